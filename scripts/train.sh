#!/usr/bin/env bash
# Trains the shipped face networks into weights/ (about 2 hours on 2 cores):
# PixelShapeCNN (about 67 min) on the full budget, the ablation networks on a
# shorter one (9-14 min each; ShapeNN 10). Resumable: rerun after an interruption and each run continues
# from its checkpoints (weights/<net>.s2fw.ckpt.*); finished networks are kept.
# Needs the model folder (scripts/model.sh). Logs: weights/<net>.s2fw.log.csv.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$(realpath -m "${BUILD_DIR:-$root/build}")/sketch2face"
cd "$root"  # the commands recorded in the weights files name weights/ relative to it
train() {  # net epochs rates [more options]
  local out="$root/weights/$1.s2fw" net="$1" epochs="$2" rates="$3"
  shift 3
  # The weights file is written only when all three steps are done.
  if [ -f "$out" ]; then echo "train: $out exists (remove it to retrain), skipped"; return; fi
  "$bin" train --net "$net" --epochs "$epochs" --lr "$rates" --seed 1 --data-seed 1 --json "$@"
}
# PixelCNN first: PixelShapeCNN trains on the shape inputs it snaps.
nets="${*:-pixel_cnn pixel_shape_cnn pixel_cnn_wrinkle pixel_cnn_single shape_nn}"
# Step 3 starts with epochs of the FC layers on cached conv features (cheap):
# PixelShapeCNN 120 on 8 sketches per model, then all layers for 24 more; the
# image ablations 60 on 3 sketches per model and stop there (a shorter
# budget). ShapeNN has no convs: 165 epochs on the shipped network's data.
head="--head-epochs 60 --head-lr 0.01"
# PixelShapeCNN learns faces, not the database's grid: 16,000 faces drawn
# afresh from the ICT model beside the database's meshes (its interpolated
# faces left out) and sketches in varied drawing conventions, a quarter of
# them with the jaw line as the outline. Its shape input is the one infer
# makes: PixelCNN's curves snapped onto each training sketch. PixelCNN
# (infer's first pass) and the other ablation networks keep the paper's data:
# on data version 2 PixelCNN moved infer 0.1 mm nearer in four drawing
# styles and 0.45 farther in the detailed one; with the jaw outline as well,
# the pair gains in the independent styles but reads a plain long face's
# head outline as a jaw line (docs/training.md).
faces="--fresh 16000 --no-interpolated --conventions"
for n in $nets; do
  case "$n" in
    pixel_shape_cnn)
      if [ ! -f weights/pixel_cnn.s2fw ]; then echo "train: pixel_shape_cnn needs weights/pixel_cnn.s2fw first" >&2; exit 1; fi
      train "$n" 3,5,48 0.01,0.01,0.001 --sketches 8 --head-epochs 120 --head-lr 0.01 $faces \
        --jaw-outline 0.25 --snapped-from weights/pixel_cnn.s2fw
      # Shipped with its FC weights in bf16: half their bytes, the part of a
      # pass that waits on memory, for at most 0.005 mm (nn/README.md).
      "$bin" weights round "$root/weights/$n.s2fw" -o "$root/weights/$n.s2fw" --fc bf16 ;;
    pixel_cnn) train "$n" 3,5,0 0.01,0.01,0.001 $head ;;
    pixel_cnn_single) train "$n" 3,5,0 0.01,0.01,0.001 $head ;;
    pixel_cnn_wrinkle) train "$n" 2,5,0 0.01,0.01,0.001 $head ;;
    shape_nn) train "$n" 0,5,165 0.01,0.01,0.01 --sketches 12 ;;
  esac
done
