// NEON fully connected layer (batch 1, memory bound): four weight rows per
// pass share each load of x, 8 columns a step as two float32x4_t per row (8
// accumulators in flight); f16 widens with fcvtl, bf16 by a 16-bit shift
// left (shll); the row tail is scalar.
#include <arm_neon.h>

#include <type_traits>

#include "nn/ops.h"

namespace s2f::nn::neon {

namespace {

template <DType T>
using Weight = std::conditional_t<T == DType::f32, float, uint16_t>;
// As on x86: software prefetch 4 KB ahead on every row keeps one core
// streaming the weights closer to the memory bandwidth.
constexpr size_t kPrefetch = 4096;

struct W8 {
  float32x4_t lo, hi;
};

template <DType T>
inline W8 load_w(const void* w, size_t at) {
  if constexpr (T == DType::f32) {
    const float* p = static_cast<const float*>(w) + at;
    return {vld1q_f32(p), vld1q_f32(p + 4)};
  } else {
    const uint16x8_t h = vld1q_u16(static_cast<const uint16_t*>(w) + at);
    if constexpr (T == DType::f16) {
      const float16x8_t f = vreinterpretq_f16_u16(h);
      return {vcvt_f32_f16(vget_low_f16(f)), vcvt_high_f32_f16(f)};
    } else {
      return {vreinterpretq_f32_u32(vshll_n_u16(vget_low_u16(h), 16)),
              vreinterpretq_f32_u32(vshll_high_n_u16(h, 16))};
    }
  }
}

template <DType T>
inline float w_scalar(const void* w, size_t at) {
  if constexpr (T == DType::f32) return static_cast<const float*>(w)[at];
  uint16_t h = static_cast<const uint16_t*>(w)[at];
  if constexpr (T == DType::f16) return f16_to_f32(h);
  return bf16_to_f32(h);
}

// acc += w * x for one row's 8 columns.
inline void fma8(float32x4_t& alo, float32x4_t& ahi, const W8& w, float32x4_t xlo, float32x4_t xhi) {
  alo = vfmaq_f32(alo, w.lo, xlo);
  ahi = vfmaq_f32(ahi, w.hi, xhi);
}

template <DType T>
void fc_rows(const FcDesc& d, const float* x, const void* w, const float* bias, float* y, int o0,
             int o1) {
  const int n = d.in;
  const int nmain = n & ~7;
  const size_t row_bytes = size_t(n) * sizeof(Weight<T>);
  const char* wb = static_cast<const char*>(w);
  int o = o0;
  for (; o + 4 <= o1; o += 4) {
    const size_t r0 = size_t(o) * n, r1 = r0 + n, r2 = r1 + n, r3 = r2 + n;
    const float32x4_t z = vdupq_n_f32(0.0f);
    float32x4_t a0 = z, b0 = z, a1 = z, b1 = z, a2 = z, b2 = z, a3 = z, b3 = z;
    for (int i = 0; i < nmain; i += 8) {
      // Past the row's end, fetch the same column of the next 4-row group.
      const size_t col = size_t(i) * sizeof(Weight<T>) + kPrefetch;
      const size_t ahead = r0 * sizeof(Weight<T>) + col + (col >= row_bytes ? 3 * row_bytes : 0);
      __builtin_prefetch(wb + ahead, 0, 3);
      __builtin_prefetch(wb + ahead + row_bytes, 0, 3);
      __builtin_prefetch(wb + ahead + 2 * row_bytes, 0, 3);
      __builtin_prefetch(wb + ahead + 3 * row_bytes, 0, 3);
      const float32x4_t xlo = vld1q_f32(x + i), xhi = vld1q_f32(x + i + 4);
      fma8(a0, b0, load_w<T>(w, r0 + i), xlo, xhi);
      fma8(a1, b1, load_w<T>(w, r1 + i), xlo, xhi);
      fma8(a2, b2, load_w<T>(w, r2 + i), xlo, xhi);
      fma8(a3, b3, load_w<T>(w, r3 + i), xlo, xhi);
    }
    float v[4] = {vaddvq_f32(vaddq_f32(a0, b0)), vaddvq_f32(vaddq_f32(a1, b1)),
                  vaddvq_f32(vaddq_f32(a2, b2)), vaddvq_f32(vaddq_f32(a3, b3))};
    for (int i = nmain; i < n; ++i) {  // tail
      v[0] += w_scalar<T>(w, r0 + i) * x[i];
      v[1] += w_scalar<T>(w, r1 + i) * x[i];
      v[2] += w_scalar<T>(w, r2 + i) * x[i];
      v[3] += w_scalar<T>(w, r3 + i) * x[i];
    }
    for (int k = 0; k < 4; ++k) {
      float r = v[k] + bias[o + k];
      y[o + k] = d.relu && r < 0 ? 0.0f : r;
    }
  }
  for (; o < o1; ++o) {  // leftover rows
    const size_t r0 = size_t(o) * n;
    float32x4_t a0 = vdupq_n_f32(0.0f), b0 = a0;
    for (int i = 0; i < nmain; i += 8) fma8(a0, b0, load_w<T>(w, r0 + i), vld1q_f32(x + i), vld1q_f32(x + i + 4));
    float r = vaddvq_f32(vaddq_f32(a0, b0));
    for (int i = nmain; i < n; ++i) r += w_scalar<T>(w, r0 + i) * x[i];
    r += bias[o];
    y[o] = d.relu && r < 0 ? 0.0f : r;
  }
}

}  // namespace

void fc(const FcDesc& d, const float* x, const void* w, const float* bias, float* y, int o0,
        int o1) {
  switch (d.wtype) {
    case DType::f32: fc_rows<DType::f32>(d, x, w, bias, y, o0, o1); break;
    case DType::f16: fc_rows<DType::f16>(d, x, w, bias, y, o0, o1); break;
    case DType::bf16: fc_rows<DType::bf16>(d, x, w, bias, y, o0, o1); break;
    case DType::i8: break;  // int8 FCs run fc_i8 (ops_int8.h)
  }
}

}  // namespace s2f::nn::neon
