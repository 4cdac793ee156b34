#include "geom/sketch/suggestive_contours.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "geom/mesh/per_vertex_normals.h"
#include "geom/mesh/principal_curvature.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

// Height field z = f(x, y) on a grid over [x0, x1] x [y0, y1], triangles facing +Z.
template <class Fn>
void height_field(Fn f, double x0, double x1, double y0, double y1, int nx, int ny,
                  Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  V.resize(nx * ny, 3);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = x0 + (x1 - x0) * i / (nx - 1), y = y0 + (y1 - y0) * j / (ny - 1);
      V.row(j * nx + i) << x, y, f(x, y);
    }
  F.resize(2 * (nx - 1) * (ny - 1), 3);
  int t = 0;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      F.row(t++) << a, b, d;
      F.row(t++) << a, d, c;
    }
}

ContourSegments contours(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                         const SuggestiveContourParams& p) {
  const Eigen::MatrixXd N = per_vertex_normals(V, F);
  Eigen::MatrixXd PD1, PD2;
  Eigen::VectorXd k1, k2;
  principal_curvature(V, F, PD1, PD2, k1, k2);
  const Eigen::VectorXd kr = radial_curvature(N, PD1, PD2, k1, k2, p.view);
  ContourSegments s;
  suggestive_contours(V, F, N, kr, Eigen::VectorXi::LinSpaced(int(F.rows()), 0, int(F.rows()) - 1),
                      p, s);
  return s;
}

}  // namespace

TEST_CASE("a bump has no suggestive contours, a wave has them at its inflections", "[contours]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  SuggestiveContourParams p;
  p.view = Eigen::Vector3d(std::sin(0.5), 0, std::cos(0.5));  // tilted towards +X
  p.min_angle_radians = 0.05;
  // Convex everywhere: radial curvature never changes sign.
  height_field([](double x, double y) { return -0.1 * (x * x + y * y); }, -3, 3, -3, 3, 60, 60, V,
               F);
  CHECK(contours(V, F, p).size() == 0);
  // z = 0.5 sin x: the curvature along x changes sign at x = k pi; the
  // derivative along w (+X) is positive where sin goes from convex to
  // concave moving towards +X ... i.e. at x = 0 (and 2 pi), not at +-pi.
  height_field([](double x, double) { return 0.5 * std::sin(x); }, -4, 8, -1, 1, 241, 21, V, F);
  const ContourSegments s = contours(V, F, p);
  REQUIRE(s.size() > 10);
  int near_0 = 0, near_2pi = 0;
  for (long k = 0; k < s.size(); ++k) {
    const double x = 0.5 * (s.A(k, 0) + s.B(k, 0)), y = 0.5 * (s.A(k, 1) + s.B(k, 1));
    if (std::abs(y) > 0.85 || x < -3.8 || x > 7.8) continue;  // one-sided estimates at the border
    CHECK((std::abs(x) < 0.1 || std::abs(x - 2 * M_PI) < 0.1));
    near_0 += std::abs(x) < 0.1;
    near_2pi += std::abs(x - 2 * M_PI) < 0.1;
    CHECK(s.strength(k) > 0);
  }
  CHECK(near_0 > 3);
  CHECK(near_2pi > 3);
  // A strength threshold above everything removes them all.
  p.min_strength = 1e6;
  CHECK(contours(V, F, p).size() == 0);
}
