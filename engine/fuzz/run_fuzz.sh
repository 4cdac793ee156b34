#!/bin/sh
# Runs the session-file fuzzer for a bounded time, seeded with the recorded
# sessions (tests/data/sessions/).
#   engine/fuzz/run_fuzz.sh [seconds] [fuzz-binary]
# Without a binary (gcc builds), configures a clang build (S2F_FUZZ_BUILD, else
# build-fuzz/) and builds only fuzz_session_file there. Exit status: libFuzzer's.
set -e
secs=${1:-20}
bin=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
if [ -z "$bin" ]; then
  command -v clang++ >/dev/null || { echo "run_fuzz.sh: clang++ not installed, skipped"; exit 0; }
  dir=${S2F_FUZZ_BUILD:-$root/build-fuzz}
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DS2F_FUZZ=ON >/dev/null
  cmake --build "$dir" --target fuzz_session_file -j2
  bin="$dir/engine/fuzz_session_file"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus"
cp "$root"/tests/data/sessions/*.json "$root"/tests/data/session_malformed.json "$work/corpus/"
"$bin" -max_total_time="$secs" -max_len=65536 -rss_limit_mb=2048 -artifact_prefix="$work/" "$work/corpus"
