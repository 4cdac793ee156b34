// Scalar reference convolution: plain CHW activations, OIHW weights (cb = 1).
#include "nn/ops.h"

namespace s2f::nn::ref {

void conv(const ConvDesc& d, const float* in, const float* w, const float* bias, float* out,
          int y0, int y1) {
  const int ihp = d.ih + 2 * d.pad, iwp = d.iw + 2 * d.pad;
  const int icg = d.ic / d.groups, ocg = d.oc / d.groups;
  for (int o = 0; o < d.oc; ++o) {
    const int g = o / ocg;
    const float* wo = w + size_t(o) * icg * d.kh * d.kw;  // [icg][kh][kw]
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < d.ow; ++x) {
        double acc = bias[o];
        for (int c = 0; c < icg; ++c) {
          const float* ic = in + size_t(g * icg + c) * ihp * iwp;  // [ihp][iwp]
          for (int ky = 0; ky < d.kh; ++ky)
            for (int kx = 0; kx < d.kw; ++kx)
              acc += double(wo[(c * d.kh + ky) * d.kw + kx]) *
                     ic[(y * d.stride + ky) * iwp + x * d.stride + kx];
        }
        float v = float(acc);
        out[(size_t(o) * d.oh + y) * d.ow + x] = d.relu && v < 0 ? 0.0f : v;
      }
  }
}

}  // namespace s2f::nn::ref
