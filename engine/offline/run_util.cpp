#include "engine/offline/run_util.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "nn/train/gemm.h"

namespace s2f::engine {

std::string format_hms(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  char b[32];
  const long t = long(s + 0.5);
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return b;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[size_t(std::min<double>(double(v.size() - 1), std::floor(q * double(v.size() - 1) + 0.5)))];
}

void gemm_colmajor(bool ta, bool tb, int rows, int cols, int inner, const float* A, int lda, const float* B,
                   int ldb, float* X, int threads) {
  // Column-major X = op(A) op(B)  <=>  row-major X' (cols x rows) = op(B)' op(A)'.
  const int parts = std::max(1, threads);
  run_threads(parts, [=](int p) {
    const int r0 = int(int64_t(rows) * p / parts), r1 = int(int64_t(rows) * (p + 1) / parts);
    if (r1 <= r0) return;
    const float* a = ta ? A + size_t(r0) * lda : A + r0;
    nn::train::sgemm(tb, ta, cols, r1 - r0, inner, 1.0f, B, ldb, a, lda, 0.0f, X + r0, rows);
  });
}

}  // namespace s2f::engine
