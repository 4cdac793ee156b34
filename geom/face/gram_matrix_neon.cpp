// NEON kernel of gram_matrix: each 16-lane sum as four 4-wide registers
// (lanes 0-3, 4-7, 8-11, 12-15), column i against two columns j at a time;
// the last chunk of rows copied into a zero-padded buffer. vmul then vadd,
// never vfma, and no contraction (geom/CMakeLists.txt), as the reference.
#include "geom/face/gram_matrix.h"

#if defined(__aarch64__)
#include <arm_neon.h>

#include <algorithm>

namespace s2f::geom {

static_assert(kGramLanes == 16, "four 4-wide registers per sum");

namespace {

float reduce16(const float32x4_t* q) {
  const float32x4_t s8a = vaddq_f32(q[0], q[2]), s8b = vaddq_f32(q[1], q[3]);
  const float32x4_t s4 = vaddq_f32(s8a, s8b);
  const float32x2_t s2 = vadd_f32(vget_low_f32(s4), vget_high_f32(s4));
  return vget_lane_f32(s2, 0) + vget_lane_f32(s2, 1);
}

// The 16 rows from r of column p, zeros past `rows`.
const float* chunk(const float* p, long r, long rows, float* pad) {
  if (rows - r >= 16) return p + r;
  std::fill(pad, pad + 16, 0.0f);
  std::copy(p + r, p + rows, pad);
  return pad;
}

}  // namespace

void gram_neon(const float* A, long lda, long rows, int k, float* G) {
  constexpr int J = 2;
  float pad_a[16], pad_b[J][16];
  for (int i = 0; i < k; ++i) {
    const float* a = A + long(i) * lda;
    for (int j0 = 0; j0 <= i; j0 += J) {
      const float* b[J];
      for (int t = 0; t < J; ++t) b[t] = A + long(std::min(j0 + t, i)) * lda;  // past i: repeats, dropped
      float32x4_t s[J][4];
      for (int t = 0; t < J; ++t)
        for (float32x4_t& v : s[t]) v = vdupq_n_f32(0.0f);
      for (long r = 0; r < rows; r += 16) {
        const float* x = chunk(a, r, rows, pad_a);
        for (int t = 0; t < J; ++t) {
          const float* y = chunk(b[t], r, rows, pad_b[t]);
          for (int q = 0; q < 4; ++q)
            s[t][q] = vaddq_f32(s[t][q], vmulq_f32(vld1q_f32(x + 4 * q), vld1q_f32(y + 4 * q)));
        }
      }
      for (int t = 0; t < J && j0 + t <= i; ++t) G[i + long(j0 + t) * k] = reduce16(s[t]);
    }
  }
}

}  // namespace s2f::geom
#endif
