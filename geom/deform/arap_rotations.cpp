#include "geom/deform/arap_rotations.h"

#include <Eigen/Geometry>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "base/cpu_features.h"
#include "geom/deform/arap_polar.h"
#include "geom/deform/arap_rows.h"

namespace s2f::geom {

Eigen::Matrix3d closest_rotation(const Eigen::Matrix3d& M) {
  // Polar factor by SVD; flipping the smallest singular direction keeps det +1.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d& W = svd.matrixV();
  Eigen::Matrix3d R = U * W.transpose();
  if (R.determinant() < 0) {
    U.col(2) = -U.col(2);
    R = U * W.transpose();
  }
  return R;
}

Eigen::Matrix3d closest_rotation_fast(const Eigen::Matrix3d& M) {
  // M = U S V^T from the closed-form eigen-decomposition of M^T M = V S^2 V^T
  // (ascending eigenvalues): u = M v / s for the two largest, the third
  // u1 x u2, so R = U V^T is a proper rotation even for the rank-2
  // covariance of a flat one-ring, and equals the SVD answer with its
  // reflection fix otherwise.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(M.transpose() * M);
  Eigen::Matrix3d W = es.eigenvectors();
  const Eigen::Vector3d v1 = W.col(2), v2 = W.col(1);
  Eigen::Vector3d u1 = M * v1;
  const double n1 = u1.norm();
  if (!(n1 > 1e-300) || !es.eigenvalues().allFinite()) return closest_rotation(M);
  u1 /= n1;
  Eigen::Vector3d u2 = M * v2;
  u2 -= u1.dot(u2) * u1;  // Gram-Schmidt: near-repeated eigenvalues blur v1, v2
  const double n2 = u2.norm();
  if (!(n2 > 1e-9 * n1)) return closest_rotation(M);  // rank 1: fall back to the SVD
  u2 /= n2;
  Eigen::Matrix3d U, V;
  U << u1, u2, u1.cross(u2);
  V << v1, v2, v1.cross(v2);
  return U * V.transpose();
}

namespace {

Eigen::Matrix3d row_major(const double s[9]) {
  Eigen::Matrix3d M;
  M << s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8];
  return M;
}

}  // namespace

void arap_rotations(const Eigen::SparseMatrix<double>& L, const Eigen::MatrixXd& P,
                    const Eigen::MatrixXd& X, const std::vector<int>& vertices,
                    std::vector<Eigen::Matrix3d>& R) {
  using RowMat3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const RowMat3 P3 = P, X3 = X;
  std::vector<double> R9(9 * size_t(P.rows()));
  arap_rotations(L, P3.data(), X3.data(), vertices.data(), int(vertices.size()), R9.data());
  for (int v : vertices) R[size_t(v)] = Eigen::Map<const Eigen::Matrix3d>(R9.data() + 9 * size_t(v));
}

void arap_rotations(const Eigen::SparseMatrix<double>& L, const double* P3, const double* X3,
                    const int* vertices, int count, double* R9) {
  constexpr int kL = kArapPolarLanes;
  alignas(64) double M[9 * kL], R[9 * kL];
  for (int n0 = 0; n0 < count; n0 += kL) {
    const int m = std::min(kL, count - n0);
    // R maps rest edges e onto deformed edges f: maximise sum f^T R e = tr(R S),
    // i.e. tr(R^T M) for M = S^T. Unused lanes get the identity (not flagged).
    arap_covariance_lanes(L, P3, X3, vertices + n0, m, M);
    closest_rotation_lanes(M, R);
    for (int l = 0; l < m; ++l) {
      double* out = R9 + 9 * size_t(vertices[n0 + l]);  // column-major
      for (int e = 0; e < 9; ++e) out[e] = R[(3 * (e % 3) + e / 3) * kL + l];
    }
  }
}

void closest_rotation_lanes(const double* M, double* R) {
  constexpr int kL = kArapPolarLanes;
  // Without a SIMD build every lane goes to closest_rotation_fast: the scalar
  // reference's std::fma calls made the fit 4x slower there (12.5 against
  // 3.3 ms on the template); the reference stays what the builds are tested
  // against.
  uint32_t flagged = simd_level() == SimdLevel::scalar ? 0xFFFFu : arap_polar_lanes(M, R);
  for (int l = 0; flagged; ++l, flagged >>= 1) {
    if (!(flagged & 1u)) continue;
    double s[9];
    for (int e = 0; e < 9; ++e) s[e] = M[e * kL + l];
    const Eigen::Matrix3d Q = closest_rotation_fast(row_major(s));
    for (int e = 0; e < 9; ++e) R[e * kL + l] = Q(e / 3, e % 3);
  }
}

double arap_energy(const Eigen::SparseMatrix<double>& L, const Eigen::MatrixXd& P,
                   const Eigen::MatrixXd& X) {
  using RowMat3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const RowMat3 P3 = P, X3 = X;
  const int n = int(P.rows());
  std::vector<int> all(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) all[size_t(v)] = v;
  std::vector<double> R9(9 * size_t(n));
  arap_rotations(L, P3.data(), X3.data(), all.data(), n, R9.data());
  double energy = 0;
  for (int k = 0; k < L.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it) {
      const int i = int(it.col()), j = int(it.row());
      if (i == j) continue;
      const Eigen::Map<const Eigen::Matrix3d> R(R9.data() + 9 * size_t(i));
      const Eigen::Vector3d f = (X3.row(j) - X3.row(i)).transpose();
      const Eigen::Vector3d e = (P3.row(j) - P3.row(i)).transpose();
      energy += std::abs(it.value()) * (f - R * e).squaredNorm();
    }
  return energy;
}

void arap_rotations_per_vertex(const Eigen::SparseMatrix<double>& L, const double* P3,
                               const double* X3, const int* vertices, int count,
                               std::vector<Eigen::Matrix3d>& R) {
  for (int n = 0; n < count; ++n) {
    double s[9];
    arap_covariance(L, P3, X3, vertices[n], s);
    R[size_t(vertices[n])] = closest_rotation_fast(row_major(s));
  }
}

}  // namespace s2f::geom
