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
    // Below the block: row r -= B_r . y0, two chains per row (even and odd
    // columns) to hide FMA latency; four rows at a time share each y0 load.
    int r = 0;
    for (; r + 4 <= k; r += 4, B += 4 * w) {
      R4 a[4], b[4];
      for (int i = 0; i < 4; ++i) a[i] = b[i] = zero4();
      int t = 0;
      for (; t + 1 < w; t += 2) {
        const R4 ya = load4(y0 + 4 * t), yb = load4(y0 + 4 * t + 4);
        for (int i = 0; i < 4; ++i) {
          a[i] = fma4(a[i], B[i * w + t], ya);
          b[i] = fma4(b[i], B[i * w + t + 1], yb);
        }
      }
      if (t < w) {
        const R4 ya = load4(y0 + 4 * t);
        for (int i = 0; i < 4; ++i) a[i] = fma4(a[i], B[i * w + t], ya);
      }
      for (int i = 0; i < 4; ++i) {
        double* yr = Y + 4 * size_t(rows[r + i]);
        store4(yr, sub4(load4(yr), add4(a[i], b[i])));
      }
    }
    for (; r < k; ++r, B += w) {  // tail rows
      R4 a = zero4(), b = zero4();
      int t = 0;
      for (; t + 1 < w; t += 2) {
        a = fma4(a, B[t], load4(y0 + 4 * t));
        b = fma4(b, B[t + 1], load4(y0 + 4 * t + 4));
      }
      if (t < w) a = fma4(a, B[t], load4(y0 + 4 * t));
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
    // acc_t = sum_r B_rt y_r over the rows in order, for 8 columns at a time
    // held in registers (one y_r load feeds 8 multiply-adds), then the rest.
    int t0 = 0;
    for (; t0 + 8 <= w; t0 += 8) {
      R4 a[8];
      for (int i = 0; i < 8; ++i) a[i] = zero4();
      const double* b = B + t0;
      for (int r = 0; r < k; ++r, b += w) {
        const R4 v = load4(Y + 4 * size_t(rows[r]));
        for (int i = 0; i < 8; ++i) a[i] = fma4(a[i], b[i], v);
      }
      for (int i = 0; i < 8; ++i) acc[t0 + i] = a[i];
    }
    for (int t = t0; t < w; ++t) acc[t] = zero4();
    if (t0 < w) {
      const double* b = B;
      for (int r = 0; r < k; ++r, b += w) {
        const R4 v = load4(Y + 4 * size_t(rows[r]));
        for (int t = t0; t < w; ++t) acc[t] = fma4(acc[t], b[t], v);
      }
    }
    for (int t = 0; t < w; ++t) acc[t] = sub4(load4(y0 + 4 * t), acc[t]);
    // Triangle: column t's packed entries start at t*w - t(t+1)/2.
    for (int t = w - 1; t >= 0; --t) {
      const double* col = tri + size_t(t) * size_t(w) - size_t(t) * size_t(t + 1) / 2;
      // Four chains over t2 (a long column is otherwise one FMA latency per entry).
      R4 a0 = acc[t], a1 = zero4(), a2 = zero4(), a3 = zero4();
      int t2 = t + 1;
      for (; t2 + 4 <= w; t2 += 4, col += 4) {
        a0 = fms4(a0, col[0], acc[t2]);
        a1 = fms4(a1, col[1], acc[t2 + 1]);
        a2 = fms4(a2, col[2], acc[t2 + 2]);
        a3 = fms4(a3, col[3], acc[t2 + 3]);
      }
      for (; t2 < w; ++t2, ++col) a0 = fms4(a0, col[0], acc[t2]);
      acc[t] = add4(add4(a0, a1), add4(a2, a3));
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
