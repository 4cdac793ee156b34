// Scalar reference max pooling (no padding, floor rounding) on plain CHW.
#include "nn/ops.h"

namespace s2f::nn::ref {

void maxpool(const PoolDesc& d, const float* in, float* out, int y0, int y1) {
  for (int c = 0; c < d.c; ++c) {
    const float* ic = in + size_t(c) * d.ih * d.iw;  // [ih][iw]
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < d.ow; ++x) {
        float m = ic[(y * d.stride) * d.iw + x * d.stride];
        for (int ky = 0; ky < d.k; ++ky)
          for (int kx = 0; kx < d.k; ++kx) {
            float v = ic[(y * d.stride + ky) * d.iw + x * d.stride + kx];
            m = v > m ? v : m;
          }
        out[(size_t(c) * d.oh + y) * d.ow + x] = m;
      }
  }
}

}  // namespace s2f::nn::ref
