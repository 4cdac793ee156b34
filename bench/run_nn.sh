#!/bin/sh
# nn benchmark: our kernels and networks (sketch2face bench --only nn), then the
# same networks in libtorch and OpenCV dnn beside ours (nn_peers), which exits
# non-zero if any engine's outputs disagree with ours.
#   bench/run_nn.sh [build-dir] [runs]      (default: build, 200)
# The machine has 2 cores: run it when nothing else is compiling.
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
runs=${2:-200}
"$here/setup.sh"
cmake -S "$here/.." -B "$build" -DS2F_BENCH_PEERS=ON >/dev/null
cmake --build "$build" --target sketch2face nn_peers -j2
echo "== sketch2face bench --only nn --runs $runs"
"$build/sketch2face" bench --only nn --runs "$runs"
echo
echo "== nn_peers --runs $runs"
"$build/nn_peers" --runs "$runs"
