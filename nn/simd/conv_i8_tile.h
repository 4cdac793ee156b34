// The int8 direct convolution shared by the SIMD sets (compiled only inside
// avx2/, avx512/, neon/): a row tile of up to P output pixels x one output
// block of T::cb channels, accumulated in int32 lanes. The reduction runs
// over (input block, ky, kx, 4-channel group): one weight vector of cb x 4
// bytes (layout_int8.h) against the group's 4 input bytes broadcast to every
// lane, one T::dot (vpdpbusd, vpmaddubsw + vpmaddwd, sdot, or smull + addp).
//
// T provides: cb, Acc, Wv, zero(), load_w(p), bcast(p) (4 bytes to every
// 32-bit lane), dot(acc, a, w) (acc[o] += sum_j a[j] w[4o + j]) and
// store(out, acc, scale, bias, relu) (y = fma(float(acc), scale, bias)).
#pragma once
#include <algorithm>

#include "nn/layout.h"
#include "nn/ops.h"

namespace s2f::nn::simd {

template <class T, int N>
inline void conv_i8_tile(const ConvDesc& d, const int8_t* in, const int8_t* w, const float* scale,
                         const float* bias, float* out, int nicb, size_t in_block, int iwp, int y, int x0) {
  constexpr int cb = T::cb;
  typename T::Acc acc[N];
  for (int i = 0; i < N; ++i) acc[i] = T::zero();
  const int8_t* wp = w;
  for (int icb = 0; icb < nicb; ++icb)
    for (int ky = 0; ky < d.kh; ++ky) {
      const int8_t* row = in + icb * in_block + (size_t(y * d.stride + ky) * iwp + size_t(x0) * d.stride) * cb;
      for (int kx = 0; kx < d.kw; ++kx)
        for (int q = 0; q < cb / 4; ++q, wp += cb * 4) {
          const typename T::Wv wv = T::load_w(wp);
          for (int i = 0; i < N; ++i)
            acc[i] = T::dot(acc[i], T::bcast(row + (size_t(i * d.stride + kx) * cb + 4 * q)), wv);
        }
    }
  for (int i = 0; i < N; ++i) T::store(out + size_t(x0 + i) * cb, acc[i], scale, bias, d.relu);
}

template <class T, int P>
void conv_i8(const ConvDesc& d, const int8_t* in, const int8_t* w, const float* scale, const float* bias,
             float* out, int y0, int y1) {
  constexpr int cb = T::cb;
  const int icg = d.ic / d.groups, ocg = d.oc / d.groups;
  const int nicb = div_up(icg, cb), nob = div_up(d.oc, cb);
  const int nob_g = d.groups == 1 ? nob : ocg / cb;
  const int iwp = d.iw + 2 * d.pad;
  const size_t in_block = size_t(d.ih + 2 * d.pad) * iwp * cb;
  const size_t per_ob = size_t(nicb) * d.kh * d.kw * cb * cb;
  for (int ob = 0; ob < nob; ++ob) {
    const int8_t* in_g = in + size_t(ob / nob_g) * nicb * in_block;
    const int8_t* wob = w + size_t(ob) * per_ob;
    const float* s = scale + size_t(ob) * cb;
    const float* b = bias + size_t(ob) * cb;
    for (int y = y0; y < y1; ++y) {
      float* orow = out + (size_t(ob) * d.oh + y) * d.ow * cb;
      int x = 0;
      for (; x + P <= d.ow; x += P) conv_i8_tile<T, P>(d, in_g, wob, s, b, orow, nicb, in_block, iwp, y, x);
      switch (d.ow - x) {  // the row's last pixels: a narrower tile
#define S2F_TAIL(n) \
  case n: conv_i8_tile<T, n>(d, in_g, wob, s, b, orow, nicb, in_block, iwp, y, x); break;
        S2F_TAIL(1) S2F_TAIL(2) S2F_TAIL(3) S2F_TAIL(4) S2F_TAIL(5) S2F_TAIL(6) S2F_TAIL(7)
        S2F_TAIL(8) S2F_TAIL(9) S2F_TAIL(10) S2F_TAIL(11)
#undef S2F_TAIL
        default: break;
      }
    }
  }
}

}  // namespace s2f::nn::simd
