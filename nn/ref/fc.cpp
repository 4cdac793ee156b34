// Scalar reference fully connected layer: y = W x + b, W [out][in] in f32/f16/bf16.
#include <cstring>

#include "nn/ops.h"

namespace s2f::nn::ref {

static inline float weight_at(const void* w, DType t, size_t i) {
  if (t == DType::f32) return static_cast<const float*>(w)[i];
  uint16_t h = static_cast<const uint16_t*>(w)[i];
  return t == DType::f16 ? f16_to_f32(h) : bf16_to_f32(h);
}

void fc(const FcDesc& d, const float* x, const void* w, const float* bias, float* y, int o0,
        int o1) {
  for (int o = o0; o < o1; ++o) {
    double acc = bias[o];
    const size_t row = size_t(o) * d.in;
    for (int i = 0; i < d.in; ++i) acc += double(weight_at(w, d.wtype, row + i)) * x[i];
    float v = float(acc);
    y[o] = d.relu && v < 0 ? 0.0f : v;
  }
}

}  // namespace s2f::nn::ref
