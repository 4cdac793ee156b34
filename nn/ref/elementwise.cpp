// Reference ReLU, and the vector ops every ISA shares (softmax, concat).
#include <cmath>
#include <cstring>

#include "nn/ops.h"

namespace s2f::nn {

namespace ref {
void relu(float* x, size_t n) {
  for (size_t i = 0; i < n; ++i) x[i] = x[i] < 0 ? 0.0f : x[i];
}
}  // namespace ref

void softmax(const float* x, float* y, int n) {
  float m = x[0];
  for (int i = 1; i < n; ++i) m = x[i] > m ? x[i] : m;
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += (y[i] = std::exp(x[i] - m));  // shift: no overflow
  const float inv = float(1.0 / sum);
  for (int i = 0; i < n; ++i) y[i] *= inv;
}

void concat(const float* a, int na, const float* b, int nb, float* y) {
  std::memmove(y, a, sizeof(float) * size_t(na));
  std::memmove(y + na, b, sizeof(float) * size_t(nb));
}

}  // namespace s2f::nn
