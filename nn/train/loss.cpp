#include "nn/train/loss.h"

#include <algorithm>
#include <cmath>

namespace s2f::nn::train {

double softmax_xent(const float* z, const float* q, int batch, int n, float* dz) {
  double loss = 0;
  for (int b = 0; b < batch; ++b) {
    const float* zb = z + size_t(b) * n;
    const float* qb = q + size_t(b) * n;
    double m = zb[0];
    for (int i = 1; i < n; ++i) m = std::max(m, double(zb[i]));
    double s = 0;
    for (int i = 0; i < n; ++i) s += std::exp(zb[i] - m);
    const double log_s = std::log(s) + m;
    for (int i = 0; i < n; ++i) {
      const double logp = zb[i] - log_s;
      if (qb[i] != 0) loss -= qb[i] * logp;
      dz[size_t(b) * n + i] = float((std::exp(logp) - qb[i]) / batch);
    }
  }
  return loss / batch;
}

double l2_loss(const float* y, const float* t, const float* w, int batch, int n, float* dy) {
  double loss = 0;
  for (int b = 0; b < batch; ++b)
    for (int i = 0; i < n; ++i) {
      const size_t k = size_t(b) * n + i;
      const double wi = w ? w[i] : 1.0, d = double(y[k]) - t[k];
      loss += wi * d * d;
      dy[k] = float(2 * wi * d / batch);
    }
  return loss / batch;
}

}  // namespace s2f::nn::train
