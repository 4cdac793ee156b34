// AVX-512 tile of bilinear_factor_half: 64 rows as four 16-wide sums, each
// half widened by vcvtph2ps. The target attribute keeps the ISA to this file.
#include "geom/face/bilinear_factor_half.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

// GCC 12 warns on _mm512_cvtph_ps's own _mm512_undefined_ps (as in nn/avx512/).
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace s2f::geom {

static_assert(kHalfTile == 64, "four 16-wide sums per tile");

__attribute__((target("avx512f"))) void half_tile_avx512(const uint16_t* block, const float* z, int r, float* y) {
  __m512 a0 = _mm512_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
  for (int k = 0; k < r; ++k) {
    const __m512 zk = _mm512_set1_ps(z[k]);
    const __m256i* col = reinterpret_cast<const __m256i*>(block + long(k) * kHalfTile);
    a0 = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_loadu_si256(col)), zk, a0);
    a1 = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_loadu_si256(col + 1)), zk, a1);
    a2 = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_loadu_si256(col + 2)), zk, a2);
    a3 = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_loadu_si256(col + 3)), zk, a3);
  }
  _mm512_storeu_ps(y, a0);
  _mm512_storeu_ps(y + 16, a1);
  _mm512_storeu_ps(y + 32, a2);
  _mm512_storeu_ps(y + 48, a3);
}

}  // namespace s2f::geom
#endif
