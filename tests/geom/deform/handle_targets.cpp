#include "geom/deform/handle_targets.h"

#include <catch2/catch.hpp>
#include <algorithm>
#include <limits>

#include "geom/deform/laplacian_deform.h"
#include "geom/mesh/ortho_view.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

TEST_CASE("follow-up targets: sketch x, y with the current depth, unchanged sketch, unchanged mesh",
          "[targets]") {
  const IctModel& m = test_ict_model();
  const Eigen::MatrixXd V =
      ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
  const Eigen::MatrixXi F = ict_template_faces(m);
  const std::vector<int>& h = m.landmarks68;
  Eigen::MatrixXd xy(68, 2);
  for (int k = 0; k < 68; ++k) xy.row(k) = V.row(h[size_t(k)]).head<2>();
  LaplacianDeformData data;
  Eigen::MatrixXd T, U;
  std::string error;
  REQUIRE(laplacian_deform_precompute(V, F, h, {}, data, error));
  REQUIRE(follow_up_targets(V, h, xy, ortho_view(0), T, error));
  REQUIRE(laplacian_deform_solve(data, V, T, 2, U, error));
  CHECK((U - V).cwiseAbs().maxCoeff() == 0);
  // A wider jaw in the sketch: x changes, z of the handles stays.
  xy.col(0) *= 1.1;
  REQUIRE(follow_up_targets(V, h, xy, ortho_view(0), T, error));
  REQUIRE(laplacian_deform_solve(data, V, T, 2, U, error));
  for (int k = 0; k < 68; ++k) {
    CHECK(U(h[size_t(k)], 0) == Approx(xy(k, 0)).margin(1e-9));
    CHECK(U(h[size_t(k)], 1) == Approx(xy(k, 1)).margin(1e-9));
    CHECK(U(h[size_t(k)], 2) == Approx(V(h[size_t(k)], 2)).margin(1e-9));
  }
  // Details survive: the detail (Laplacian coordinate) error of the result is
  // below that of the plain x-stretch meeting the same targets.
  Eigen::MatrixXd S = V;
  S.col(0) *= 1.1;
  const Eigen::MatrixXd dV = data.L * V, dU = data.L * U, dS = data.L * S;
  CHECK((dU - dV).squaredNorm() < (dS - dV).squaredNorm());
  // In a side view the screen x is depth-ish; the kept coordinate is the view depth.
  const Eigen::Matrix3d side = ortho_view(90);
  Eigen::MatrixXd sxy(68, 2);
  for (int k = 0; k < 68; ++k) sxy.row(k) = (side * V.row(h[size_t(k)]).transpose()).head<2>().transpose();
  REQUIRE(follow_up_targets(V, h, sxy, side, T, error));
  for (int k = 0; k < 68; ++k) CHECK((T.row(k) - V.row(h[size_t(k)])).norm() < 1e-12);
}

TEST_CASE("translate targets move handles in the view plane", "[targets]") {
  Eigen::MatrixXd V = Eigen::MatrixXd::Random(10, 3);
  Eigen::MatrixXd T;
  std::string error;
  REQUIRE(translate_targets(V, {1, 4}, Eigen::Vector2d(0.5, -0.25), ortho_view(0), T, error));
  CHECK((T.row(0) - V.row(1) - Eigen::RowVector3d(0.5, -0.25, 0)).norm() < 1e-15);
  REQUIRE(translate_targets(V, {1}, Eigen::Vector2d(1, 0), ortho_view(90), T, error));
  // Screen right in the side view (yaw 90) is model -z... whatever the sign, no y.
  const Eigen::RowVector3d d = T.row(0) - V.row(1);
  CHECK(d.norm() == Approx(1));
  CHECK(std::abs(d.y()) < 1e-15);
  CHECK(std::abs(d.x()) < 1e-12);
  CHECK_FALSE(translate_targets(V, {10}, Eigen::Vector2d(1, 0), ortho_view(0), T, error));
  CHECK_FALSE(translate_targets(V, {1}, Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0),
                                ortho_view(0), T, error));
  CHECK_FALSE(follow_up_targets(V, {1, 2}, Eigen::MatrixXd::Zero(3, 2), ortho_view(0), T, error));
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(2, 2);
  bad(1, 1) = std::numeric_limits<double>::infinity();
  CHECK_FALSE(follow_up_targets(V, {1, 2}, bad, ortho_view(0), T, error));
  CHECK(error.find("NaN") != std::string::npos);
}
