// Direct convolution on channel-blocked activations, generic over a vector
// type V (V::W lanes == the channel block). Included by avx2/conv.cpp,
// avx512/conv.cpp and neon/conv.cpp, each compiled with its own ISA flags.
//
// It is an implicit GEMM: M = output channels (NOB blocks of W), N = NX output
// pixels of one row, K = input channels x kh x kw; the NOB x NX accumulators
// stay in registers, each weight vector is reused NX times and each broadcast
// input value NOB times. Weights are pre-packed (layout.h) as
//   [oc block][in block][kh][kw][in_cb][W]
// and the input is already zero-padded, so the inner loop has no bounds tests.
#pragma once
#include <algorithm>
#include <array>
#include <utility>

#include "nn/ops.h"

namespace s2f::nn::simd {

// One K chunk of the reduction: input block k, kernel rows [ky0, ky1). The
// caller walks chunks outermost so a chunk's weights (<= ~24 KB) stay in L1
// over every tile of the rows; partial sums go through the output buffer.
struct KChunk {
  int k, ky0, ky1;
  bool first, last;  // first: start from the bias; last: apply the fused ReLU
};

// S: stride and ICB: input channel block as compile-time constants (0: read
// them from the desc), so broadcast offsets become immediate displacements.
template <class V, int NOB, int NX, int S, int ICB>
void conv_tile(const ConvDesc& d, const KChunk& ch, const float* in_g, const float* w_ob,
               size_t w_ob_stride, const float* bias, float* out_ob, size_t out_ob_stride, int y,
               int x0) {
  constexpr int W = V::W;
  const int s = S ? S : d.stride;
  const int icb = ICB ? ICB : d.in_cb;
  const int iwp = d.iw + 2 * d.pad, ihp = d.ih + 2 * d.pad;
  const int icg = d.ic / d.groups;
  const size_t in_block = size_t(ihp) * iwp * icb;       // floats per input block
  const size_t w_block = size_t(d.kh) * d.kw * icb * W;  // floats per (in block) of one ob

  typename V::T acc[NOB][NX];
  for (int b = 0; b < NOB; ++b) {
    typename V::T bv = V::load(bias + b * W);
    for (int j = 0; j < NX; ++j)
      acc[b][j] = ch.first ? bv : V::load(out_ob + b * out_ob_stride + (size_t(y) * d.ow + x0 + j) * W);
  }
  {
    const int k = ch.k;
    const int cnt = std::min(icb, icg - k * icb);  // valid channels in this block
    const float* ib = in_g + k * in_block;         // [ihp][iwp][icb]
    const float* wb = w_ob + k * w_block;          // [kh][kw][icb][W]
    for (int ky = ch.ky0; ky < ch.ky1; ++ky) {
      const float* row = ib + (size_t(y * s + ky) * iwp + size_t(x0) * s) * icb;
      for (int kx = 0; kx < d.kw; ++kx) {
        const float* px = row + kx * icb;
        const float* wk = wb + size_t(ky * d.kw + kx) * icb * W;
        for (int c = 0; c < cnt; ++c) {
          typename V::T wv[NOB];
          for (int b = 0; b < NOB; ++b) wv[b] = V::load(wk + b * w_ob_stride + c * W);
          for (int j = 0; j < NX; ++j) {
            typename V::T a = V::set1(px[j * s * icb + c]);
            for (int b = 0; b < NOB; ++b) acc[b][j] = V::fmadd(a, wv[b], acc[b][j]);
          }
        }
      }
    }
  }
  const bool relu = d.relu && ch.last;
  for (int b = 0; b < NOB; ++b)
    for (int j = 0; j < NX; ++j) {
      typename V::T v = relu ? V::max(acc[b][j], V::zero()) : acc[b][j];
      V::store(out_ob + b * out_ob_stride + (size_t(y) * d.ow + x0 + j) * W, v);
    }
}

using TileFn = void (*)(const ConvDesc&, const KChunk&, const float*, const float*, size_t,
                         const float*, float*, size_t, int, int);

template <class V, int NOB, int S, int ICB, int... NX>
constexpr std::array<TileFn, sizeof...(NX) + 1> tile_table(std::integer_sequence<int, NX...>) {
  return {nullptr, &conv_tile<V, NOB, NX + 1, S, ICB>...};
}

// Full conv over output rows [y0, y1). NXMAX: widest tile for NOB = 2
// (register budget); NOB = 1 tiles (odd block count in a group) use the same width.
template <class V, int NXMAX>
void conv_blocked(const ConvDesc& d, const float* in, const float* w, const float* bias,
                  float* out, int y0, int y1) {
  constexpr int W = V::W;
  using Seq = std::make_integer_sequence<int, NXMAX>;
  // Pick the specialisation for (stride, input block); others read the desc.
  static constexpr auto t1_s1 = tile_table<V, 1, 1, W>(Seq{});
  static constexpr auto t2_s1 = tile_table<V, 2, 1, W>(Seq{});
  static constexpr auto t1_s2 = tile_table<V, 1, 2, W>(Seq{});
  static constexpr auto t2_s2 = tile_table<V, 2, 2, W>(Seq{});
  static constexpr auto t1_f = tile_table<V, 1, 4, 1>(Seq{});
  static constexpr auto t2_f = tile_table<V, 2, 4, 1>(Seq{});
  static constexpr auto t1_g = tile_table<V, 1, 0, 0>(Seq{});
  static constexpr auto t2_g = tile_table<V, 2, 0, 0>(Seq{});
  const TileFn* t1 = t1_g.data();
  const TileFn* t2 = t2_g.data();
  if (d.in_cb == W && d.stride == 1) t1 = t1_s1.data(), t2 = t2_s1.data();
  else if (d.in_cb == W && d.stride == 2) t1 = t1_s2.data(), t2 = t2_s2.data();
  else if (d.in_cb == 1 && d.stride == 4) t1 = t1_f.data(), t2 = t2_f.data();

  const int icg = d.ic / d.groups, ocg = d.oc / d.groups;
  const int nicb = (icg + d.in_cb - 1) / d.in_cb;
  const int nob = (d.oc + W - 1) / W;
  const int nob_g = d.groups == 1 ? nob : ocg / W;  // oc blocks per group
  const size_t w_ob = size_t(nicb) * d.kh * d.kw * d.in_cb * W;  // packed floats per ob
  const size_t in_block = size_t(d.ih + 2 * d.pad) * (d.iw + 2 * d.pad) * d.in_cb;
  const size_t out_ob = size_t(d.oh) * d.ow * W;
  // Kernel rows per chunk: the chunk's weights for NOB = 2 within ~24 KB.
  const size_t row_bytes = size_t(d.kw) * d.in_cb * W * 2 * sizeof(float);
  const int rows = std::max(1, std::min(d.kh, int((24 << 10) / row_bytes)));
  for (int g = 0; g < d.groups; ++g) {
    const float* in_g = in + size_t(g) * (icg / d.in_cb) * in_block;
    for (int ob = g * nob_g; ob < (g + 1) * nob_g; ob += 2) {
      const bool pair = ob + 1 < (g + 1) * nob_g;
      const TileFn* t = pair ? t2 : t1;
      // Balanced tiles (14 -> 7 + 7, not 12 + 2) keep every tile's reuse high.
      const int ntiles = (d.ow + NXMAX - 1) / NXMAX;
      const int tw = (d.ow + ntiles - 1) / ntiles;
      for (int k = 0; k < nicb; ++k)
        for (int ky0 = 0; ky0 < d.kh; ky0 += rows) {
          const KChunk ch{k, ky0, std::min(d.kh, ky0 + rows), k == 0 && ky0 == 0,
                           k == nicb - 1 && ky0 + rows >= d.kh};
          for (int y = y0; y < y1; ++y)
            for (int x0 = 0; x0 < d.ow; x0 += tw) {
              const int nx = std::min(tw, d.ow - x0);
              t[nx](d, ch, in_g, w + ob * w_ob, w_ob, bias + ob * W, out + ob * out_ob, out_ob, y, x0);
            }
        }
    }
  }
}

}  // namespace s2f::nn::simd
