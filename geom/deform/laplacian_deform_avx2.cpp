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
    for (int r = 0; r < k; ++r, B += w) {
      __m256d a = _mm256_setzero_pd(), b = _mm256_setzero_pd();  // two chains hide FMA latency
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
    for (int t = 0; t < w; ++t) acc[t] = _mm256_setzero_pd();
    for (int r = 0; r < k; ++r, B += w) {
      const __m256d v = _mm256_loadu_pd(Y + 4 * size_t(rows[r]));
      for (int t = 0; t < w; ++t) acc[t] = _mm256_fmadd_pd(_mm256_broadcast_sd(B + t), v, acc[t]);
    }
    for (int t = 0; t < w; ++t) acc[t] = _mm256_sub_pd(_mm256_loadu_pd(y0 + 4 * t), acc[t]);
    // Triangle: column t's packed entries start at t*w - t(t+1)/2.
    for (int t = w - 1; t >= 0; --t) {
      const double* col = tri + size_t(t) * size_t(w) - size_t(t) * size_t(t + 1) / 2;
      __m256d a = acc[t];
      for (int t2 = t + 1; t2 < w; ++t2) a = _mm256_fnmadd_pd(_mm256_broadcast_sd(col + (t2 - t - 1)), acc[t2], a);
      acc[t] = a;
    }
    for (int t = 0; t < w; ++t) _mm256_storeu_pd(y0 + 4 * t, acc[t]);
  }
}

}  // namespace s2f::geom
#endif
