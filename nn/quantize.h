// int8 quantisation of a trained network (post-training, no retraining):
// per-output-channel symmetric weights (scale = max |row| / 127) and one
// activation step per layer input (its maximum over a calibration set / 127).
// A layer becomes int8 when its input is a feature map or vector the
// calibration saw only >= 0 (ReLU outputs); the first conv (the one-channel
// image) and the FCs reading the shape code stay as they were, and by default
// so do the later FCs of the shape-code path (`<b>.shape<d>`): measured on
// the shipped PixelShapeCNN, their 7-bit inputs cost 0.05-0.07 mm of the
// eval's p95 column, every other layer together about 0.01 (nn/README.md).
#pragma once
#include <string>
#include <vector>

#include "base/thread_pool.h"
#include "nn/net.h"
#include "nn/weights.h"

namespace s2f::nn {

enum class QuantizeClip {
  max,  // step = largest calibration input / 127: nothing clips
  mse,  // the clip level (0.2 to 1 x the largest) with the least squared error over the calibration inputs
};

struct QuantizeOptions {
  std::vector<std::string> keep;   // layers (parameter prefixes: "u.out") to leave as they are
  QuantizeClip clip = QuantizeClip::mse;
  bool shape_path = false;         // quantise the shape-code path's later FCs too
  std::string calibration;         // recorded in the file (quant.calibration)
};

struct QuantizeLayer {
  std::string name;
  bool int8 = false;
  float input_max = 0;  // over the calibration set
  float step = 0;       // the activation step chosen (int8 layers)
  std::string why;      // when not int8
};

// One calibration input: a network image (input_size^2, or empty) and a shape code (or empty).
struct QuantizeSample {
  std::vector<float> image, shape;
};

// The quantised file of `f` (metadata and untouched tensors copied) in `out`.
// False with "net_quantize: ..." for a file that does not build, is already
// int8, or no calibration sample.
bool net_quantize(const WeightsFile& f, const std::vector<QuantizeSample>& calibration, const QuantizeOptions& opt,
                  ThreadPool* pool, WeightsBuilder& out, std::vector<QuantizeLayer>& report, std::string& error);

// The file of `f` with every FC layer's weights stored as `type` (bf16 or
// f16, rounded to nearest), everything else copied. Halves the FC bytes, the
// memory-bound part of a small network's pass; its cost is measured by eval
// (nn/README.md). False with "net_round_fc: ..." for a file that does not
// build, an int8 FC, or a type that is neither.
bool net_round_fc(const WeightsFile& f, DType type, WeightsBuilder& out, std::string& error);

}  // namespace s2f::nn
