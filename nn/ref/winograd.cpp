// Scalar reference of Winograd F(2x2, 3x3) and F(2x2, 5x5) (ops.h WinoFn,
// nn/winograd.h): the transforms in double and the channel sums accumulated
// in double, on any channel block (d.in_cb; the scalar set uses 1, plain CHW);
// v holds [position][tile][cb] per in block.
#include "nn/layout.h"
#include "nn/ops.h"
#include "nn/winograd.h"

namespace s2f::nn::ref {

namespace {

template <int R>
void input_transform(const ConvDesc& d, const float* in, float* v, int b0, int b1) {
  constexpr int A = WinoF2<R>::A;
  const auto& BT = WinoF2<R>::BT;
  const int cb = d.in_cb, ihp = d.ih + 2 * d.pad, iwp = d.iw + 2 * d.pad;
  const int ntx = div_up(d.ow, 2), nt = wino_tiles(d);
  for (int b = b0; b < b1; ++b)
    for (int t = 0; t < nt; ++t)
      for (int l = 0; l < cb; ++l) {
        const int y0 = 2 * (t / ntx), x0 = 2 * (t % ntx);
        double p[A][A], q[A][A];
        for (int i = 0; i < A; ++i)
          for (int j = 0; j < A; ++j) {
            const int y = y0 + i, x = x0 + j;  // past the padded border (odd sizes): zero
            p[i][j] = y < ihp && x < iwp ? in[((size_t(b) * ihp + y) * iwp + x) * cb + l] : 0.0;
          }
        for (int i = 0; i < A; ++i)
          for (int j = 0; j < A; ++j) {
            q[i][j] = 0;
            for (int k = 0; k < A; ++k) q[i][j] += BT[i][k] * p[k][j];
          }
        for (int i = 0; i < A; ++i)
          for (int j = 0; j < A; ++j) {
            double r = 0;
            for (int k = 0; k < A; ++k) r += q[i][k] * BT[j][k];
            v[b * wino_v_block(d, cb) + (size_t(i * A + j) * nt + t) * cb + l] = float(r);
          }
      }
}

template <int R>
void gemm_output(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out) {
  constexpr int A = WinoF2<R>::A, P = A * A;
  const auto& AT = WinoF2<R>::AT;
  const int cb = d.in_cb, nicb = div_up(d.ic, cb), ntx = div_up(d.ow, 2), nt = wino_tiles(d);
  for (int o = 0; o < d.oc; ++o)
    for (int t = 0; t < nt; ++t) {
      const int ob = o / cb, lo = o % cb;
      double m[P];
      for (int p = 0; p < P; ++p) {
        double acc = 0;
        for (int c = 0; c < d.ic; ++c)
          acc += double(u[(((size_t(ob) * P + p) * nicb + c / cb) * cb + c % cb) * cb + lo]) *
                 v[(c / cb) * wino_v_block(d, cb) + (size_t(p) * nt + t) * cb + c % cb];
        m[p] = acc;
      }
      double s[2][A];  // A^T m
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < A; ++j) {
          s[i][j] = 0;
          for (int k = 0; k < A; ++k) s[i][j] += AT[i][k] * m[k * A + j];
        }
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          const int y = 2 * (t / ntx) + i, x = 2 * (t % ntx) + j;
          if (y >= d.oh || x >= d.ow) continue;
          double r = bias[o];
          for (int k = 0; k < A; ++k) r += s[i][k] * AT[j][k];
          const float val = float(r);
          out[((size_t(ob) * d.oh + y) * d.ow + x) * cb + lo] = d.relu && val < 0 ? 0.0f : val;
        }
    }
}

}  // namespace

void wino_in(const ConvDesc& d, const float* in, float* v, int b0, int b1) {
  if (d.kh == 3) input_transform<3>(d, in, v, b0, b1);
  else input_transform<5>(d, in, v, b0, b1);
}

void wino(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out) {
  if (d.kh == 3) gemm_output<3>(d, v, u, bias, out);
  else gemm_output<5>(d, v, u, bias, out);
}

}  // namespace s2f::nn::ref
