#pragma once
#include <Eigen/Core>

namespace s2f::geom {

// Discrete Gaussian curvature per vertex (#V): angle defect divided by a third
// of the incident triangle area. Boundary vertices (and isolated ones) get 0.
Eigen::VectorXd gaussian_curvature(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);
// Same, with the boundary flags (#V, from boundary_vertices) given, for repeated calls.
Eigen::VectorXd gaussian_curvature(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                   const Eigen::Matrix<bool, Eigen::Dynamic, 1>& boundary);

// Per-vertex flag (#V): true where the vertex lies on a boundary edge of F.
Eigen::Matrix<bool, Eigen::Dynamic, 1> boundary_vertices(const Eigen::MatrixXi& F, long n_vertices);

}  // namespace s2f::geom
