#include "geom/deform/bulge.h"

#include <catch2/catch.hpp>
#include <limits>

#include "geom/deform/laplacian_deform.h"
#include "geom/mesh/per_vertex_normals.h"
#include "geom/deform/region.h"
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

TEST_CASE("bulge: handles move along their normals by level x step", "[bulge]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  template_mesh(V, F);
  const IctModel& m = test_ict_model();
  const int cheek = m.landmarks68[3];
  std::vector<int> handles, region;
  std::string error;
  REQUIRE(region_around(V, F, {cheek}, 0.8, handles, error));
  REQUIRE(region_around(V, F, {cheek}, 4.0, region, error));
  const Eigen::MatrixXd N = per_vertex_normals(V, F);
  LaplacianDeformData data;
  REQUIRE(laplacian_deform_precompute(V, F, handles, region, data, error));
  double previous = 0;
  for (int level : {1, 2, 3, -1, -2, -3}) {
    Eigen::MatrixXd T;
    REQUIRE(bulge_targets(V, F, handles, level, kBulgeStepCm, T, error));
    for (size_t k = 0; k < handles.size(); ++k) {
      const Eigen::RowVector3d d = T.row(Eigen::Index(k)) - V.row(handles[k]);
      CHECK(d.dot(N.row(handles[k])) == Approx(level * kBulgeStepCm));
      CHECK((d - d.dot(N.row(handles[k])) * N.row(handles[k])).norm() < 1e-12);
    }
    Eigen::MatrixXd U;
    REQUIRE(laplacian_deform_solve(data, V, T, 1, U, error));
    // The free vertices around the handles follow along the normal too.
    double along = 0, across = 0;
    for (int v : data.free_vertices) {
      const Eigen::RowVector3d d = U.row(v) - V.row(v);
      const double a = d.dot(N.row(v));
      along += a;
      across += (d - a * N.row(v)).norm();
    }
    INFO("level " << level << ": along " << along << " across " << across);
    CHECK(along * level > 0);
    CHECK(across < 0.5 * std::abs(along));
    if (level > 1) CHECK(along > previous);
    if (level > 0) previous = along;
  }
}

TEST_CASE("bulge: bad levels, steps and handles are refused", "[bulge]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  template_mesh(V, F);
  Eigen::MatrixXd T;
  std::string error;
  CHECK_FALSE(bulge_targets(V, F, {10}, 0, 0.1, T, error));
  CHECK_FALSE(bulge_targets(V, F, {10}, 4, 0.1, T, error));
  CHECK(error.find("level") != std::string::npos);
  CHECK_FALSE(bulge_targets(V, F, {10}, 1, std::numeric_limits<double>::quiet_NaN(), T, error));
  CHECK_FALSE(bulge_targets(V, F, {10}, 1, -0.1, T, error));
  CHECK_FALSE(bulge_targets(V, F, {int(V.rows())}, 1, 0.1, T, error));
  CHECK(error.find("outside the mesh") != std::string::npos);
  CHECK_FALSE(bulge_targets(V, F, {}, 1, 0.1, T, error));
  CHECK(T.size() == 0);
}
