// AVX2 + FMA + F16C tile of bilinear_factor_half: 64 rows as eight 8-wide
// sums, each half widened by vcvtph2ps. The target attribute keeps the ISA to
// this file (the project builds baseline x86-64).
#include "geom/face/bilinear_factor_half.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

namespace s2f::geom {

static_assert(kHalfTile == 64, "eight 8-wide sums per tile");

__attribute__((target("avx2,fma,f16c"))) void half_tile_avx2(const uint16_t* block, const float* z, int r,
                                                             float* y) {
  __m256 acc[8];
  for (__m256& a : acc) a = _mm256_setzero_ps();
  for (int k = 0; k < r; ++k) {
    const __m256 zk = _mm256_broadcast_ss(z + k);
    const uint16_t* col = block + long(k) * kHalfTile;
    for (int j = 0; j < 8; ++j) {
      const __m128i h = _mm_loadu_si128(reinterpret_cast<const __m128i*>(col + 8 * j));
      acc[j] = _mm256_fmadd_ps(_mm256_cvtph_ps(h), zk, acc[j]);
    }
  }
  for (int j = 0; j < 8; ++j) _mm256_storeu_ps(y + 8 * j, acc[j]);
}

}  // namespace s2f::geom
#endif
