#include "geom/face/gram_matrix.h"

namespace s2f::geom {

#if defined(__x86_64__) && defined(__GNUC__)
void gram_avx2(const float* A, long lda, long rows, int k, float* G);    // _avx2.cpp
void gram_avx512(const float* A, long lda, long rows, int k, float* G);  // _avx512.cpp
#elif defined(__aarch64__)
void gram_neon(const float* A, long lda, long rows, int k, float* G);  // _neon.cpp
#endif

namespace {

// The lanes pairwise, as every kernel reduces them.
float reduce_lanes(float* s) {
  for (int half = kGramLanes / 2; half >= 1; half /= 2)
    for (int l = 0; l < half; ++l) s[l] = s[l] + s[l + half];
  return s[0];
}

void gram_scalar(const float* A, long lda, long rows, int k, float* G) {
  for (int i = 0; i < k; ++i)
    for (int j = 0; j <= i; ++j) {
      const float *a = A + long(i) * lda, *b = A + long(j) * lda;
      float s[kGramLanes] = {};
      for (long r0 = 0; r0 < rows; r0 += kGramLanes)
        for (int l = 0; l < kGramLanes; ++l) {
          const long r = r0 + l;
          const float x = r < rows ? a[r] : 0.0f, y = r < rows ? b[r] : 0.0f;
          s[l] = s[l] + x * y;
        }
      G[i + long(j) * k] = reduce_lanes(s);
    }
}

}  // namespace

GramKernel gram_matrix_kernel(SimdLevel level) {
  if (level == SimdLevel::scalar) return gram_scalar;
  if (!cpu_supports(level)) return nullptr;
#if defined(__x86_64__) && defined(__GNUC__)
  if (level == SimdLevel::avx512) return gram_avx512;
  if (level == SimdLevel::avx2) return gram_avx2;
#elif defined(__aarch64__)
  if (level == SimdLevel::neon) return gram_neon;
#endif
  return nullptr;
}

// The one dispatch point.
SimdLevel gram_matrix_level() {
  const SimdLevel l = simd_level();
  return gram_matrix_kernel(l) ? l : SimdLevel::scalar;
}

Eigen::MatrixXf gram_matrix(const Eigen::Ref<const Eigen::MatrixXf>& A) {
  const int k = int(A.cols());
  Eigen::MatrixXf G(k, k);
  if (k == 0) return G;
  gram_matrix_kernel(gram_matrix_level())(A.data(), A.outerStride(), A.rows(), k, G.data());
  G.triangularView<Eigen::StrictlyUpper>() = G.transpose();
  return G;
}

}  // namespace s2f::geom
