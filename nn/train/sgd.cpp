#include "nn/train/sgd.h"

namespace s2f::nn::train {

void sgd_step(TrainNet& t, const SgdOptions& opt, float lr, ThreadPool* pool) {
  for_each_trainable(t, pool, [&](TrainParam& q) {
    const float wd = q.decay ? opt.weight_decay : 0.0f;
    for (size_t i = 0; i < q.value.size(); ++i) {
      const float v = opt.momentum * q.momentum[i] - lr * (q.grad[i] + wd * q.value[i]);
      q.momentum[i] = v;
      q.value[i] += v;
    }
  });
}

}  // namespace s2f::nn::train
