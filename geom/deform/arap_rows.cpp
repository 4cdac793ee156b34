#include "geom/deform/arap_rows.h"

#include <cmath>

#include "base/cpu_features.h"
#include "geom/deform/arap_polar.h"
#include "geom/deform/arap_rows_csc.h"

namespace s2f::geom {

#if defined(__x86_64__) && defined(__GNUC__)
// arap_rows_avx2.cpp, on L's arrays (that file includes no Eigen: built with
// -mavx2, it must not instantiate inline code the baseline build shares).
void arap_covariance_lanes_avx2(const ArapCsc& L, const double* P3, const double* X3,
                                const int* vertices, int count, double* M);
void arap_rotated_rows_avx2(const ArapCsc& L, const int* rows, int q0, int q1, const double* P3,
                            const double* R9, const double* r0, double* r);

namespace {
ArapCsc csc(const Eigen::SparseMatrix<double>& L) {
  return {L.outerIndexPtr(), L.innerIndexPtr(), L.valuePtr(), L.innerNonZeroPtr()};
}
}  // namespace
#endif

bool arap_rows_simd() {
#if defined(__x86_64__) && defined(__GNUC__)
  return simd_level() == SimdLevel::avx2 || simd_level() == SimdLevel::avx512;
#else
  return false;
#endif
}

void arap_covariance(const Eigen::SparseMatrix<double>& L, const double* P3, const double* X3, int i,
                     double s[9]) {
  const int* outer = L.outerIndexPtr();
  const int* inner = L.innerIndexPtr();
  const double* val = L.valuePtr();
  const int* nnz = L.innerNonZeroPtr();  // null when compressed
  for (int e = 0; e < 9; ++e) s[e] = 0;
  const double* pi = P3 + 3 * size_t(i);
  const double* xi = X3 + 3 * size_t(i);
  // L is symmetric, so column i holds row i's neighbours.
  const int end = nnz ? outer[i] + nnz[i] : outer[i + 1];
  for (int p = outer[i]; p < end; ++p) {
    const int j = inner[p];
    if (j == i) continue;
    const double w = std::abs(val[p]);
    const double* pj = P3 + 3 * size_t(j);
    const double* xj = X3 + 3 * size_t(j);
    const double e[3] = {w * (pj[0] - pi[0]), w * (pj[1] - pi[1]), w * (pj[2] - pi[2])};
    const double f[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s[3 * a + b] += f[a] * e[b];
  }
}

void arap_covariance_lanes(const Eigen::SparseMatrix<double>& L, const double* P3, const double* X3,
                           const int* vertices, int count, double* M, bool baseline) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (!baseline && arap_rows_simd()) return arap_covariance_lanes_avx2(csc(L), P3, X3, vertices, count, M);
#endif
  constexpr int kL = kArapPolarLanes;
  for (int l = 0; l < kL; ++l) {
    double s[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (l < count) arap_covariance(L, P3, X3, vertices[l], s);
    for (int e = 0; e < 9; ++e) M[e * kL + l] = s[e];
  }
}

void arap_rotated_rows(const Eigen::SparseMatrix<double>& L, const int* rows, int q0, int q1,
                       const double* P3, const double* R9, const double* r0, double* r,
                       bool baseline) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (!baseline && arap_rows_simd()) return arap_rotated_rows_avx2(csc(L), rows, q0, q1, P3, R9, r0, r);
#endif
  const int* outer = L.outerIndexPtr();
  const int* inner = L.innerIndexPtr();
  const double* val = L.valuePtr();
  const int* nnz = L.innerNonZeroPtr();
  for (int q = q0; q < q1; ++q) {
    const int i = rows[q];
    const double* pi = P3 + 3 * size_t(i);
    double g[3] = {0, 0, 0}, acc[3] = {0, 0, 0};
    const int end = nnz ? outer[i] + nnz[i] : outer[i + 1];
    for (int p = outer[i]; p < end; ++p) {
      const int j = inner[p];
      if (j == i) continue;
      const double* pj = P3 + 3 * size_t(j);
      const double* Rj = R9 + 9 * size_t(j);
      const double e[3] = {val[p] * (pj[0] - pi[0]), val[p] * (pj[1] - pi[1]), val[p] * (pj[2] - pi[2])};
      for (int a = 0; a < 3; ++a) {
        g[a] += e[a];
        acc[a] += Rj[a] * e[0] + Rj[3 + a] * e[1] + Rj[6 + a] * e[2];
      }
    }
    const double* Ri = R9 + 9 * size_t(i);
    for (int a = 0; a < 3; ++a) {
      const double rg = Ri[a] * g[0] + Ri[3 + a] * g[1] + Ri[6 + a] * g[2];
      r[3 * size_t(q) + size_t(a)] = r0[3 * size_t(q) + size_t(a)] + (0.5 * (rg + acc[a]) - g[a]);
    }
  }
}

}  // namespace s2f::geom
