// AVX2 + FMA build of arap_rows.h's gathers: a vertex's 3-vector in one
// 4-wide register (masked loads, lane 3 zero), a covariance row or a rotation
// column per fused multiply-add. Built with -mavx2 -mfma for this file only
// (geom/CMakeLists.txt); chosen by arap_rows.cpp when simd_level() allows.
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

#include <cstddef>

#include "geom/deform/arap_polar.h"
#include "geom/deform/arap_rows_csc.h"

namespace s2f::geom {

namespace {

inline __m256d load3(const double* p, __m256i mask) { return _mm256_maskload_pd(p, mask); }

}  // namespace

void arap_covariance_lanes_avx2(const ArapCsc& L, const double* P3, const double* X3,
                                const int* vertices, int count, double* M) {
  constexpr int kL = kArapPolarLanes;
  const __m256i m3 = _mm256_setr_epi64x(-1, -1, -1, 0);
  const __m256d sign = _mm256_set1_pd(-0.0);
  for (int l = 0; l < kL; ++l) {
    alignas(32) double s[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
    if (l < count) {
      const int i = vertices[l];
      const double* xi = X3 + 3 * size_t(i);
      const __m256d pi = load3(P3 + 3 * size_t(i), m3);
      const __m256d x0 = _mm256_broadcast_sd(xi), x1 = _mm256_broadcast_sd(xi + 1),
                    x2 = _mm256_broadcast_sd(xi + 2);
      __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0;
      for (int p = L.outer[i], end = L.end(i); p < end; ++p) {
        const int j = L.inner[p];
        if (j == i) continue;
        const double* xj = X3 + 3 * size_t(j);
        const __m256d w = _mm256_andnot_pd(sign, _mm256_broadcast_sd(L.val + p));  // |w_ij|
        const __m256d e = _mm256_mul_pd(w, _mm256_sub_pd(load3(P3 + 3 * size_t(j), m3), pi));
        // Row a of S^T: f_a e.
        s0 = _mm256_fmadd_pd(_mm256_sub_pd(_mm256_broadcast_sd(xj), x0), e, s0);
        s1 = _mm256_fmadd_pd(_mm256_sub_pd(_mm256_broadcast_sd(xj + 1), x1), e, s1);
        s2 = _mm256_fmadd_pd(_mm256_sub_pd(_mm256_broadcast_sd(xj + 2), x2), e, s2);
      }
      _mm256_store_pd(s[0], s0), _mm256_store_pd(s[1], s1), _mm256_store_pd(s[2], s2);
    }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) M[(3 * a + b) * kL + l] = s[a][b];
  }
}

void arap_rotated_rows_avx2(const ArapCsc& L, const int* rows, int q0, int q1, const double* P3,
                            const double* R9, const double* r0, double* r) {
  const __m256i m3 = _mm256_setr_epi64x(-1, -1, -1, 0);
  const __m256d half = _mm256_set1_pd(0.5);
  // R v = col0 v0 + col1 v1 + col2 v2, one sum per column (three short
  // dependency chains, added at the end); the first two columns load 4 wide
  // (their lane 3, the next column's first entry, only reaches lane 3).
  auto col0 = [](const double* R) { return _mm256_loadu_pd(R); };
  auto col1 = [](const double* R) { return _mm256_loadu_pd(R + 3); };
  auto col2 = [&](const double* R) { return load3(R + 6, m3); };
  auto bc = [](__m256d v, int c) {
    return c == 0 ? _mm256_permute4x64_pd(v, 0x00) : c == 1 ? _mm256_permute4x64_pd(v, 0x55)
                                                            : _mm256_permute4x64_pd(v, 0xAA);
  };
  for (int q = q0; q < q1; ++q) {
    const int i = rows[q];
    const __m256d pi = load3(P3 + 3 * size_t(i), m3);
    __m256d g = _mm256_setzero_pd(), a0 = g, a1 = g, a2 = g;
    for (int p = L.outer[i], end = L.end(i); p < end; ++p) {
      const int j = L.inner[p];
      if (j == i) continue;
      const __m256d e =
          _mm256_mul_pd(_mm256_broadcast_sd(L.val + p), _mm256_sub_pd(load3(P3 + 3 * size_t(j), m3), pi));
      const double* Rj = R9 + 9 * size_t(j);
      g = _mm256_add_pd(g, e);
      a0 = _mm256_fmadd_pd(col0(Rj), bc(e, 0), a0);
      a1 = _mm256_fmadd_pd(col1(Rj), bc(e, 1), a1);
      a2 = _mm256_fmadd_pd(col2(Rj), bc(e, 2), a2);
    }
    const double* Ri = R9 + 9 * size_t(i);
    a0 = _mm256_fmadd_pd(col0(Ri), bc(g, 0), a0);
    a1 = _mm256_fmadd_pd(col1(Ri), bc(g, 1), a1);
    a2 = _mm256_fmadd_pd(col2(Ri), bc(g, 2), a2);
    const __m256d sum = _mm256_add_pd(_mm256_add_pd(a0, a1), a2);  // R_i g + sum_j R_j e_ij
    const __m256d out =
        _mm256_add_pd(load3(r0 + 3 * size_t(q), m3), _mm256_fmsub_pd(half, sum, g));
    _mm256_maskstore_pd(r + 3 * size_t(q), m3, out);
  }
}

}  // namespace s2f::geom
#endif
