// Op descriptions and the per-ISA kernel table (one dispatch point).
//
// Activations are fp32 in a channel-blocked layout chosen by the kernel set:
//   [ceil(C / cb)][H][W][cb]   (cb = 1: plain CHW, used by the scalar reference)
// with channels >= C in the last block held at zero. Conv weights are pre-packed
// once at load (layout.h) into the same blocking; FC weights stay row-major
// [out][in] in f32, f16 or bf16.
#pragma once
#include <cstddef>
#include <cstdint>

#include "nn/dtype.h"
#include "nn/ops_int8.h"

namespace s2f::nn {

// Same numbers as base/cpu_features.h SimdLevel.
enum class Isa { scalar = 0, avx2 = 1, avx512 = 2, neon = 3 };
const char* isa_name(Isa i);

// Convolution over a zero-padded input: the input buffer is
// [ceil(ic/in_cb)][ih + 2*pad][iw + 2*pad][in_cb], the output
// [ceil(oc/cb)][oh][ow][cb]. The first layer (ic == 1) reads in_cb = 1.
struct ConvDesc {
  int ic, ih, iw;     // input channels and unpadded size
  int oc, oh, ow;     // output channels and size
  int kh, kw, stride, pad;
  int groups;         // as packed: 1 when the group split is not block aligned
  int in_cb;          // channel block of the input buffer (cb, or 1 for one channel)
  bool relu;          // fused ReLU on the output
};

struct FcDesc {
  int in, out;
  nn::DType wtype;    // weights [out][in] of this type
  bool relu;
};

struct PoolDesc {
  int c, ih, iw, oh, ow, k, stride;  // max pool, no padding, floor rounding
};

// Output rows [y0, y1) / output units [o0, o1) so two threads can split a call.
using ConvFn = void (*)(const ConvDesc& d, const float* in, const float* w, const float* bias,
                         float* out, int y0, int y1);
using FcFn = void (*)(const FcDesc& d, const float* x, const void* w, const float* bias,
                       float* y, int o0, int o1);
using PoolFn = void (*)(const PoolDesc& d, const float* in, float* out, int y0, int y1);
using ReluFn = void (*)(float* x, size_t n);

// Winograd F(2x2, 3x3) and F(2x2, 5x5) (nn/winograd.h) for stride-1 convs
// padded to keep their size, on blocked inputs (in_cb == cb; layout.h
// wino_fits): 2.25x (3x3) and 2.8x (5x5) fewer multiplies than the direct
// kernel. A 2x2 output tile reads an (r+1)^2 input patch; tiles =
// ceil(oh/2) x ceil(ow/2), positions P = (r+1)^2.
//   wino_in:  input channel blocks [b0, b1) of the padded input -> v
//             (B^T d B per tile), layout.h wino_v_block floats per in block,
//             laid out as the set's wino reads them;
//   wino:     the P GEMMs over channels and the output transform (A^T m A),
//             bias and ReLU, for all d.oc outputs, from u packed by
//             conv_pack_winograd (layout.h); d.groups must be 1 (a slice).
using WinoInFn = void (*)(const ConvDesc& d, const float* in, float* v, int b0, int b1);
using WinoFn = void (*)(const ConvDesc& d, const float* v, const float* u, const float* bias,
                         float* out);

struct Kernels {
  nn::Isa isa;
  int cb;  // activation channel block
  ConvFn conv;
  FcFn fc;
  PoolFn maxpool;
  ReluFn relu;
  ConvI8Fn conv_i8;   // int8 weights (nn/ops_int8.h)
  FcI8Fn fc_i8;
  const char* i8_variant;  // which int8 instructions: "scalar", "avx2", "avx512bw", "vnni", "neon", "dotprod"
  WinoInFn wino_in;  // Winograd 3x3 and 5x5 (see WinoFn)
  WinoFn wino;
};

// The kernel set for this CPU, chosen once: the best the CPU supports, or the
// one named by S2F_ISA=scalar|avx2|avx512 (x86-64) or scalar|neon (aarch64),
// clamped to what the CPU supports.
const Kernels& kernels_best();
// A specific set; null when this CPU (or this build) lacks it.
const Kernels* kernels_for(nn::Isa i);

// Vector ops shared by every ISA (sizes of 10 to 600: not worth SIMD).
void softmax(const float* x, float* y, int n);
void concat(const float* a, int na, const float* b, int nb, float* y);

namespace ref {
void conv(const ConvDesc& d, const float* in, const float* w, const float* bias, float* out,
          int y0, int y1);
void fc(const FcDesc& d, const float* x, const void* w, const float* bias, float* y, int o0,
        int o1);
void maxpool(const PoolDesc& d, const float* in, float* out, int y0, int y1);
void relu(float* x, size_t n);
void wino_in(const ConvDesc& d, const float* in, float* v, int b0, int b1);
void wino(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out);
}  // namespace ref

namespace avx2 {
void conv(const ConvDesc& d, const float* in, const float* w, const float* bias, float* out,
          int y0, int y1);
void fc(const FcDesc& d, const float* x, const void* w, const float* bias, float* y, int o0,
        int o1);
void maxpool(const PoolDesc& d, const float* in, float* out, int y0, int y1);
void relu(float* x, size_t n);
void wino_in(const ConvDesc& d, const float* in, float* v, int b0, int b1);
void wino(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out);
}  // namespace avx2

namespace avx512 {
void conv(const ConvDesc& d, const float* in, const float* w, const float* bias, float* out,
          int y0, int y1);
void fc(const FcDesc& d, const float* x, const void* w, const float* bias, float* y, int o0,
        int o1);
void maxpool(const PoolDesc& d, const float* in, float* out, int y0, int y1);
void relu(float* x, size_t n);
void wino_in(const ConvDesc& d, const float* in, float* v, int b0, int b1);
void wino(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out);
}  // namespace avx512

namespace neon {
void conv(const ConvDesc& d, const float* in, const float* w, const float* bias, float* out,
          int y0, int y1);
void fc(const FcDesc& d, const float* x, const void* w, const float* bias, float* y, int o0,
        int o1);
void maxpool(const PoolDesc& d, const float* in, float* out, int y0, int y1);
void relu(float* x, size_t n);
void wino_in(const ConvDesc& d, const float* in, float* v, int b0, int b1);
void wino(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out);
}  // namespace neon

}  // namespace s2f::nn
