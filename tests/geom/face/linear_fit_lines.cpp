// geom/face/linear_fit_lines: a linear face fitted to front-view lines,
// point-to-line, under a Gaussian prior.
#include "geom/face/linear_fit_lines.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "base/rng.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

// A random model of `vertices` vertices and k weights (the first half identity).
LinearFaceModel random_model(int vertices, int k, uint64_t seed) {
  Rng rng(seed);
  LinearFaceModel m;
  m.n_identity = k / 2;
  m.mean.resize(3L * vertices);
  m.basis.resize(3L * vertices, k);
  for (long i = 0; i < m.mean.size(); ++i) m.mean(i) = float(rng.normal());
  for (long i = 0; i < m.basis.size(); ++i) m.basis.data()[i] = float(rng.normal());
  return m;
}

Eigen::Vector2d xy(const LinearFaceModel& m, const Eigen::VectorXd& w, int v) {
  const Eigen::MatrixXd V = linear_face_vertices(m, w);
  return V.row(v).leftCols(2).transpose();
}

}  // namespace

TEST_CASE("linear_fit_lines recovers the weights from two lines through every vertex", "[linear_fit_lines]") {
  const LinearFaceModel m = random_model(40, 10, 1);
  Rng rng(2);
  Eigen::VectorXd truth(m.k());
  for (int j = 0; j < m.k(); ++j) truth(j) = rng.normal();
  std::vector<LineConstraint> cons;
  for (int v = 0; v < 40; ++v) {
    const Eigen::Vector2d p = xy(m, truth, v);
    for (double a : {0.3, 1.9}) {  // two directions pin the point down
      LineConstraint c;
      c.vertex = v;
      c.normal = Eigen::Vector2d(std::cos(a + v), std::sin(a + v));
      c.offset = c.normal.dot(p);
      c.weight = 1e6;
      cons.push_back(c);
    }
  }
  const Eigen::VectorXd w = linear_fit_lines(m, cons, Eigen::VectorXd::Zero(m.k()), Eigen::VectorXd::Ones(m.k()));
  CHECK((w - truth).cwiseAbs().maxCoeff() < 1e-3);
}

TEST_CASE("linear_fit_lines lets a point slide along its line", "[linear_fit_lines]") {
  const LinearFaceModel m = random_model(30, 8, 3);
  Rng rng(4);
  Eigen::VectorXd truth(m.k());
  for (int j = 0; j < m.k(); ++j) truth(j) = rng.normal();
  // Offsets from points slid along their lines: the same constraints.
  std::vector<LineConstraint> exact, slid;
  for (int v = 0; v < 30; ++v) {
    LineConstraint c;
    c.vertex = v;
    c.normal = Eigen::Vector2d(std::cos(0.7 * v), std::sin(0.7 * v));
    const Eigen::Vector2d p = xy(m, truth, v), along(-c.normal.y(), c.normal.x());
    c.offset = c.normal.dot(p);
    c.weight = 100;
    exact.push_back(c);
    c.offset = c.normal.dot(p + 2.5 * along);
    slid.push_back(c);
  }
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.k()), one = Eigen::VectorXd::Ones(m.k());
  CHECK((linear_fit_lines(m, exact, zero, one) - linear_fit_lines(m, slid, zero, one)).norm() < 1e-9);
  // Each line holds its vertex: the fitted face's points lie on them.
  const Eigen::VectorXd w = linear_fit_lines(m, exact, zero, one);
  double off = 0;
  for (const LineConstraint& c : exact) off += std::abs(c.normal.dot(xy(m, w, c.vertex)) - c.offset);
  CHECK(off / double(exact.size()) < 0.05);
}

TEST_CASE("linear_fit_lines: the prior decides what the lines do not", "[linear_fit_lines]") {
  const LinearFaceModel m = random_model(20, 6, 5);
  Eigen::VectorXd mean(m.k()), sd = Eigen::VectorXd::Constant(m.k(), 0.5);
  for (int j = 0; j < m.k(); ++j) mean(j) = 0.1 * j - 0.2;
  // No constraint (or only ones naming no vertex, or weightless): the prior mean.
  CHECK((linear_fit_lines(m, {}, mean, sd) - mean).norm() < 1e-12);
  LineConstraint bad;
  bad.vertex = 20;  // one past the last
  LineConstraint none;
  none.vertex = 3, none.weight = 0, none.offset = 50;
  CHECK((linear_fit_lines(m, {bad, none}, mean, sd) - mean).norm() < 1e-12);
  // One line far away: a tight prior barely moves, a loose one follows it.
  LineConstraint c;
  c.vertex = 2;
  c.normal = Eigen::Vector2d(1, 0);
  c.offset = xy(m, mean, 2).x() + 5;
  c.weight = 1;
  const Eigen::VectorXd tight = linear_fit_lines(m, {c}, mean, Eigen::VectorXd::Constant(m.k(), 1e-3));
  const Eigen::VectorXd loose = linear_fit_lines(m, {c}, mean, Eigen::VectorXd::Constant(m.k(), 10));
  CHECK(std::abs(xy(m, tight, 2).x() - xy(m, mean, 2).x()) < 0.01);
  CHECK(std::abs(xy(m, loose, 2).x() - c.offset) < 0.05);
}
