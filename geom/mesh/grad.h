#pragma once
#include <Eigen/Core>
#include <Eigen/Sparse>

namespace s2f::geom {

// Per-triangle gradient operator G (3#F by #V): for a scalar field u on the
// vertices, (G u) rows 3f..3f+2 are the constant gradient of its linear
// interpolant on triangle f of V (#V by 3), F (#F by 3). Degenerate triangles
// get zero rows. With A = diag(area) repeated 3 times, G^T A G = -cotmatrix.
Eigen::SparseMatrix<double> grad(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// Triangle areas (#F).
Eigen::VectorXd triangle_areas(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace s2f::geom
