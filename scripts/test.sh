#!/usr/bin/env bash
# Every test: install, build, build the face model if needed, run CTest.
# The output ends with CTest's summary line.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
build="${BUILD_DIR:-$root/build}"
[ "${S2F_SANITIZE:-0}" = "1" ] && build="${BUILD_DIR:-$root/build-asan}"
BUILD_DIR="$build" bash "$root/scripts/model.sh"
export SKETCH2FACE_MODEL="${SKETCH2FACE_MODEL:-$build/model}"
cd "$build"
ctest --output-on-failure -j"${S2F_TEST_JOBS:-2}" --timeout 1200
