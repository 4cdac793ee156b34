// AVX2 kernel of gram_matrix: each 16-lane sum as two 8-wide registers
// (lanes 0-7, 8-15), column i against four columns j at a time; the last
// chunk of rows by masked loads (zeros past the end). The target attribute
// keeps the ISA to this file (the project builds baseline x86-64).
#include "geom/face/gram_matrix.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

#include <algorithm>

namespace s2f::geom {

static_assert(kGramLanes == 16, "two 8-wide registers per sum");

namespace {

// Eight floats from p, those at or past `valid` read as zero.
__attribute__((target("avx2"))) inline __m256 load8(const float* p, long valid) {
  if (valid >= 8) return _mm256_loadu_ps(p);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  return _mm256_maskload_ps(p, _mm256_cmpgt_epi32(_mm256_set1_epi32(int(std::max(valid, 0L))), lane));
}

__attribute__((target("avx2"))) inline float reduce16(__m256 lo, __m256 hi) {
  const __m256 s8 = _mm256_add_ps(lo, hi);
  const __m128 s4 = _mm_add_ps(_mm256_castps256_ps128(s8), _mm256_extractf128_ps(s8, 1));
  const __m128 s2 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
  return _mm_cvtss_f32(_mm_add_ss(s2, _mm_shuffle_ps(s2, s2, 1)));
}

}  // namespace

__attribute__((target("avx2"))) void gram_avx2(const float* A, long lda, long rows, int k, float* G) {
  constexpr int J = 4;
  for (int i = 0; i < k; ++i) {
    const float* a = A + long(i) * lda;
    for (int j0 = 0; j0 <= i; j0 += J) {
      const float* b[J];
      for (int t = 0; t < J; ++t) b[t] = A + long(std::min(j0 + t, i)) * lda;  // past i: repeats, dropped
      __m256 lo[J], hi[J];
      for (int t = 0; t < J; ++t) lo[t] = hi[t] = _mm256_setzero_ps();
      for (long r = 0; r < rows; r += 16) {
        const long left = rows - r;
        const __m256 xl = load8(a + r, left), xh = load8(a + r + 8, left - 8);
        for (int t = 0; t < J; ++t) {
          lo[t] = _mm256_add_ps(lo[t], _mm256_mul_ps(xl, load8(b[t] + r, left)));
          hi[t] = _mm256_add_ps(hi[t], _mm256_mul_ps(xh, load8(b[t] + r + 8, left - 8)));
        }
      }
      for (int t = 0; t < J && j0 + t <= i; ++t) G[i + long(j0 + t) * k] = reduce16(lo[t], hi[t]);
    }
  }
}

}  // namespace s2f::geom
#endif
