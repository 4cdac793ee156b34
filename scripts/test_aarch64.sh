#!/usr/bin/env bash
# The aarch64 port's check (docs/porting.md): installs the cross tools,
# cross-builds the whole product with scripts/aarch64.cmake into
# build-aarch64/ (headless: -DS2F_GUI=OFF), and runs the test suite under
# qemu-aarch64, where the op-versus-reference tests run on the NEON kernels
# (tests/nn/ops.cpp and tests/base/cpu_features.cpp assert that NEON is the
# level in force). Run before every release of the weights.
#
# Left out under emulation (arch-independent, or x86 by construction):
#   fuzz targets   the clang side build is a host (x86-64) build
#   cli/bad_inputs its bash driver execs the binary directly (no binfmt_misc
#                  here), and it checks argument handling, not kernels
#   five engine tests over the 25,000-model training data (training resumed,
#                  held-out faces, the committed networks' check figures, the
#                  split, the Gram-matrix loss): 100 to 700 s each natively,
#                  hours under qemu; they exercise the same kernels as the
#                  nn/ tests on more data. S2F_AARCH64_ALL=1 runs them too.
#   the checks of the recorded sessions' mesh checksums
#                  (engine/...every recorded session replays to its checksum,
#                  engine/...restamp rewrites only the checksum,
#                  cli/session_check_*, cli/infer_session_glb,
#                  cli/session_restamp; cli/json_paths, cli/eval_drawings and that one have drivers (bash, python) that exec the
#                  binary directly): a checksum
#                  holds on the build and machine that recorded it only
#                  (docs/session_format.md, "Determinism"), and the NEON
#                  kernels round differently (measured: initial.json replays
#                  to 716c997c3ef2a535, the file says c31e873f3ff3cb4f).
#                  The sessions still replay through the other session tests.
# S2F_AARCH64_TESTS=REGEX runs only the matching tests (ctest -R);
# S2F_TEST_JOBS sets the parallel tests (2), S2F_BUILD_JOBS the build's.
# The output ends with CTest's summary line and the wall time of the run.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build-aarch64}"
bash "$root/scripts/setup.sh"          # host side: header-only libraries, cmake, ninja
bash "$root/scripts/setup_aarch64.sh"  # cross compiler, qemu-user, arm64 tinygltf

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$root/scripts/aarch64.cmake" \
  -DCMAKE_BUILD_TYPE=Release -DS2F_GUI=OFF -DS2F_EXCLUDE_SOURCES= \
  "${launcher[@]}" >/dev/null
cmake --build "$build" -j"${S2F_BUILD_JOBS:-$(nproc)}"
file "$build/sketch2face" | grep -q "ARM aarch64" || { echo "test_aarch64: $build/sketch2face is not an aarch64 binary"; exit 1; }

# The programs load the arm64 multiarch loader and libraries
# (/lib/aarch64-linux-gnu); no QEMU_LD_PREFIX: scripts/aarch64.cmake says why.
unset QEMU_LD_PREFIX
# The model folder is data: little-endian float32 and the checksummed formats
# of docs/, read the same on aarch64 (little-endian) as on x86-64.
export SKETCH2FACE_MODEL="${SKETCH2FACE_MODEL:-$root/build/model}"
[ -d "$SKETCH2FACE_MODEL" ] || echo "test_aarch64: no model folder at $SKETCH2FACE_MODEL (scripts/model.sh builds it natively); model tests will fail"
unset S2F_ISA  # the default must be NEON (the tests check it)

select=()
[ -n "${S2F_AARCH64_TESTS:-}" ] && select=(-R "$S2F_AARCH64_TESTS")
cd "$build"
start=$(date +%s)
set +e
skip='^(nn/fuzz_|engine/fuzz_|fuzz/|cli/bad_inputs$)'
skip="$skip|^engine/session files: (every recorded session replays to its checksum|restamp rewrites only the checksum)"
skip="$skip|^cli/(session_check_.*|infer_session_glb|session_restamp|json_paths|eval_drawings)\$"
heavy='^engine/(face training stopped|infer on held-out faces|the committed face networks load|the split holds out|the Gram-matrix vertex loss)'
[ "${S2F_AARCH64_ALL:-0}" = "1" ] || skip="$skip|$heavy"
ctest --output-on-failure -j"${S2F_TEST_JOBS:-2}" --timeout 3000 -E "$skip" "${select[@]}"
rc=$?
set -e
echo "test_aarch64: qemu-aarch64 run took $(( $(date +%s) - start )) s wall"
exit $rc
