// Scalar reference of Winograd F(2x2, 3x3) (ops.h WinoFn): the transforms in
// double and the channel sums accumulated in double, on any channel block
// (d.in_cb; the scalar set uses 1, plain CHW).
#include "nn/layout.h"
#include "nn/ops.h"

namespace s2f::nn::ref {

// B^T p B of a 4x4 patch.
static void wino_input_tile(const double p[4][4], double r[4][4]) {
  double q[4][4];
  for (int j = 0; j < 4; ++j) {
    q[0][j] = p[0][j] - p[2][j], q[1][j] = p[1][j] + p[2][j];
    q[2][j] = p[2][j] - p[1][j], q[3][j] = p[1][j] - p[3][j];
  }
  for (int i = 0; i < 4; ++i) {
    r[i][0] = q[i][0] - q[i][2], r[i][1] = q[i][1] + q[i][2];
    r[i][2] = q[i][2] - q[i][1], r[i][3] = q[i][1] - q[i][3];
  }
}

void wino_in(const ConvDesc& d, const float* in, float* v, int b0, int b1) {
  const int cb = d.in_cb, ihp = d.ih + 2, iwp = d.iw + 2, ntx = div_up(d.ow, 2), nt = wino_tiles(d);
  for (int b = b0; b < b1; ++b)
    for (int t = 0; t < nt; ++t)
      for (int l = 0; l < cb; ++l) {
        const int y0 = 2 * (t / ntx), x0 = 2 * (t % ntx);
        double p[4][4], r[4][4];
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) {
            const int y = y0 + i, x = x0 + j;  // past the padded border (odd sizes): zero
            p[i][j] = y < ihp && x < iwp ? in[((size_t(b) * ihp + y) * iwp + x) * cb + l] : 0.0;
          }
        wino_input_tile(p, r);
        for (int i = 0; i < 16; ++i) v[((size_t(b) * 16 + i) * nt + t) * cb + l] = float(r[i / 4][i % 4]);
      }
}

void wino(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out) {
  const int cb = d.in_cb, nicb = div_up(d.ic, cb), ntx = div_up(d.ow, 2), nt = wino_tiles(d);
  for (int o = 0; o < d.oc; ++o)
    for (int t = 0; t < nt; ++t) {
      const int ob = o / cb, lo = o % cb;
      double m[16];
      for (int p = 0; p < 16; ++p) {
        double acc = 0;
        for (int c = 0; c < d.ic; ++c)
          acc += double(u[(((size_t(ob) * 16 + p) * nicb + c / cb) * cb + c % cb) * cb + lo]) *
                 v[((size_t(c / cb) * 16 + p) * nt + t) * cb + c % cb];
        m[p] = acc;
      }
      // A^T m A: 2x2 outputs.
      double s[2][4];
      for (int j = 0; j < 4; ++j)
        s[0][j] = m[j] + m[4 + j] + m[8 + j], s[1][j] = m[4 + j] - m[8 + j] - m[12 + j];
      for (int i = 0; i < 2; ++i) {
        const double yv[2] = {s[i][0] + s[i][1] + s[i][2], s[i][1] - s[i][2] - s[i][3]};
        for (int j = 0; j < 2; ++j) {
          const int y = 2 * (t / ntx) + i, x = 2 * (t % ntx) + j;
          if (y >= d.oh || x >= d.ow) continue;
          const float val = float(yv[j] + bias[o]);
          out[((size_t(ob) * d.oh + y) * d.ow + x) * cb + lo] = d.relu && val < 0 ? 0.0f : val;
        }
      }
    }
}

}  // namespace s2f::nn::ref
