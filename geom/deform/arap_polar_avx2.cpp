// AVX2 + FMA build of arap_polar_lanes: 4 lanes per pack, 4 packs per block.
// Built with -mavx2 -mfma for this file only (geom/CMakeLists.txt; the rest
// stays baseline x86-64); chosen by arap_polar_lanes when simd_level() allows.
#include "geom/deform/arap_polar.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

#include "geom/deform/arap_polar_impl.h"

namespace s2f::geom {

namespace {

struct Avx2Ops {
  using V = __m256d;
  using Mask = __m256d;  // all-ones lanes where true
  static constexpr int kWidth = 4;
  static V load(const double* p) { return _mm256_loadu_pd(p); }
  static void store(double* p, V v) { _mm256_storeu_pd(p, v); }
  static V set1(double v) { return _mm256_set1_pd(v); }
  static V sub(V a, V b) { return _mm256_sub_pd(a, b); }
  static V mul(V a, V b) { return _mm256_mul_pd(a, b); }
  static V div(V a, V b) { return _mm256_div_pd(a, b); }
  static V sqrt(V a) { return _mm256_sqrt_pd(a); }
  static V fma(V a, V b, V c) { return _mm256_fmadd_pd(a, b, c); }
  static V fms(V a, V b, V c) { return _mm256_fmsub_pd(a, b, c); }
  static Mask gt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
  static Mask and_(Mask a, Mask b) { return _mm256_and_pd(a, b); }
  static uint32_t bits(Mask m) { return uint32_t(_mm256_movemask_pd(m)); }
  static V blend(Mask m, V a, V b) { return _mm256_blendv_pd(b, a, m); }
};

}  // namespace

uint32_t arap_polar_lanes_avx2(const double* M, double* R) {
  return arap_polar_detail::polar_lanes<Avx2Ops>(M, R);
}

}  // namespace s2f::geom
#endif
