#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install, build, build the face
# model, then open the desktop app when there is a display (and the build has
# it), else run the headless demo (a mesh and a picture in the model folder).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
bash "$root/scripts/model.sh"
bin="${BUILD_DIR:-$root/build}/sketch2face"
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && "$bin" ui --help >/dev/null 2>&1 &&
   grep -q "S2F_GUI:BOOL=ON" "${BUILD_DIR:-$root/build}/CMakeCache.txt" 2>/dev/null; then
  exec "$bin" ui
fi
echo "run: no display (or a build without the desktop app): the headless demo instead"
"$bin" demo
