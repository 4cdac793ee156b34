// Scalar reference int8 fully connected layer: y = scale * (W x) + b with
// exact int32 sums (ops_int8.h).
#include <cmath>

#include "nn/ops.h"

namespace s2f::nn::ref {

void fc_i8(const FcDesc& d, const int8_t* x, const int8_t* w, const float* scale, const float* bias, float* y,
           int o0, int o1) {
  for (int o = o0; o < o1; ++o) {
    const int8_t* wr = w + size_t(o) * d.in;
    int32_t acc = 0;
    for (int i = 0; i < d.in; ++i) acc += int32_t(wr[i]) * x[i];
    const float v = std::fma(float(acc), scale[o], bias[o]);
    y[o] = d.relu && v < 0 ? 0.0f : v;
  }
}

}  // namespace s2f::nn::ref
