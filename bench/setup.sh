#!/bin/sh
# Installs the benchmark peers (never linked into the product): libtorch and
# OpenCV's dnn module for bench/nn_peers. Idempotent: does nothing when present.
set -e
need=""
dpkg -s libtorch-dev >/dev/null 2>&1 || need="$need libtorch-dev"
dpkg -s libopencv-dev >/dev/null 2>&1 || need="$need libopencv-dev"
if [ -z "$need" ]; then
  echo "bench/setup.sh: peers already installed"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends $need
