#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install, build, build the face
# model, then run the headless demo (a mesh and a picture in the model folder).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
bash "$root/scripts/model.sh"
"${BUILD_DIR:-$root/build}/sketch2face" demo
