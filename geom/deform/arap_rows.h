// The gathers of an ARAP round (laplacian_deform_solve's rotation rounds):
// per-vertex covariances into the lanes of arap_polar.h, and the rotated
// right-hand-side rows. A portable build (arap_rows.cpp) and an AVX2 + FMA one
// (arap_rows_avx2.cpp, x86-64: 3-vectors in 4-wide registers, masked loads);
// each vertex and row is computed whole, in one order, by either, so results
// do not depend on blocks or threads. `baseline` forces the portable build.
#pragma once
#include <Eigen/Sparse>

namespace s2f::geom {

// s = S_i^T = sum_j |w_ij| (x_j - x_i)(p_j - p_i)^T for vertex i, row-major
// (the portable order every build of the gathers reproduces).
void arap_covariance(const Eigen::SparseMatrix<double>& L, const double* P3, const double* X3, int i,
                     double s[9]);

// Lane l < count of M (entry-major, kArapPolarLanes lanes) gets
// S^T = sum_j |w_ij| (x_j - x_i)(p_j - p_i)^T for i = vertices[l], row-major
// entries; lanes from count on get the identity. P3, X3: #V by 3 row-major.
void arap_covariance_lanes(const Eigen::SparseMatrix<double>& L, const double* P3, const double* X3,
                           const int* vertices, int count, double* M, bool baseline = false);

// For q in q0..q1-1, vertex i = rows[q]:
// r[q] = r0[q] + (R_i g + sum_j w_ij R_j e_ij) / 2 - g, e_ij = p_j - p_i,
// g = sum_j w_ij e_ij (3 doubles per row); R9: column-major rotations,
// 9 doubles per vertex.
void arap_rotated_rows(const Eigen::SparseMatrix<double>& L, const int* rows, int q0, int q1,
                       const double* P3, const double* R9, const double* r0, double* r,
                       bool baseline = false);

// Whether arap_covariance_lanes / arap_rotated_rows run their AVX2 build here.
bool arap_rows_simd();

}  // namespace s2f::geom
