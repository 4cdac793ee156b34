#include "geom/face/linear_fit_lines.h"

#include <Eigen/Cholesky>

namespace s2f::geom {

Eigen::VectorXd linear_fit_lines(const LinearFaceModel& m, const std::vector<LineConstraint>& constraints,
                                 const Eigen::VectorXd& prior_mean, const Eigen::VectorXd& prior_sd) {
  const int k = m.k();
  const long n_vertices = m.n() / 3;
  // One row per constraint, scaled by sqrt(weight): then A'A is one product.
  Eigen::MatrixXf A(Eigen::Index(constraints.size()), k);
  Eigen::VectorXd b(A.rows());
  Eigen::Index rows = 0;
  for (const LineConstraint& c : constraints) {
    if (c.vertex < 0 || c.vertex >= n_vertices || !(c.weight > 0)) continue;
    const float s = float(std::sqrt(c.weight));
    const long x = 3L * c.vertex;
    A.row(rows) = s * (float(c.normal.x()) * m.basis.row(x) + float(c.normal.y()) * m.basis.row(x + 1));
    b(rows) = double(s) * (c.offset - (c.normal.x() * m.mean(x) + c.normal.y() * m.mean(x + 1)));
    ++rows;
  }
  const Eigen::VectorXd precision = prior_sd.array().square().inverse();
  // A'A as a symmetric rank update: half the products of a general one.
  Eigen::MatrixXf G = Eigen::MatrixXf::Zero(k, k);
  G.selfadjointView<Eigen::Lower>().rankUpdate(A.topRows(rows).transpose());
  Eigen::MatrixXd N = Eigen::MatrixXf(G.selfadjointView<Eigen::Lower>()).cast<double>();
  N.diagonal() += precision;
  const Eigen::VectorXd rhs = A.topRows(rows).cast<double>().transpose() * b.head(rows) + precision.cwiseProduct(prior_mean);
  return N.llt().solve(rhs);  // N is positive definite: the prior's precision is on its diagonal
}

}  // namespace s2f::geom
