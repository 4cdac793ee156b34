#pragma once
#include <Eigen/Core>
#include <Eigen/Sparse>

namespace s2f::geom {

// Cotangent Laplacian L (#V by #V, symmetric, negative semi-definite: L_ij =
// (cot a_ij + cot b_ij)/2 off the diagonal, rows summing to zero) of triangles
// F (#F by 3) over V (#V by 3).
Eigen::SparseMatrix<double> cotmatrix(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace s2f::geom
