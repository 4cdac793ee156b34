// SGD with momentum and weight decay (the paper's 0.9 and 0.0005):
//   v = momentum * v - lr * (g + weight_decay * w),  w += v
// decay only on parameters with TrainParam::decay (weights, not biases);
// frozen parameters are left alone.
#pragma once
#include "nn/train/train_net.h"

namespace s2f::nn::train {

struct SgdOptions {
  float momentum = 0.9f;
  float weight_decay = 0.0005f;
};

void sgd_step(TrainNet& t, const SgdOptions& opt, float lr, ThreadPool* pool);

}  // namespace s2f::nn::train
