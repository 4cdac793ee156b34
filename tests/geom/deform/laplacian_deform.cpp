#include "geom/deform/laplacian_deform.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <thread>

#include "geom/deform/arap_rotations.h"
#include "geom/mesh/cotmatrix.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

struct Template {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  std::vector<int> landmarks;
};

const Template& tmpl() {
  static Template t;
  if (t.V.rows() == 0) {
    const IctModel& m = test_ict_model();
    t.V = ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
    t.F = ict_template_faces(m);
    t.landmarks = m.landmarks68;
  }
  return t;
}

Eigen::MatrixXd handle_rows(const Eigen::MatrixXd& V, const std::vector<int>& h) {
  Eigen::MatrixXd T(int(h.size()), 3);
  for (size_t k = 0; k < h.size(); ++k) T.row(int(k)) = V.row(h[k]);
  return T;
}

// Every 40th vertex plus the landmarks: handles spread over the whole mesh.
std::vector<int> spread_handles(const Template& t) {
  std::vector<char> mark(size_t(t.V.rows()), 0);
  for (int v = 0; v < t.V.rows(); v += 40) mark[size_t(v)] = 1;
  for (int v : t.landmarks) mark[size_t(v)] = 1;
  std::vector<int> h;
  for (int v = 0; v < t.V.rows(); ++v)
    if (mark[size_t(v)]) h.push_back(v);
  return h;
}

// Vertices within `radius` cm of vertex `c`.
std::vector<int> ball(const Eigen::MatrixXd& V, int c, double radius) {
  std::vector<int> r;
  for (int v = 0; v < V.rows(); ++v)
    if ((V.row(v) - V.row(c)).norm() < radius) r.push_back(v);
  return r;
}

}  // namespace

TEST_CASE("laplacian deform: unchanged targets leave the mesh unchanged", "[deform]") {
  const Template& t = tmpl();
  LaplacianDeformData data;
  std::string error;
  REQUIRE(laplacian_deform_precompute(t.V, t.F, spread_handles(t), {}, data, error));
  Eigen::MatrixXd U;
  for (int iters : {0, 3}) {
    REQUIRE(laplacian_deform_solve(data, t.V, handle_rows(t.V, data.handles), iters, U, error));
    CHECK((U - t.V).cwiseAbs().maxCoeff() == 0);
  }
}

TEST_CASE("laplacian deform: the 3-column factor solve matches Eigen's solve", "[deform]") {
  const Template& t = tmpl();
  LaplacianDeformData data;
  std::string error;
  REQUIRE(laplacian_deform_precompute(t.V, t.F, t.landmarks, {}, data, error));
  const Eigen::SparseMatrix<double> AtA = data.A.transpose() * data.A;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ref(AtA);
  const int nu = int(data.free_vertices.size());
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> b =
      Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>::Random(nu, 3);
  const Eigen::MatrixXd x_ref = ref.solve(Eigen::MatrixXd(b));
  for (bool baseline : {false, true}) {
    INFO("kernel " << (baseline ? "baseline" : laplacian_deform_kernel()));
    auto x = b;
    laplacian_deform_factor_solve(data, x.data(), baseline);
    CHECK((Eigen::MatrixXd(x) - x_ref).norm() <= 1e-10 * x_ref.norm());
  }
  // Regions give small factors with narrow supernodes: check one too.
  std::vector<int> region;
  for (int v = 0; v < t.V.rows(); ++v)
    if ((t.V.row(v) - t.V.row(t.landmarks[33])).norm() < 2.5) region.push_back(v);
  const std::vector<int> h = {t.landmarks[33]};
  LaplacianDeformData small;
  INFO(error);
  REQUIRE(laplacian_deform_precompute(t.V, t.F, h, region, small, error));
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ref2(
      Eigen::SparseMatrix<double>(small.A.transpose() * small.A));
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> c =
      Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>::Random(
          Eigen::Index(small.free_vertices.size()), 3);
  const Eigen::MatrixXd c_ref = ref2.solve(Eigen::MatrixXd(c));
  for (bool baseline : {false, true}) {
    auto x = c;
    laplacian_deform_factor_solve(small, x.data(), baseline);
    CHECK((Eigen::MatrixXd(x) - c_ref).norm() <= 1e-10 * c_ref.norm());
  }
}

