// int8 versions of the face networks (nn/quantize.h), calibrated on the
// training split: the training sketches (variant 0, augmented as trained, with
// or without wrinkles as the network was) of N grid-split training models of
// the network's own data seed, spread evenly over the split. No test model
// (grid or new-face split) is ever used.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "engine/offline/face_data.h"
#include "nn/quantize.h"
#include "nn/weights.h"

namespace s2f::engine {

struct FaceQuantizeOptions {
  std::string model_dir;
  int calibration = 64;            // training sketches
  int threads = 2;
  std::vector<std::string> keep;   // layers left as they are (nn::QuantizeOptions::keep)
  nn::QuantizeClip clip = nn::QuantizeClip::mse;
  bool shape_path = false;         // nn::QuantizeOptions::shape_path
  std::function<void(const std::string&, bool)> progress;
};

// Loads the face data of the network's data seed, then face_quantize_data.
bool face_quantize(const std::string& in_path, const FaceQuantizeOptions& o, nn::WeightsBuilder& out,
                   std::vector<nn::QuantizeLayer>& report, std::string& error);
// With the face data already loaded (its seed must be the network's).
bool face_quantize_data(const FaceData& d, const std::string& in_path, const FaceQuantizeOptions& o,
                        nn::WeightsBuilder& out, std::vector<nn::QuantizeLayer>& report, std::string& error);

// face_quantize, then the file written to `out_path`.
bool face_quantize_to_file(const std::string& in_path, const std::string& out_path, const FaceQuantizeOptions& o,
                           std::vector<nn::QuantizeLayer>& report, std::string& error);

// The network at `in_path` with its FC weights stored as `type` (bf16 or
// f16; nn::net_round_fc), written to `out_path`.
bool face_round_fc_to_file(const std::string& in_path, const std::string& out_path, nn::DType type,
                           std::string& error);

// A weights file described for people: version, kind, every tensor's dtype
// and shape, the quantisation's calibration. False with `error` when the file
// is refused (weights_open).
bool weights_describe(const std::string& path, std::string& text, std::string& error);

// The calibration models: n of d.train spread evenly over it (all of it when shorter).
std::vector<int> face_calibration_models(const FaceData& d, int n);

}  // namespace s2f::engine
