#include "engine/edit_history.h"

#include <catch2/catch.hpp>
#include <limits>

#include "geom/deform/bulge.h"
#include "geom/deform/handle_targets.h"
#include "geom/deform/laplacian_deform.h"
#include "geom/deform/region.h"
#include "geom/deform/silhouette_edit.h"
#include "geom/face/ict_model.h"

using namespace s2f;
using namespace s2f::geom;
using namespace s2f::engine;

TEST_CASE("edit history: undo and redo restore meshes exactly", "[history]") {
  EditHistory h;
  std::string error;
  const Eigen::MatrixXd V0 = Eigen::MatrixXd::Random(500, 3);
  Eigen::MatrixXd V1 = V0, V2;
  V1.middleRows(10, 40).array() += 0.123456789;  // a local edit
  V2 = V1;
  V2.row(300) *= 1.0 / 3.0;  // another one
  REQUIRE(edit_history_record(h, V0, V1, "bulge 1", error));
  REQUIRE(edit_history_record(h, V1, V2, "translate", error));
  CHECK(h.done.back().vertices.size() == 1);
  Eigen::MatrixXd V = V2;
  REQUIRE(edit_history_undo(h, V, error));
  CHECK((V.array() == V1.array()).all());
  REQUIRE(edit_history_undo(h, V, error));
  CHECK((V.array() == V0.array()).all());
  CHECK_FALSE(edit_history_undo(h, V, error));
  CHECK(error.find("nothing to undo") != std::string::npos);
  REQUIRE(edit_history_redo(h, V, error));
  REQUIRE(edit_history_redo(h, V, error));
  CHECK((V.array() == V2.array()).all());
  CHECK_FALSE(edit_history_redo(h, V, error));
  // A new edit after an undo drops the redo list.
  REQUIRE(edit_history_undo(h, V, error));
  Eigen::MatrixXd V3 = V;
  V3.row(0).setZero();
  REQUIRE(edit_history_record(h, V, V3, "silhouette", error));
  CHECK_FALSE(edit_history_can_redo(h));
  // No-op edits are not recorded.
  const size_t n = h.done.size();
  REQUIRE(edit_history_record(h, V3, V3, "nothing", error));
  CHECK(h.done.size() == n);
}

TEST_CASE("edit history: refuses foreign meshes and NaN, leaving the mesh alone", "[history]") {
  EditHistory h;
  std::string error;
  const Eigen::MatrixXd V0 = Eigen::MatrixXd::Random(50, 3);
  Eigen::MatrixXd V1 = V0;
  V1(3, 1) += 1;
  REQUIRE(edit_history_record(h, V0, V1, "edit", error));
  Eigen::MatrixXd other = V1;
  other(3, 1) += 0.5;  // changed behind the history's back
  const Eigen::MatrixXd keep = other;
  CHECK_FALSE(edit_history_undo(h, other, error));
  CHECK(error.find("outside the history") != std::string::npos);
  CHECK((other.array() == keep.array()).all());
  Eigen::MatrixXd small = Eigen::MatrixXd::Zero(10, 3);
  CHECK_FALSE(edit_history_undo(h, small, error));
  CHECK_FALSE(edit_history_record(h, small, small, "x", error));
  Eigen::MatrixXd nan = V1;
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(edit_history_record(h, V1, nan, "x", error));
  CHECK(h.done.size() == 1);
  h.max_edits = 2;
  Eigen::MatrixXd a = V1, b = V1;
  for (int k = 0; k < 4; ++k) {
    b(k, 0) += 1;
    REQUIRE(edit_history_record(h, a, b, "k", error));
    a = b;
  }
  CHECK(h.done.size() == 2);
}

#include "geom/deform/bulge.h"
#include "geom/deform/handle_targets.h"
#include "geom/deform/laplacian_deform.h"
#include "geom/mesh/ortho_view.h"
#include "geom/deform/region.h"
#include "geom/deform/silhouette_edit.h"
#include "test_util.h"

TEST_CASE("edit history: refinement edits on the template undo and redo exactly", "[history]") {
  const IctModel& m = test_ict_model();
  const Eigen::MatrixXd V0 =
      ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
  const Eigen::MatrixXi F = ict_template_faces(m);
  EditHistory h;
  std::string error;
  Eigen::MatrixXd V = V0;
  // 1. bulge the nose by level 2.
  std::vector<int> handles, region;
  REQUIRE(region_around(V, F, {m.landmarks68[30]}, 0.6, handles, error));
  REQUIRE(region_around(V, F, {m.landmarks68[30]}, 3.0, region, error));
  LaplacianDeformData d;
  REQUIRE(laplacian_deform_precompute(V, F, handles, region, d, error));
  Eigen::MatrixXd T, U;
  REQUIRE(bulge_targets(V, F, handles, 2, kBulgeStepCm, T, error));
  REQUIRE(laplacian_deform_solve(d, V, T, 1, U, error));
  REQUIRE(edit_history_record(h, V, U, "bulge 2", error));
  const Eigen::MatrixXd V1 = U;
  V = U;
  // 2. translate the same handles up by 0.3 cm.
  REQUIRE(translate_targets(V, handles, Eigen::Vector2d(0, 0.3), ortho_view(0), T, error));
  REQUIRE(laplacian_deform_solve(d, V, T, 1, U, error));
  REQUIRE(edit_history_record(h, V, U, "translate", error));
  V = U;
  const Eigen::MatrixXd V2 = V;
  // 3. a side-view silhouette edit of the nose profile.
  const Eigen::Matrix3d side = ortho_view(90);
  const Eigen::Vector3d tip = side * V.row(m.landmarks68[30]).transpose();
  Eigen::MatrixXd line(2, 2);
  line << tip.x() + 0.2, tip.y() + 1.5, tip.x() + 0.2, tip.y() - 1.5;
  std::vector<int> sh, sr;
  REQUIRE(silhouette_edit_targets(V, F, side, line, 3.0, sh, T, error));
  REQUIRE(region_around(V, F, sh, 2.5, sr, error));
  LaplacianDeformData ds;
  REQUIRE(laplacian_deform_precompute(V, F, sh, sr, ds, error));
  REQUIRE(laplacian_deform_solve(ds, V, T, 1, U, error));
  REQUIRE(edit_history_record(h, V, U, "silhouette", error));
  V = U;
  const Eigen::MatrixXd V3 = V;
  CHECK((V3 - V2).cwiseAbs().maxCoeff() > 0.05);
  REQUIRE(edit_history_undo(h, V, error));
  CHECK((V.array() == V2.array()).all());
  REQUIRE(edit_history_undo(h, V, error));
  CHECK((V.array() == V1.array()).all());
  REQUIRE(edit_history_undo(h, V, error));
  CHECK((V.array() == V0.array()).all());
  for (int k = 0; k < 3; ++k) REQUIRE(edit_history_redo(h, V, error));
  CHECK((V.array() == V3.array()).all());
}
