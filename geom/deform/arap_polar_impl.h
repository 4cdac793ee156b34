// The one algorithm of arap_polar.h, written once over a pack type O (a few
// lanes of doubles and its correctly rounded operations); included only by
// arap_polar*.cpp, each with its own O. Every multiply-add is an explicit
// fused one and the files are built without contraction, so each lane's
// result is the same in every build.
#pragma once
#include <cstdint>

#include "geom/deform/arap_polar.h"

namespace s2f::geom::arap_polar_detail {

// Newton rounds: the first kScaled with Frobenius scaling (the fast start for
// ill-conditioned one-rings), then plain ones, quadratic once close.
constexpr int kScaled = 5, kRounds = 8;
// The last round's change |X' - X|_F^2 above which a lane counts as not
// converged (then its error is ~ the change, otherwise ~ its square).
constexpr double kConverged2 = 1e-18;

template <class O>
inline void cofactors(const typename O::V* x, typename O::V* c) {
  // C's rows are the cross products of X's rows: X^-T = C / det X.
  c[0] = O::fms(x[4], x[8], O::mul(x[5], x[7]));
  c[1] = O::fms(x[5], x[6], O::mul(x[3], x[8]));
  c[2] = O::fms(x[3], x[7], O::mul(x[4], x[6]));
  c[3] = O::fms(x[7], x[2], O::mul(x[8], x[1]));
  c[4] = O::fms(x[8], x[0], O::mul(x[6], x[2]));
  c[5] = O::fms(x[6], x[1], O::mul(x[7], x[0]));
  c[6] = O::fms(x[1], x[5], O::mul(x[2], x[4]));
  c[7] = O::fms(x[2], x[3], O::mul(x[0], x[5]));
  c[8] = O::fms(x[0], x[4], O::mul(x[1], x[3]));
}

template <class O>
inline typename O::V frob2(const typename O::V* x) {
  typename O::V s = O::mul(x[0], x[0]);
  for (int e = 1; e < 9; ++e) s = O::fma(x[e], x[e], s);
  return s;
}

template <class O>
inline typename O::V det3(const typename O::V* x, const typename O::V* c) {
  return O::fma(x[2], c[2], O::fma(x[1], c[1], O::mul(x[0], c[0])));
}

template <class O>
uint32_t polar_lanes(const double* M, double* R) {
  using V = typename O::V;
  using Mask = typename O::Mask;
  constexpr int W = O::kWidth, K = kArapPolarLanes / W;
  static_assert(K * W == kArapPolarLanes, "whole packs per block");
  const V one = O::set1(1.0), zero = O::set1(0.0), half = O::set1(0.5);
  V x[K][9];
  Mask ok[K];
  for (int k = 0; k < K; ++k) {
    V m[9], c[9];
    for (int e = 0; e < 9; ++e) m[e] = O::load(M + e * kArapPolarLanes + k * W);
    cofactors<O>(m, c);
    const V n2 = frob2<O>(m), n = O::sqrt(n2);
    const V det = det3<O>(m, c);
    // det > floor |M|^3; false for NaN, so non-finite lanes fail too.
    ok[k] = O::gt(det, O::mul(O::mul(O::set1(kArapPolarDetFloor), n2), n));
    const V inv = O::div(one, n);
    for (int e = 0; e < 9; ++e)  // flagged lanes run on the identity
      x[k][e] = O::blend(ok[k], O::mul(m[e], inv), (e % 4 == 0) ? one : zero);
  }
  for (int round = 0; round < kRounds; ++round) {
    const bool last = round + 1 == kRounds;
    for (int k = 0; k < K; ++k) {
      V c[9];
      cofactors<O>(x[k], c);
      const V det = det3<O>(x[k], c);
      V a = half, b;
      if (round < kScaled) {
        // zeta = (|X^-1|_F / |X|_F)^(1/2) = (|C|^2 / (det^2 |X|^2))^(1/4).
        const V q = O::div(frob2<O>(c), O::mul(O::mul(det, det), frob2<O>(x[k])));
        const V zeta = O::sqrt(O::sqrt(q));
        a = O::mul(half, zeta);
        b = O::div(half, O::mul(zeta, det));
      } else {
        b = O::div(half, det);
      }
      V change = zero;
      for (int e = 0; e < 9; ++e) {
        const V xn = O::fma(a, x[k][e], O::mul(b, c[e]));
        if (last) {
          const V dx = O::sub(xn, x[k][e]);
          change = O::fma(dx, dx, change);
        }
        x[k][e] = xn;
      }
      if (last) ok[k] = O::and_(ok[k], O::gt(O::set1(kConverged2), change));
    }
  }
  uint32_t bad = 0;
  for (int k = 0; k < K; ++k) {
    for (int e = 0; e < 9; ++e)
      O::store(R + e * kArapPolarLanes + k * W, O::blend(ok[k], x[k][e], (e % 4 == 0) ? one : zero));
    bad |= (~O::bits(ok[k]) & ((1u << W) - 1u)) << (k * W);
  }
  return bad;
}

}  // namespace s2f::geom::arap_polar_detail
