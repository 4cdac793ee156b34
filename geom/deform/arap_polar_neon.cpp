// NEON build of arap_polar_lanes (aarch64): 2 lanes per pack, 8 packs per
// block. Advanced SIMD is baseline on aarch64: no flags; chosen by
// arap_polar_lanes unless S2F_ISA=scalar.
#include "geom/deform/arap_polar.h"

#if defined(__aarch64__)
#include <arm_neon.h>

#include "geom/deform/arap_polar_impl.h"

namespace s2f::geom {

namespace {

struct NeonOps {
  using V = float64x2_t;
  using Mask = uint64x2_t;  // all-ones lanes where true
  static constexpr int kWidth = 2;
  static V load(const double* p) { return vld1q_f64(p); }
  static void store(double* p, V v) { vst1q_f64(p, v); }
  static V set1(double v) { return vdupq_n_f64(v); }
  static V sub(V a, V b) { return vsubq_f64(a, b); }
  static V mul(V a, V b) { return vmulq_f64(a, b); }
  static V div(V a, V b) { return vdivq_f64(a, b); }
  static V sqrt(V a) { return vsqrtq_f64(a); }
  static V fma(V a, V b, V c) { return vfmaq_f64(c, a, b); }
  // a b - c as (-c) + a b: one rounding, and an exact zero is +0 as on x86.
  static V fms(V a, V b, V c) { return vfmaq_f64(vnegq_f64(c), a, b); }
  static Mask gt(V a, V b) { return vcgtq_f64(a, b); }
  static Mask and_(Mask a, Mask b) { return vandq_u64(a, b); }
  static uint32_t bits(Mask m) {
    return uint32_t(vgetq_lane_u64(m, 0) & 1u) | uint32_t(vgetq_lane_u64(m, 1) & 1u) << 1;
  }
  static V blend(Mask m, V a, V b) { return vbslq_f64(m, a, b); }
};

}  // namespace

uint32_t arap_polar_lanes_neon(const double* M, double* R) {
  return arap_polar_detail::polar_lanes<NeonOps>(M, R);
}

}  // namespace s2f::geom
#endif
