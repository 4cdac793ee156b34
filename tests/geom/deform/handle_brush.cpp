#include "geom/deform/handle_brush.h"

#include <catch2/catch.hpp>
#include <limits>

#include "geom/mesh/ortho_view.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

TEST_CASE("handle brush: brushing adds visible vertices under the stroke, erasing removes them",
          "[brush]") {
  const IctModel& m = test_ict_model();
  const Eigen::MatrixXd V =
      ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
  const Eigen::MatrixXi F = ict_template_faces(m);
  const Eigen::Matrix3d view = ortho_view(0);
  // A stroke along the brow line: landmarks 17..21.
  Eigen::MatrixXd stroke(5, 2);
  for (int k = 0; k < 5; ++k) stroke.row(k) = V.row(m.landmarks68[17 + k]).head<2>();
  std::vector<int> sel;
  std::string error;
  REQUIRE(handle_brush(V, F, view, stroke, 0.3, false, sel, error));
  CHECK(sel.size() > 20);
  CHECK(std::is_sorted(sel.begin(), sel.end()));
  for (int v : sel) {
    CHECK(polyline_distance(stroke, V(v, 0), V(v, 1)) <= 0.3);
    CHECK(V(v, 2) > 0);  // front of the face, not the back of the head
  }
  const size_t n_brushed = sel.size();
  // Brushing the same stroke again adds nothing; a second stroke adds more.
  REQUIRE(handle_brush(V, F, view, stroke, 0.3, false, sel, error));
  CHECK(sel.size() == n_brushed);
  Eigen::MatrixXd dab = V.row(m.landmarks68[30]).head<2>();
  REQUIRE(handle_brush(V, F, view, dab, 0.3, false, sel, error));
  CHECK(sel.size() > n_brushed);
  // Erasing the first stroke leaves only the dab.
  REQUIRE(handle_brush(V, F, view, stroke, 0.3, true, sel, error));
  CHECK_FALSE(sel.empty());
  for (int v : sel) CHECK(polyline_distance(dab, V(v, 0), V(v, 1)) <= 0.3);
  // Bad input leaves the selection alone.
  const std::vector<int> keep = sel;
  CHECK_FALSE(handle_brush(V, F, view, Eigen::MatrixXd(0, 2), 0.3, false, sel, error));
  CHECK_FALSE(handle_brush(V, F, view, stroke, -1, false, sel, error));
  stroke(2, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(handle_brush(V, F, view, stroke, 0.3, false, sel, error));
  CHECK(sel == keep);
}
