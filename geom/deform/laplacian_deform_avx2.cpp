// AVX2 + FMA build of laplacian_deform's supernodal solve: rows padded to 4
// doubles (x, y, z, 0), so each factor entry is one broadcast and one 4-wide
// fused multiply-add. Chosen at run time by laplacian_deform_factor_solve when
// the CPU has both; the target attribute keeps the ISA to this file (the
// project builds baseline x86-64).
#include "geom/deform/laplacian_deform.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

namespace s2f::geom {

__attribute__((target("avx2,fma"))) void laplacian_deform_solve4_avx2(const LaplacianDeformData& d,
                                                                     double* Y) {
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
      const __m256d a = _mm256_loadu_pd(y0 + 4 * t);
      for (int t2 = t + 1; t2 < w; ++t2, ++tri)
        _mm256_storeu_pd(y0 + 4 * t2,
                         _mm256_fnmadd_pd(_mm256_broadcast_sd(tri), a, _mm256_loadu_pd(y0 + 4 * t2)));
    }
    // Below the block: row r -= B_r . y0, two chains per row (even and odd
    // columns) to hide FMA latency; four rows at a time share each y0 load.
    int r = 0;
    for (; r + 4 <= k; r += 4, B += 4 * w) {
      __m256d a[4], b[4];
      for (int i = 0; i < 4; ++i) a[i] = b[i] = _mm256_setzero_pd();
      int t = 0;
      for (; t + 1 < w; t += 2) {
        const __m256d ya = _mm256_loadu_pd(y0 + 4 * t), yb = _mm256_loadu_pd(y0 + 4 * t + 4);
        for (int i = 0; i < 4; ++i) {
          a[i] = _mm256_fmadd_pd(_mm256_broadcast_sd(B + i * w + t), ya, a[i]);
          b[i] = _mm256_fmadd_pd(_mm256_broadcast_sd(B + i * w + t + 1), yb, b[i]);
        }
      }
      if (t < w) {
        const __m256d ya = _mm256_loadu_pd(y0 + 4 * t);
        for (int i = 0; i < 4; ++i) a[i] = _mm256_fmadd_pd(_mm256_broadcast_sd(B + i * w + t), ya, a[i]);
      }
      for (int i = 0; i < 4; ++i) {
        double* yr = Y + 4 * size_t(rows[r + i]);
        _mm256_storeu_pd(yr, _mm256_sub_pd(_mm256_loadu_pd(yr), _mm256_add_pd(a[i], b[i])));
      }
    }
    for (; r < k; ++r, B += w) {  // tail rows
      __m256d a = _mm256_setzero_pd(), b = _mm256_setzero_pd();
      int t = 0;
      for (; t + 1 < w; t += 2) {
        a = _mm256_fmadd_pd(_mm256_broadcast_sd(B + t), _mm256_loadu_pd(y0 + 4 * t), a);
        b = _mm256_fmadd_pd(_mm256_broadcast_sd(B + t + 1), _mm256_loadu_pd(y0 + 4 * t + 4), b);
      }
      if (t < w) a = _mm256_fmadd_pd(_mm256_broadcast_sd(B + t), _mm256_loadu_pd(y0 + 4 * t), a);
      double* yr = Y + 4 * size_t(rows[r]);
      _mm256_storeu_pd(yr, _mm256_sub_pd(_mm256_loadu_pd(yr), _mm256_add_pd(a, b)));
    }
  }
  for (int j = 0; j < n; ++j)
    _mm256_storeu_pd(Y + 4 * j, _mm256_mul_pd(_mm256_loadu_pd(Y + 4 * j), _mm256_set1_pd(1.0 / d.d[size_t(j)])));
  __m256d acc[128];  // widest supernode is 96 columns (build_supernodes)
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
      __m256d a[8];
      for (int i = 0; i < 8; ++i) a[i] = _mm256_setzero_pd();
      const double* b = B + t0;
      for (int r = 0; r < k; ++r, b += w) {
        const __m256d v = _mm256_loadu_pd(Y + 4 * size_t(rows[r]));
        for (int i = 0; i < 8; ++i) a[i] = _mm256_fmadd_pd(_mm256_broadcast_sd(b + i), v, a[i]);
      }
      for (int i = 0; i < 8; ++i) acc[t0 + i] = a[i];
    }
    for (int t = t0; t < w; ++t) acc[t] = _mm256_setzero_pd();
    if (t0 < w) {
      const double* b = B;
      for (int r = 0; r < k; ++r, b += w) {
        const __m256d v = _mm256_loadu_pd(Y + 4 * size_t(rows[r]));
        for (int t = t0; t < w; ++t) acc[t] = _mm256_fmadd_pd(_mm256_broadcast_sd(b + t), v, acc[t]);
      }
    }
    for (int t = 0; t < w; ++t) acc[t] = _mm256_sub_pd(_mm256_loadu_pd(y0 + 4 * t), acc[t]);
    // Triangle: column t's packed entries start at t*w - t(t+1)/2.
    for (int t = w - 1; t >= 0; --t) {
      const double* col = tri + size_t(t) * size_t(w) - size_t(t) * size_t(t + 1) / 2;
      // Four chains over t2 (a long column is otherwise one FMA latency per entry).
      __m256d a0 = acc[t], a1 = _mm256_setzero_pd(), a2 = a1, a3 = a1;
      int t2 = t + 1;
      for (; t2 + 4 <= w; t2 += 4, col += 4) {
        a0 = _mm256_fnmadd_pd(_mm256_broadcast_sd(col), acc[t2], a0);
        a1 = _mm256_fnmadd_pd(_mm256_broadcast_sd(col + 1), acc[t2 + 1], a1);
        a2 = _mm256_fnmadd_pd(_mm256_broadcast_sd(col + 2), acc[t2 + 2], a2);
        a3 = _mm256_fnmadd_pd(_mm256_broadcast_sd(col + 3), acc[t2 + 3], a3);
      }
      for (; t2 < w; ++t2, ++col) a0 = _mm256_fnmadd_pd(_mm256_broadcast_sd(col), acc[t2], a0);
      acc[t] = _mm256_add_pd(_mm256_add_pd(a0, a1), _mm256_add_pd(a2, a3));
    }
    for (int t = 0; t < w; ++t) _mm256_storeu_pd(y0 + 4 * t, acc[t]);
  }
}

