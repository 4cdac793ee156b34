// int8 conv and FC on Advanced SIMD (no dot product): smull + pairwise adds (nn/neon/int8_impl.h).
#include "nn/neon/int8_impl.h"

namespace s2f::nn::neon {

void conv_i8(const ConvDesc& d, const int8_t* in, const int8_t* w, const float* scale, const float* bias,
             float* out, int y0, int y1) {
  simd::conv_i8<neon_i8::Conv<false>, 8>(d, in, w, scale, bias, out, y0, y1);
}

void fc_i8(const FcDesc& d, const int8_t* x, const int8_t* w, const float* scale, const float* bias, float* y,
           int o0, int o1) {
  neon_i8::fc<false>(d, x, w, scale, bias, y, o0, o1);
}

}  // namespace s2f::nn::neon
