#include "geom/deform/region.h"

#include <catch2/catch.hpp>
#include <limits>

#include "geom/mesh/ortho_view.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {
void template_mesh(Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  const IctModel& m = test_ict_model();
  V = ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
  F = ict_template_faces(m);
}
}  // namespace

TEST_CASE("region: a lasso selects the visible vertices inside it", "[region]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  template_mesh(V, F);
  const IctModel& m = test_ict_model();
  const Eigen::RowVector3d nose = V.row(m.landmarks68[30]);
  // A square of 4 cm around the nose tip in the front view.
  Eigen::MatrixXd lasso(4, 2);
  lasso << nose.x() - 2, nose.y() - 2, nose.x() + 2, nose.y() - 2, nose.x() + 2, nose.y() + 2,
      nose.x() - 2, nose.y() + 2;
  std::vector<int> region;
  std::string error;
  REQUIRE(region_lasso(V, F, ortho_view(0), lasso, region, error));
  CHECK(std::is_sorted(region.begin(), region.end()));
  CHECK(std::find(region.begin(), region.end(), m.landmarks68[30]) != region.end());
  for (int v : region) {
    CHECK(std::abs(V(v, 0) - nose.x()) <= 2);
    CHECK(std::abs(V(v, 1) - nose.y()) <= 2);
    CHECK(V(v, 2) > nose.z() - 8);  // the front of the head only
  }
  CHECK(region.size() > 100);
}

TEST_CASE("region: geodesic neighbourhoods grow with the radius", "[region]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  template_mesh(V, F);
  const int seed = test_ict_model().landmarks68[30];
  std::vector<int> small, large;
  std::string error;
  REQUIRE(region_around(V, F, {seed}, 1.0, small, error));
  REQUIRE(region_around(V, F, {seed}, 3.0, large, error));
  CHECK(small.size() < large.size());
  CHECK(std::includes(large.begin(), large.end(), small.begin(), small.end()));
  for (int v : small) CHECK((V.row(v) - V.row(seed)).norm() <= 1.0 + 1e-12);
}

TEST_CASE("region: empty and degenerate regions are refused", "[region]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  template_mesh(V, F);
  std::vector<int> region = {1, 2, 3};
  std::string error;
  Eigen::MatrixXd line(3, 2);
  line << 0, 0, 1, 1, 2, 2;  // collinear: no area
  CHECK_FALSE(region_lasso(V, F, ortho_view(0), line, region, error));
  CHECK(error.find("area") != std::string::npos);
  CHECK_FALSE(region_lasso(V, F, ortho_view(0), line.topRows(2), region, error));
  Eigen::MatrixXd far(3, 2);
  far << 100, 100, 101, 100, 100, 101;
  CHECK_FALSE(region_lasso(V, F, ortho_view(0), far, region, error));
  CHECK(error.find("no vertex") != std::string::npos);
  far(1, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(region_lasso(V, F, ortho_view(0), far, region, error));
  CHECK_FALSE(region_around(V, F, {}, 1.0, region, error));
  CHECK_FALSE(region_around(V, F, {-4}, 1.0, region, error));
  CHECK_FALSE(region_around(V, F, {4}, 0.0, region, error));
  CHECK(region == std::vector<int>{1, 2, 3});  // untouched
}
