// NEON micro-kernel: the 6 x 16 tile as 24 float32x4_t accumulators (of 32 v
// registers), each a row's value broadcast by lane into a fused multiply-add.
#include "nn/train/gemm.h"

#if defined(__aarch64__)
#include <arm_neon.h>

namespace s2f::nn::train::detail {

void gemm_micro_neon(int K, const float* a, const float* b, float* acc) {
  static_assert(kMR == 6 && kNR == 16, "kernel is written for 6 x 16");
  float32x4_t c[kMR][4];
  for (int i = 0; i < kMR; ++i)
    for (int j = 0; j < 4; ++j) c[i][j] = vdupq_n_f32(0.0f);
  for (int k = 0; k < K; ++k, a += kMR, b += kNR) {
    const float32x4_t b0 = vld1q_f32(b), b1 = vld1q_f32(b + 4), b2 = vld1q_f32(b + 8),
                      b3 = vld1q_f32(b + 12);
    for (int i = 0; i < kMR; ++i) {  // unrolled by the compiler: kMR is constant
      const float x = a[i];
      c[i][0] = vfmaq_n_f32(c[i][0], b0, x);
      c[i][1] = vfmaq_n_f32(c[i][1], b1, x);
      c[i][2] = vfmaq_n_f32(c[i][2], b2, x);
      c[i][3] = vfmaq_n_f32(c[i][3], b3, x);
    }
  }
  for (int i = 0; i < kMR; ++i)
    for (int j = 0; j < 4; ++j) vst1q_f32(acc + i * kNR + 4 * j, c[i][j]);
}

}  // namespace s2f::nn::train::detail
#endif
