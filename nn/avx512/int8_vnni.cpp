// int8 conv and FC on AVX-512 VNNI: vpdpbusd (nn/avx512/int8_impl.h).
#include "nn/avx512/int8_impl.h"

namespace s2f::nn::avx512_vnni {

void conv_i8(const ConvDesc& d, const int8_t* in, const int8_t* w, const float* scale, const float* bias,
             float* out, int y0, int y1) {
  simd::conv_i8<avx512_i8::Conv<true>, 12>(d, in, w, scale, bias, out, y0, y1);
}

void fc_i8(const FcDesc& d, const int8_t* x, const int8_t* w, const float* scale, const float* bias, float* y,
           int o0, int o1) {
  avx512_i8::fc<true>(d, x, w, scale, bias, y, o0, o1);
}

}  // namespace s2f::nn::avx512_vnni