// xyz = H dh through the blocked handle_basis: per block of 8 free vertices,
// six 4-wide sums (x, y, z for two halves) over the handles in order.
__attribute__((target("avx2,fma"))) void laplacian_deform_basis_avx2(const LaplacianDeformData& d,
                                                                    const double* dh, double* xyz) {
  static_assert(kHandleBasisBlock == 8, "two 4-wide halves per block");
  const int nu = int(d.free_vertices.size()), nh = int(d.handles.size());
  const double* m = d.handle_basis.data();
  for (int u0 = 0; u0 < nu; u0 += 8) {
    __m256d x0 = _mm256_setzero_pd(), x1 = x0, y0 = x0, y1 = x0, z0 = x0, z1 = x0;
    for (int k = 0; k < nh; ++k, m += 8) {
      const __m256d m0 = _mm256_loadu_pd(m), m1 = _mm256_loadu_pd(m + 4);
      const __m256d a = _mm256_broadcast_sd(dh + 3 * k), b = _mm256_broadcast_sd(dh + 3 * k + 1),
                    c = _mm256_broadcast_sd(dh + 3 * k + 2);
      x0 = _mm256_fmadd_pd(m0, a, x0), x1 = _mm256_fmadd_pd(m1, a, x1);
      y0 = _mm256_fmadd_pd(m0, b, y0), y1 = _mm256_fmadd_pd(m1, b, y1);
      z0 = _mm256_fmadd_pd(m0, c, z0), z1 = _mm256_fmadd_pd(m1, c, z1);
    }
    alignas(32) double s[3][8];
    _mm256_store_pd(s[0], x0), _mm256_store_pd(s[0] + 4, x1);
    _mm256_store_pd(s[1], y0), _mm256_store_pd(s[1] + 4, y1);
    _mm256_store_pd(s[2], z0), _mm256_store_pd(s[2] + 4, z1);
    for (int t = 0; t < 8 && u0 + t < nu; ++t)
      for (int c = 0; c < 3; ++c) xyz[3 * size_t(u0 + t) + size_t(c)] = s[c][t];
  }
}

}  // namespace s2f::geom
#endif
