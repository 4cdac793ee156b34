// NEON max pooling and ReLU: one vector per channel block and pixel.
#include "nn/simd/pool.h"
#include "nn/simd/vec.h"

namespace s2f::nn::neon {

void maxpool(const PoolDesc& d, const float* in, float* out, int y0, int y1) {
  simd::maxpool_blocked<simd::V4>(d, in, out, y0, y1);
}

void relu(float* x, size_t n) { simd::relu_vec<simd::V4>(x, n); }

}  // namespace s2f::nn::neon
