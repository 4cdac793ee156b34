// A trainable network built from the same nn::net_config the inference engine
// runs: fp32 parameters in the canonical layout of net_config_params()
// (conv OIHW, FC [out][in], flattened conv features in C,H,W order), a forward
// pass that keeps what the backward pass needs, and the backward pass.
//
// Layout: plain CHW per sample (no channel blocking); a conv is im2col +
// sgemm per sample and group, an FC one sgemm per shard.
// Threads: the batch is cut into a fixed number of shards (train_options::
// shards); each shard has its own activations and gradient buffers and the
// shard gradients are summed in shard order, so a run is bit-identical for a
// seed whatever the thread count or scheduling.
//
//   train_net t;  train_net_init(config, {}, seed, t, error);
//   train_forward(t, batch, images, shapes, &pool);   // logits in t.outputs
//   softmax_xent(...) -> t.d_outputs;  train_backward(t, &pool);  sgd_step(...)
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "nn/net_config.h"
#include "nn/thread_pool.h"
#include "nn/weights.h"

namespace s2f::nn::train {

// xoshiro256** seeded by splitmix64: the same numbers everywhere.
struct train_rng {
  uint64_t s[4];
  explicit train_rng(uint64_t seed = 0);
  uint64_t next();
  double uniform();  // [0, 1)
  double normal();   // N(0, 1), Box-Muller (no cached pair: state is just s)
};

struct train_param {
  std::string name;
  std::vector<int64_t> dims;  // as net_config_params()
  std::vector<float> value, grad, momentum;
  bool frozen = false;  // no gradient, no update (training step 2 freezes the convs)
  bool decay = true;    // weight decay applies (weights yes, biases no)
};

enum class layer_op { conv, maxpool, fc, concat };
constexpr int kTrainImage = -1, kTrainShape = -2;  // layer inputs

struct train_layer {
  layer_op op;
  std::string name;
  int in0 = kTrainImage, in1 = kTrainImage;
  int c = 0, h = 1, w = 1;  // output shape (vectors: c x 1 x 1)
  // conv: input ic x ih x iw; fc: in -> c
  int ic = 0, ih = 0, iw = 0, k = 0, stride = 1, pad = 0, groups = 1, in = 0;
  int pool_k = 0, pool_stride = 0;
  bool relu = false;
  int weight = -1, bias = -1;  // indices into params
  bool needs_input_grad = true;  // false below the first trainable layer
  int64_t size() const { return int64_t(c) * h * w; }
};

struct train_options {
  int shards = 2;  // fixed split of every batch (part of the result's definition)
};

// Per-shard run state.
struct train_shard {
  int begin = 0, count = 0;                // samples [begin, begin + count) of the batch
  std::vector<std::vector<float>> act;     // per layer: count x size
  std::vector<std::vector<float>> dact;    // per layer: count x size
  std::vector<std::vector<int32_t>> arg;   // maxpool layers: argmax input index per output
  std::vector<std::vector<float>> grad;    // per param
  std::vector<float> col, dcol;            // im2col buffers
};

struct train_net {
  net_config config;
  train_options options;
  std::vector<train_param> params;
  std::vector<train_layer> layers;
  std::vector<int> branch_out;   // per branch: layer index of its output FC (logits)
  std::vector<train_shard> shards;
  int batch = 0;
  const float* images = nullptr;  // batch x input_size^2 (last forward)
  const float* shapes = nullptr;  // batch x shape_dim
  // Per branch, batch x out: the output FC's values (logits for a softmax
  // branch) after train_forward; the caller fills d_outputs before backward.
  std::vector<std::vector<float>> outputs, d_outputs;
};

// Builds the network for `config` (validated) with He-normal weights and zero
// biases drawn from `seed`. False with error for an invalid config.
bool train_net_init(const net_config& config, const train_options& opt, uint64_t seed,
                    train_net& out, std::string& error);
// Replaces parameter values with the same-named tensors of `f` (any of them;
// `required` = all must be present with the right shapes).
bool train_net_load_params(const weights_file& f, bool required, train_net& t, std::string& error);
train_param* train_net_find(train_net& t, const std::string& name);
// Freezes (or unfreezes) every parameter whose name starts with `prefix`.
void train_net_freeze(train_net& t, const std::string& prefix, bool frozen);

// Forward pass of `batch` samples (images: batch x input_size^2, 1 = line;
// shapes: batch x shape_dim; either null when the network has none).
// The inputs must stay alive until train_backward.
void train_forward(train_net& t, int batch, const float* images, const float* shapes,
                   thread_pool* pool);
// Frozen convolutions give the same features every epoch, so a training step
// that freezes them can compute them once per sketch and train the rest:
// the index of the layer holding the flattened conv features (the last conv
// or pool layer; -1 without an image) ...
int train_net_feature_layer(const train_net& t);
// ... the features of `batch` images (features: batch x that layer's size) ...
void train_features(train_net& t, int batch, const float* images, float* features, thread_pool* pool);
// ... and the forward pass from them (the image layers are skipped: they must
// be frozen before train_backward). Same outputs as train_forward.
void train_forward_features(train_net& t, int batch, const float* features, const float* shapes,
                            thread_pool* pool);
// Backward pass from t.d_outputs (dLoss/d output FC values, batch x out per
// branch): fills params[i].grad (summed over the batch; frozen params left 0).
void train_backward(train_net& t, thread_pool* pool);

// The output as the inference engine gives it (softmax applied where the
// branch has one), branch b, sample i: out[] of the branch width.
void train_net_output(const train_net& t, int branch, int sample, float* out);

// Writes the parameters in the inference file format (FC weights f32) with
// the config's metadata, plus any caller metadata already in `b`.
void train_net_to_builder(const train_net& t, weights_builder& b);
bool train_net_save_weights(const train_net& t, const std::string& path, std::string& error);

}  // namespace s2f::nn::train
