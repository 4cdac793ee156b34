#!/usr/bin/env bash
# The sanitizer suite: a clang build of the whole tree with ASan, UBSan and
# float-cast-overflow, any report fatal (S2F_FUZZ=ON, -O1) in build-san/ (or
# $SAN_BUILD_DIR), then CTest there: the unit tests (less the minutes-long
# training and evaluation ones, which the release suite runs), the bad-input
# table, and every reader's libFuzzer target for a bounded time.
# Needs the model folder of the release build ($SKETCH2FACE_MODEL).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SAN_BUILD_DIR:-$root/build-san}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DS2F_FUZZ=ON -DS2F_BUILD_BENCH=OFF -DS2F_GUI=OFF -DS2F_EXCLUDE_SOURCES= >/dev/null
cmake --build "$build" -j"$(nproc)"
echo "build: $build"
cd "$build"
# Left to the release suite (CI must stay under 30 minutes): the tests that
# train or evaluate for 20 s or more there (five to fifteen times that under
# ASan at -O1: the linear probes took 701 s), the accuracy checks that take
# 15 s or more under ASan and read no outside input, and the engine's replay
# of every recorded session (cli/session_check_* replay each one here too).
# The desktop app is left out of this build (S2F_GUI=OFF): LeakSanitizer
# would report Mesa's and GLFW's allocations, not ours.
slow='linear probes: the handles|network trained on curve samples|network trained on snapped shape inputs|training sketches can carry the shape input|floor of a full-rank model|blendshape axis: the floor|face training stopped|step 3 under Adam|fresh faces follow|eval_drawings|committed face networks load|held-out faces redrawn|Gram-matrix vertex loss|split holds out|AlexNet-width PixelShapeCNN|front view tells: exact|front view tells: the same faces|front view tells: curves left out|database is deterministic|calibrated on the training split only|gesture set: the shipped classifier|factored core stays within|every recorded session replays'
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}" \
  ctest --output-on-failure -j"${S2F_TEST_JOBS:-2}" --timeout 1500 -E "$slow"
