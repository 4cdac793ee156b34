#include "geom/deform/arap_polar.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <cstring>
#include <random>

#include "base/cpu_features.h"
#include "geom/deform/arap_rotations.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

constexpr int kL = kArapPolarLanes;

void put(double* M, int l, const Eigen::Matrix3d& A) {
  for (int e = 0; e < 9; ++e) M[e * kL + l] = A(e / 3, e % 3);
}

Eigen::Matrix3d get(const double* M, int l) {
  Eigen::Matrix3d A;
  for (int e = 0; e < 9; ++e) A(e / 3, e % 3) = M[e * kL + l];
  return A;
}

// U diag(s) V^T with U, V proper rotations: det = s0 s1 s2.
Eigen::Matrix3d with_singular_values(std::mt19937& rng, const Eigen::Vector3d& s) {
  std::normal_distribution<double> n;
  auto rotation = [&] {
    const Eigen::Vector3d axis(n(rng), n(rng), n(rng));
    return Eigen::AngleAxisd(3.0 * n(rng), axis.normalized()).toRotationMatrix();
  };
  return rotation() * s.asDiagonal() * rotation().transpose();
}

std::vector<SimdLevel> supported_levels() {
  std::vector<SimdLevel> out;
  for (SimdLevel l : {SimdLevel::avx2, SimdLevel::avx512, SimdLevel::neon})
    if (cpu_supports(l)) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("arap polar: every build gives the scalar reference's bits, the SVD's rotation", "[arap]") {
  // Well- to ill-conditioned (condition 1 to 1e7), scales 1e-6 to 1e6: the
  // covariances of smooth, flat-ish and tiny or huge one-rings.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0, worst_orth = 0;
  int flagged = 0;
  for (int block = 0; block < 200; ++block) {
    double M[9 * kL], R0[9 * kL];
    for (int l = 0; l < kL; ++l) {
      const double c = std::pow(10.0, -7.0 * u(rng)), scale = std::pow(10.0, 12.0 * u(rng) - 6.0);
      put(M, l, scale * with_singular_values(rng, Eigen::Vector3d(1, 0.2 + 0.8 * u(rng), c)));
    }
    const uint32_t bad0 = arap_polar_lanes(M, R0, SimdLevel::scalar);
    for (SimdLevel level : supported_levels()) {
      INFO("level " << simd_level_name(level));
      double R[9 * kL];
      CHECK(arap_polar_lanes(M, R, level) == bad0);
      CHECK(std::memcmp(R, R0, sizeof R) == 0);
    }
    for (int l = 0; l < kL; ++l) {
      if (bad0 >> l & 1u) {
        ++flagged;
        continue;
      }
      const Eigen::Matrix3d R = get(R0, l);
      worst = std::max(worst, (R - closest_rotation(get(M, l))).norm());
      worst_orth = std::max(worst_orth, (R * R.transpose() - Eigen::Matrix3d::Identity()).norm());
      worst_orth = std::max(worst_orth, std::abs(R.determinant() - 1));
    }
  }
  INFO("worst distance to the SVD rotation " << worst << ", orthonormality " << worst_orth);
  CHECK(flagged == 0);
  CHECK(worst < 1e-9);
  CHECK(worst_orth < 1e-13);
}

TEST_CASE("arap polar: degenerate lanes are flagged and fitted by the scalar path", "[arap]") {
  std::mt19937 rng(5);
  double M[9 * kL], R[9 * kL];
  const Eigen::Matrix3d good = with_singular_values(rng, Eigen::Vector3d(1, 0.8, 0.5));
  for (int l = 0; l < kL; ++l) put(M, l, good);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix3d reflection = with_singular_values(rng, Eigen::Vector3d(1, 0.7, 0.3));
  reflection.col(0) = -reflection.col(0);
  const Eigen::Matrix3d cases[] = {
      with_singular_values(rng, Eigen::Vector3d(1.5, 0.7, 0)),      // rank 2: a flat one-ring
      with_singular_values(rng, Eigen::Vector3d(1.0, 0.9, 1e-12)),  // rank 2 within rounding
      with_singular_values(rng, Eigen::Vector3d(2.0, 0, 0)),        // rank 1: an edge
      Eigen::Matrix3d::Zero(),                                      // no neighbours / collapsed
      reflection,                                                   // det < 0: an inverted ring
      Eigen::Matrix3d::Constant(nan),
  };
  const int n = int(sizeof cases / sizeof cases[0]);
  for (int c = 0; c < n; ++c) put(M, 2 * c + 1, cases[c]);
  const uint32_t bad = arap_polar_lanes(M, R);
  uint32_t expected = 0;
  for (int c = 0; c < n; ++c) expected |= 1u << (2 * c + 1);
  CHECK(bad == expected);
  for (int l = 0; l < kL; ++l) {
    INFO("lane " << l);
    if (bad >> l & 1u) CHECK(get(R, l) == Eigen::Matrix3d::Identity());
    else CHECK((get(R, l) - closest_rotation(good)).norm() < 1e-12);
  }
  // closest_rotation_lanes fills them in: proper rotations, the SVD's where it
  // is unique (rank >= 2), and as good as the SVD's for rank 1 and 0. (NaN
  // never reaches it: laplacian_deform_solve refuses non-finite meshes.)
  put(M, 2 * (n - 1) + 1, good);
  closest_rotation_lanes(M, R);
  for (int c = 0; c < n - 1; ++c) {
    INFO("case " << c);
    const Eigen::Matrix3d Q = get(R, 2 * c + 1), Qs = closest_rotation(cases[c]);
    CHECK((Q * Q.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(Q.determinant() == Approx(1).margin(1e-12));
    if (c == 0 || c == 1 || c == 4) CHECK((Q - Qs).norm() < 1e-9);
    CHECK((Q.transpose() * cases[c]).trace() == Approx((Qs.transpose() * cases[c]).trace()).margin(1e-12));
  }
  for (int l = 0; l < kL; l += 2) CHECK((get(R, l) - closest_rotation(good)).norm() < 1e-12);
}
