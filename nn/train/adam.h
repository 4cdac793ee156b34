// Adam (Kingma & Ba) with decoupled weight decay (AdamW):
//   m = b1 m + (1 - b1) g,  s = b2 s + (1 - b2) g^2
//   w -= lr * (m / (1 - b1^k)) / (sqrt(s / (1 - b2^k)) + eps) + lr * wd * w
// k is the 1-based step count of this optimiser's run. m lives in
// TrainParam::momentum, s in TrainParam::second (sized on first use), so a
// checkpoint keeps both. Decay only where TrainParam::decay; frozen
// parameters are left alone. Each coordinate's step is about lr whatever its
// gradient's scale, where SGD's follows the gradient's size.
#pragma once
#include <cstdint>

#include "nn/train/train_net.h"

namespace s2f::nn::train {

struct AdamOptions {
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-8f;
  float weight_decay = 0.0005f;
};

void adam_step(TrainNet& t, const AdamOptions& opt, float lr, int64_t k, ThreadPool* pool);

}  // namespace s2f::nn::train
