// AVX-512 (F, DQ) build of arap_polar_lanes: 8 lanes per pack, 2 packs per block.
// Built with -mavx512f -mavx512dq -mfma for this file only (geom/CMakeLists.txt; the rest
// stays baseline x86-64); chosen by arap_polar_lanes when simd_level() allows.
#include "geom/deform/arap_polar.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

#include "geom/deform/arap_polar_impl.h"

namespace s2f::geom {

namespace {

struct Avx512Ops {
  using V = __m512d;
  using Mask = __mmask8;
  static constexpr int kWidth = 8;
  static V load(const double* p) { return _mm512_loadu_pd(p); }
  static void store(double* p, V v) { _mm512_storeu_pd(p, v); }
  static V set1(double v) { return _mm512_set1_pd(v); }
  static V sub(V a, V b) { return _mm512_sub_pd(a, b); }
  static V mul(V a, V b) { return _mm512_mul_pd(a, b); }
  static V div(V a, V b) { return _mm512_div_pd(a, b); }
  static V sqrt(V a) { return _mm512_sqrt_pd(a); }
  static V fma(V a, V b, V c) { return _mm512_fmadd_pd(a, b, c); }
  static V fms(V a, V b, V c) { return _mm512_fmsub_pd(a, b, c); }
  static Mask gt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
  static Mask and_(Mask a, Mask b) { return Mask(a & b); }
  static uint32_t bits(Mask m) { return uint32_t(m); }
  static V blend(Mask m, V a, V b) { return _mm512_mask_blend_pd(m, b, a); }
};

}  // namespace

uint32_t arap_polar_lanes_avx512(const double* M, double* R) {
  return arap_polar_detail::polar_lanes<Avx512Ops>(M, R);
}

}  // namespace s2f::geom
#endif
