#!/bin/sh
# Installs the deformation benchmark peers (never linked into the product):
# CHOLMOD (SuiteSparse) and CGAL's Surface_mesh_deformation, for
# bench/deform_peers. Idempotent: does nothing when both are present.
set -e
need=""
dpkg -s libsuitesparse-dev >/dev/null 2>&1 || need="$need libsuitesparse-dev"
dpkg -s libcgal-dev >/dev/null 2>&1 || need="$need libcgal-dev"
if [ -z "$need" ]; then
  echo "bench/setup_deform.sh: peers already installed"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends $need
