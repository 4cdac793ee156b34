// NEON convolution: 4-channel blocks, tiles of 2 oc blocks x 14 pixels
// (28 accumulators + 2 weights + 1 broadcast of the 32 v registers, as the
// AVX-512 set spends its 32 zmm; 14 is also the width of conv3-5 rows).
#include "nn/simd/conv_tile.h"
#include "nn/simd/vec.h"
#include "nn/simd/winograd.h"

namespace s2f::nn::neon {

void conv(const ConvDesc& d, const float* in, const float* w, const float* bias, float* out,
          int y0, int y1) {
  simd::conv_blocked<simd::V4, 14>(d, in, w, bias, out, y0, y1);
}

// Winograd 3x3 and 5x5: the same register tile over (oc blocks, tiles).
void wino_in(const ConvDesc& d, const float* in, float* v, int b0, int b1) {
  simd::wino_in_blocked<simd::V4, 14>(d, in, v, b0, b1);
}

void wino(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out) {
  simd::wino_blocked<simd::V4, 14>(d, v, u, bias, out);
}

}  // namespace s2f::nn::neon
