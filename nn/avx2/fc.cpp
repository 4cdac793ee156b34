// AVX2 + FMA + F16C fully connected layer (batch 1, memory bound): four weight
// rows per pass share each load of x; f16 widens with vcvtph2ps, bf16 by a
// 16-bit shift; the row tail is scalar.
#include <immintrin.h>

#include <type_traits>

#include "nn/ops.h"

namespace s2f::nn::avx2 {

namespace {

template <DType T>
using Weight = std::conditional_t<T == DType::f32, float, uint16_t>;
constexpr size_t kPrefetch = 4096;

template <DType T>
inline __m256 load_w(const void* w, size_t at) {
  if constexpr (T == DType::f32) {
    return _mm256_loadu_ps(static_cast<const float*>(w) + at);
  } else {
    __m128i h = _mm_loadu_si128(reinterpret_cast<const __m128i*>(static_cast<const uint16_t*>(w) + at));
    if constexpr (T == DType::f16) return _mm256_cvtph_ps(h);
    return _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_cvtepu16_epi32(h), 16));
  }
}

template <DType T>
inline float w_scalar(const void* w, size_t at) {
  if constexpr (T == DType::f32) return static_cast<const float*>(w)[at];
  uint16_t h = static_cast<const uint16_t*>(w)[at];
  if constexpr (T == DType::f16) return f16_to_f32(h);
  return bf16_to_f32(h);
}

inline float hsum(__m256 v) {
  __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s = _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

template <DType T>
void fc_rows(const FcDesc& d, const float* x, const void* w, const float* bias, float* y, int o0,
             int o1) {
  const int n = d.in;
  const int nmain = n & ~7;
  int o = o0;
  for (; o + 4 <= o1; o += 4) {
    const size_t r0 = size_t(o) * n, r1 = r0 + n, r2 = r1 + n, r3 = r2 + n;
    __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    const char* wb = static_cast<const char*>(w);
    for (int i = 0; i < nmain; i += 8) {
      // Prefetch each row kPrefetch bytes ahead: hardware prefetch alone
      // leaves a single core well short of the memory bandwidth.
      // Past the row's end, fetch the same column of the next 4-row group.
      const size_t col = size_t(i) * sizeof(Weight<T>) + kPrefetch, row_bytes = size_t(n) * sizeof(Weight<T>);
      const size_t ahead = r0 * sizeof(Weight<T>) + col + (col >= row_bytes ? 3 * row_bytes : 0);
      _mm_prefetch(wb + ahead, _MM_HINT_T0);
      _mm_prefetch(wb + ahead + size_t(n) * sizeof(Weight<T>), _MM_HINT_T0);
      _mm_prefetch(wb + ahead + 2 * size_t(n) * sizeof(Weight<T>), _MM_HINT_T0);
      _mm_prefetch(wb + ahead + 3 * size_t(n) * sizeof(Weight<T>), _MM_HINT_T0);
      __m256 xv = _mm256_loadu_ps(x + i);
      a0 = _mm256_fmadd_ps(load_w<T>(w, r0 + i), xv, a0);
      a1 = _mm256_fmadd_ps(load_w<T>(w, r1 + i), xv, a1);
      a2 = _mm256_fmadd_ps(load_w<T>(w, r2 + i), xv, a2);
      a3 = _mm256_fmadd_ps(load_w<T>(w, r3 + i), xv, a3);
    }
    float v[4] = {hsum(a0), hsum(a1), hsum(a2), hsum(a3)};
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
    __m256 a0 = _mm256_setzero_ps();
    for (int i = 0; i < nmain; i += 8)
      a0 = _mm256_fmadd_ps(load_w<T>(w, r0 + i), _mm256_loadu_ps(x + i), a0);
    float r = hsum(a0);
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

}  // namespace s2f::nn::avx2
