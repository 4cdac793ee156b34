#include "geom/deform/arap_polar.h"

#include <cmath>

#include "geom/deform/arap_polar_impl.h"

namespace s2f::geom {

#if defined(__x86_64__) && defined(__GNUC__)
uint32_t arap_polar_lanes_avx2(const double* M, double* R);    // arap_polar_avx2.cpp
uint32_t arap_polar_lanes_avx512(const double* M, double* R);  // arap_polar_avx512.cpp
#elif defined(__aarch64__)
uint32_t arap_polar_lanes_neon(const double* M, double* R);  // arap_polar_neon.cpp
#endif

namespace {

// The scalar reference: one lane per pack, std::fma for every fused step
// (a libm call on baseline x86-64, exact like the SIMD builds' instruction).
struct ScalarOps {
  using V = double;
  using Mask = bool;
  static constexpr int kWidth = 1;
  static V load(const double* p) { return *p; }
  static void store(double* p, V v) { *p = v; }
  static V set1(double v) { return v; }
  static V sub(V a, V b) { return a - b; }
  static V mul(V a, V b) { return a * b; }
  static V div(V a, V b) { return a / b; }
  static V sqrt(V a) { return std::sqrt(a); }
  static V fma(V a, V b, V c) { return std::fma(a, b, c); }
  static V fms(V a, V b, V c) { return std::fma(a, b, -c); }
  static Mask gt(V a, V b) { return a > b; }
  static Mask and_(Mask a, Mask b) { return a && b; }
  static uint32_t bits(Mask m) { return m ? 1u : 0u; }
  static V blend(Mask m, V a, V b) { return m ? a : b; }
};

}  // namespace

uint32_t arap_polar_lanes(const double* M, double* R, SimdLevel level) {
  switch (level) {
#if defined(__x86_64__) && defined(__GNUC__)
    case SimdLevel::avx2: return arap_polar_lanes_avx2(M, R);
    case SimdLevel::avx512: return arap_polar_lanes_avx512(M, R);
#elif defined(__aarch64__)
    case SimdLevel::neon: return arap_polar_lanes_neon(M, R);
#endif
    default: return arap_polar_detail::polar_lanes<ScalarOps>(M, R);
  }
}

uint32_t arap_polar_lanes(const double* M, double* R) { return arap_polar_lanes(M, R, simd_level()); }

const char* arap_polar_kernel() {
  switch (simd_level()) {
#if defined(__x86_64__) && defined(__GNUC__)
    case SimdLevel::avx2: return "avx2";
    case SimdLevel::avx512: return "avx512";
#elif defined(__aarch64__)
    case SimdLevel::neon: return "neon";
#endif
    default: return "scalar";
  }
}

}  // namespace s2f::geom
