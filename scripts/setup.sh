#!/usr/bin/env bash
# Installs what sketch2face needs to build and test, from Debian packages only.
# Idempotent: installs nothing when everything is present. Run as root (or with sudo).
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config        # toolchain
  libeigen3-dev                           # dense and sparse linear algebra (geom)
  libglfw3-dev libglm-dev libimgui-dev    # window, maths and UI of the desktop app
  libxi-dev                               # the desktop app's pen pressure on X11 (XInput 2; GLFW 3.3 has no pressure API)
  libstb-dev                              # PNG read/write
  nlohmann-json3-dev                      # strict JSON: session files, stroke files, ICT vertex_indices.json, the independent gesture set
  libtinygltf-dev                         # .glb face meshes (engine/mesh_glb.cpp)
  catch2                                  # unit tests
  python3                                 # tests only: the tests/cli/*.py checks (standard library only)
  xvfb xauth libgl1-mesa-dri              # the desktop app's window tests: virtual X server, Mesa's software OpenGL
  clang libclang-rt-14-dev                # the sanitizer build: ASan, UBSan, libFuzzer targets (scripts/test_sanitized.sh)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
