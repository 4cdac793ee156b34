// Scalar reference int8 convolution: plain CHW int8 activations, OIHW int8
// weights (cb = in_cb = 1), exact int32 sums (ops_int8.h).
#include <cmath>

#include "nn/ops.h"

namespace s2f::nn::ref {

void conv_i8(const ConvDesc& d, const int8_t* in, const int8_t* w, const float* scale, const float* bias,
             float* out, int y0, int y1) {
  const int ihp = d.ih + 2 * d.pad, iwp = d.iw + 2 * d.pad;
  const int icg = d.ic / d.groups, ocg = d.oc / d.groups;
  for (int o = 0; o < d.oc; ++o) {
    const int g = o / ocg;
    const int8_t* wo = w + size_t(o) * icg * d.kh * d.kw;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < d.ow; ++x) {
        int32_t acc = 0;
        for (int c = 0; c < icg; ++c) {
          const int8_t* ic = in + size_t(g * icg + c) * ihp * iwp;
          for (int ky = 0; ky < d.kh; ++ky)
            for (int kx = 0; kx < d.kw; ++kx)
              acc += int32_t(wo[(c * d.kh + ky) * d.kw + kx]) * ic[(y * d.stride + ky) * iwp + x * d.stride + kx];
        }
        const float v = std::fma(float(acc), scale[o], bias[o]);
        out[(size_t(o) * d.oh + y) * d.ow + x] = d.relu && v < 0 ? 0.0f : v;
      }
  }
}

}  // namespace s2f::nn::ref
