// ARAP's rotation fit for kArapPolarLanes covariances at once, stored as
// structure of arrays, one build per ISA (arap_polar_{avx2,avx512,neon}.cpp)
// of the one algorithm in arap_polar_impl.h; arap_polar.cpp holds the scalar
// reference and the dispatch.
//
// Algorithm: the orthogonal polar factor by Newton's iteration
// X <- (zeta X + X^-T / zeta) / 2 from X = M / |M|_F, zeta the Frobenius
// scaling (Higham 1986), a fixed number of rounds, X^-T as cofactors over the
// determinant: a few dozen multiply-adds and 4 divisions or square roots per
// round, no branches, so every lane runs the same instructions. For det M > 0
// the polar factor is the rotation closest_rotation gives. Lanes it cannot do
// (det M <= kArapPolarDetFloor |M|_F^3: rank < 3 within tolerance,
// reflections, zero, non-finite; or not converged) are flagged for the scalar
// closest_rotation_fast.
//
// Every build uses only correctly rounded operations (fused multiply-adds,
// division, square root) in the same order per lane, and these files are
// compiled without contraction, so all builds give the same bits
// (tests/geom/deform/arap_polar.cpp).
#pragma once
#include <cstdint>

#include "base/cpu_features.h"

namespace s2f::geom {

constexpr int kArapPolarLanes = 16;
// Relative determinant below which a lane is left to the scalar fit.
constexpr double kArapPolarDetFloor = 1e-9;

// M and R are 9 x kArapPolarLanes, entry-major: M[e * kArapPolarLanes + l]
// is entry e = 3 * row + col of lane l's matrix. Writes R = the rotation
// maximising tr(R^T M) for every lane not in the returned bit mask (those get
// the identity). `level` must be supported by the CPU (cpu_supports).
uint32_t arap_polar_lanes(const double* M, double* R, SimdLevel level);

// The same with simd_level()'s build.
uint32_t arap_polar_lanes(const double* M, double* R);

// The build arap_polar_lanes(M, R) runs: "avx512", "avx2", "neon" or "scalar"
// (with "scalar", arap_rotations fits every lane by closest_rotation_fast).
const char* arap_polar_kernel();

}  // namespace s2f::geom
