#include "geom/deform/silhouette_edit.h"

#include <catch2/catch.hpp>
#include <limits>
#include <set>

#include "geom/deform/handle_brush.h"
#include "geom/deform/laplacian_deform.h"
#include "geom/mesh/ortho_view.h"
#include "geom/deform/region.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

struct Mesh {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
};

const Mesh& mesh() {
  static Mesh t;
  if (t.V.rows() == 0) {
    const IctModel& m = test_ict_model();
    t.V = ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
    t.F = ict_template_faces(m);
  }
  return t;
}

// Drags the silhouette piece between the silhouette points nearest to p0 and
// p1 (screen cm) by `shift` and checks the result.
void drag_and_check(const Eigen::Matrix3d& view, const Eigen::RowVector2d& p0,
                    const Eigen::RowVector2d& p1, const Eigen::RowVector2d& shift) {
  const Mesh& t = mesh();
  std::vector<int> h;
  Eigen::MatrixXd T;
  std::string error;
  Eigen::MatrixXd line(2, 2);
  line << p0, p1;
  REQUIRE(silhouette_edit_targets(t.V, t.F, view, line, 3.0, h, T, error));
  REQUIRE(h.size() >= 3);
  // The handles form a path of silhouette edges.
  Eigen::MatrixXi E;
  silhouette_edges(t.V, t.F, view, E);
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index e = 0; e < E.rows(); ++e) edges.emplace(std::min(E(e, 0), E(e, 1)), std::max(E(e, 0), E(e, 1)));
  for (size_t k = 0; k + 1 < h.size(); ++k)
    CHECK(edges.count({std::min(h[k], h[k + 1]), std::max(h[k], h[k + 1])}) == 1);
  // Targets lie on the drawn line and keep the view depth.
  for (size_t k = 0; k < h.size(); ++k) {
    const Eigen::Vector3d s = view * T.row(Eigen::Index(k)).transpose();
    CHECK(polyline_distance(line, s.x(), s.y()) < 1e-9);
    CHECK(s.z() == Approx(view.row(2).dot(t.V.row(h[k]))).margin(1e-9));
  }
  // The silhouette traced by its own path gives targets on the mesh itself.
  Eigen::MatrixXd path(Eigen::Index(h.size()), 2);
  for (size_t k = 0; k < h.size(); ++k)
    path.row(Eigen::Index(k)) = (view * t.V.row(h[k]).transpose()).head<2>().transpose();
  std::vector<int> h2;
  Eigen::MatrixXd T2;
  REQUIRE(silhouette_edit_targets(t.V, t.F, view, path, 3.0, h2, T2, error));
  REQUIRE(h2 == h);
  for (size_t k = 0; k < h.size(); ++k) CHECK((T2.row(Eigen::Index(k)) - t.V.row(h[k])).norm() < 1e-9);
  // Dragging the path sideways moves the silhouette there; outside the ROI nothing moves.
  Eigen::MatrixXd moved = path;
  moved.rowwise() += shift;
  // (the ends moved too, so the piece may gain or lose a vertex at either end)
  REQUIRE(silhouette_edit_targets(t.V, t.F, view, moved, 3.0, h2, T2, error));
  REQUIRE(h2.size() + 4 >= h.size());
  std::vector<int> region;
  REQUIRE(region_around(t.V, t.F, h2, 3.0, region, error));
  LaplacianDeformData data;
  REQUIRE(laplacian_deform_precompute(t.V, t.F, h2, region, data, error));
  Eigen::MatrixXd U;
  REQUIRE(laplacian_deform_solve(data, t.V, T2, 2, U, error));
  for (size_t k = 0; k < h2.size(); ++k) {
    const Eigen::Vector3d s = view * U.row(h2[k]).transpose();
    CHECK(polyline_distance(moved, s.x(), s.y()) < 1e-9);
    CHECK(s.z() == Approx(view.row(2).dot(t.V.row(h2[k]))).margin(1e-9));
  }
  std::vector<char> in(size_t(t.V.rows()), 0);
  for (int v : region) in[size_t(v)] = 1;
  for (Eigen::Index v = 0; v < t.V.rows(); ++v)
    if (!in[size_t(v)]) REQUIRE((U.row(v) - t.V.row(v)).cwiseAbs().maxCoeff() == 0);
}

}  // namespace

TEST_CASE("silhouette edit: side-view profile dragged to a drawn line", "[silhouette]") {
  const Mesh& t = mesh();
  const IctModel& m = test_ict_model();
  const Eigen::Matrix3d side = ortho_view(90);
  const Eigen::Vector3d nose = side * t.V.row(m.landmarks68[30]).transpose();
  // From above the nose tip to below it, in front of the face: the nose profile.
  drag_and_check(side, Eigen::RowVector2d(nose.x(), nose.y() + 1.5),
                 Eigen::RowVector2d(nose.x(), nose.y() - 1.5), Eigen::RowVector2d(0.3, 0));
}

TEST_CASE("silhouette edit: front-view outline dragged outwards", "[silhouette]") {
  const Mesh& t = mesh();
  const Eigen::Matrix3d front = ortho_view(0);
  // The head's outline on the +x side at mid height, 3 cm tall.
  const double y0 = t.V.col(1).mean();
  double xmax = -1e9;
  for (Eigen::Index v = 0; v < t.V.rows(); ++v)
    if (std::abs(t.V(v, 1) - y0) < 0.5) xmax = std::max(xmax, t.V(v, 0));
  drag_and_check(front, Eigen::RowVector2d(xmax, y0 + 1.5), Eigen::RowVector2d(xmax, y0 - 1.5),
                 Eigen::RowVector2d(0.25, 0));
}

TEST_CASE("silhouette edit: bad lines are refused", "[silhouette]") {
  const Mesh& t = mesh();
  std::vector<int> h = {7};
  Eigen::MatrixXd T;
  std::string error;
  Eigen::MatrixXd far(2, 2);
  far << 200, 200, 201, 200;
  CHECK_FALSE(silhouette_edit_targets(t.V, t.F, ortho_view(0), far, 3.0, h, T, error));
  CHECK(error.find("not near") != std::string::npos);
  CHECK_FALSE(silhouette_edit_targets(t.V, t.F, ortho_view(0), far.topRows(1), 3.0, h, T, error));
  Eigen::MatrixXd nan = far;
  nan(1, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(silhouette_edit_targets(t.V, t.F, ortho_view(0), nan, 3.0, h, T, error));
  Eigen::MatrixXd dot(2, 2);
  dot << 1, 1, 1, 1;
  CHECK_FALSE(silhouette_edit_targets(t.V, t.F, ortho_view(0), dot, 3.0, h, T, error));
  CHECK(h == std::vector<int>{7});
}
