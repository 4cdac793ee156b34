// Winograd F(2x2, 3x3) on channel-blocked activations (ops.h WinoFn), generic
// over a vector type V (V::W lanes == the channel block), like conv_tile.h.
//
// Per 2x2 output tile the 4x4 input patch d becomes B^T d B (16 positions);
// the conv is then 16 GEMMs over channels, out_p = U_p x V_p, each shaped as
// the direct kernel's 1x1 case: NOB output blocks x NX tiles of accumulators,
// weight vectors reused NX times, broadcast inputs NOB times; A^T m A maps the
// 16 sums back to 2x2 outputs. The GEMMs walk the whole K in registers (no
// partial sums through memory); the 16 x NX x NOB sums of one tile group stay
// in an L1 buffer until the output transform reads them.
#pragma once
#include <algorithm>
#include <array>
#include <utility>

#include "nn/ops.h"

namespace s2f::nn::simd {

template <class V>
void wino_in_blocked(const ConvDesc& d, const float* in, float* v, int b0, int b1) {
  using T = typename V::T;
  constexpr int W = V::W;
  const int ihp = d.ih + 2, iwp = d.iw + 2, ntx = (d.ow + 1) / 2, nty = (d.oh + 1) / 2;
  const int nt = ntx * nty;
  for (int b = b0; b < b1; ++b) {
    const float* ib = in + size_t(b) * ihp * iwp * W;
    float* vb = v + size_t(b) * 16 * nt * W;
    for (int ty = 0; ty < nty; ++ty)
      for (int tx = 0; tx < ntx; ++tx) {
        T p[4][4], q[4][4];
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) {
            const int y = 2 * ty + i, x = 2 * tx + j;  // past the border (odd sizes): zero
            p[i][j] = y < ihp && x < iwp ? V::load(ib + (size_t(y) * iwp + x) * W) : V::zero();
          }
        for (int j = 0; j < 4; ++j) {  // B^T p
          q[0][j] = V::sub(p[0][j], p[2][j]), q[1][j] = V::add(p[1][j], p[2][j]);
          q[2][j] = V::sub(p[2][j], p[1][j]), q[3][j] = V::sub(p[1][j], p[3][j]);
        }
        float* vt = vb + size_t(ty * ntx + tx) * W;
        const size_t ps = size_t(nt) * W;  // between positions
        for (int i = 0; i < 4; ++i) {  // (B^T p) B
          V::store(vt + (i * 4 + 0) * ps, V::sub(q[i][0], q[i][2]));
          V::store(vt + (i * 4 + 1) * ps, V::add(q[i][1], q[i][2]));
          V::store(vt + (i * 4 + 2) * ps, V::sub(q[i][2], q[i][1]));
          V::store(vt + (i * 4 + 3) * ps, V::sub(q[i][1], q[i][3]));
        }
      }
  }
}

struct WinoArgs {
  const ConvDesc* d;
  const float *v, *u, *bias;
  float* out;
  int nicb, nt, ntx;
  size_t u_ob, v_k, out_ob;  // floats between oc blocks of u, in blocks of v, oc blocks of out
};

// One GEMM: position p of tiles [t0, t0 + NX) for NOB oc blocks from ob into m[NX][NOB][W].
template <class V, int NOB, int NX>
inline void wino_gemm(const WinoArgs& a, int ob, int p, int t0, float* m) {
  using T = typename V::T;
  constexpr int W = V::W;
  T acc[NOB][NX];
  for (int b = 0; b < NOB; ++b)
    for (int j = 0; j < NX; ++j) acc[b][j] = V::zero();
  const float* u = a.u + size_t(ob) * a.u_ob + size_t(p) * a.nicb * W * W;
  const float* v = a.v + (size_t(p) * a.nt + t0) * W;
  for (int k = 0; k < a.nicb; ++k, u += W * W, v += a.v_k)
    for (int c = 0; c < W; ++c) {
      T wv[NOB];
      for (int b = 0; b < NOB; ++b) wv[b] = V::load(u + b * a.u_ob + c * W);
      for (int j = 0; j < NX; ++j) {
        const T x = V::set1(v[j * W + c]);
        for (int b = 0; b < NOB; ++b) acc[b][j] = V::fmadd(x, wv[b], acc[b][j]);
      }
    }
  for (int j = 0; j < NX; ++j)
    for (int b = 0; b < NOB; ++b) V::store(m + (j * NOB + b) * W, acc[b][j]);
}

