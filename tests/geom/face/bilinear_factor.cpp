#include "geom/face/bilinear_factor.h"

#include <catch2/catch.hpp>

#include "base/file.h"
#include "base/rng.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

// An n by r_id*r_ex core of rank `rank` (a product of two random matrices).
Eigen::MatrixXf low_rank_core(long n, int k, int rank, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXf A(n, rank), B(rank, k);
  for (long i = 0; i < A.size(); ++i) A.data()[i] = float(rng.normal());
  for (long i = 0; i < B.size(); ++i) B.data()[i] = float(rng.normal());
  return A * B;
}

BilinearModel model_of(const Eigen::MatrixXf& core, int r_id, int r_ex) {
  BilinearModel m;
  m.mode_id = Eigen::MatrixXd::Identity(r_id, r_id);
  m.mode_ex = Eigen::MatrixXd::Identity(r_ex, r_ex);
  m.core = core;
  return m;
}

}  // namespace

TEST_CASE("a factor of the core's rank reproduces its faces", "[bilinear_factor]") {
  const int r_id = 6, r_ex = 4;
  const Eigen::MatrixXf core = low_rank_core(3000, r_id * r_ex, 9, 3);
  const BilinearModel m = model_of(core, r_id, r_ex);
  BilinearFactor f;
  bilinear_factor(core, r_id, 9, f, 2);
  REQUIRE(f.rank() == 9);
  REQUIRE(f.n() == 3000);
  double mean = 0, max = 0;
  bilinear_factor_error(m, f, 24, mean, max);
  CHECK(max < 1e-3 * core.cwiseAbs().maxCoeff());
  // One rank too few loses a direction the faces use.
  BilinearFactor g;
  bilinear_factor(core, r_id, 8, g, 2);
  double mean8 = 0, max8 = 0;
  bilinear_factor_error(m, g, 24, mean8, max8);
  CHECK(mean8 > 100 * mean);
}

TEST_CASE("the factor and its faces do not depend on the thread count", "[bilinear_factor]") {
  const Eigen::MatrixXf core = low_rank_core(5000, 20, 20, 5);  // several Gram blocks and eval tiles
  BilinearFactor a, b;
  bilinear_factor(core, 5, 7, a, 1);
  bilinear_factor(core, 5, 7, b, 2);
  CHECK(a.basis == b.basis);
  CHECK(a.coeffs == b.coeffs);
  const Eigen::VectorXf u = Eigen::VectorXf::LinSpaced(5, -1, 1), v = Eigen::VectorXf::LinSpaced(4, 0.5, 2);
  const Eigen::VectorXf z = bilinear_factor_code(a, u, v);
  const Eigen::VectorXf y1 = bilinear_factor_eval(a, z, 1), y2 = bilinear_factor_eval(a, z, 2);
  CHECK(y1 == y2);
  // And B z is the plain product.
  CHECK((y1 - a.basis * z).cwiseAbs().maxCoeff() < 1e-3f);
}

TEST_CASE("factor files round-trip and refuse damage", "[bilinear_factor]") {
  BilinearFactor f;
  bilinear_factor(low_rank_core(100, 12, 5, 7), 3, 4, f, 1);
  const std::string dir = test_temp_dir("bilinear_factor");
  const std::string path = dir + "/face_factor.bin";
  std::string error;
  REQUIRE(write_bilinear_factor(path, f, error));
  BilinearFactor g;
  REQUIRE(read_bilinear_factor(path, g, error));
  CHECK(g.basis == f.basis);
  CHECK(g.coeffs == f.coeffs);
  CHECK(g.r_id == 3);
  std::string bytes;
  REQUIRE(read_whole_file(path, bytes, error));
  REQUIRE(write_file_atomically(path, bytes.substr(0, bytes.size() - 9), error));
  CHECK_FALSE(read_bilinear_factor(path, g, error));
  CHECK(error.find("truncated") != std::string::npos);
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  REQUIRE(write_file_atomically(path, flipped, error));
  CHECK_FALSE(read_bilinear_factor(path, g, error));
  CHECK(error.find("checksum") != std::string::npos);
  CHECK(g.basis == f.basis);  // a refused file leaves the output alone
}
