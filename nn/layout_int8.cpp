#include "nn/layout_int8.h"

#include <cmath>
#include <cstring>

#include "nn/layout.h"

namespace s2f::nn {

void conv_pack_i8(const int8_t* oihw, const float* weight_scale, float input_scale, const float* bias,
                  int groups, int cb, ConvDesc& d, std::vector<int8_t>& w_packed, std::vector<float>& scale,
                  std::vector<float>& b_packed) {
  const int icg_file = d.ic / groups, ocg = d.oc / groups;
  const bool aligned = groups == 1 || (icg_file % d.in_cb == 0 && ocg % cb == 0);
  d.groups = aligned ? groups : 1;
  const int icg = d.ic / d.groups;
  const int nicb = div_up(icg, d.in_cb), nob = div_up(d.oc, cb);
  const int G = d.in_cb >= 4 ? 4 : 1;
  const size_t per_ob = size_t(nicb) * d.kh * d.kw * d.in_cb * cb;
  w_packed.assign(per_ob * nob, 0);
  scale.assign(size_t(nob) * cb, 0.0f);
  b_packed.assign(size_t(nob) * cb, 0.0f);
  for (int o = 0; o < d.oc; ++o) {
    b_packed[o] = bias[o];
    scale[o] = input_scale * weight_scale[o];
    const int g_file = o / ocg;
    const int first_ic = aligned ? (o / (d.oc / d.groups)) * icg : 0;
    int8_t* wo = w_packed.data() + size_t(o / cb) * per_ob + size_t(o % cb) * G;
    for (int c = 0; c < icg_file; ++c) {
      const int lc = g_file * icg_file + c - first_ic;
      const int in_blk = lc / d.in_cb, ch = lc % d.in_cb;
      for (int ky = 0; ky < d.kh; ++ky)
        for (int kx = 0; kx < d.kw; ++kx) {
          const size_t lane = ((size_t(in_blk) * d.kh + ky) * d.kw + kx) * (d.in_cb / G) + ch / G;
          wo[lane * cb * G + ch % G] = oihw[((size_t(o) * icg_file + c) * d.kh + ky) * d.kw + kx];
        }
    }
  }
}

void quantize_acts(const float* x, size_t n, float inv_step, int8_t* out) {
  for (size_t i = 0; i < n; ++i) out[i] = quantize_act(x[i], inv_step);
}

void pad_quantize_blocked(const float* in, int c, int h, int w, int cb, int pad, float inv_step, int8_t* out) {
  const int nb = div_up(c, cb), hp = h + 2 * pad, wp = w + 2 * pad;
  const size_t row = size_t(wp) * cb;
  for (int b = 0; b < nb; ++b) {
    const float* ib = in + size_t(b) * h * w * cb;
    int8_t* ob = out + size_t(b) * hp * row;
    std::memset(ob, 0, size_t(pad) * row);
    std::memset(ob + size_t(pad + h) * row, 0, size_t(pad) * row);
    for (int y = 0; y < h; ++y) {
      int8_t* r = ob + size_t(y + pad) * row;
      std::memset(r, 0, size_t(pad) * cb);
      quantize_acts(ib + size_t(y) * w * cb, size_t(w) * cb, inv_step, r + size_t(pad) * cb);
      std::memset(r + size_t(pad + w) * cb, 0, size_t(pad) * cb);
    }
  }
}

void quantize_rows(const float* w, int64_t rows, int64_t cols, std::vector<int8_t>& q, std::vector<float>& scale) {
  q.assign(size_t(rows * cols), 0);
  scale.assign(size_t(rows), 1.0f);
  for (int64_t r = 0; r < rows; ++r) {
    const float* wr = w + r * cols;
    float m = 0;
    for (int64_t i = 0; i < cols; ++i) m = std::max(m, std::fabs(wr[i]));
    if (m > 0) scale[size_t(r)] = m / 127.0f;
    const float inv = 1.0f / scale[size_t(r)];
    for (int64_t i = 0; i < cols; ++i) {
      const float t = std::nearbyint(wr[i] * inv);
      q[size_t(r * cols + i)] = int8_t(t > 127 ? 127 : t < -127 ? -127 : t);
    }
  }
}

}  // namespace s2f::nn