TEST_CASE("laplacian deform: handles meet their targets and the rest solves the normal equations",
          "[deform]") {
  const Template& t = tmpl();
  const std::vector<int>& h = t.landmarks;
  LaplacianDeformData data;
  std::string error;
  REQUIRE(laplacian_deform_precompute(t.V, t.F, h, {}, data, error));
  Eigen::MatrixXd T = handle_rows(t.V, h);
  T.col(0).array() += 0.3 * T.col(1).array().sin();  // a non-rigid pull in x
  T.col(1).array() += 0.2;
  Eigen::MatrixXd U;
  REQUIRE(laplacian_deform_solve(data, t.V, T, 0, U, error));
  CHECK((handle_rows(U, h) - T).cwiseAbs().maxCoeff() < 1e-12);
  // Gradient of the energy over the free vertices: A^T (L U - L V)_rows = 0.
  const Eigen::MatrixXd LU = data.L * (U - t.V);
  Eigen::MatrixXd res(data.rows.size(), 3);
  for (size_t q = 0; q < data.rows.size(); ++q) res.row(int(q)) = LU.row(data.rows[q]);
  const Eigen::MatrixXd g = data.A.transpose() * res;
  const Eigen::MatrixXd scale = data.A.transpose() * data.A_h.cwiseAbs() *
                                (handle_rows(U, h) - handle_rows(t.V, h)).cwiseAbs();
  CHECK(g.cwiseAbs().maxCoeff() < 1e-9 * std::max(1.0, scale.cwiseAbs().maxCoeff()));
  // And the mesh really moved near the handles.
  CHECK((U - t.V).rowwise().norm().maxCoeff() > 0.1);
}

TEST_CASE("laplacian deform: a translation of all handles translates the mesh", "[deform]") {
  const Template& t = tmpl();
  LaplacianDeformData data;
  std::string error;
  REQUIRE(laplacian_deform_precompute(t.V, t.F, spread_handles(t), {}, data, error));
  const Eigen::RowVector3d shift(1.5, -0.7, 0.4);
  Eigen::MatrixXd T = handle_rows(t.V, data.handles);
  T.rowwise() += shift;
  Eigen::MatrixXd U;
  REQUIRE(laplacian_deform_solve(data, t.V, T, 0, U, error));
  CHECK(((U.rowwise() - shift) - t.V).cwiseAbs().maxCoeff() < 1e-8);
}

TEST_CASE("laplacian deform: a rotation of all handles rotates the mesh with ARAP iterations",
          "[deform]") {
  const Template& t = tmpl();
  LaplacianDeformData data;
  std::string error;
  REQUIRE(laplacian_deform_precompute(t.V, t.F, spread_handles(t), {}, data, error));
  const Eigen::Matrix3d Rm = Eigen::AngleAxisd(0.35, Eigen::Vector3d(0.2, 1, 0.1).normalized())
                                 .toRotationMatrix();
  const Eigen::RowVector3d shift(0.5, 0.2, -1.0);
  const Eigen::MatrixXd rigid = (t.V * Rm.transpose()).rowwise() + shift;
  const Eigen::MatrixXd T = handle_rows(rigid, data.handles);
  Eigen::MatrixXd U0, U;
  REQUIRE(laplacian_deform_solve(data, t.V, T, 0, U0, error));
  REQUIRE(laplacian_deform_solve(data, t.V, T, 8, U, error));
  // Mean and 95th percentile of the distance to the rigid result; the slowest
  // part to converge is the open neck boundary, far from the face.
  auto stats = [&](const Eigen::MatrixXd& U_) {
    Eigen::VectorXd e = (U_ - rigid).rowwise().norm();
    std::sort(e.data(), e.data() + e.size());
    return std::make_pair(e.mean(), e[Eigen::Index(e.size() * 95 / 100)]);
  };
  const auto [mean_plain, p95_plain] = stats(U0);
  const auto [mean_arap, p95_arap] = stats(U);
  INFO("plain mean " << mean_plain << " p95 " << p95_plain << " cm; arap mean " << mean_arap
                     << " p95 " << p95_arap << " cm");
  CHECK(mean_arap < 0.2 * mean_plain);
  CHECK(p95_arap < 0.2 * p95_plain);
  CHECK(p95_arap < 0.05);  // the head is ~25 cm across
}

