// Winograd F(2x2, 3x3) and F(2x2, 5x5) on channel-blocked activations (ops.h
// WinoFn, nn/winograd.h), generic over a vector type V (V::W lanes == the
// channel block), like conv_tile.h.
//
// Per 2x2 output tile the a x a input patch d becomes B^T d B (a * a
// positions); the conv is then one GEMM per position over the channels,
// out_p = U_p x V_p, each shaped as the direct kernel's 1x1 case: NOB output
// blocks x NX tiles of accumulators, weight vectors reused NX times, broadcast
// inputs NOB times, the whole K in registers (no partial sums through
// memory). The sums of one tile group stay in an L1 buffer (<= 32 KB) until
// A^T m A maps them back to 2x2 outputs. The transformed input is laid out
// for the GEMMs: per in block [tile group][position][tw][W], so a group's
// GEMMs read each in block as one sequential stream.
#pragma once
#include <algorithm>
#include <array>
#include <utility>

#include "nn/layout.h"
#include "nn/ops.h"
#include "nn/winograd.h"

namespace s2f::nn::simd {

// Row I of B^T (M = 0) or A^T (M = 1) of F times x: sum_k c_k x[k * stride],
// each c_k a constant expression, so zeros vanish and +-1 are adds.
template <class F, int M, int I, int K>
constexpr float wino_coef() {
  return M == 0 ? F::BT[I][K] : F::AT[I][K];
}

template <class V, class F, int M, int I, int K>
inline void wino_term(typename V::T& acc, bool& any, const typename V::T* x, int stride) {
  constexpr float c = wino_coef<F, M, I, K>();
  if constexpr (c != 0) {
    const typename V::T xk = x[K * stride];
    if constexpr (c == 1) acc = any ? V::add(acc, xk) : xk;
    else if constexpr (c == -1) acc = any ? V::sub(acc, xk) : V::sub(V::zero(), xk);
    else acc = any ? V::fmadd(V::set1(c), xk, acc) : V::mul(V::set1(c), xk);
    any = true;
  }
}

template <class V, class F, int M, int I, int... K>
inline typename V::T wino_row(const typename V::T* x, int stride, std::integer_sequence<int, K...>) {
  typename V::T acc = V::zero();
  bool any = false;
  (wino_term<V, F, M, I, K>(acc, any, x, stride), ...);
  return acc;
}

template <class V, class F, int M, int I>
inline typename V::T wino_row(const typename V::T* x, int stride) {
  return wino_row<V, F, M, I>(x, stride, std::make_integer_sequence<int, F::A>{});
}

// q = B^T p and r = q B for an A x A patch of vectors (row-major).
template <class V, class F, int... I>
inline void wino_bt_left(const typename V::T* p, typename V::T* q, std::integer_sequence<int, I...>) {
  for (int j = 0; j < F::A; ++j) ((q[I * F::A + j] = wino_row<V, F, 0, I>(p + j, F::A)), ...);
}
template <class V, class F, int... J>
inline void wino_bt_right(const typename V::T* q, float* vt, size_t ps, std::integer_sequence<int, J...>) {
  for (int i = 0; i < F::A; ++i) (V::store(vt + (i * F::A + J) * ps, wino_row<V, F, 0, J>(q + i * F::A, 1)), ...);
}

// Register tile width for F(2x2, RxR): NXMAX (the register budget for NOB =
// 2) or less, so a group's sums ([P][NX][2][W]) stay within 32 KB; and the
// balanced group width tw for nt tiles (14 -> 7 + 7, not 12 + 2).
template <class V, int R, int NXMAX>
constexpr int wino_nx() {
  constexpr int P = WinoF2<R>::A * WinoF2<R>::A;
  return std::min(NXMAX, 8192 / (P * 2 * V::W));
}
inline int wino_group_width(int nt, int nx) {
  const int ngroups = (nt + nx - 1) / nx;
  return (nt + ngroups - 1) / ngroups;
}

template <class V, int R, int NXMAX>
void wino_in_blocked(const ConvDesc& d, const float* in, float* v, int b0, int b1) {
  using T = typename V::T;
  using F = WinoF2<R>;
  constexpr int W = V::W, A = F::A, P = A * A;
  const int ihp = d.ih + 2 * d.pad, iwp = d.iw + 2 * d.pad, ntx = (d.ow + 1) / 2, nty = (d.oh + 1) / 2;
  const int tw = wino_group_width(ntx * nty, wino_nx<V, R, NXMAX>());
  for (int b = b0; b < b1; ++b) {
    const float* ib = in + size_t(b) * ihp * iwp * W;
    float* vb = v + b * wino_v_block(d, W);
    for (int ty = 0; ty < nty; ++ty)
      for (int tx = 0; tx < ntx; ++tx) {
        T p[P], q[P];
        for (int i = 0; i < A; ++i)
          for (int j = 0; j < A; ++j) {
            const int y = 2 * ty + i, x = 2 * tx + j;  // past the border (odd sizes): zero
            p[i * A + j] = y < ihp && x < iwp ? V::load(ib + (size_t(y) * iwp + x) * W) : V::zero();
          }
        wino_bt_left<V, F>(p, q, std::make_integer_sequence<int, A>{});
        const int t = ty * ntx + tx;
        float* vt = vb + (size_t(t / tw) * P * tw + t % tw) * W;  // [group][p][tw][W]
        wino_bt_right<V, F>(q, vt, size_t(tw) * W, std::make_integer_sequence<int, A>{});
      }
  }
}

struct WinoArgs {
  const ConvDesc* d;
  const float *v, *u, *bias;
  float* out;
  int nicb, last_cnt, nt, ntx, tw;  // last_cnt: valid channels in the last in block; tw: group width
  size_t u_ob, v_k, out_ob;     // floats between oc blocks of u, in blocks of v, oc blocks of out
};

// One GEMM: position p of tiles [t0, t0 + NX) (a group) for NOB oc blocks
// from ob into m[NX][NOB][W].
template <class V, int P, int NOB, int NX>
inline void wino_gemm(const WinoArgs& a, int ob, int p, int t0, float* m) {
  using T = typename V::T;
  constexpr int W = V::W;
  T acc[NOB][NX];
  for (int b = 0; b < NOB; ++b)
    for (int j = 0; j < NX; ++j) acc[b][j] = V::zero();
  const float* u = a.u + size_t(ob) * a.u_ob + size_t(p) * a.nicb * W * W;
  const float* v = a.v + (size_t(t0 / a.tw) * P + p) * a.tw * W;
  auto step = [&](const float* uc, const float* vc) {
    T wv[NOB];
    for (int b = 0; b < NOB; ++b) wv[b] = V::load(uc + b * a.u_ob);
    for (int j = 0; j < NX; ++j) {
      const T x = V::set1(vc[j * W]);
      for (int b = 0; b < NOB; ++b) acc[b][j] = V::fmadd(x, wv[b], acc[b][j]);
    }
  };
  int k = 0;
  for (; k + 1 < a.nicb; ++k, u += W * W, v += a.v_k)
    for (int c = 0; c < W; ++c) step(u + c * W, v + c);
  for (int c = 0; c < a.last_cnt; ++c) step(u + c * W, v + c);  // padding channels hold zeros: skipped
  for (int j = 0; j < NX; ++j)
    for (int b = 0; b < NOB; ++b) V::store(m + (j * NOB + b) * W, acc[b][j]);
}

// A^T m A + bias (+ ReLU) of one tile's sums (stride `ps` floats between
// positions), stored where the 2x2 outputs fall inside the map.
template <class V, int R>
inline void wino_output_tile(const WinoArgs& a, const float* m, size_t ps, const float* bias,
                             float* out, int t) {
  using T = typename V::T;
  using F = WinoF2<R>;
  constexpr int W = V::W, A = F::A;
  const ConvDesc& d = *a.d;
  T mv[A * A], s[2 * A];
  for (int k = 0; k < A * A; ++k) mv[k] = V::load(m + k * ps);
  for (int j = 0; j < A; ++j)  // A^T m
    s[j] = wino_row<V, F, 1, 0>(mv + j, A), s[A + j] = wino_row<V, F, 1, 1>(mv + j, A);
  const T bv = V::load(bias);
  const int y0 = 2 * (t / a.ntx), x0 = 2 * (t % a.ntx);
  for (int i = 0; i < 2 && y0 + i < d.oh; ++i)
    for (int j = 0; j < 2 && x0 + j < d.ow; ++j) {
      T r = V::add(j == 0 ? wino_row<V, F, 1, 0>(s + i * A, 1) : wino_row<V, F, 1, 1>(s + i * A, 1), bv);
      if (d.relu) r = V::max(r, V::zero());
      V::store(out + (size_t(y0 + i) * d.ow + x0 + j) * W, r);
    }
}

// Tiles [t0, t0 + NX) of oc blocks [ob, ob + NOB): the GEMMs of every
// position, then the output transform.
template <class V, int R, int NOB, int NX>
void wino_group(const WinoArgs& a, int ob, int t0) {
  constexpr int W = V::W, P = WinoF2<R>::A * WinoF2<R>::A;
  alignas(64) float m[P * NX * NOB * W];  // [p][NX][NOB][W]
  for (int p = 0; p < P; ++p) wino_gemm<V, P, NOB, NX>(a, ob, p, t0, m + p * NX * NOB * W);
  for (int j = 0; j < NX; ++j)
    for (int b = 0; b < NOB; ++b)
      wino_output_tile<V, R>(a, m + (j * NOB + b) * W, size_t(NX) * NOB * W, a.bias + (ob + b) * W,
                             a.out + (ob + b) * a.out_ob, t0 + j);
}

using WinoGroupFn = void (*)(const WinoArgs&, int, int);

template <class V, int R, int NOB, int... NX>
constexpr std::array<WinoGroupFn, sizeof...(NX) + 1> wino_table(std::integer_sequence<int, NX...>) {
  return {nullptr, &wino_group<V, R, NOB, NX + 1>...};
}

// The whole conv of d (one group: a slice), tiles in groups of wino_nx.
template <class V, int R, int NXMAX>
void wino_blocked_r(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out) {
  constexpr int W = V::W, P = WinoF2<R>::A * WinoF2<R>::A, NX = wino_nx<V, R, NXMAX>();
  using Seq = std::make_integer_sequence<int, NX>;
  static constexpr auto t1 = wino_table<V, R, 1>(Seq{});
  static constexpr auto t2 = wino_table<V, R, 2>(Seq{});
  WinoArgs a;
  a.d = &d, a.v = v, a.u = u, a.bias = bias, a.out = out;
  a.nicb = (d.ic + W - 1) / W;
  a.last_cnt = d.ic - (a.nicb - 1) * W;
  a.ntx = (d.ow + 1) / 2;
  a.nt = a.ntx * ((d.oh + 1) / 2);
  a.tw = wino_group_width(a.nt, NX);
  a.u_ob = size_t(P) * a.nicb * W * W;
  a.v_k = wino_v_block(d, W);
  a.out_ob = size_t(d.oh) * d.ow * W;
  const int nob = (d.oc + W - 1) / W;
  for (int ob = 0; ob < nob; ob += 2) {
    const WinoGroupFn* t = ob + 1 < nob ? t2.data() : t1.data();
    for (int t0 = 0; t0 < a.nt; t0 += a.tw) t[std::min(a.tw, a.nt - t0)](a, ob, t0);
  }
}

template <class V, int NXMAX>
void wino_in_blocked(const ConvDesc& d, const float* in, float* v, int b0, int b1) {
  if (d.kh == 3) wino_in_blocked<V, 3, NXMAX>(d, in, v, b0, b1);
  else wino_in_blocked<V, 5, NXMAX>(d, in, v, b0, b1);
}

template <class V, int NXMAX>
void wino_blocked(const ConvDesc& d, const float* v, const float* u, const float* bias, float* out) {
  if (d.kh == 3) wino_blocked_r<V, 3, NXMAX>(d, v, u, bias, out);
  else wino_blocked_r<V, 5, NXMAX>(d, v, u, bias, out);
}

}  // namespace s2f::nn::simd
