// engine/gesture_ops: the gesture -> operation table, and each mapped
// operation applied to the ICT template through the deformation API.
#include "engine/gesture_ops.h"

#include <catch2/catch.hpp>

#include "geom/deform/bulge.h"
#include "geom/face/ict_model.h"
#include "geom/mesh/per_vertex_normals.h"
#include "geom/deform/region.h"
#include "geom/deform/silhouette_edit.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;
using namespace s2f::engine;

namespace {

RefineState base_state() {
  static RefineState s;
  if (s.V.rows() == 0) {
    const IctModel& m = test_ict_model();
    s.V = ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
    s.F = ict_template_faces(m);
    s.V_ref = s.V;
  }
  return s;
}

int nose_tip(const Eigen::MatrixXd& V) {
  Eigen::Index i;
  V.col(2).maxCoeff(&i);
  return int(i);
}

Eigen::MatrixXd circle(double cx, double cy, double r) {
  Eigen::MatrixXd P(48, 2);
  for (int k = 0; k < 48; ++k) P.row(k) << cx + r * std::cos(k * M_PI / 24), cy + r * std::sin(k * M_PI / 24);
  return P;
}

// Handles around the nose tip and a lasso region around them.
RefineState nose_state() {
  RefineState s = base_state();
  std::string error;
  const int tip = nose_tip(s.V);
  REQUIRE(region_around(s.V, s.F, {tip}, 0.6, s.handles, error));
  REQUIRE(gesture_apply(Gesture::region, circle(s.V(tip, 0), s.V(tip, 1), 3.0), s, error));
  return s;
}

}  // namespace

TEST_CASE("gesture table maps every class to its operation", "[gesture]") {
  CHECK(gesture_action(Gesture::line, true).op == GestureOp::move_handles);
  CHECK(gesture_action(Gesture::line, false).op == GestureOp::silhouette_edit);
  for (bool h : {false, true}) {
    CHECK(gesture_action(Gesture::region, h).op == GestureOp::set_region);
    CHECK(gesture_action(Gesture::left_arrow, h).op == GestureOp::undo);
    CHECK(gesture_action(Gesture::right_arrow, h).op == GestureOp::redo);
    for (int k = 1; k <= 3; ++k) {
      const GestureAction up = gesture_action(Gesture(int(Gesture::up_roll_1) + k - 1), h);
      const GestureAction down = gesture_action(Gesture(int(Gesture::down_roll_1) + k - 1), h);
      CHECK((up.op == GestureOp::bulge && up.strength == k));
      CHECK((down.op == GestureOp::depress && down.strength == k));
    }
  }
}

TEST_CASE("region gesture sets the region of interest and leaves the mesh", "[gesture]") {
  RefineState s = nose_state();
  const int tip = nose_tip(s.V);
  CHECK(std::binary_search(s.region.begin(), s.region.end(), tip));
  CHECK(s.region.size() > s.handles.size());
  CHECK(s.region.size() < size_t(s.V.rows()) / 4);
  CHECK(s.V == base_state().V);
  CHECK_FALSE(edit_history_can_undo(s.history));
}

TEST_CASE("up and down rolls bulge and depress the handles by their strength", "[gesture]") {
  const RefineState s0 = nose_state();
  const Eigen::MatrixXd N = per_vertex_normals(s0.V, s0.F);
  double last_up = 0;
  for (int k = 1; k <= 3; ++k) {
    for (bool up : {true, false}) {
      RefineState s = s0;
      std::string error;
      const Gesture g = Gesture(int(up ? Gesture::up_roll_1 : Gesture::down_roll_1) + k - 1);
      REQUIRE(gesture_apply(g, Eigen::MatrixXd::Zero(2, 2), s, error));
      double along = 0;
      for (int h : s.handles) along += (s.V.row(h) - s0.V.row(h)).dot(N.row(h).normalized());
      along /= double(s.handles.size());
      INFO("k " << k << (up ? " up" : " down"));
      CHECK(along == Approx((up ? 1 : -1) * k * kBulgeStepCm).epsilon(0.02));
      // Outside the region nothing moves.
      std::vector<char> in(size_t(s.V.rows()), 0);
      for (int v : s.region) in[size_t(v)] = 1;
      double outside = 0;
      for (Eigen::Index v = 0; v < s.V.rows(); ++v)
        if (!in[size_t(v)]) outside = std::max(outside, (s.V.row(v) - s0.V.row(v)).norm());
      CHECK(outside == 0.0);
      if (up) {
        CHECK(along > last_up);
        last_up = along;
      }
    }
  }
}

TEST_CASE("line with handles moves them in the view plane, arrows undo and redo", "[gesture]") {
  RefineState s = nose_state();
  std::string error;
  CHECK_FALSE(gesture_apply(Gesture::left_arrow, Eigen::MatrixXd::Zero(2, 2), s, error));  // nothing to undo
  const Eigen::MatrixXd V0 = s.V;
  Eigen::MatrixXd line(3, 2);
  line << 1.0, 2.0, 1.2, 2.1, 1.5, 2.3;  // start to end: (0.5, 0.3)
  REQUIRE(gesture_apply(Gesture::line, line, s, error));
  for (int h : s.handles) {
    CHECK(s.V(h, 0) - V0(h, 0) == Approx(0.5).margin(1e-9));
    CHECK(s.V(h, 1) - V0(h, 1) == Approx(0.3).margin(1e-9));
    CHECK(s.V(h, 2) - V0(h, 2) == Approx(0).margin(1e-9));
  }
  const Eigen::MatrixXd V1 = s.V;
  REQUIRE(gesture_apply(Gesture::left_arrow, Eigen::MatrixXd::Zero(2, 2), s, error));
  CHECK(s.V == V0);
  REQUIRE(gesture_apply(Gesture::right_arrow, Eigen::MatrixXd::Zero(2, 2), s, error));
  CHECK(s.V == V1);
  CHECK_FALSE(gesture_apply(Gesture::right_arrow, Eigen::MatrixXd::Zero(2, 2), s, error));  // nothing to redo
}

