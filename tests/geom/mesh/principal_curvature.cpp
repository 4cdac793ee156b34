#include "geom/mesh/principal_curvature.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace s2f;
using namespace s2f::geom;

namespace {

// Latitude-longitude sphere of radius r (poles excluded from the checks).
void sphere(double r, int nu, int nv, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  V.resize(nu * (nv - 1) + 2, 3);
  int k = 0;
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
      V.row(k++) << r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph),
          r * std::cos(th);
    }
  const int north = k, south = k + 1;
  V.row(north) << 0, 0, r;
  V.row(south) << 0, 0, -r;
  std::vector<Eigen::Vector3i> f;
  auto id = [&](int j, int i) { return (j - 1) * nu + (i % nu); };
  for (int i = 0; i < nu; ++i) {
    f.emplace_back(north, id(1, i), id(1, i + 1));
    f.emplace_back(south, id(nv - 1, i + 1), id(nv - 1, i));
    for (int j = 1; j < nv - 1; ++j) {
      f.emplace_back(id(j, i), id(j + 1, i), id(j + 1, i + 1));
      f.emplace_back(id(j, i), id(j + 1, i + 1), id(j, i + 1));
    }
  }
  F.resize(long(f.size()), 3);
  for (size_t t = 0; t < f.size(); ++t) F.row(long(t)) = f[t].transpose();
}

// Open cylinder of radius r around +Z, outward triangles.
void cylinder(double r, int nu, int nz, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  V.resize(nu * nz, 3);
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nu; ++i) {
      const double ph = 2 * M_PI * i / nu;
      V.row(j * nu + i) << r * std::cos(ph), r * std::sin(ph), 0.2 * j;
    }
  F.resize(2 * nu * (nz - 1), 3);
  int t = 0;
  for (int j = 0; j + 1 < nz; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = j * nu + i, b = j * nu + (i + 1) % nu, c = a + nu, d = b + nu;
      F.row(t++) << a, b, d;
      F.row(t++) << a, d, c;
    }
}

}  // namespace

TEST_CASE("principal curvature of a sphere is 1/r both ways, convex positive", "[curvature]") {
  Eigen::MatrixXd V, PD1, PD2;
  Eigen::MatrixXi F;
  Eigen::VectorXd k1, k2;
  sphere(2.0, 48, 24, V, F);
  principal_curvature(V, F, PD1, PD2, k1, k2);
  // Away from the poles, where the latitude-longitude triangles degenerate.
  for (long i = 3 * 48; i < 20 * 48; ++i) {
    CHECK(k1(i) == Approx(0.5).epsilon(0.03));
    CHECK(k2(i) == Approx(0.5).epsilon(0.03));
  }
  // Flipping the triangles flips the normals and the sign.
  Eigen::MatrixXi Ff = F;
  Ff.col(1).swap(Ff.col(2));
  principal_curvature(V, Ff, PD1, PD2, k1, k2);
  CHECK(k1(100) == Approx(-0.5).epsilon(0.03));
}

TEST_CASE("principal curvature of a cylinder: 1/r around, 0 along the axis", "[curvature]") {
  Eigen::MatrixXd V, PD1, PD2;
  Eigen::MatrixXi F;
  Eigen::VectorXd k1, k2;
  cylinder(1.5, 64, 20, V, F);
  principal_curvature(V, F, PD1, PD2, k1, k2);
  for (int j = 2; j < 18; ++j)
    for (int i = 0; i < 64; ++i) {
      const int v = j * 64 + i;
      CHECK(k1(v) == Approx(1 / 1.5).epsilon(0.03));
      CHECK(std::abs(k2(v)) < 0.02);
      CHECK(std::abs(PD2(v, 2)) > 0.99);  // the flat direction is the axis
      CHECK(std::abs(PD1(v, 2)) < 0.05);
    }
}

TEST_CASE("principal curvature over a subset of triangles matches the full estimate inside",
          "[curvature]") {
  Eigen::MatrixXd V, PD1, PD2, QD1, QD2;
  Eigen::MatrixXi F;
  Eigen::VectorXd k1, k2, q1, q2;
  sphere(1.0, 32, 16, V, F);
  // Vertex normals from the full mesh, as render_sketch does.
  PrincipalCurvatureData all, some;
  principal_curvature_precompute(F, int(V.rows()), all);
  Eigen::VectorXi faces = Eigen::VectorXi::LinSpaced(int(F.rows()) / 2, 0, int(F.rows()) / 2 - 1);
  principal_curvature_precompute(F, int(V.rows()), faces, some);
  Eigen::MatrixXd N = V.rowwise().normalized();
  principal_curvature(all, V, N, PD1, PD2, k1, k2);
  principal_curvature(some, V, N, QD1, QD2, q1, q2);
  // Vertex 40 (ring 2) has all its triangles among the first half.
  CHECK(q1(40) == Approx(k1(40)));
  CHECK(q2(40) == Approx(k2(40)));
}
