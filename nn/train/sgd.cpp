#include "nn/train/sgd.h"

namespace s2f::nn::train {

void sgd_step(TrainNet& t, const SgdOptions& opt, float lr, ThreadPool* pool) {
  parallel_for(pool, int(t.params.size()), [&](int p0, int p1) {
    for (int p = p0; p < p1; ++p) {
      TrainParam& q = t.params[p];
      if (q.frozen) continue;
      const float wd = q.decay ? opt.weight_decay : 0.0f;
      for (size_t i = 0; i < q.value.size(); ++i) {
        const float v = opt.momentum * q.momentum[i] - lr * (q.grad[i] + wd * q.value[i]);
        q.momentum[i] = v;
        q.value[i] += v;
      }
    }
  });
}

}  // namespace s2f::nn::train
