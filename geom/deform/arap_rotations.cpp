#include "geom/deform/arap_rotations.h"

#include <Eigen/Geometry>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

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

void arap_rotations(const Eigen::SparseMatrix<double>& L, const Eigen::MatrixXd& P,
                    const Eigen::MatrixXd& X, const std::vector<int>& vertices,
                    std::vector<Eigen::Matrix3d>& R) {
  using RowMat3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const RowMat3 P3 = P, X3 = X;
  arap_rotations(L, P3.data(), X3.data(), vertices.data(), int(vertices.size()), R);
}

void arap_rotations(const Eigen::SparseMatrix<double>& L, const double* P3, const double* X3,
                    const int* vertices, int count, std::vector<Eigen::Matrix3d>& R) {
  const int* outer = L.outerIndexPtr();
  const int* inner = L.innerIndexPtr();
  const double* val = L.valuePtr();
  const int* nnz = L.innerNonZeroPtr();  // null when compressed
  for (int n = 0; n < count; ++n) {
    const int i = vertices[n];
    // S^T = sum_j |w_ij| f e^T accumulated in plain doubles, row-major.
    double s[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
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
    // R maps rest edges e onto deformed edges f: maximise sum f^T R e = tr(R S).
    Eigen::Matrix3d St;
    St << s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8];
    R[size_t(i)] = closest_rotation_fast(St);
  }
}

}  // namespace s2f::geom
