#include "geom/face/bilinear_factor_half.h"

#include <catch2/catch.hpp>
#include <cstring>

#include "base/half.h"
#include "base/rng.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

// A factor with n rows (not a multiple of the tile, to reach the padding) and
// columns of decreasing scale, like a singular basis times its values.
BilinearFactor random_factor(long n, int rank, uint64_t seed) {
  Rng rng(seed);
  BilinearFactor f;
  f.r_id = 1;
  f.basis.resize(n, rank);
  for (int k = 0; k < rank; ++k)
    for (long i = 0; i < n; ++i) f.basis(i, k) = float(rng.normal() * 10.0 / (1 + k));
  f.coeffs = Eigen::MatrixXf::Identity(rank, rank);
  return f;
}

Eigen::VectorXf random_code(int rank, uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXf z(rank);
  for (int k = 0; k < rank; ++k) z(k) = float(rng.normal());
  return z;
}

bool same_bits(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(float) * size_t(a.size())) == 0;
}

}  // namespace

TEST_CASE("the half basis holds each entry rounded to the nearest half", "[bilinear_factor_half]") {
  const BilinearFactor f = random_factor(200, 7, 1);
  BilinearFactorHalf h;
  bilinear_factor_half(f, h, 0);
  REQUIRE(h.n == 200);
  REQUIRE(h.rank == 7);
  REQUIRE(h.tiles() == 4);
  REQUIRE(h.basis.size() == size_t(4 * kHalfTile * 7));
  for (long i = 0; i < 200; i += 13)
    for (int k = 0; k < 7; ++k) {
      const uint16_t v = h.basis[size_t((i / kHalfTile) * kHalfTile * 7 + k * kHalfTile + i % kHalfTile)];
      CHECK(v == f16_from_f32(f.basis(i, k)));
    }
  // The last tile's padding rows are zero.
  for (int k = 0; k < 7; ++k) CHECK(h.basis[size_t(3 * kHalfTile * 7 + k * kHalfTile + 63)] == 0);
}

TEST_CASE("a split column is stored as its rounded value and its rounding error", "[bilinear_factor_half]") {
  const BilinearFactor f = random_factor(100, 5, 8);
  BilinearFactorHalf h;
  bilinear_factor_half(f, h, 2);
  REQUIRE(h.split == 2);
  REQUIRE(h.columns() == 7);
  // Columns 0..3 hold the pairs of B's columns 0 and 1, then B's columns 2..4.
  const long cols = h.columns();
  for (long i : {0L, 37L, 99L}) {
    const uint16_t* block = h.basis.data() + (i / kHalfTile) * kHalfTile * cols;
    const long r = i % kHalfTile;
    for (int k = 0; k < 2; ++k) {
      const float hi = f16_to_f32(block[2 * k * kHalfTile + r]), lo = f16_to_f32(block[(2 * k + 1) * kHalfTile + r]);
      CHECK(block[2 * k * kHalfTile + r] == f16_from_f32(f.basis(i, k)));
      CHECK(std::abs(hi + lo - f.basis(i, k)) <= std::abs(f.basis(i, k)) * (1.0f / (1 << 20)));
    }
    for (int k = 2; k < 5; ++k) CHECK(block[(k + 2) * kHalfTile + r] == f16_from_f32(f.basis(i, k)));
  }
  // The pairs make those columns exact to about 22 bits: a face of them alone
  // is far nearer the float one than with single halves.
  Eigen::VectorXf z = Eigen::VectorXf::Zero(5);
  z(0) = 1.3f;
  z(1) = -0.7f;
  BilinearFactorHalf single;
  bilinear_factor_half(f, single, 0);
  const Eigen::VectorXf exact = bilinear_factor_eval(f, z);
  const float err_split = (bilinear_factor_half_eval(h, z) - exact).cwiseAbs().maxCoeff();
  const float err_single = (bilinear_factor_half_eval(single, z) - exact).cwiseAbs().maxCoeff();
  CHECK(err_split < err_single / 50);
}

TEST_CASE("the half basis's faces are within half precision of the float basis's", "[bilinear_factor_half]") {
  const BilinearFactor f = random_factor(1000, 128, 2);
  BilinearFactorHalf h;
  bilinear_factor_half(f, h, 0);
  const Eigen::VectorXf z = random_code(128, 3);
  const Eigen::VectorXf exact = bilinear_factor_eval(f, z);
  const Eigen::VectorXf fast = bilinear_factor_half_eval(h, z);
  REQUIRE(fast.size() == 1000);
  // Each product is off by at most 2^-11 of itself (half's rounding), so a
  // row by at most 2^-11 times the sum of |B_ik z_k| (plus float sums' noise).
  const Eigen::VectorXf bound = (f.basis.cwiseAbs() * z.cwiseAbs()) * (1.0f / 2048) * 1.01f;
  for (long i = 0; i < 1000; ++i) REQUIRE(std::abs(fast(i) - exact(i)) <= bound(i) + 1e-4f);
  // And not exact: the half path is really in use.
  CHECK((fast - exact).cwiseAbs().maxCoeff() > 0);
}

TEST_CASE("every SIMD level's half tile gives the scalar reference's bits", "[bilinear_factor_half]") {
  const BilinearFactor f = random_factor(3 * kHalfTile, 128, 4);
  BilinearFactorHalf h;
  bilinear_factor_half(f, h);
  const Eigen::VectorXf z = random_code(128, 5);
  const HalfTileKernel ref = bilinear_factor_half_tile(SimdLevel::scalar);
  REQUIRE(ref != nullptr);
  int checked = 0;
  for (SimdLevel l : {SimdLevel::avx2, SimdLevel::avx512, SimdLevel::neon}) {
    const HalfTileKernel k = bilinear_factor_half_tile(l);
    if (!k) continue;
    ++checked;
    for (int r : {1, 5, 128}) {
      for (long t = 0; t < h.tiles(); ++t) {
        float a[kHalfTile], b[kHalfTile];
        const uint16_t* block = h.basis.data() + t * kHalfTile * h.columns();
        ref(block, z.data(), r, a);
        k(block, z.data(), r, b);
        INFO(simd_level_name(l) << " r " << r << " tile " << t);
        REQUIRE(std::memcmp(a, b, sizeof a) == 0);
      }
    }
  }
  WARN(checked << " SIMD kernel(s) checked against the scalar tile");
}

TEST_CASE("the half face is the same for any thread count", "[bilinear_factor_half]") {
  const BilinearFactor f = random_factor(33 * kHalfTile + 17, 40, 6);
  BilinearFactorHalf h;
  bilinear_factor_half(f, h);
  const Eigen::VectorXf z = random_code(40, 7);
  const Eigen::VectorXf one = bilinear_factor_half_eval(h, z, 1);
  for (int t : {2, 3, 5}) REQUIRE(same_bits(one, bilinear_factor_half_eval(h, z, t)));
}
