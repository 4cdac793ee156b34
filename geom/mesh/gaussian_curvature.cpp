#include "geom/mesh/gaussian_curvature.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace s2f::geom {

Eigen::Matrix<bool, Eigen::Dynamic, 1> boundary_vertices(const Eigen::MatrixXi& F, long n_vertices) {
  std::map<std::pair<int, int>, int> edge_count;
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      int a = F(f, k), b = F(f, (k + 1) % 3);
      edge_count[{std::min(a, b), std::max(a, b)}]++;
    }
  Eigen::Matrix<bool, Eigen::Dynamic, 1> on = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(n_vertices, false);
  for (const auto& [e, c] : edge_count)
    if (c == 1) on(e.first) = on(e.second) = true;
  return on;
}

Eigen::VectorXd gaussian_curvature(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  return gaussian_curvature(V, F, boundary_vertices(F, V.rows()));
}

Eigen::VectorXd gaussian_curvature(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                   const Eigen::Matrix<bool, Eigen::Dynamic, 1>& boundary) {
  Eigen::VectorXd angle = Eigen::VectorXd::Zero(V.rows()), area = Eigen::VectorXd::Zero(V.rows());
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    const double a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      angle(F(f, k)) += std::atan2(u.cross(w).norm(), u.dot(w));
      area(F(f, k)) += a / 3;
    }
  }
  Eigen::VectorXd K(V.rows());
  for (long i = 0; i < V.rows(); ++i)
    K(i) = (boundary(i) || area(i) <= 0) ? 0.0 : (2 * M_PI - angle(i)) / area(i);
  return K;
}

}  // namespace s2f::geom
