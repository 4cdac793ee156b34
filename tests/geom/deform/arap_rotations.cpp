#include "geom/deform/arap_rotations.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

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
