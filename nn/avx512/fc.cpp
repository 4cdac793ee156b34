// AVX-512 fully connected layer (batch 1, memory bound, software prefetch): four weight rows per
// pass share each load of x; f16 rows widen with vcvtph2ps, bf16 rows by a
// 16-bit shift. The tail of each row uses masked loads.
#include <immintrin.h>

#include <type_traits>

#include "nn/ops.h"

namespace s2f::nn::avx512 {

namespace {

template <DType T>
using Weight = std::conditional_t<T == DType::f32, float, uint16_t>;
constexpr size_t kPrefetch = 4096;

// 16 weights of row r starting at column i, widened to fp32; `m` masks the tail.
template <DType T>
inline __m512 load_w(const void* w, size_t at, __mmask16 m) {
  if constexpr (T == DType::f32) {
    return _mm512_maskz_loadu_ps(m, static_cast<const float*>(w) + at);
  } else {
    __m256i h = _mm256_maskz_loadu_epi16(m, static_cast<const uint16_t*>(w) + at);
    if constexpr (T == DType::f16) return _mm512_cvtph_ps(h);
    return _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_cvtepu16_epi32(h), 16));
  }
}

template <DType T>
void fc_rows(const FcDesc& d, const float* x, const void* w, const float* bias, float* y, int o0,
             int o1) {
  const int n = d.in;
  const int nmain = n & ~15;
  const __mmask16 tail = __mmask16((1u << (n & 15)) - 1);
  int o = o0;
  for (; o + 4 <= o1; o += 4) {
    const size_t r0 = size_t(o) * n;
    __m512 a0 = _mm512_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    const char* wb = static_cast<const char*>(w);
    for (int i = 0; i < nmain; i += 16) {
      // Prefetch each row kPrefetch bytes ahead: hardware prefetch alone
      // leaves a single core well short of the memory bandwidth.
      // Past the row's end, fetch the same column of the next 4-row group.
      const size_t col = size_t(i) * sizeof(Weight<T>) + kPrefetch, row_bytes = size_t(n) * sizeof(Weight<T>);
      const size_t ahead = r0 * sizeof(Weight<T>) + col + (col >= row_bytes ? 3 * row_bytes : 0);
      _mm_prefetch(wb + ahead, _MM_HINT_T0);
      _mm_prefetch(wb + ahead + size_t(n) * sizeof(Weight<T>), _MM_HINT_T0);
      _mm_prefetch(wb + ahead + 2 * size_t(n) * sizeof(Weight<T>), _MM_HINT_T0);
      _mm_prefetch(wb + ahead + 3 * size_t(n) * sizeof(Weight<T>), _MM_HINT_T0);
      __m512 xv = _mm512_loadu_ps(x + i);
      a0 = _mm512_fmadd_ps(load_w<T>(w, r0 + i, 0xffff), xv, a0);
      a1 = _mm512_fmadd_ps(load_w<T>(w, r0 + n + i, 0xffff), xv, a1);
      a2 = _mm512_fmadd_ps(load_w<T>(w, r0 + 2 * size_t(n) + i, 0xffff), xv, a2);
      a3 = _mm512_fmadd_ps(load_w<T>(w, r0 + 3 * size_t(n) + i, 0xffff), xv, a3);
    }
    if (tail) {
      __m512 xv = _mm512_maskz_loadu_ps(tail, x + nmain);
      a0 = _mm512_fmadd_ps(load_w<T>(w, r0 + nmain, tail), xv, a0);
      a1 = _mm512_fmadd_ps(load_w<T>(w, r0 + n + nmain, tail), xv, a1);
      a2 = _mm512_fmadd_ps(load_w<T>(w, r0 + 2 * size_t(n) + nmain, tail), xv, a2);
      a3 = _mm512_fmadd_ps(load_w<T>(w, r0 + 3 * size_t(n) + nmain, tail), xv, a3);
    }
    float v[4] = {_mm512_reduce_add_ps(a0), _mm512_reduce_add_ps(a1), _mm512_reduce_add_ps(a2),
                  _mm512_reduce_add_ps(a3)};
    for (int k = 0; k < 4; ++k) {
      float r = v[k] + bias[o + k];
      y[o + k] = d.relu && r < 0 ? 0.0f : r;
    }
  }
  for (; o < o1; ++o) {  // leftover rows
    const size_t r0 = size_t(o) * n;
    __m512 a0 = _mm512_setzero_ps();
    for (int i = 0; i < nmain; i += 16)
      a0 = _mm512_fmadd_ps(load_w<T>(w, r0 + i, 0xffff), _mm512_loadu_ps(x + i), a0);
    if (tail)
      a0 = _mm512_fmadd_ps(load_w<T>(w, r0 + nmain, tail), _mm512_maskz_loadu_ps(tail, x + nmain),
                           a0);
    float r = _mm512_reduce_add_ps(a0) + bias[o];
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

}  // namespace s2f::nn::avx512
