#include "geom/deform/arap_rotations.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "geom/deform/arap_polar.h"
#include "geom/deform/arap_rows.h"
#include "geom/mesh/cotmatrix.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

TEST_CASE("arap rotations: the iterative polar factor matches the SVD one", "[arap]") {
  // ARAP's covariances: a rotation times a stretch (positive definite), here
  // up to 60 degrees from the identity start and 40% anisotropic.
  srand(7);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
    const double angle = 1.05 * (k + 1) / 200.0;
    const Eigen::Matrix3d Q = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    const Eigen::Matrix3d G = 0.2 * Eigen::Matrix3d::Random();
    const Eigen::Matrix3d M = Q * (Eigen::Matrix3d::Identity() + 0.5 * (G + G.transpose()));
    const Eigen::Matrix3d R = closest_rotation(M);
    CHECK((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(R.determinant() == Approx(1));
    const Eigen::Matrix3d Ri = closest_rotation_fast(M);
    CHECK((Ri - R).norm() < 1e-9);
  }
  // Rank 2 (a flat one-ring) and reflections still give the proper rotation.
  const Eigen::Matrix3d flat = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                               Eigen::Vector3d(1.5, 0.7, 0).asDiagonal();
  CHECK((closest_rotation_fast(flat) - closest_rotation(flat)).norm() < 1e-9);
  const Eigen::Matrix3d Mflip = Eigen::Vector3d(1, 1, -1).asDiagonal();
  CHECK(closest_rotation(Mflip).determinant() == Approx(1));
  CHECK(closest_rotation_fast(Mflip).determinant() == Approx(1));
}

TEST_CASE("arap rotations: a rigidly rotated mesh gives that rotation everywhere", "[arap]") {
  const IctModel& m = test_ict_model();
  const Eigen::MatrixXd V =
      ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
  const Eigen::MatrixXi F = ict_template_faces(m);
  const Eigen::Matrix3d Rm = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::MatrixXd X = (V * Rm.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3);
  std::vector<int> all;
  for (int v = 0; v < V.rows(); v += 7) all.push_back(v);
  std::vector<Eigen::Matrix3d> R(size_t(V.rows()), Eigen::Matrix3d::Identity());
  arap_rotations(cotmatrix(V, F), V, X, all, R);
  double worst = 0;
  for (int v : all) worst = std::max(worst, (R[size_t(v)] - Rm).norm());
  CHECK(worst < 1e-9);
}

TEST_CASE("arap rotations: the lane-wise fit and its gathers match the per-vertex ones", "[arap]") {
  const IctModel& m = test_ict_model();
  const Eigen::MatrixXd V =
      ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
  const Eigen::SparseMatrix<double> L = cotmatrix(V, ict_template_faces(m));
  // A smooth non-rigid deformation: a twist about y and a bend.
  Eigen::MatrixXd X = V;
  for (int v = 0; v < V.rows(); ++v) {
    const double a = 0.05 * V(v, 1), c = std::cos(a), s = std::sin(a);
    X(v, 0) = c * V(v, 0) + s * V(v, 2);
    X(v, 2) = -s * V(v, 0) + c * V(v, 2) + 0.01 * V(v, 0) * V(v, 0);
  }
  using RowMat3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const RowMat3 P3 = V, X3 = X;
  const int n = int(V.rows());
  std::vector<int> all(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) all[size_t(v)] = v;
  std::vector<double> R9(9 * size_t(n));
  arap_rotations(L, P3.data(), X3.data(), all.data(), n, R9.data());
  std::vector<Eigen::Matrix3d> Rp(static_cast<size_t>(n));
  arap_rotations_per_vertex(L, P3.data(), X3.data(), all.data(), n, Rp);
  double worst = 0, orth = 0;
  for (int v = 0; v < n; ++v) {
    const Eigen::Map<const Eigen::Matrix3d> R(R9.data() + 9 * size_t(v));
    worst = std::max(worst, (R - Rp[size_t(v)]).norm());
    orth = std::max(orth, (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() +
                              std::abs(R.determinant() - 1));
  }
  INFO("worst distance to the per-vertex fit " << worst << ", orthonormality " << orth);
  CHECK(worst < 1e-8);
  CHECK(orth < 1e-13);

  // The gathers' SIMD build against the portable one, over every vertex.
  double worst_cov = 0, worst_row = 0;
  for (int v0 = 0; v0 < n; v0 += kArapPolarLanes) {
    const int count = std::min(kArapPolarLanes, n - v0);
    double M0[9 * kArapPolarLanes], M1[9 * kArapPolarLanes];
    arap_covariance_lanes(L, P3.data(), X3.data(), all.data() + v0, count, M0, true);
    arap_covariance_lanes(L, P3.data(), X3.data(), all.data() + v0, count, M1);
    for (int k = 0; k < 9 * kArapPolarLanes; ++k)
      worst_cov = std::max(worst_cov, std::abs(M0[k] - M1[k]) / (1 + std::abs(M0[k])));
  }
  std::vector<double> r0(3 * size_t(n)), ra(3 * size_t(n)), rb(3 * size_t(n));
  for (size_t k = 0; k < r0.size(); ++k) r0[k] = 1e-3 * double(k % 17);
  arap_rotated_rows(L, all.data(), 0, n, P3.data(), R9.data(), r0.data(), ra.data(), true);
  arap_rotated_rows(L, all.data(), 0, n, P3.data(), R9.data(), r0.data(), rb.data());
  for (size_t k = 0; k < ra.size(); ++k) worst_row = std::max(worst_row, std::abs(ra[k] - rb[k]));
  INFO("covariances " << worst_cov << " relative, rows " << worst_row << " (SIMD " << arap_rows_simd() << ")");
  CHECK(worst_cov < 1e-13);
  CHECK(worst_row < 1e-12);
}
