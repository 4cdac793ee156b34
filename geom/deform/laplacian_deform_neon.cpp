// NEON build of laplacian_deform's supernodal solve (aarch64), the
// counterpart of laplacian_deform_avx2.cpp: rows padded to 4 doubles
// (x, y, z, 0) held as two float64x2_t, so each factor entry is one scalar
// times two 2-wide fused multiply-adds. Advanced SIMD is baseline on aarch64:
// no flags, chosen by laplacian_deform_factor_solve unless S2F_ISA=scalar.
#include "geom/deform/laplacian_deform.h"

#if defined(__aarch64__)
#include <arm_neon.h>

namespace s2f::geom {

namespace {

struct R4 {  // one padded row
  float64x2_t lo, hi;
};
inline R4 load4(const double* p) { return {vld1q_f64(p), vld1q_f64(p + 2)}; }
inline void store4(double* p, R4 v) { vst1q_f64(p, v.lo), vst1q_f64(p + 2, v.hi); }
inline R4 zero4() { return {vdupq_n_f64(0.0), vdupq_n_f64(0.0)}; }
inline R4 fma4(R4 acc, double s, R4 v) {  // acc + s * v
  return {vfmaq_n_f64(acc.lo, v.lo, s), vfmaq_n_f64(acc.hi, v.hi, s)};
}
inline R4 fms4(R4 acc, double s, R4 v) {  // acc - s * v
  return {vfmsq_n_f64(acc.lo, v.lo, s), vfmsq_n_f64(acc.hi, v.hi, s)};
}
inline R4 sub4(R4 a, R4 b) { return {vsubq_f64(a.lo, b.lo), vsubq_f64(a.hi, b.hi)}; }
inline R4 add4(R4 a, R4 b) { return {vaddq_f64(a.lo, b.lo), vaddq_f64(a.hi, b.hi)}; }

}  // namespace

void laplacian_deform_solve4_neon(const LaplacianDeformData& d, double* Y) {
  const int n = int(d.d.size());
  const int ns = int(d.sn_col.size()) - 1;
  for (int s = 0; s < ns; ++s) {
    const int j0 = d.sn_col[size_t(s)], w = d.sn_col[size_t(s) + 1] - j0;
    const int* rows = d.sn_rows.data() + d.sn_row_ptr[size_t(s)];
    const int k = d.sn_row_ptr[size_t(s) + 1] - d.sn_row_ptr[size_t(s)];
    const double* tri = d.sn_val.data() + d.sn_val_ptr[size_t(s)];
    const double* B = tri + size_t(w) * size_t(w - 1) / 2;
    double* y0 = Y + 4 * size_t(j0);
    for (int t = 0; t < w; ++t) {
      const R4 a = load4(y0 + 4 * t);
      for (int t2 = t + 1; t2 < w; ++t2, ++tri) store4(y0 + 4 * t2, fms4(load4(y0 + 4 * t2), *tri, a));
    }
    for (int r = 0; r < k; ++r, B += w) {
      R4 a = zero4(), b = zero4();  // two chains hide FMA latency
      int t = 0;
      for (; t + 1 < w; t += 2) {
        a = fma4(a, B[t], load4(y0 + 4 * t));
        b = fma4(b, B[t + 1], load4(y0 + 4 * t + 4));
      }
      if (t < w) a = fma4(a, B[t], load4(y0 + 4 * t));  // tail
      double* yr = Y + 4 * size_t(rows[r]);
      store4(yr, sub4(load4(yr), add4(a, b)));
    }
  }
  for (int j = 0; j < n; ++j) {
    const float64x2_t inv = vdupq_n_f64(1.0 / d.d[size_t(j)]);
    const R4 v = load4(Y + 4 * j);
    store4(Y + 4 * j, {vmulq_f64(v.lo, inv), vmulq_f64(v.hi, inv)});
  }
  R4 acc[128];  // widest supernode is 96 columns (build_supernodes)
  for (int s = ns - 1; s >= 0; --s) {
    const int j0 = d.sn_col[size_t(s)], w = d.sn_col[size_t(s) + 1] - j0;
    const int* rows = d.sn_rows.data() + d.sn_row_ptr[size_t(s)];
    const int k = d.sn_row_ptr[size_t(s) + 1] - d.sn_row_ptr[size_t(s)];
    const double* tri = d.sn_val.data() + d.sn_val_ptr[size_t(s)];
    const double* B = tri + size_t(w) * size_t(w - 1) / 2;
    double* y0 = Y + 4 * size_t(j0);
    for (int t = 0; t < w; ++t) acc[t] = zero4();
    for (int r = 0; r < k; ++r, B += w) {
      const R4 v = load4(Y + 4 * size_t(rows[r]));
      for (int t = 0; t < w; ++t) acc[t] = fma4(acc[t], B[t], v);
    }
    for (int t = 0; t < w; ++t) acc[t] = sub4(load4(y0 + 4 * t), acc[t]);
    // Triangle: column t's packed entries start at t*w - t(t+1)/2.
    for (int t = w - 1; t >= 0; --t) {
      const double* col = tri + size_t(t) * size_t(w) - size_t(t) * size_t(t + 1) / 2;
      R4 a = acc[t];
      for (int t2 = t + 1; t2 < w; ++t2) a = fms4(a, col[t2 - t - 1], acc[t2]);
      acc[t] = a;
    }
    for (int t = 0; t < w; ++t) store4(y0 + 4 * t, acc[t]);
  }
}

// xyz = H dh through the blocked handle_basis: per block of 8 free vertices,
// twelve 2-wide sums (x, y, z for four quarters) over the handles in order.
void laplacian_deform_basis_neon(const LaplacianDeformData& d, const double* dh, double* xyz) {
  static_assert(kHandleBasisBlock == 8, "four 2-wide quarters per block");
  const int nu = int(d.free_vertices.size()), nh = int(d.handles.size());
  const double* m = d.handle_basis.data();
  for (int u0 = 0; u0 < nu; u0 += 8) {
    float64x2_t acc[3][4];
    for (int c = 0; c < 3; ++c)
      for (int q = 0; q < 4; ++q) acc[c][q] = vdupq_n_f64(0.0);
    for (int k = 0; k < nh; ++k, m += 8) {
      const float64x2_t mv[4] = {vld1q_f64(m), vld1q_f64(m + 2), vld1q_f64(m + 4), vld1q_f64(m + 6)};
      for (int c = 0; c < 3; ++c)
        for (int q = 0; q < 4; ++q) acc[c][q] = vfmaq_n_f64(acc[c][q], mv[q], dh[3 * k + c]);
    }
    double s[3][8];
    for (int c = 0; c < 3; ++c)
      for (int q = 0; q < 4; ++q) vst1q_f64(s[c] + 2 * q, acc[c][q]);
    for (int t = 0; t < 8 && u0 + t < nu; ++t)
      for (int c = 0; c < 3; ++c) xyz[3 * size_t(u0 + t) + size_t(c)] = s[c][t];
  }
}

}  // namespace s2f::geom
#endif
