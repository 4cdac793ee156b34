// Training of the face regression networks (paper 4.4) with the project's
// own trainer (nn/train), in the paper's three steps:
//   1. the image part as a classifier of the 600 identity rows and 25
//      expressions (softmax, pack models only: interpolated faces have no class);
//   2. u-v regression (L2 to the scaled mode rows) with the convolutions frozen;
//   3. the vertex loss, sum_i w_i |V_i(u, v) - g_i|^2 with
//      w_i = handle_weight on curve-handle vertices, 1 elsewhere, through the
//      precomputed Gram matrix (engine/offline/face_data.h, VertexLoss): optionally
//      first on the fully connected layers alone (head_epochs, convolutions
//      still frozen), then over all layers.
// ShapeNN has no image and skips step 1 (and freezes nothing in step 2).
// Outputs are trained in the whitened code space of CodeMap (face_data.h),
// where step 2's L2 loss is the vertex loss linearised at the mean code; the
// map is folded into the output layers when the weights are written, so the
// file's "u" and "v" are the bilinear model's codes.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "engine/offline/face_data.h"
#include "nn/net_config.h"
#include "nn/train/train_net.h"

namespace s2f::engine {

// The networks of the ablation table (paper 7.3).
struct FaceVariant {
  std::string name;   // pixel_shape_cnn, pixel_cnn, pixel_cnn_wrinkle, shape_nn, pixel_cnn_single
  nn::NetConfig config;
  bool wrinkles = true;  // sketches with wrinkle lines (false: PixelCNN-Wrinkle)
  bool image() const { return config.input_size > 0; }
  bool shape() const { return config.shape_dim > 0; }
};
bool face_variant(const std::string& name, FaceVariant& out, std::string& error);
const char* const kFaceVariants[] = {"pixel_shape_cnn", "pixel_cnn", "pixel_cnn_wrinkle", "shape_nn",
                                     "pixel_cnn_single"};

struct FaceTrainOptions {
  std::string variant = "pixel_shape_cnn";
  std::string model_dir;
  std::string out;         // weights file
  std::string checkpoint;  // base path (default out + ".ckpt"): <base>.step1..3, resumed
  std::string log;         // training curve CSV (default out + ".log.csv"), appended
  uint64_t seed = 1;       // weights and shuffling
  uint64_t data_seed = 1;  // split and augmentation
  int sketch_variants = 3; // augmented sketches per training model (cached)
  int epochs[3] = {2, 2, 8};
  float lr[3] = {0.01f, 0.003f, 0.003f};  // base rates; x0.1 at 70% and 90% of each step
  // Step 3 starts with this many epochs of the fully connected layers alone
  // (convolutions still frozen, their features computed once), at head_lr
  // with its own decay, then runs epochs[2] over all layers. The FC layers
  // need many epochs and the convs cost 95% of an all-layer step.
  int head_epochs = 0;
  float head_lr = 0.01f;
  int batch = 50;
  double clip = 5;         // global gradient-norm clip (0: none)
  bool clip_per_tensor = false;  // clip each tensor to clip / sqrt(tensors) instead
  bool adam = false;       // step 3's all-layer epochs use Adam (nn/train/adam.h) at lr[2], not SGD
  int threads = 2;
  double handle_weight = 5;
  int checkpoint_every = 100;  // steps
  int max_steps = -1;          // stop (checkpointed) after this many steps in this run
  int limit_models = 0;        // train on the first N training models only (tests; 0: all)
  int fresh_faces = 0;         // fresh training faces beside the database's (face_data.h)
  bool train_interpolated = true;  // the database's interpolated faces in the training set
  bool conventions = false;    // drawing conventions in the training sketches (drawing_conventions.h)
  double jaw_outline = 0;      // with conventions: the share drawn with the jaw as the outline (needs fresh faces)
  double extra_lines = 0;      // with conventions: ConventionParams::extra_lines (pupils, double brows, folds)
  double rule_ears = 0;        // with conventions: ConventionParams::rule_ears (ears by the common rule)
  bool shape_samples = false;  // the shape input is the curves' samples, not the code (FaceRegressor)
  std::string snapped_from;    // a PixelCNN: shape inputs as infer's first round makes them (sketch_set_snap)
  int val_models = 500;        // test models scored at the end of each epoch (the curve):
                               // the new-face split's when there are fresh faces, else the grid's
  std::string command;         // recorded in the weights file
  std::function<void(const std::string& line, bool final)> progress;
};

struct FaceTrainReport {
  bool finished = false;
  int64_t steps = 0;
  double seconds = 0;       // this run, all steps
  double seconds_data = 0;  // loading and rendering
  double val_rms_mm = 0;    // last validation figure (weighted RMS, ICT mm)
};

bool face_train(const FaceTrainOptions& options, FaceTrainReport& report, std::string& error);

// The shape code's entries differ in scale by 10x and are small (mode rows
// of an orthonormal basis), so the layers reading them would train far slower
// than the rest: they are standardised over the training sketches while
// training, and the standardisation is folded into those layers when the
// weights are written (the file reads the raw code).
struct InputNorm {
  std::vector<float> mean, inv_std;  // per code entry
};
InputNorm shape_input_norm(const SketchSet& set);
void normalise_code(const InputNorm& n, const float* code, float* out);
// x' = (x - mean) * inv_std folded into every FC of `t` reading the shape
// input: W' = W diag(inv_std), bias' = bias - W' mean.
void fold_input_norm(nn::train::TrainNet& t, const InputNorm& n);

}  // namespace s2f::engine
