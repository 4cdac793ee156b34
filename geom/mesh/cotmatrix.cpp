#include "geom/mesh/cotmatrix.h"

#include <Eigen/Geometry>
#include <vector>

namespace s2f::geom {

Eigen::SparseMatrix<double> cotmatrix(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(size_t(F.rows()) * 12);
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, (k + 1) % 3), j = F(f, (k + 2) % 3), o = F(f, k);
      const Eigen::Vector3d a = V.row(i) - V.row(o), b = V.row(j) - V.row(o);
      const double cross = a.cross(b).norm();
      // Degenerate triangles contribute nothing rather than infinities.
      const double w = cross > 1e-20 ? 0.5 * a.dot(b) / cross : 0.0;
      t.emplace_back(i, j, w);
      t.emplace_back(j, i, w);
      t.emplace_back(i, i, -w);
      t.emplace_back(j, j, -w);
    }
  }
  Eigen::SparseMatrix<double> L(V.rows(), V.rows());
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

}  // namespace s2f::geom
