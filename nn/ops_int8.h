// int8 conv and FC kernels (weights s8 -127..127 with per-output-channel
// scales, activations quantised per layer to 0..127; docs/weights_format.md).
//
// Why 0..127 and not 0..255: every int8 layer reads a ReLU output (or the
// pooled one), so activations are >= 0 and need no zero point; with 7 bits
// the products of a pair fit int16 (2 x 127 x 127 < 32767), so AVX2's
// vpmaddubsw never saturates, NEON's sdot (s8 x s8) takes them as they are and
// every ISA computes the same integers as the scalar reference.
//
// Each output is y = fma(float(acc), scale[o], bias[o]) (then ReLU) with acc
// the exact int32 sum and scale[o] = input_scale x weight_scale[o]: one
// rounding, so SIMD and reference outputs are bit-identical.
#pragma once
#include <cstddef>
#include <cstdint>

namespace s2f::nn {

struct ConvDesc;
struct FcDesc;

// Conv over a zero-padded int8 input laid out as the f32 one
// ([ceil(ic/in_cb)][ih+2p][iw+2p][in_cb]); weights packed by conv_pack_i8
// for the set's cb; output f32 [ceil(oc/cb)][oh][ow][cb]. SIMD sets need
// in_cb == cb (the first, one-channel conv stays f32).
using ConvI8Fn = void (*)(const ConvDesc& d, const int8_t* in, const int8_t* w, const float* scale,
                          const float* bias, float* out, int y0, int y1);
// FC: x int8 [d.in], w int8 [out][d.in], d.in a multiple of kFcI8Align.
using FcI8Fn = void (*)(const FcDesc& d, const int8_t* x, const int8_t* w, const float* scale,
                        const float* bias, float* y, int o0, int o1);
constexpr int kFcI8Align = 64;

#define S2F_NN_I8_DECL                                                                                      \
  void conv_i8(const ConvDesc& d, const int8_t* in, const int8_t* w, const float* scale, const float* bias, \
               float* out, int y0, int y1);                                                                 \
  void fc_i8(const FcDesc& d, const int8_t* x, const int8_t* w, const float* scale, const float* bias,      \
             float* y, int o0, int o1);

namespace ref { S2F_NN_I8_DECL }
namespace avx2 { S2F_NN_I8_DECL }
namespace avx512 { S2F_NN_I8_DECL }          // AVX-512BW: vpmaddubsw + vpmaddwd
namespace avx512_vnni { S2F_NN_I8_DECL }     // AVX-512 VNNI: vpdpbusd
namespace neon { S2F_NN_I8_DECL }            // Advanced SIMD: smull + addp
namespace neon_dot { S2F_NN_I8_DECL }        // ARMv8.2 dot product: sdot
#undef S2F_NN_I8_DECL

}  // namespace s2f::nn
