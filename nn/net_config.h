// What a network is: the description stored in a weights file's metadata
// (docs/weights_format.md, "Network metadata"), read and written here.
//
// Every network is  [image -> convs -> flatten | shape code] -> shared FCs ->
// branches; a branch is hidden FCs, then (optionally) the shape code through
// its own FC concatenated before the branch's output FC, then optionally softmax.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "nn/dtype.h"
#include "nn/weights.h"

namespace s2f::nn {

struct ConvLayerConfig {
  int channels = 0, kernel = 0, stride = 1, pad = 0, groups = 1;
  bool relu = true;
  bool pool = false;  // max pool (pool_size, pool_stride) after the ReLU
};

struct BranchConfig {
  std::string name;      // output name: "u", "v", "id", "expr", "class"
  std::vector<int> fc;   // hidden FC widths (ReLU after each)
  int shape_fc = 0;      // width of the shape-code FCs concatenated before the output (0: none)
  int out = 0;           // output width
  bool softmax = false;
  int shape_depth = 1;   // how many shape-code FCs, one after the other (ReLU after each)
};

struct NetConfig {
  std::string kind;      // pixel_shape_cnn, pixel_cnn, pixel_cnn_single, shape_nn,
                         // gesture_cnn, classifier
  int input_size = 256;  // square single-channel image, 1 = line, 0 = background (0 = no image)
  int shape_dim = 0;     // shape-code length (66 for the face networks, 0 = no shape input)
  int pool_size = 3, pool_stride = 2;
  std::vector<ConvLayerConfig> convs;
  std::vector<int> fc;   // shared FC widths after the convs (ReLU after each)
  std::vector<BranchConfig> branches;
  // Provenance, stored verbatim.
  std::string train_command, data_version;
  int64_t seed = 0;
};

// Presets. `full`: the paper's AlexNet widths (96-256-384-384-256, FC-4096,
// AlexNet's two groups in conv2/4/5); otherwise the small shipped widths.
NetConfig net_config_pixel_shape_cnn(bool full);
NetConfig net_config_pixel_cnn(bool full);
NetConfig net_config_pixel_cnn_single(bool full);
NetConfig net_config_shape_nn(bool full);
NetConfig net_config_classifier(bool full);  // training step 1: 600 + 25 softmax outputs
NetConfig net_config_gesture_cnn();
// Preset by kind name; false if unknown.
bool net_config_preset(const std::string& kind, bool full, NetConfig& out);

// Checks the description is consistent and is the network its kind claims
// to be; also derives every layer size (convs must leave >= 1 pixel).
bool net_config_validate(const NetConfig& c, std::string& error);

void net_config_to_metadata(const NetConfig& c, WeightsBuilder& b);
bool net_config_from_metadata(const WeightsFile& f, NetConfig& out, std::string& error);

// One parameter tensor the network expects: name and OIHW / [out][in] shape.
struct ParamSpec {
  std::string name;
  std::vector<int64_t> dims;
  bool fc_weight;  // may be f32, f16 or bf16; all others are f32
};
std::vector<ParamSpec> net_config_params(const NetConfig& c);
// Tensor base name of shape FC `d` (0-based) of a branch: "u.shape", "u.shape2", ...
std::string shape_fc_name(const std::string& branch, int d);

// Random weights (He-uniform, seeded) for tests and the bench, FC weights in `fc_type`.
void net_config_random_weights(const NetConfig& c, uint64_t seed, DType fc_type,
                               WeightsBuilder& b);

}  // namespace s2f::nn