TEST_CASE("line with no handles edits the silhouette towards it", "[gesture]") {
  RefineState s = base_state();
  std::string error;
  Eigen::MatrixXi E;
  silhouette_edges(s.V, s.F, s.view, E);
  REQUIRE(E.rows() > 0);
  // The right-most silhouette point and one about 3 cm below it.
  int a = E(0, 0);
  for (Eigen::Index e = 0; e < E.rows(); ++e)
    for (int j = 0; j < 2; ++j)
      if (s.V(E(e, j), 0) > s.V(a, 0)) a = E(e, j);
  int b = a;
  double best = 1e30;
  for (Eigen::Index e = 0; e < E.rows(); ++e)
    for (int j = 0; j < 2; ++j) {
      const int v = E(e, j);
      const double d = std::abs(s.V(v, 1) - (s.V(a, 1) - 3.0)) + std::abs(s.V(v, 0) - s.V(a, 0));
      if (d < best) best = d, b = v;
    }
  Eigen::MatrixXd line(2, 2);
  line << s.V(a, 0) + 0.5, s.V(a, 1), s.V(b, 0) + 0.5, s.V(b, 1);
  const Eigen::MatrixXd V0 = s.V;
  REQUIRE(gesture_apply(Gesture::line, line, s, error));
  const double moved_x = (s.V.col(0) - V0.col(0)).maxCoeff();
  CHECK(moved_x > 0.3);
  CHECK(edit_history_can_undo(s.history));
}

TEST_CASE("bulge without handles and a lasso around nothing are refused, state kept", "[gesture]") {
  RefineState s = base_state();
  std::string error;
  CHECK_FALSE(gesture_apply(Gesture::up_roll_2, Eigen::MatrixXd::Zero(2, 2), s, error));
  CHECK(error.find("handles") != std::string::npos);
  CHECK_FALSE(gesture_apply(Gesture::region, circle(500, 500, 1), s, error));
  CHECK(s.region.empty());
  Eigen::MatrixXd nan = Eigen::MatrixXd::Constant(2, 2, std::nan(""));
  CHECK_FALSE(gesture_apply(Gesture::line, nan, s, error));
  CHECK(s.V == base_state().V);
}

TEST_CASE("with no lasso, bulges and lines move only the neighbourhood of the marked handles", "[gesture]") {
  // Over the whole mesh a bulge of the nose tip moved every vertex of the
  // head by about 1.8 cm, and a line dragged the whole head along.
  RefineState s0 = base_state();
  std::string error;
  const int tip = nose_tip(s0.V);
  REQUIRE(region_around(s0.V, s0.F, {tip}, 0.6, s0.handles, error));
  REQUIRE(s0.region.empty());
  std::vector<int> reach;  // a little beyond the automatic region
  REQUIRE(region_around(s0.V_ref, s0.F, s0.handles, s0.auto_region_cm + 0.01, reach, error));
  REQUIRE(reach.size() < size_t(s0.V.rows()) / 4);
  std::vector<char> near(size_t(s0.V.rows()), 0);
  for (int v : reach) near[size_t(v)] = 1;
  auto far_move = [&](const RefineState& s) {
    double m = 0;
    for (Eigen::Index v = 0; v < s.V.rows(); ++v)
      if (!near[size_t(v)]) m = std::max(m, (s.V.row(v) - s0.V.row(v)).norm());
    return m;
  };

  RefineState bulged = s0;
  REQUIRE(gesture_apply(Gesture::up_roll_2, Eigen::MatrixXd::Zero(2, 2), bulged, error));
  const Eigen::MatrixXd N = per_vertex_normals(s0.V, s0.F);
  double along = 0;
  for (int h : s0.handles) along += (bulged.V.row(h) - s0.V.row(h)).dot(N.row(h).normalized());
  CHECK(along / double(s0.handles.size()) == Approx(2 * kBulgeStepCm).epsilon(0.02));
  CHECK(far_move(bulged) == 0.0);
  // The same handles again reuse the region and its factor.
  REQUIRE(gesture_apply(Gesture::down_roll_1, Eigen::MatrixXd::Zero(2, 2), bulged, error));
  CHECK(bulged.auto_handles == s0.handles);
  CHECK(far_move(bulged) == 0.0);

  RefineState moved = s0;
  Eigen::MatrixXd line(2, 2);
  line << 0.0, 0.0, 0.4, -0.2;
  REQUIRE(gesture_apply(Gesture::line, line, moved, error));
  for (int h : s0.handles) CHECK((moved.V.row(h) - s0.V.row(h)).head<2>().norm() == Approx(std::hypot(0.4, 0.2)));
  CHECK(far_move(moved) == 0.0);
  // Halfway out, the neighbourhood follows the handles part of the way.
  std::vector<int> inner;
  REQUIRE(region_around(s0.V_ref, s0.F, s0.handles, 0.6 + 0.5 * s0.auto_region_cm, inner, error));
  double mid = 0;
  int n_mid = 0;
  for (int v : inner)
    if (!std::binary_search(s0.handles.begin(), s0.handles.end(), v)) mid += (moved.V.row(v) - s0.V.row(v)).norm(), ++n_mid;
  REQUIRE(n_mid > 0);
  CHECK(mid / n_mid > 0.05);
  CHECK(mid / n_mid < std::hypot(0.4, 0.2));
}
