// NEON tile of bilinear_factor_half: 64 rows as sixteen 4-wide sums, each half
// widened by fcvtl (vcvt_f32_f16), multiply-adds fused (vfmaq_f32).
#include "geom/face/bilinear_factor_half.h"

#if defined(__aarch64__)
#include <arm_neon.h>

namespace s2f::geom {

static_assert(kHalfTile == 64, "sixteen 4-wide sums per tile");

void half_tile_neon(const uint16_t* block, const float* z, int r, float* y) {
  float32x4_t acc[16];
  for (float32x4_t& a : acc) a = vdupq_n_f32(0.0f);
  for (int k = 0; k < r; ++k) {
    const float32x4_t zk = vdupq_n_f32(z[k]);
    const uint16_t* col = block + long(k) * kHalfTile;
    for (int j = 0; j < 16; ++j)
      acc[j] = vfmaq_f32(acc[j], vcvt_f32_f16(vreinterpret_f16_u16(vld1_u16(col + 4 * j))), zk);
  }
  for (int j = 0; j < 16; ++j) vst1q_f32(y + 4 * j, acc[j]);
}

}  // namespace s2f::geom
#endif
