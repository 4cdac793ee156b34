#!/bin/sh
# Deformation benchmark: ours beside CHOLMOD and CGAL on the same mesh and handles.
#   bench/run_deform.sh [build-dir] [repeats]      (default: build, 50)
# The machine has 2 cores: run it when nothing else is compiling.
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
repeats=${2:-50}
"$here/setup_deform.sh"
cmake -S "$here/.." -B "$build" -DS2F_BENCH_PEERS=ON >/dev/null
cmake --build "$build" --target deform_peers -j2
"$build/deform_peers" --repeats "$repeats"
