// The factored core's basis B in half precision, for the run time's faces.
// B z streams B once per face; after the networks have run it comes from
// memory, so half the bytes is half the time. The rows are stored in tiles of
// kHalfTile, each tile's kHalfTile x r block column by column, so that one
// face reads a single sequential stream. Every kernel (scalar, AVX2 + F16C,
// AVX-512, NEON) sums a row's r products in order with fused multiply-adds
// from zero, so all give the same bits, for any thread count.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "base/cpu_features.h"
#include "geom/face/bilinear_factor.h"

namespace s2f::geom {

constexpr long kHalfTile = 64;  // rows per tile: the tile's sums stay in registers

// The leading `split` columns carry most of a face (the first is nearly the
// mean face) and half's 11 bits lose a few hundredths of a millimetre there,
// so each is stored twice: rounded, then its rounding error rounded (22 bits).
struct BilinearFactorHalf {
  std::vector<uint16_t> basis;  // ceil(n / kHalfTile) tiles of kHalfTile x columns(), zero-padded
  long n = 0;
  int rank = 0;
  int split = 0;  // leading columns stored as a pair (value, error)
  int columns() const { return rank + split; }
  long tiles() const { return (n + kHalfTile - 1) / kHalfTile; }
};

// B rounded to the nearest half (IEEE binary16, ties to even), the first
// `split` columns as pairs.
void bilinear_factor_half(const BilinearFactor& f, BilinearFactorHalf& h, int split = 4);
// B z, z of length rank; `threads` share the tiles.
Eigen::VectorXf bilinear_factor_half_eval(const BilinearFactorHalf& h, const Eigen::VectorXf& z, int threads = 1);

// One tile of kHalfTile rows: y = block z (block kHalfTile x r, column by
// column). The kernel of each SIMD level (bilinear_factor_half_*.cpp; the
// scalar one is the reference), or null where this build or CPU lacks it.
using HalfTileKernel = void (*)(const uint16_t* block, const float* z, int r, float* y);
HalfTileKernel bilinear_factor_half_tile(SimdLevel level);
// The level bilinear_factor_half_eval uses: simd_level() where it has a
// kernel, else scalar.
SimdLevel bilinear_factor_half_level();

}  // namespace s2f::geom
