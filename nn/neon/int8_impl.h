// NEON int8 conv and FC, shared by int8.cpp (Advanced SIMD: smull + pairwise
// adds) and int8_dot.cpp (ARMv8.2 dot product: sdot); included by those two
// files only. Both give the exact int32 sums (ops_int8.h): weights and
// activations are both within -127..127, so s8 x s8 sdot needs no i8mm.
#pragma once
#include <arm_neon.h>

#include <cmath>
#include <cstring>

#include "nn/simd/conv_i8_tile.h"

namespace s2f::nn::neon_i8 {

// acc[o] += sum_j a[4o + j] w[4o + j] over the 4 lanes of 4 bytes.
template <bool Dot>
inline int32x4_t dot4(int32x4_t acc, int8x16_t a, int8x16_t w) {
  if constexpr (Dot) {
    return vdotq_s32(acc, w, a);
  } else {
    const int32x4_t lo = vpaddlq_s16(vmull_s8(vget_low_s8(w), vget_low_s8(a)));  // lanes 0,1 in pairs
    const int32x4_t hi = vpaddlq_s16(vmull_high_s8(w, a));                         // lanes 2,3
    return vaddq_s32(acc, vpaddq_s32(lo, hi));
  }
}

// 4 output channels x 4 input channels per weight vector.
template <bool Dot>
struct Conv {
  static constexpr int cb = 4;
  using Acc = int32x4_t;
  using Wv = int8x16_t;
  static Acc zero() { return vdupq_n_s32(0); }
  static Wv load_w(const int8_t* p) { return vld1q_s8(p); }
  static int8x16_t bcast(const int8_t* p) {
    int32_t v;
    std::memcpy(&v, p, 4);
    return vreinterpretq_s8_s32(vdupq_n_s32(v));
  }
  static Acc dot(Acc acc, int8x16_t a, Wv w) { return dot4<Dot>(acc, a, w); }
  static void store(float* out, Acc acc, const float* s, const float* b, bool relu) {
    float32x4_t v = vfmaq_f32(vld1q_f32(b), vcvtq_f32_s32(acc), vld1q_f32(s));
    if (relu) v = vmaxq_f32(v, vdupq_n_f32(0.0f));
    vst1q_f32(out, v);
  }
};

// Sum of the 16 products of x and w into the 4 lanes of acc.
template <bool Dot>
inline int32x4_t dot16(int32x4_t acc, int8x16_t x, int8x16_t w) {
  if constexpr (Dot) {
    return vdotq_s32(acc, x, w);
  } else {
    acc = vpadalq_s16(acc, vmull_s8(vget_low_s8(x), vget_low_s8(w)));
    return vpadalq_s16(acc, vmull_high_s8(x, w));
  }
}

inline float finish(int32_t acc, float scale, float bias, bool relu) {
  const float v = std::fma(float(acc), scale, bias);
  return relu && v < 0 ? 0.0f : v;
}

// Four rows per pass share each 16-byte load of x.
template <bool Dot>
void fc(const FcDesc& d, const int8_t* x, const int8_t* w, const float* scale, const float* bias, float* y,
        int o0, int o1) {
  const size_t n = size_t(d.in);
  int o = o0;
  for (; o + 4 <= o1; o += 4) {
    const int8_t* r = w + size_t(o) * n;
    int32x4_t a0 = vdupq_n_s32(0), a1 = a0, a2 = a0, a3 = a0;
    for (size_t i = 0; i < n; i += 16) {
      const int8x16_t xv = vld1q_s8(x + i);
      a0 = dot16<Dot>(a0, xv, vld1q_s8(r + i));
      a1 = dot16<Dot>(a1, xv, vld1q_s8(r + n + i));
      a2 = dot16<Dot>(a2, xv, vld1q_s8(r + 2 * n + i));
      a3 = dot16<Dot>(a3, xv, vld1q_s8(r + 3 * n + i));
    }
    const int32_t s[4] = {vaddvq_s32(a0), vaddvq_s32(a1), vaddvq_s32(a2), vaddvq_s32(a3)};
    for (int k = 0; k < 4; ++k) y[o + k] = finish(s[k], scale[o + k], bias[o + k], d.relu);
  }
  for (; o < o1; ++o) {
    const int8_t* r = w + size_t(o) * n;
    int32x4_t a = vdupq_n_s32(0);
    for (size_t i = 0; i < n; i += 16) a = dot16<Dot>(a, vld1q_s8(x + i), vld1q_s8(r + i));
    y[o] = finish(vaddvq_s32(a), scale[o], bias[o], d.relu);
  }
}

}  // namespace s2f::nn::neon_i8
