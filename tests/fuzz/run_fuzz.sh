#!/bin/sh
# Runs one libFuzzer target of tests/fuzz (or nn's fuzz_weights) for a bounded time.
#   tests/fuzz/run_fuzz.sh TARGET [seconds] [fuzz-binary]
# Without a binary (gcc builds), configures a clang build with S2F_FUZZ=ON in
# build-fuzz/ (S2F_FUZZ_BUILD overrides the folder) and builds TARGET there.
# Reads the committed corpus tests/fuzz/corpus/TARGET (never writes it: new
# inputs go to a scratch folder; S2F_FUZZ_CAMPAIGN=1 adds them to the corpus
# instead). S2F_FUZZ_SEEDS: extra seed files (space-separated) copied in
# before the run. A hang is a unit slower than 10 s. Exit status: libFuzzer's (0 = no
# crash, leak, hang or sanitizer report). The last lines are libFuzzer's figures.
set -e
target=${1:?target}
secs=${2:-10}
bin=$3
root=$(cd "$(dirname "$0")/../.." && pwd)
if [ -z "$bin" ]; then
  command -v clang++ >/dev/null || { echo "run_fuzz.sh: clang++ not installed, skipped"; exit 0; }
  dir=${S2F_FUZZ_BUILD:-$root/build-fuzz}
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DS2F_FUZZ=ON -DS2F_BUILD_BENCH=OFF >/dev/null
  cmake --build "$dir" --target "$target" -j2 >/dev/null
  bin=$(find "$dir" -name "$target" -type f -perm -u+x | head -n 1)
fi
corpus="$root/tests/fuzz/corpus/$target"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/new" "$work/seeds" "$corpus"
for f in ${S2F_FUZZ_SEEDS:-}; do cp "$f" "$work/seeds/"; done
out="$work/new"
[ "${S2F_FUZZ_CAMPAIGN:-0}" = "1" ] && out="$corpus"
# Targets with an LLVMFuzzerInitialize (fuzz_weights, fuzz_model_files) write
# small valid files into $work/seeds first.
TMPDIR="$work" S2F_FUZZ_SEED_DIR="$work/seeds" "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
  -print_final_stats=1 -artifact_prefix="$work/" "$out" "$corpus" "$work/seeds" 2>"$work/log" || {
  rc=$?
  tail -n 40 "$work/log"
  for a in "$work"/crash-* "$work"/timeout-* "$work"/leak-* "$work"/oom-*; do
    [ -f "$a" ] && cp "$a" "$root/" && echo "run_fuzz.sh: reproducer saved as $root/$(basename "$a")"
  done
  exit $rc
}
grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)|^stat::|Done [0-9]+ runs' "$work/log" | tail -n 8
