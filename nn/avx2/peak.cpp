// avx2 FMA peak loop: 12 independent accumulators hide the FMA latency.
#include <immintrin.h>

#include "nn/peak.h"

namespace s2f::nn::avx2 {

double fma_loop(long iters) {
  __m256 a[12];
  for (int j = 0; j < 12; ++j) a[j] = _mm256_set1_ps(float(j) * 1e-3f);
  const __m256 m = _mm256_set1_ps(0.999999f), c = _mm256_set1_ps(1e-7f);
  for (long i = 0; i < iters; ++i)
    for (int j = 0; j < 12; ++j) a[j] = _mm256_fmadd_ps(a[j], m, c);
  __m256 s = a[0];
  for (int j = 1; j < 12; ++j) s = _mm256_add_ps(s, a[j]);
  float out[sizeof(__m256) / 4];
  _mm256_storeu_ps(out, s);
  return out[0];
}

}  // namespace s2f::nn::avx2