TEST_CASE("laplacian deform: vertices outside the region never move", "[deform]") {
  const Template& t = tmpl();
  const int nose = t.landmarks[30];
  const std::vector<int> region = ball(t.V, nose, 3.0);
  const std::vector<int> handles = ball(t.V, nose, 0.6);
  LaplacianDeformData data;
  std::string error;
  REQUIRE(laplacian_deform_precompute(t.V, t.F, handles, region, data, error));
  CHECK(data.free_vertices.size() == region.size() - handles.size());
  Eigen::MatrixXd T = handle_rows(t.V, handles);
  T.col(2).array() += 0.8;
  Eigen::MatrixXd U;
  REQUIRE(laplacian_deform_solve(data, t.V, T, 2, U, error));
  std::vector<char> in(size_t(t.V.rows()), 0);
  for (int v : region) in[size_t(v)] = 1;
  double outside = 0, inside = 0;
  for (int v = 0; v < t.V.rows(); ++v) {
    const double m = (U.row(v) - t.V.row(v)).norm();
    (in[size_t(v)] ? inside : outside) = std::max(in[size_t(v)] ? inside : outside, m);
  }
  CHECK(outside == 0);
  CHECK(inside >= 0.8 - 1e-9);
}

TEST_CASE("laplacian deform: bad input is refused and the mesh is left alone", "[deform]") {
  const Template& t = tmpl();
  std::string error;
  LaplacianDeformData data;
  const int n = int(t.V.rows());
  SECTION("handle out of range") {
    CHECK_FALSE(laplacian_deform_precompute(t.V, t.F, {1, n}, {}, data, error));
    CHECK(error.find("outside the mesh") != std::string::npos);
    CHECK_FALSE(laplacian_deform_precompute(t.V, t.F, {-1}, {}, data, error));
    CHECK(data.n_vertices == 0);
  }
  SECTION("no handles, duplicate handles, handle outside the region") {
    CHECK_FALSE(laplacian_deform_precompute(t.V, t.F, {}, {}, data, error));
    CHECK(error.find("no handle") != std::string::npos);
    CHECK_FALSE(laplacian_deform_precompute(t.V, t.F, {5, 5}, {}, data, error));
    CHECK(error.find("twice") != std::string::npos);
    CHECK_FALSE(laplacian_deform_precompute(t.V, t.F, {5}, {6, 7}, data, error));
    CHECK(error.find("outside the region") != std::string::npos);
  }
  SECTION("region out of range") {
    CHECK_FALSE(laplacian_deform_precompute(t.V, t.F, {5}, {5, n + 3}, data, error));
    CHECK(error.find("region vertex") != std::string::npos);
  }
  SECTION("NaN reference") {
    Eigen::MatrixXd V = t.V;
    V(10, 1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(laplacian_deform_precompute(V, t.F, {5}, {}, data, error));
    CHECK(error.find("NaN") != std::string::npos);
  }
  SECTION("NaN targets, wrong sizes") {
    REQUIRE(laplacian_deform_precompute(t.V, t.F, t.landmarks, {}, data, error));
    Eigen::MatrixXd U = t.V * 2.0;
    const Eigen::MatrixXd before = U;
    Eigen::MatrixXd T = handle_rows(t.V, t.landmarks);
    T(3, 2) = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(laplacian_deform_solve(data, t.V, T, 1, U, error));
    CHECK(error.find("NaN") != std::string::npos);
    T(3, 2) = std::numeric_limits<double>::infinity();
    CHECK_FALSE(laplacian_deform_solve(data, t.V, T, 1, U, error));
    CHECK_FALSE(laplacian_deform_solve(data, t.V, T.topRows(10), 0, U, error));
    CHECK(error.find("targets") != std::string::npos);
    CHECK_FALSE(laplacian_deform_solve(data, t.V.topRows(100), T, 0, U, error));
    CHECK((U - before).cwiseAbs().maxCoeff() == 0);
  }
}

TEST_CASE("laplacian deform: a part with no handle and no fixed vertex is refused", "[deform]") {
  // Two separate quads (2 triangles each); handles on the first only.
  Eigen::MatrixXd V(8, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 6, 1, 0, 5, 1, 0;
  Eigen::MatrixXi F(4, 3);
  F << 0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7;
  LaplacianDeformData data;
  std::string error;
  CHECK_FALSE(laplacian_deform_precompute(V, F, {0, 1}, {}, data, error));
  CHECK(error.find("undetermined") != std::string::npos);
  // Restricting the region to the first quad makes it solvable.
  CHECK(laplacian_deform_precompute(V, F, {0, 1}, {0, 1, 2, 3}, data, error));
  // A degenerate region: all triangles collapsed to a point.
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(8, 3);
  CHECK_FALSE(laplacian_deform_precompute(Z, F, {0}, {0, 1, 2, 3}, data, error));
}

// The emulated aarch64 run (scripts/test_aarch64.sh) must test the NEON solve
// above, not the baseline twice.
TEST_CASE("laplacian deform: the SIMD solve in force is this architecture's", "[deform]") {
  const char* env = std::getenv("S2F_ISA");
  const bool scalar = env && !std::strcmp(env, "scalar");
  const std::string k = laplacian_deform_kernel();
#if defined(__aarch64__)
  CHECK(k == (scalar ? "baseline" : "neon"));
#elif defined(__x86_64__)
  CHECK((k == "avx2+fma" || k == "baseline"));
  if (scalar) CHECK(k == "baseline");
#else
  CHECK(k == "baseline");
#endif
}

TEST_CASE("laplacian deform: few handles take the handle basis, which matches Eigen's LDLT solve",
          "[deform]") {
  const Template& t = tmpl();
  LaplacianDeformData data;
  std::string error;
  REQUIRE(laplacian_deform_precompute(t.V, t.F, t.landmarks, {}, data, error));
  REQUIRE(!data.handle_basis.empty());  // 68 handles: H is smaller than the factor
  Eigen::MatrixXd T = handle_rows(t.V, t.landmarks);
  T.col(0).array() += 0.3 * T.col(1).array().sin();
  T.col(1).array() += 0.2;
  // Reference: the double-precision SimplicialLDLT of A^T A, rhs -A^T A_h dh.
  const Eigen::SparseMatrix<double> AtA = data.A.transpose() * data.A;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ref(AtA);
  const Eigen::MatrixXd dh = T - handle_rows(t.V, t.landmarks);
  const Eigen::MatrixXd x_ref = ref.solve(Eigen::MatrixXd(-(data.A.transpose() * (data.A_h * dh))));
  Eigen::MatrixXd U;
  REQUIRE(laplacian_deform_solve(data, t.V, T, 0, U, error));
  double worst = 0;
  for (size_t u = 0; u < data.free_vertices.size(); ++u)
    worst = std::max(worst, (U.row(data.free_vertices[u]) - t.V.row(data.free_vertices[u]) -
                             x_ref.row(Eigen::Index(u))).cwiseAbs().maxCoeff());
  CHECK(worst <= 1e-10 * x_ref.cwiseAbs().maxCoeff());
  CHECK((handle_rows(U, t.landmarks) - T).cwiseAbs().maxCoeff() == 0);
  // The factor path (basis dropped) and the baseline kernel agree with it.
  LaplacianDeformData solves = data;
  solves.handle_basis.clear();
  Eigen::MatrixXd U2;
  REQUIRE(laplacian_deform_solve(solves, t.V, T, 0, U2, error));
  CHECK((U2 - U).cwiseAbs().maxCoeff() <= 1e-10 * x_ref.cwiseAbs().maxCoeff());
  const int nu = int(data.free_vertices.size());
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> dhr = dh, xs(nu, 3), xb(nu, 3);
  laplacian_deform_basis_apply(data, dhr.data(), xs.data());
  laplacian_deform_basis_apply(data, dhr.data(), xb.data(), true);
  CHECK((xs - xb).cwiseAbs().maxCoeff() <= 1e-12 * x_ref.cwiseAbs().maxCoeff());
  // Many handles: the solves are cheaper, no basis is kept.
  LaplacianDeformData many;
  REQUIRE(laplacian_deform_precompute(t.V, t.F, spread_handles(t), {}, many, error));
  CHECK(many.handle_basis.empty());
}

TEST_CASE("laplacian deform: edits are bit-identical run to run, from concurrent threads, at any thread count",
          "[deform]") {
  const Template& t = tmpl();
  LaplacianDeformData data;
  std::string error;
  REQUIRE(laplacian_deform_precompute(t.V, t.F, t.landmarks, {}, data, error));
  Eigen::MatrixXd T = handle_rows(t.V, t.landmarks);
  T.col(0).array() += 0.25 * T.col(2).array().cos();
  for (int iters : {0, 1}) {
    INFO("rotation_iterations " << iters);
    Eigen::MatrixXd U0, U1;
    REQUIRE(laplacian_deform_solve(data, t.V, T, iters, U0, error));
    REQUIRE(laplacian_deform_solve(data, t.V, T, iters, U1, error));
    CHECK(std::memcmp(U0.data(), U1.data(), sizeof(double) * size_t(U0.size())) == 0);
    // Two threads at once on one shared data: nothing in the solve depends on
    // the thread it runs on or on a shared scratch buffer.
    Eigen::MatrixXd Ua, Ub;
    bool oka = false, okb = false;
    std::string ea, eb;
    std::thread ta([&] { oka = laplacian_deform_solve(data, t.V, T, iters, Ua, ea); });
    std::thread tb([&] { okb = laplacian_deform_solve(data, t.V, T, iters, Ub, eb); });
    ta.join();
    tb.join();
    REQUIRE(oka);
    REQUIRE(okb);
    CHECK(std::memcmp(U0.data(), Ua.data(), sizeof(double) * size_t(U0.size())) == 0);
    CHECK(std::memcmp(U0.data(), Ub.data(), sizeof(double) * size_t(U0.size())) == 0);
    // Any thread count for the rotation rounds: fixed shares, the same bits.
    for (int threads : {2, 3, 8}) {
      INFO("threads " << threads);
      LaplacianDeformData dt = data;
      dt.threads = threads;
      Eigen::MatrixXd Ut;
      REQUIRE(laplacian_deform_solve(dt, t.V, T, iters, Ut, error));
      CHECK(std::memcmp(U0.data(), Ut.data(), sizeof(double) * size_t(U0.size())) == 0);
    }
  }
}

TEST_CASE("laplacian deform: the rotation rounds match the previous ones and lower the ARAP energy",
          "[deform][arap]") {
  const Template& t = tmpl();
  const Eigen::SparseMatrix<double> L = cotmatrix(t.V, t.F);
  std::string error;
  // Whole mesh with the landmarks (the handle basis) and a region (R = I
  // outside it), with an edit large enough to turn the details.
  LaplacianDeformData full, region;
  REQUIRE(laplacian_deform_precompute(L, t.landmarks, {}, full, error));
  const int nose = t.landmarks[30];
  REQUIRE(laplacian_deform_precompute(L, {nose}, ball(t.V, nose, 3.0), region, error));
  for (LaplacianDeformData* d : {&full, &region}) {
    Eigen::MatrixXd T = handle_rows(t.V, d->handles);
    T.col(0).array() += 0.6 * T.col(2).array().cos();
    T.col(1).array() += 0.4;
    LaplacianDeformData prev = *d;
    prev.arap_previous = true;
    Eigen::MatrixXd U0;
    REQUIRE(laplacian_deform_solve(*d, t.V, T, 0, U0, error));
    const double e0 = arap_energy(L, t.V, U0);
    for (int iters : {1, 3}) {
      INFO("region " << (d == &region) << ", rounds " << iters);
      Eigen::MatrixXd U, Up;
      REQUIRE(laplacian_deform_solve(*d, t.V, T, iters, U, error));
      REQUIRE(laplacian_deform_solve(prev, t.V, T, iters, Up, error));
      const double e = arap_energy(L, t.V, U), ep = arap_energy(L, t.V, Up);
      INFO("energy plain " << e0 << ", now " << e << ", previous " << ep << "; max distance "
                           << (U - Up).rowwise().norm().maxCoeff() << " cm");
      CHECK((U - Up).rowwise().norm().maxCoeff() < 1e-8);
      CHECK(std::abs(e - ep) < 1e-9 * ep);
      CHECK(e < e0);
    }
  }
}
