#include "geom/face/linear_fit_lines.h"

#include <Eigen/Cholesky>

#include "geom/face/gram_matrix.h"

namespace s2f::geom {

Eigen::VectorXd linear_fit_lines(const LinearFaceModel& m, const std::vector<LineConstraint>& constraints,
                                 const Eigen::VectorXd& prior_mean, const Eigen::VectorXd& prior_sd) {
  const int k = m.k();
  const long n_vertices = m.n() / 3;
  // One row per constraint, scaled by sqrt(weight): then A'A is one product.
  struct Row {
    long x;
    float nx, ny;  // sqrt(weight) n
  };
  std::vector<Row> kept;
  kept.reserve(constraints.size());
  Eigen::VectorXd b(Eigen::Index(constraints.size()));
  for (const LineConstraint& c : constraints) {
    if (c.vertex < 0 || c.vertex >= n_vertices || !(c.weight > 0)) continue;
    const float s = float(std::sqrt(c.weight));
    const long x = 3L * c.vertex;
    b(Eigen::Index(kept.size())) = double(s) * (c.offset - (c.normal.x() * m.mean(x) + c.normal.y() * m.mean(x + 1)));
    kept.push_back({x, s * float(c.normal.x()), s * float(c.normal.y())});
  }
  // Column by column: each reads one column of the basis, which stays in cache.
  const Eigen::Index rows = Eigen::Index(kept.size());
  Eigen::MatrixXf A(rows, k);
  for (int j = 0; j < k; ++j) {
    const float* basis = m.basis.col(j).data();
    float* a = A.col(j).data();
    for (Eigen::Index r = 0; r < rows; ++r) {
      const Row& w = kept[size_t(r)];
      a[r] = w.nx * basis[w.x] + w.ny * basis[w.x + 1];
    }
  }
  const Eigen::VectorXd precision = prior_sd.array().square().inverse();
  Eigen::MatrixXd N = gram_matrix(A).cast<double>();
  N.diagonal() += precision;
  const Eigen::VectorXd rhs = A.cast<double>().transpose() * b.head(rows) + precision.cwiseProduct(prior_mean);
  return N.llt().solve(rhs);  // N is positive definite: the prior's precision is on its diagonal
}

}  // namespace s2f::geom
