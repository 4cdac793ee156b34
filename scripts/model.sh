#!/usr/bin/env bash
# Builds the face model folder (database, bilinear core from the committed
# weights/face_modes.txt) unless it is already there. Model folder:
# $SKETCH2FACE_MODEL, else <build>/model.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
model="${SKETCH2FACE_MODEL:-$build/model}"
if [ -f "$model/db.json" ] && [ -f "$model/face_model.bin" ] && [ -f "$model/face_factor.bin" ] && [ "$model/db.json" -nt "$root/weights/face_modes.txt" ]; then
  # A folder built before infer's fit had its linear face space and jaw
  # contour gets only those.
  { [ -f "$model/linear_model.bin" ] && [ -f "$model/jaw.txt" ]; } || "$build/sketch2face" db linear --out "$model"
  echo "model: $model is built"
  exit 0
fi
"$build/sketch2face" db build --out "$model"
