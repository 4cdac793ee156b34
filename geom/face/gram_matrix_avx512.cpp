// AVX-512 kernel of gram_matrix: one 16-lane sum per entry, column i against
// eight columns j at a time; the last chunk of rows by a masked load (zeros
// past the end). The target attribute keeps the ISA to this file.
#include "geom/face/gram_matrix.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

#include <algorithm>

// GCC 12 warns on _mm512_extractf64x4_pd's own undefined register (as in nn/avx512/).
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace s2f::geom {

static_assert(kGramLanes == 16, "one 16-wide register per sum");

namespace {

__attribute__((target("avx512f"))) inline float reduce16(__m512 v) {
  const __m256 lo = _mm512_castps512_ps256(v);
  const __m256 hi = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1));
  const __m256 s8 = _mm256_add_ps(lo, hi);
  const __m128 s4 = _mm_add_ps(_mm256_castps256_ps128(s8), _mm256_extractf128_ps(s8, 1));
  const __m128 s2 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
  return _mm_cvtss_f32(_mm_add_ss(s2, _mm_shuffle_ps(s2, s2, 1)));
}

}  // namespace

__attribute__((target("avx512f"))) void gram_avx512(const float* A, long lda, long rows, int k, float* G) {
  constexpr int J = 8;
  for (int i = 0; i < k; ++i) {
    const float* a = A + long(i) * lda;
    for (int j0 = 0; j0 <= i; j0 += J) {
      const float* b[J];
      for (int t = 0; t < J; ++t) b[t] = A + long(std::min(j0 + t, i)) * lda;  // past i: repeats, dropped
      __m512 s[J];
      for (__m512& v : s) v = _mm512_setzero_ps();
      for (long r = 0; r < rows; r += 16) {
        const long left = rows - r;
        const __mmask16 m = left >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << left) - 1);
        const __m512 x = _mm512_maskz_loadu_ps(m, a + r);
        for (int t = 0; t < J; ++t) s[t] = _mm512_add_ps(s[t], _mm512_mul_ps(x, _mm512_maskz_loadu_ps(m, b[t] + r)));
      }
      for (int t = 0; t < J && j0 + t <= i; ++t) G[i + long(j0 + t) * k] = reduce16(s[t]);
    }
  }
}

}  // namespace s2f::geom
#endif
