// AVX2 + FMA convolution: 8-channel blocks, tiles of 2 oc blocks x 6 pixels
// (12 accumulators + 2 weights + 1 broadcast of the 16 ymm registers).
#include "nn/simd/conv_tile.h"
#include "nn/simd/vec.h"
#include "nn/simd/winograd.h"

namespace s2f::nn::avx2 {

void conv(const ConvDesc& d, const float* in, const float* w, const float* bias, float* out,
          int y0, int y1) {
  simd::conv_blocked<simd::V8, 6>(d, in, w, bias, out, y0, y1);
}

// Winograd 3x3 and 5x5: the same register tile over (oc blocks, tiles).
void wino_in(const ConvDesc& d, const float* in, float* v, int b0, int b1) {
  simd::wino_in_blocked<simd::V8, 6>(d, in, v, b0, b1);
}

void wino(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out) {
  simd::wino_blocked<simd::V8, 6>(d, v, u, bias, out);
}

}  // namespace s2f::nn::avx2
