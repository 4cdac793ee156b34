// Channel-blocked activation layout and weight pre-packing (see ops.h).
#pragma once
#include <cstddef>
#include <vector>

#include "nn/ops.h"

namespace s2f::nn {

inline int div_up(int a, int b) { return (a + b - 1) / b; }
// Floats in a [ceil(c/cb)][h][w][cb] buffer.
inline size_t blocked_size(int c, int h, int w, int cb) { return size_t(div_up(c, cb)) * cb * h * w; }

// CHW -> [ceil(c/cb)][h][w][cb] with zeroed padding channels, and back.
void to_blocked(const float* chw, int c, int h, int w, int cb, float* out);
void from_blocked(const float* blocked, int c, int h, int w, int cb, float* chw);

// Copies a blocked tensor into one with a zero border of `pad` pixels:
// [nb][h][w][cb] -> [nb][h+2p][w+2p][cb].
void pad_blocked(const float* in, int c, int h, int w, int cb, int pad, float* out);

// Packs OIHW conv weights ([oc][ic/groups][kh][kw]) and the bias for a kernel
// set with output block `cb` and input block `in_cb`. A group split that is not
// a whole number of blocks is packed densely (zeros across groups) and
// d.groups is set to 1; d must have every other field filled in.
void conv_pack(const float* oihw, const float* bias, int groups, int cb, ConvDesc& d,
               std::vector<float>& w_packed, std::vector<float>& b_packed);

// Winograd F(2x2, rxr) (ops.h WinoFn, nn/winograd.h): whether a conv can take
// it (3x3 pad 1 or 5x5 pad 2, stride 1, blocked input), its positions per
// tile ((r+1)^2) and tile count, and the transformed input: per in block
// wino_v_block floats (room for twice the tiles, so a kernel set may pad them
// into groups of its register tile), wino_v_size for all.
bool wino_fits(const ConvDesc& d, int cb);
inline int wino_positions(const ConvDesc& d) { return (d.kh + 1) * (d.kh + 1); }
inline int wino_tiles(const ConvDesc& d) { return div_up(d.oh, 2) * div_up(d.ow, 2); }
inline size_t wino_v_block(const ConvDesc& d, int cb) {
  return size_t(wino_positions(d)) * 2 * wino_tiles(d) * cb;
}
inline size_t wino_v_size(const ConvDesc& d, int cb) { return size_t(div_up(d.ic, cb)) * wino_v_block(d, cb); }

// conv_pack, then each rxr kernel g to G g G^T ((r+1)^2, in double), packed as
// [oc block][position][in block][in_cb][cb]: per position a 1x1 conv's weights.
void conv_pack_winograd(const float* oihw, const float* bias, int groups, int cb, ConvDesc& d,
                        std::vector<float>& w_packed, std::vector<float>& b_packed);

// The column permutation that lets an FC layer read a blocked [C][H][W]
// tensor directly: returns, for each blocked index, the CHW column it holds
// (-1 for padding channels, whose weight is zero).
std::vector<long> fc_blocked_columns(int c, int h, int w, int cb);

}  // namespace s2f::nn
