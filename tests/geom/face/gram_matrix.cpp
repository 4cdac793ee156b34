#include "geom/face/gram_matrix.h"

#include <catch2/catch.hpp>
#include <cstring>

#include "base/rng.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

// rows x k in a column-major buffer of leading dimension lda (rows + 3, so
// no kernel may assume packed columns), entries of mixed sign and scale.
std::vector<float> random_columns(long rows, int k, long lda, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> a(size_t(lda * k), 1e30f);  // the gaps must never be read
  for (int j = 0; j < k; ++j)
    for (long r = 0; r < rows; ++r) a[size_t(j * lda + r)] = float(rng.normal() * std::pow(2.0, int(j % 7) - 3));
  return a;
}

}  // namespace

TEST_CASE("gram_matrix: A'A, both triangles, within float rounding of the exact sum", "[gram_matrix]") {
  for (long rows : {0L, 1L, 15L, 16L, 17L, 100L, 533L})
    for (int k : {1, 3, 8, 9, 159}) {
      const long lda = rows + 3;
      const std::vector<float> buf = random_columns(rows, k, lda, uint64_t(rows * 1000 + k));
      const Eigen::Map<const Eigen::MatrixXf, 0, Eigen::OuterStride<>> A(buf.data(), rows, k, Eigen::OuterStride<>(lda));
      const Eigen::MatrixXf G = gram_matrix(A);
      const Eigen::MatrixXd exact = A.cast<double>().transpose() * A.cast<double>();
      INFO("rows " << rows << " k " << k);
      REQUIRE(G.rows() == k);
      REQUIRE(G.cols() == k);
      CHECK(G == G.transpose());
      // Each entry's error is bounded by its terms' magnitude times the
      // rounding of a 16-lane sum (rows / 16 + 4 additions).
      const Eigen::MatrixXd bound =
          (A.cast<double>().cwiseAbs().transpose() * A.cast<double>().cwiseAbs()) * (double(rows) / 16 + 5) * 6e-8;
      CHECK(((G.cast<double>() - exact).cwiseAbs().array() <= bound.array() + 1e-30).all());
      if (rows == 0) CHECK(G.isZero(0));
    }
}

TEST_CASE("gram_matrix: every SIMD level's kernel gives the scalar reference's bits", "[gram_matrix]") {
  const GramKernel ref = gram_matrix_kernel(SimdLevel::scalar);
  REQUIRE(ref != nullptr);
  int checked = 0;
  for (SimdLevel l : {SimdLevel::avx2, SimdLevel::avx512, SimdLevel::neon}) {
    const GramKernel kernel = gram_matrix_kernel(l);
    if (!kernel) continue;
    ++checked;
    for (long rows : {1L, 7L, 15L, 16L, 17L, 31L, 100L, 533L})
      for (int k : {1, 2, 5, 8, 9, 17, 159}) {
        const long lda = rows + 3;
        const std::vector<float> buf = random_columns(rows, k, lda, uint64_t(rows * 7 + k));
        // The upper triangle is the caller's: marked, and it must stay so.
        std::vector<float> a(size_t(k * k), -7.0f), b = a;
        ref(buf.data(), lda, rows, k, a.data());
        kernel(buf.data(), lda, rows, k, b.data());
        INFO(simd_level_name(l) << " rows " << rows << " k " << k);
        REQUIRE(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
        for (int j = 1; j < k; ++j) CHECK(b[size_t(j * k)] == -7.0f);  // row 0 above the diagonal
      }
  }
  WARN(checked << " SIMD kernel(s) checked against the scalar Gram matrix");
}

TEST_CASE("gram_matrix: the level in use has a kernel and is the process's own when it can be", "[gram_matrix]") {
  const SimdLevel l = gram_matrix_level();
  CHECK(gram_matrix_kernel(l) != nullptr);
  if (gram_matrix_kernel(simd_level())) CHECK(l == simd_level());
}
