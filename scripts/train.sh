#!/usr/bin/env bash
# Trains the shipped face networks into weights/ (about 1.5 hours on 2 cores):
# (step 1 of PixelShapeCNN: 3.5 min; its steps 2-3: 30 min; each ablation 12-18 min)
# PixelShapeCNN on the full budget, the ablation networks on a shorter one.
# Resumable: rerun after an interruption and each run continues from its
# checkpoints (weights/<net>.s2fw.ckpt.step1..3); finished networks are kept.
# Needs the model folder (scripts/model.sh). Logs: weights/<net>.s2fw.log.csv.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${BUILD_DIR:-$root/build}/sketch2face"
train() {  # net epochs
  local out="$root/weights/$1.s2fw"
  # The weights file is written only when all three steps are done.
  if [ -f "$out" ]; then echo "train: $out exists (remove it to retrain), skipped"; return; fi
  "$bin" train --net "$1" --epochs "$2" --lr 0.01,0.01,0.01 --seed 1 --data-seed 1 --json
}
# Step 1 (the classifier) is the same network, seed and data for every net
# that reads sketches with wrinkles, so they start from PixelShapeCNN's.
share_step1() {
  local from="$root/weights/pixel_shape_cnn.s2fw.ckpt.step1" to="$root/weights/$1.s2fw.ckpt.step1"
  if [ -f "$from" ] && [ ! -f "$to" ] && [ ! -f "$root/weights/$1.s2fw" ]; then cp "$from" "$to"; fi
}
nets="${*:-pixel_shape_cnn pixel_cnn pixel_cnn_wrinkle pixel_cnn_single shape_nn}"
for n in $nets; do
  case "$n" in
    pixel_shape_cnn) train "$n" 3,3,14 ;;
    pixel_cnn|pixel_cnn_single) share_step1 "$n"; train "$n" 3,2,5 ;;
    pixel_cnn_wrinkle) train "$n" 2,2,5 ;;
    shape_nn) train "$n" 0,3,14 ;;
  esac
done
