#!/bin/sh
# Runs the weights-loader fuzzer for a bounded time.
#   nn/fuzz/run_fuzz.sh [seconds] [fuzz-binary]
# Without a binary (gcc builds), configures a clang build in build-fuzz/ and
# builds only fuzz_weights there (S2F_FUZZ_BUILD overrides the directory). Exit status: libFuzzer's (0 = no crash).
set -e
secs=${1:-20}
bin=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
if [ -z "$bin" ]; then
  command -v clang++ >/dev/null || { echo "run_fuzz.sh: clang++ not installed, skipped"; exit 0; }
  dir=${S2F_FUZZ_BUILD:-$root/build-fuzz}
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DS2F_FUZZ=ON >/dev/null
  cmake --build "$dir" --target fuzz_weights -j2
  bin="$dir/nn/fuzz_weights"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus"
S2F_FUZZ_SEED_DIR="$work/corpus" "$bin" -max_total_time="$secs" -max_len=8192 -rss_limit_mb=2048 \
  -artifact_prefix="$work/" "$work/corpus"
