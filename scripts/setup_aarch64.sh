#!/usr/bin/env bash
# Installs what the aarch64 cross build and its emulated tests need, from
# Debian packages only (scripts/test_aarch64.sh runs it). Idempotent.
# The header-only dependencies (Eigen, nlohmann-json, stb, Catch2 2.x) come
# from the host's packages (scripts/setup.sh); the one compiled library the
# product links, tinygltf, comes as arm64 through Debian multiarch, and so do
# the C and C++ run-time libraries the emulated programs load. Multiarch
# needs the arm64 libc6 at the host libc6's exact version, so on a host
# behind the archive this also upgrades the host's libc6 (a point release).
set -euo pipefail
host=(g++-aarch64-linux-gnu qemu-user)        # cross compiler, user-mode emulator
arm64=(libtinygltf-dev:arm64                  # engine/mesh_glb.cpp (pulls libstb0:arm64)
       libc6:arm64 libstdc++6:arm64)         # run time under qemu (scripts/aarch64.cmake says why not the cross sysroot's)
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
missing=()
for p in "${host[@]}" "${arm64[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup_aarch64: all packages present"
  exit 0
fi
export DEBIAN_FRONTEND=noninteractive
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  $SUDO dpkg --add-architecture arm64
fi
echo "setup_aarch64: installing ${missing[*]}"
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
