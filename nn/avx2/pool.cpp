// avx2 max pooling and ReLU: one vector per channel block and pixel.
#include "nn/simd/pool.h"
#include "nn/simd/vec.h"

namespace s2f::nn::avx2 {

void maxpool(const pool_desc& d, const float* in, float* out, int y0, int y1) {
  simd::maxpool_blocked<simd::v8>(d, in, out, y0, y1);
}

void relu(float* x, size_t n) { simd::relu_vec<simd::v8>(x, n); }

}  // namespace s2f::nn::avx2
