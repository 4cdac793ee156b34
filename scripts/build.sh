#!/usr/bin/env bash
# Configures and builds sketch2face (Release, -O3) into build/ (or $BUILD_DIR).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -G Ninja -DS2F_EXCLUDE_SOURCES= >/dev/null
cmake --build "$build" -j"$(nproc)"
echo "build: $build"
