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
  for (int i : vertices) {
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    const Eigen::RowVector3d pi = P.row(i), xi = X.row(i);
    // L is symmetric, so column i holds row i's neighbours.
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, i); it; ++it) {
      const int j = int(it.row());
      if (j == i) continue;
      const Eigen::Vector3d e = (P.row(j) - pi).transpose();
      const Eigen::Vector3d f = (X.row(j) - xi).transpose();
      S.noalias() += std::abs(it.value()) * e * f.transpose();
    }
    // R maps rest edges e onto deformed edges f: maximise sum f^T R e = tr(R S).
    R[size_t(i)] = closest_rotation_fast(S.transpose());
  }
}

}  // namespace s2f::geom
