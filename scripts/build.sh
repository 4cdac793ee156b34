#!/usr/bin/env bash
# Configures and builds sketch2face (Release, -O3) into build/ (or $BUILD_DIR).
# S2F_SANITIZE=1 builds with AddressSanitizer + UBSan into build-asan/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
extra=()
if [ "${S2F_SANITIZE:-0}" = "1" ]; then
  build="${BUILD_DIR:-$root/build-asan}"
  extra+=(-DS2F_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo)
fi
cmake -S "$root" -B "$build" -G Ninja -DS2F_EXCLUDE_SOURCES= -DS2F_FUZZ_TESTS="${S2F_FUZZ_TESTS:-OFF}" "${extra[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)"
echo "build: $build"
