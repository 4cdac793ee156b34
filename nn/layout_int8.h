// int8 weight packing and activation quantisation (see ops_int8.h).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "nn/ops.h"

namespace s2f::nn {

// Packs int8 OIHW conv weights for a kernel set with output block `cb`:
// per output block, [icb][kh][kw][in_cb / G][cb][G] with G = 4 input channels
// (one 32-bit lane of vpdpbusd / sdot) when in_cb >= 4, else G = 1 (the
// scalar reference's plain OIHW). Groups as conv_pack (d.groups set).
// scale[o] = input_scale x weight_scale[o]; padding channels get 0 weights,
// 0 scale and 0 bias, so they stay at zero.
void conv_pack_i8(const int8_t* oihw, const float* weight_scale, float input_scale, const float* bias,
                  int groups, int cb, ConvDesc& d, std::vector<int8_t>& w_packed, std::vector<float>& scale,
                  std::vector<float>& b_packed);

// One activation to 0..127 in steps of `step` (= 1 / inv_step): round half up,
// clamped (negative values, which no int8 layer reads, give 0; so does a NaN,
// whose cast to int would be undefined).
inline int8_t quantize_act(float x, float inv_step) {
  float t = x * inv_step;
  t = t > 0.0f ? (t < 127.0f ? t : 127.0f) : 0.0f;
  return int8_t(int(t + 0.5f));
}
void quantize_acts(const float* x, size_t n, float inv_step, int8_t* out);

// pad_blocked and quantisation in one pass: blocked f32 [nb][h][w][cb] ->
// int8 [nb][h+2p][w+2p][cb] with a zero border.
void pad_quantize_blocked(const float* in, int c, int h, int w, int cb, int pad, float inv_step, int8_t* out);

// Symmetric per-row quantisation of a [rows][cols] f32 matrix: scale[r] =
// max |row| / 127 (1 for an all-zero row), q = round(w / scale).
void quantize_rows(const float* w, int64_t rows, int64_t cols, std::vector<int8_t>& q, std::vector<float>& scale);

}  // namespace s2f::nn
