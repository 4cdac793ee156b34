// nn/train/gemm: every transpose combination and odd sizes against a double
// reference, for every micro-kernel this CPU has.
#include <catch2/catch.hpp>

#include "nn/train/gemm.h"
#include "nn/nn_test_util.h"

using namespace s2f;
using namespace s2f::nn;

TEST_CASE("sgemm matches the reference for every transpose and odd sizes", "[train]") {
  const int sizes[][3] = {{1, 1, 1}, {7, 5, 3}, {13, 33, 17}, {6, 16, 1}, {97, 45, 300}, {5, 2100, 11}};
  for (train::GemmIsa isa : {train::GemmIsa::scalar, train::GemmIsa::avx2, train::GemmIsa::neon}) {
    if (!train::gemm_isa_available(isa)) continue;
    for (auto& s : sizes)
      for (int ta = 0; ta < 2; ++ta)
        for (int tb = 0; tb < 2; ++tb) {
          const int M = s[0], N = s[1], K = s[2];
          const int lda = (ta ? M : K) + 3, ldb = (tb ? K : N) + 1, ldc = N + 2;
          auto A = test::random_vec(size_t(ta ? K : M) * lda, 1);
          auto B = test::random_vec(size_t(tb ? N : K) * ldb, 2);
          auto C = test::random_vec(size_t(M) * ldc, 3);
          std::vector<float> ref(C.size());
          const float alpha = 0.75f, beta = 0.5f;
          for (int i = 0; i < M; ++i)
            for (int j = 0; j < N; ++j) {
              double acc = 0;
              for (int k = 0; k < K; ++k)
                acc += double(ta ? A[size_t(k) * lda + i] : A[size_t(i) * lda + k]) *
                       (tb ? B[size_t(j) * ldb + k] : B[size_t(k) * ldb + j]);
              ref[size_t(i) * ldc + j] = float(alpha * acc + beta * C[size_t(i) * ldc + j]);
            }
          for (int i = 0; i < M; ++i)  // padding columns must stay untouched
            for (int j = N; j < ldc; ++j) ref[size_t(i) * ldc + j] = C[size_t(i) * ldc + j];
          train::sgemm_isa(isa, ta, tb, M, N, K, alpha, A.data(), lda, B.data(), ldb, beta, C.data(), ldc);
          INFO(train::gemm_isa_name(isa) << " ta " << ta << " tb " << tb << " " << M << "x" << N << "x" << K);
          CHECK(test::nmse(C.data(), ref.data(), C.size()) < 1e-12);
        }
  }
}

TEST_CASE("sgemm with beta 0 ignores what C held (NaN included)", "[train]") {
  std::vector<float> A = {1, 2, 3, 4}, B = {1, 0, 0, 1}, C(4, std::numeric_limits<float>::quiet_NaN());
  train::sgemm(false, false, 2, 2, 2, 1.0f, A.data(), 2, B.data(), 2, 0.0f, C.data(), 2);
  CHECK(C == A);
}
