#include "nn/layout.h"

#include <cstring>

#include "nn/winograd.h"

namespace s2f::nn {

void to_blocked(const float* chw, int c, int h, int w, int cb, float* out) {
  const size_t hw = size_t(h) * w;
  std::memset(out, 0, sizeof(float) * blocked_size(c, h, w, cb));
  for (int ch = 0; ch < c; ++ch) {
    float* o = out + size_t(ch / cb) * hw * cb + ch % cb;
    for (size_t p = 0; p < hw; ++p) o[p * cb] = chw[ch * hw + p];
  }
}

void from_blocked(const float* blocked, int c, int h, int w, int cb, float* chw) {
  const size_t hw = size_t(h) * w;
  for (int ch = 0; ch < c; ++ch) {
    const float* b = blocked + size_t(ch / cb) * hw * cb + ch % cb;
    for (size_t p = 0; p < hw; ++p) chw[ch * hw + p] = b[p * cb];
  }
}

void pad_blocked(const float* in, int c, int h, int w, int cb, int pad, float* out) {
  const int nb = div_up(c, cb), hp = h + 2 * pad, wp = w + 2 * pad;
  for (int b = 0; b < nb; ++b) {
    const float* ib = in + size_t(b) * h * w * cb;
    float* ob = out + size_t(b) * hp * wp * cb;
    std::memset(ob, 0, sizeof(float) * size_t(pad) * wp * cb);                       // top
    std::memset(ob + size_t(pad + h) * wp * cb, 0, sizeof(float) * size_t(pad) * wp * cb);  // bottom
    for (int y = 0; y < h; ++y) {
      float* row = ob + size_t(y + pad) * wp * cb;
      std::memset(row, 0, sizeof(float) * size_t(pad) * cb);
      std::memcpy(row + size_t(pad) * cb, ib + size_t(y) * w * cb, sizeof(float) * size_t(w) * cb);
      std::memset(row + size_t(pad + w) * cb, 0, sizeof(float) * size_t(pad) * cb);
    }
  }
}

void conv_pack(const float* oihw, const float* bias, int groups, int cb, ConvDesc& d,
               std::vector<float>& w_packed, std::vector<float>& b_packed) {
  const int icg_file = d.ic / groups, ocg = d.oc / groups;
  const bool aligned = groups == 1 || (icg_file % d.in_cb == 0 && ocg % cb == 0);
  d.groups = aligned ? groups : 1;
  const int icg = d.ic / d.groups;                   // input channels seen by one oc block
  const int nicb = div_up(icg, d.in_cb), nob = div_up(d.oc, cb);
  const size_t per_ob = size_t(nicb) * d.kh * d.kw * d.in_cb * cb;
  w_packed.assign(per_ob * nob, 0.0f);
  b_packed.assign(size_t(nob) * cb, 0.0f);
  for (int o = 0; o < d.oc; ++o) {
    b_packed[o] = bias[o];
    const int g_file = o / ocg;                      // the group this output reads in the file
    const int first_ic = aligned ? (o / (d.oc / d.groups)) * icg : 0;  // packed group's first ic
    float* wo = w_packed.data() + size_t(o / cb) * per_ob + o % cb;
    for (int c = 0; c < icg_file; ++c) {
      const int ic = g_file * icg_file + c;          // absolute input channel
      const int lc = ic - first_ic;                  // channel index inside the packed group
      for (int ky = 0; ky < d.kh; ++ky)
        for (int kx = 0; kx < d.kw; ++kx) {
          size_t at = ((size_t(lc / d.in_cb) * d.kh + ky) * d.kw + kx) * d.in_cb + lc % d.in_cb;
          wo[at * cb] = oihw[((size_t(o) * icg_file + c) * d.kh + ky) * d.kw + kx];
        }
    }
  }
}

bool wino_fits(const ConvDesc& d, int cb) {
  return (d.kh == 3 || d.kh == 5) && d.kw == d.kh && d.stride == 1 && d.pad == d.kh / 2 &&
         d.in_cb == cb && d.ic > 1;
}

template <int R>
static void wino_pack_weights(const ConvDesc& d, int cb, const std::vector<float>& direct,
                              std::vector<float>& w_packed) {
  constexpr int A = WinoF2<R>::A;
  const auto& G = WinoF2<R>::G;
  const int nicb = div_up(d.ic / d.groups, d.in_cb), nob = div_up(d.oc, cb);
  const size_t lanes = size_t(d.in_cb) * cb;  // one (ky, kx) of one in block
  w_packed.assign(size_t(nob) * A * A * nicb * lanes, 0.0f);
  for (int ob = 0; ob < nob; ++ob)
    for (int k = 0; k < nicb; ++k)
      for (size_t l = 0; l < lanes; ++l) {
        const float* g = direct.data() + (size_t(ob) * nicb + k) * R * R * lanes + l;
        double gt[A][R];  // G g
        for (int i = 0; i < A; ++i)
          for (int j = 0; j < R; ++j) {
            gt[i][j] = 0;
            for (int t = 0; t < R; ++t) gt[i][j] += G[i][t] * g[(t * R + j) * lanes];
          }
        for (int i = 0; i < A; ++i)
          for (int j = 0; j < A; ++j) {
            double u = 0;
            for (int t = 0; t < R; ++t) u += gt[i][t] * G[j][t];
            w_packed[((size_t(ob) * A * A + i * A + j) * nicb + k) * lanes + l] = float(u);
          }
      }
}

void conv_pack_winograd(const float* oihw, const float* bias, int groups, int cb, ConvDesc& d,
                        std::vector<float>& w_packed, std::vector<float>& b_packed) {
  std::vector<float> direct;  // [ob][in block][r][r][in_cb][cb]
  conv_pack(oihw, bias, groups, cb, d, direct, b_packed);
  if (d.kh == 3) wino_pack_weights<3>(d, cb, direct, w_packed);
  else wino_pack_weights<5>(d, cb, direct, w_packed);
}

std::vector<long> fc_blocked_columns(int c, int h, int w, int cb) {
  const size_t hw = size_t(h) * w;
  std::vector<long> cols(blocked_size(c, h, w, cb), -1);
  for (int ch = 0; ch < c; ++ch)
    for (size_t p = 0; p < hw; ++p) cols[(size_t(ch / cb) * hw + p) * cb + ch % cb] = long(ch * hw + p);
  return cols;
}

}  // namespace s2f::nn
