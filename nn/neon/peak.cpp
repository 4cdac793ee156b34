// NEON FMA peak loop: 12 independent accumulators hide the FMA latency
// (4 cycles on the common cores, 2 or more FMA pipes).
#include <arm_neon.h>

#include "nn/peak.h"

namespace s2f::nn::neon {

double fma_loop(long iters) {
  float32x4_t a[12];
  for (int j = 0; j < 12; ++j) a[j] = vdupq_n_f32(float(j) * 1e-3f);
  const float32x4_t m = vdupq_n_f32(0.999999f), c = vdupq_n_f32(1e-7f);
  for (long i = 0; i < iters; ++i)
    for (int j = 0; j < 12; ++j) a[j] = vfmaq_f32(c, a[j], m);
  float32x4_t s = a[0];
  for (int j = 1; j < 12; ++j) s = vaddq_f32(s, a[j]);
  return vgetq_lane_f32(s, 0);
}

}  // namespace s2f::nn::neon
