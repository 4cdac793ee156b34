#include "geom/face/bilinear_model.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "base/file.h"
#include "base/rng.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

// A random I x E tensor of n coordinates with a low-rank part plus noise.
std::vector<float> random_tensor(long n, int I, int E, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> t(size_t(n) * I * E);
  for (auto& x : t) x = float(rng.normal());
  return t;
}

}  // namespace

TEST_CASE("full-rank HOSVD reproduces the tensor exactly", "[bilinear]") {
  const long n = 300;
  const int I = 7, E = 5;
  const auto data = random_tensor(n, I, E, 1);
  TensorView T{data.data(), n, I, E};
  BilinearModel m;
  hosvd_modes(T, I, E, m.mode_id, m.mode_ex, 2);
  CHECK((m.mode_id.transpose() * m.mode_id - Eigen::MatrixXd::Identity(I, I)).norm() < 1e-10);
  CHECK((m.mode_ex.transpose() * m.mode_ex - Eigen::MatrixXd::Identity(E, E)).norm() < 1e-10);
  m.core = bilinear_core(T, m.mode_id, m.mode_ex, 2);
  double worst = 0;
  for (int i = 0; i < I; ++i)
    for (int e = 0; e < E; ++e) {
      const Eigen::VectorXf rec = bilinear_eval(m, m.mode_id.row(i).transpose().cast<float>(),
                                                m.mode_ex.row(e).transpose().cast<float>());
      for (long k = 0; k < n; ++k) worst = std::max(worst, double(std::abs(rec(k) - T.slice(i, e)[k])));
    }
  CHECK(worst < 1e-4);
}

TEST_CASE("truncated HOSVD keeps the dominant subspace and the fit recovers codes", "[bilinear]") {
  // Tensor built exactly from a rank (3, 2) core: truncation to (3, 2) is exact.
  const long n = 200;
  const int I = 9, E = 6;
  Rng rng(5);
  Eigen::MatrixXd A(I, 3), B(E, 2);
  for (long k = 0; k < A.size(); ++k) A.data()[k] = rng.normal();
  for (long k = 0; k < B.size(); ++k) B.data()[k] = rng.normal();
  Eigen::MatrixXd C(n, 6);
  for (long k = 0; k < C.size(); ++k) C.data()[k] = rng.normal();
  std::vector<float> data(size_t(n) * I * E);
  for (int i = 0; i < I; ++i)
    for (int e = 0; e < E; ++e)
      for (long k = 0; k < n; ++k) {
        double s = 0;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 2; ++b) s += C(k, a + 3 * b) * A(i, a) * B(e, b);
        data[size_t((i * E + e) * n + k)] = float(s);
      }
  TensorView T{data.data(), n, I, E};
  BilinearModel m;
  hosvd_modes(T, 3, 2, m.mode_id, m.mode_ex, 1);
  m.core = bilinear_core(T, m.mode_id, m.mode_ex, 1);
  const Eigen::VectorXf u0 = m.mode_id.row(4).transpose().cast<float>();
  const Eigen::VectorXf v0 = m.mode_ex.row(2).transpose().cast<float>();
  const Eigen::VectorXf target = bilinear_eval(m, u0, v0);
  for (long k = 0; k < n; ++k) CHECK(std::abs(target(k) - T.slice(4, 2)[k]) < 1e-3);
  Eigen::VectorXf u = Eigen::VectorXf::Constant(3, 0.3f), v = Eigen::VectorXf::Constant(2, 0.5f);
  bilinear_fit(m, target, Eigen::VectorXi(), 30, 0.0, u, v);
  CHECK((bilinear_eval(m, u, v) - target).norm() < 1e-3 * target.norm());
}

TEST_CASE("mode matrices round-trip exactly through the text file", "[bilinear]") {
  Rng rng(3);
  Eigen::MatrixXd U(11, 4), W(6, 3);
  for (long k = 0; k < U.size(); ++k) U.data()[k] = rng.normal() * 1e-3;
  for (long k = 0; k < W.size(); ++k) W.data()[k] = rng.normal();
  const std::string path = test_temp_dir("modes") + "/modes.txt";
  std::string error;
  REQUIRE(write_modes(path, U, W, "test\nsecond line", error));
  Eigen::MatrixXd U2, W2;
  REQUIRE(read_modes(path, U2, W2, error));
  CHECK(U2 == U);
  CHECK(W2 == W);
  std::string bytes;
  REQUIRE(read_whole_file(path, bytes, error));
  REQUIRE(write_file_atomically(path, bytes.substr(0, bytes.size() / 2), error));
  CHECK_FALSE(read_modes(path, U2, W2, error));
  CHECK(error.find("truncated") != std::string::npos);
}

TEST_CASE("bilinear model file refuses corruption and truncation", "[bilinear]") {
  BilinearModel m;
  m.mode_id = Eigen::MatrixXd::Identity(4, 2);
  m.mode_ex = Eigen::MatrixXd::Identity(3, 2);
  m.core = Eigen::MatrixXf::Random(30, 4);
  const std::string path = test_temp_dir("bilin") + "/m.bin";
  std::string error, bytes;
  REQUIRE(write_bilinear(path, m, error));
  BilinearModel r;
  REQUIRE(read_bilinear(path, r, error));
  CHECK(r.core == m.core);
  REQUIRE(read_whole_file(path, bytes, error));
  std::string bad = bytes;
  bad[bad.size() / 2] ^= 0x40;
  REQUIRE(write_file_atomically(path, bad, error));
  CHECK_FALSE(read_bilinear(path, r, error));
  CHECK(error.find("checksum") != std::string::npos);
  REQUIRE(write_file_atomically(path, bytes.substr(0, bytes.size() - 9), error));
  CHECK_FALSE(read_bilinear(path, r, error));
  CHECK(error.find("truncated") != std::string::npos);
  REQUIRE(write_file_atomically(path, "S2FXXXXX" + bytes.substr(8), error));
  CHECK_FALSE(read_bilinear(path, r, error));
  CHECK(error.find("magic") != std::string::npos);
}
