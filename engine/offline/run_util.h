// Small helpers the long-running engine jobs (training, data, evaluation) share.
#pragma once
#include <string>
#include <vector>

#include "base/file.h"
#include "base/thread_pool.h"

namespace s2f::engine {

// Seconds as h:mm:ss for progress lines ("?" when unknown or absurd).
std::string format_hms(double seconds);

// The q-quantile of v (0 <= q <= 1) by nearest rank: the entry at
// round(q * (n - 1)) of v sorted; 0 when v is empty.
double percentile(std::vector<double> v, double q);

// Column-major X (rows x cols) = op(A) * op(B) through the trainer's SIMD
// sgemm, the output's rows split across threads. A: rows x inner (ta: stored
// inner x rows), B: inner x cols (tb: stored cols x inner).
void gemm_colmajor(bool ta, bool tb, int rows, int cols, int inner, const float* A, int lda, const float* B,
                   int ldb, float* X, int threads);

}  // namespace s2f::engine
