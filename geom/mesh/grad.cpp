#include "geom/mesh/grad.h"

#include <Eigen/Geometry>
#include <vector>

namespace s2f::geom {

Eigen::SparseMatrix<double> grad(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(size_t(F.rows()) * 9);
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double dbl_area = n.norm();
    if (dbl_area < 1e-20) continue;
    const Eigen::Vector3d u = n / dbl_area;
    // grad of the hat function of corner k: (u x e_k) / (2 area), e_k the opposite edge.
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = p[(k + 2) % 3] - p[(k + 1) % 3];
      const Eigen::Vector3d g = u.cross(e) / dbl_area;
      for (int d = 0; d < 3; ++d) t.emplace_back(3 * f + d, F(f, k), g(d));
    }
  }
  Eigen::SparseMatrix<double> G(3 * F.rows(), V.rows());
  G.setFromTriplets(t.begin(), t.end());
  return G;
}

Eigen::VectorXd triangle_areas(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::VectorXd A(F.rows());
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    A(f) = 0.5 * (b - a).cross(c - a).norm();
  }
  return A;
}

}  // namespace s2f::geom