// A^T m A + bias (+ ReLU) of one tile's 16 sums (stride `ps` floats), stored
// where the 2x2 outputs fall inside the map.
template <class V>
inline void wino_output_tile(const WinoArgs& a, const float* m, size_t ps, const float* bias,
                             float* out, int t) {
  using T = typename V::T;
  constexpr int W = V::W;
  const ConvDesc& d = *a.d;
  T s[2][4];
  for (int j = 0; j < 4; ++j) {
    const T m0 = V::load(m + j * ps), m1 = V::load(m + (4 + j) * ps);
    const T m2 = V::load(m + (8 + j) * ps), m3 = V::load(m + (12 + j) * ps);
    s[0][j] = V::add(V::add(m0, m1), m2);
    s[1][j] = V::sub(V::sub(m1, m2), m3);
  }
  const T bv = V::load(bias);
  const int y0 = 2 * (t / a.ntx), x0 = 2 * (t % a.ntx);
  for (int i = 0; i < 2; ++i) {
    T r[2] = {V::add(V::add(V::add(s[i][0], s[i][1]), s[i][2]), bv),
              V::add(V::sub(V::sub(s[i][1], s[i][2]), s[i][3]), bv)};
    if (y0 + i >= d.oh) break;
    for (int j = 0; j < 2 && x0 + j < d.ow; ++j) {
      if (d.relu) r[j] = V::max(r[j], V::zero());
      V::store(out + (size_t(y0 + i) * d.ow + x0 + j) * W, r[j]);
    }
  }
}

// Tiles [t0, t0 + NX) of oc blocks [ob, ob + NOB): 16 GEMMs, then the output transform.
template <class V, int NOB, int NX>
void wino_group(const WinoArgs& a, int ob, int t0) {
  constexpr int W = V::W;
  alignas(64) float m[16 * NX * NOB * W];  // [p][NX][NOB][W]
  for (int p = 0; p < 16; ++p) wino_gemm<V, NOB, NX>(a, ob, p, t0, m + p * NX * NOB * W);
  for (int j = 0; j < NX; ++j)
    for (int b = 0; b < NOB; ++b)
      wino_output_tile<V>(a, m + (j * NOB + b) * W, size_t(NX) * NOB * W, a.bias + (ob + b) * W,
                          a.out + (ob + b) * a.out_ob, t0 + j);
}

using WinoGroupFn = void (*)(const WinoArgs&, int, int);

template <class V, int NOB, int... NX>
constexpr std::array<WinoGroupFn, sizeof...(NX) + 1> wino_table(std::integer_sequence<int, NX...>) {
  return {nullptr, &wino_group<V, NOB, NX + 1>...};
}

// The whole conv of d (one group: a slice), tiles in balanced groups of at
// most NXMAX (the register budget for NOB = 2, as in conv_blocked).
template <class V, int NXMAX>
void wino_blocked(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out) {
  constexpr int W = V::W;
  using Seq = std::make_integer_sequence<int, NXMAX>;
  static constexpr auto t1 = wino_table<V, 1>(Seq{});
  static constexpr auto t2 = wino_table<V, 2>(Seq{});
  WinoArgs a;
  a.d = &d, a.v = v, a.u = u, a.bias = bias, a.out = out;
  a.nicb = (d.ic + W - 1) / W;
  a.ntx = (d.ow + 1) / 2;
  a.nt = a.ntx * ((d.oh + 1) / 2);
  a.u_ob = size_t(16) * a.nicb * W * W;
  a.v_k = size_t(16) * a.nt * W;
  a.out_ob = size_t(d.oh) * d.ow * W;
  const int nob = (d.oc + W - 1) / W;
  const int ngroups = (a.nt + NXMAX - 1) / NXMAX;
  const int tw = (a.nt + ngroups - 1) / ngroups;
  for (int ob = 0; ob < nob; ob += 2) {
    const WinoGroupFn* t = ob + 1 < nob ? t2.data() : t1.data();
    for (int t0 = 0; t0 < a.nt; t0 += tw) t[std::min(tw, a.nt - t0)](a, ob, t0);
  }
}

}  // namespace s2f::nn::simd
