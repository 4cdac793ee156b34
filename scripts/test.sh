#!/usr/bin/env bash
# Every test: install, build, build the face model if needed, the release
# suite (CTest in build/), then the sanitizer suite (scripts/test_sanitized.sh;
# S2F_SANITIZED=0 skips it). The output ends with the last CTest summary line.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
build="${BUILD_DIR:-$root/build}"
BUILD_DIR="$build" bash "$root/scripts/model.sh"
export SKETCH2FACE_MODEL="${SKETCH2FACE_MODEL:-$build/model}"
(cd "$build" && ctest --output-on-failure -j"${S2F_TEST_JOBS:-2}" --timeout 1200)
if [ "${S2F_SANITIZED:-1}" = "1" ]; then
  bash "$root/scripts/test_sanitized.sh"
fi
