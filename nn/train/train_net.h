// A trainable network built from the same nn::NetConfig the inference engine
// runs: fp32 parameters in the canonical layout of net_config_params()
// (conv OIHW, FC [out][in], flattened conv features in C,H,W order), a forward
// pass that keeps what the backward pass needs, and the backward pass.
//
// Layout: plain CHW per sample (no channel blocking); a conv is im2col +
// sgemm per sample and group, an FC one sgemm per shard.
// Threads: the batch is cut into a fixed number of shards (TrainOptions::
// shards); each shard has its own activations and gradient buffers and the
// shard gradients are summed in shard order, so a run is bit-identical for a
// seed whatever the thread count or scheduling.
//
//   TrainNet t;  train_net_init(config, {}, seed, t, error);
//   train_forward(t, batch, images, shapes, &pool);   // logits in t.outputs
//   softmax_xent(...) -> t.d_outputs;  train_backward(t, &pool);  sgd_step(...)
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "base/rng.h"
#include "nn/net_config.h"
#include "base/thread_pool.h"
#include "nn/weights.h"

namespace s2f::nn::train {

// The trainer's generator: base's xoshiro256** (state just `s`, checkpointed)
// with a Box-Muller normal that keeps no cached pair.
struct TrainRng : Xoshiro256 {
  using Xoshiro256::Xoshiro256;
  double normal();  // N(0, 1)
};

struct TrainParam {
  std::string name;
  std::vector<int64_t> dims;  // as net_config_params()
  std::vector<float> value, grad, momentum;
  std::vector<float> second;  // Adam's second moments (adam.h); empty under SGD
  bool frozen = false;  // no gradient, no update (training step 2 freezes the convs)
  bool decay = true;    // weight decay applies (weights yes, biases no)
};

enum class LayerOp { conv, maxpool, fc, concat };
constexpr int kTrainImage = -1, kTrainShape = -2;  // layer inputs

struct TrainLayer {
  LayerOp op;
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

struct TrainOptions {
  int shards = 2;  // fixed split of every batch (part of the result's definition)
};

// Per-shard run state.
struct TrainShard {
  int begin = 0, count = 0;                // samples [begin, begin + count) of the batch
  std::vector<std::vector<float>> act;     // per layer: count x size
  std::vector<std::vector<float>> dact;    // per layer: count x size
  std::vector<std::vector<int32_t>> arg;   // maxpool layers: argmax input index per output
  std::vector<std::vector<float>> grad;    // per param
  std::vector<float> col, dcol;            // im2col buffers
};

struct TrainNet {
  NetConfig config;
  TrainOptions options;
  std::vector<TrainParam> params;
  std::vector<TrainLayer> layers;
  std::vector<int> branch_out;   // per branch: layer index of its output FC (logits)
  std::vector<TrainShard> shards;
  int batch = 0;
  const float* images = nullptr;  // batch x input_size^2 (last forward)
  const float* shapes = nullptr;  // batch x shape_dim
  // Per branch, batch x out: the output FC's values (logits for a softmax
  // branch) after train_forward; the caller fills d_outputs before backward.
  std::vector<std::vector<float>> outputs, d_outputs;
};

// Builds the network for `config` (validated) with He-normal weights and zero
// biases drawn from `seed`. False with error for an invalid config.
bool train_net_init(const NetConfig& config, const TrainOptions& opt, uint64_t seed,
                    TrainNet& out, std::string& error);
// Replaces parameter values with the same-named tensors of `f` (any of them;
// `required` = all must be present with the right shapes).
bool train_net_load_params(const WeightsFile& f, bool required, TrainNet& t, std::string& error);
TrainParam* train_net_find(TrainNet& t, const std::string& name);
// Freezes (or unfreezes) every parameter whose name starts with `prefix`.
void train_net_freeze(TrainNet& t, const std::string& prefix, bool frozen);
// fn(param) for every parameter that is not frozen, spread over the pool (the
// optimisers' update loop).
template <class F>
void for_each_trainable(TrainNet& t, ThreadPool* pool, F fn) {
  parallel_for(pool, int(t.params.size()), [&](int p0, int p1) {
    for (int p = p0; p < p1; ++p)
      if (!t.params[size_t(p)].frozen) fn(t.params[size_t(p)]);
  });
}

// Forward pass of `batch` samples (images: batch x input_size^2, 1 = line;
// shapes: batch x shape_dim; either null when the network has none).
// The inputs must stay alive until train_backward.
void train_forward(TrainNet& t, int batch, const float* images, const float* shapes,
                   ThreadPool* pool);
// Frozen convolutions give the same features every epoch, so a training step
// that freezes them can compute them once per sketch and train the rest:
// the index of the layer holding the flattened conv features (the last conv
// or pool layer; -1 without an image) ...
int train_net_feature_layer(const TrainNet& t);
// ... the features of `batch` images (features: batch x that layer's size) ...
void train_features(TrainNet& t, int batch, const float* images, float* features, ThreadPool* pool);
// ... and the forward pass from them (the image layers are skipped: they must
// be frozen before train_backward). Same outputs as train_forward.
void train_forward_features(TrainNet& t, int batch, const float* features, const float* shapes,
                            ThreadPool* pool);
// Backward pass from t.d_outputs (dLoss/d output FC values, batch x out per
// branch): fills params[i].grad (summed over the batch; frozen params left 0).
void train_backward(TrainNet& t, ThreadPool* pool);

// The output as the inference engine gives it (softmax applied where the
// branch has one), branch b, sample i: out[] of the branch width.
void train_net_output(const TrainNet& t, int branch, int sample, float* out);

// Writes the parameters in the inference file format (FC weights f32) with
// the config's metadata, plus any caller metadata already in `b`.
void train_net_to_builder(const TrainNet& t, WeightsBuilder& b);
bool train_net_save_weights(const TrainNet& t, const std::string& path, std::string& error);

}  // namespace s2f::nn::train
