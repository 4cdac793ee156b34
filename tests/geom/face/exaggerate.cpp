#include "geom/face/exaggerate.h"

#include <catch2/catch.hpp>
#include <Eigen/Geometry>

#include "geom/face/expressions.h"
#include "geom/face/face_database.h"
#include "geom/face/ict_model.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

struct Setup {
  Eigen::MatrixXd V0;
  Eigen::MatrixXi F;
  ExaggerateData data;
  std::vector<int> fixed;
};

const Setup& setup() {
  static Setup* s = nullptr;
  if (!s) {
    s = new Setup;
    const IctModel& m = test_ict_model();
    s->F = ict_template_faces(m);
    s->V0 = ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
    s->fixed = eye_mouth_region(s->V0, m.landmarks68, 1.6, 1.2);
    std::string error;
    if (!exaggerate_precompute(s->V0, s->F, s->fixed, s->data, error)) FAIL(error);
  }
  return *s;
}

Eigen::MatrixXd some_face() {
  const IctModel& m = test_ict_model();
  Eigen::VectorXd id = Eigen::VectorXd::Zero(m.n_identity);
  id(0) = 1.5, id(3) = -1.0, id(7) = 0.8;
  Eigen::VectorXd ex;
  std::string error;
  REQUIRE(expression_weights(m, expression_recipes()[1], ex, error));
  return ict_synthesize(m, id, ex);
}

}  // namespace

TEST_CASE("exaggeration by 1 reproduces the input", "[exaggerate]") {
  const Setup& s = setup();
  const Eigen::MatrixXd X = some_face();
  Eigen::MatrixXd Y;
  exaggerate(s.data, X, 1.0, Y);
  CHECK((Y - X).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("exaggeration holds eyes and mouth, enlarges features, folds nothing", "[exaggerate]") {
  const Setup& s = setup();
  const IctModel& m = test_ict_model();
  const Eigen::MatrixXd X = some_face();
  Eigen::MatrixXd Y;
  exaggerate(s.data, X, 1.3, Y);
  REQUIRE(Y.allFinite());
  for (int i : s.fixed) CHECK((Y.row(i) - X.row(i)).norm() == 0);
  // The nose tip (landmark 30) comes further out; the chin (8) goes further down.
  const int nose = m.landmarks68[30], chin = m.landmarks68[8];
  CHECK(Y(nose, 2) - X(nose, 2) > 0.2);
  CHECK(Y(chin, 1) - X(chin, 1) < -0.2);
  // The face gets wider (cheeks, ears) and taller (forehead).
  const double w0 = X.col(0).maxCoeff() - X.col(0).minCoeff(), w1 = Y.col(0).maxCoeff() - Y.col(0).minCoeff();
  CHECK(w1 > 1.05 * w0);
  CHECK(Y.col(1).maxCoeff() > X.col(1).maxCoeff() + 0.5);
  // No folds: no triangle turns over. No spikes: each triangle grows about as
  // much as its neighbours (ratio to the mean stretch around its corners).
  int flipped = 0;
  Eigen::VectorXd stretch = Eigen::VectorXd::Zero(s.F.rows());
  for (long f = 0; f < s.F.rows(); ++f) {
    auto n = [&](const Eigen::MatrixXd& P) {
      const Eigen::Vector3d a = P.row(s.F(f, 0)), b = P.row(s.F(f, 1)), c = P.row(s.F(f, 2));
      return Eigen::Vector3d((b - a).cross(c - a));
    };
    const Eigen::Vector3d n0 = n(X), n1 = n(Y);
    if (n0.norm() < 1e-12) continue;
    if (n0.dot(n1) <= 0) ++flipped;
    stretch(f) = n1.norm() / n0.norm();
  }
  CHECK(flipped == 0);
  Eigen::VectorXd around = Eigen::VectorXd::Zero(X.rows()), count = around;
  for (long f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) around(s.F(f, k)) += stretch(f), count(s.F(f, k)) += 1;
  double worst = 0;
  for (long f = 0; f < s.F.rows(); ++f) {
    if (stretch(f) == 0) continue;
    double m = 0;
    for (int k = 0; k < 3; ++k) m += around(s.F(f, k)) / count(s.F(f, k)) / 3;
    worst = std::max(worst, std::max(stretch(f) / m, m / stretch(f)));
  }
  CHECK(worst < 1.5);
  CHECK(stretch.maxCoeff() < std::pow(1.3, 2 * 3.0) * 1.05);  // the scale is clamped
}

TEST_CASE("exaggeration refuses an empty or out-of-range fixed set", "[exaggerate]") {
  const Setup& s = setup();
  ExaggerateData d;
  std::string error;
  CHECK_FALSE(exaggerate_precompute(s.V0, s.F, {}, d, error));
  CHECK(error.find("no fixed") != std::string::npos);
  CHECK_FALSE(exaggerate_precompute(s.V0, s.F, {0, int(s.V0.rows())}, d, error));
  CHECK(error.find("out of range") != std::string::npos);
}
