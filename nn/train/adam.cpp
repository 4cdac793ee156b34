#include "nn/train/adam.h"

#include <cmath>

namespace s2f::nn::train {

void adam_step(TrainNet& t, const AdamOptions& opt, float lr, int64_t k, ThreadPool* pool) {
  const double kk = double(k < 1 ? 1 : k);
  const float c1 = float(1.0 / (1.0 - std::pow(double(opt.beta1), kk)));
  const float c2 = float(1.0 / (1.0 - std::pow(double(opt.beta2), kk)));
  for_each_trainable(t, pool, [&](TrainParam& q) {
    if (q.second.size() != q.value.size()) q.second.assign(q.value.size(), 0.0f);
    const float wd = q.decay ? opt.weight_decay : 0.0f;
    for (size_t i = 0; i < q.value.size(); ++i) {
      const float g = q.grad[i];
      const float m = opt.beta1 * q.momentum[i] + (1 - opt.beta1) * g;
      const float s = opt.beta2 * q.second[i] + (1 - opt.beta2) * g * g;
      q.momentum[i] = m, q.second[i] = s;
      q.value[i] -= lr * ((m * c1) / (std::sqrt(s * c2) + opt.eps) + wd * q.value[i]);
    }
  });
}

}  // namespace s2f::nn::train
