// SGD with momentum and weight decay (the paper's 0.9 and 0.0005):
//   v = momentum * v - lr * (g + weight_decay * w),  w += v
// decay only on parameters with train_param::decay (weights, not biases);
// frozen parameters are left alone.
#pragma once
#include "nn/train/train_net.h"

namespace s2f::nn::train {

struct sgd_options {
  float momentum = 0.9f;
  float weight_decay = 0.0005f;
};

void sgd_step(train_net& t, const sgd_options& opt, float lr, thread_pool* pool);

}  // namespace s2f::nn::train
