#include "geom/face/bilinear_factor_half.h"

#include <algorithm>
#include <cmath>

#include "base/cpu_features.h"
#include "base/half.h"
#include "base/thread_pool.h"

namespace s2f::geom {

#if defined(__x86_64__) && defined(__GNUC__)
void half_tile_avx2(const uint16_t* block, const float* z, int r, float* y);    // _avx2.cpp
void half_tile_avx512(const uint16_t* block, const float* z, int r, float* y);  // _avx512.cpp
#elif defined(__aarch64__)
void half_tile_neon(const uint16_t* block, const float* z, int r, float* y);  // _neon.cpp
#endif

namespace {

void half_tile_scalar(const uint16_t* block, const float* z, int r, float* y) {
  float acc[kHalfTile] = {};
  for (int k = 0; k < r; ++k) {
    const uint16_t* col = block + long(k) * kHalfTile;
    for (long i = 0; i < kHalfTile; ++i) acc[i] = std::fma(f16_to_f32(col[i]), z[k], acc[i]);
  }
  std::copy(acc, acc + kHalfTile, y);
}

}  // namespace

HalfTileKernel bilinear_factor_half_tile(SimdLevel level) {
  if (level == SimdLevel::scalar) return half_tile_scalar;
  if (!cpu_supports(level)) return nullptr;
#if defined(__x86_64__) && defined(__GNUC__)
  if (level == SimdLevel::avx512) return half_tile_avx512;
  if (level == SimdLevel::avx2) return half_tile_avx2;
#elif defined(__aarch64__)
  if (level == SimdLevel::neon) return half_tile_neon;
#endif
  return nullptr;
}

// The one dispatch point.
SimdLevel bilinear_factor_half_level() {
  const SimdLevel l = simd_level();
  return bilinear_factor_half_tile(l) ? l : SimdLevel::scalar;
}

void bilinear_factor_half(const BilinearFactor& f, BilinearFactorHalf& h, int split) {
  h.n = f.n();
  h.rank = f.rank();
  h.split = std::clamp(split, 0, h.rank);
  const long cols = h.columns();
  h.basis.assign(size_t(h.tiles() * kHalfTile * cols), 0);
  for (long t = 0; t < h.tiles(); ++t) {
    uint16_t* block = h.basis.data() + t * kHalfTile * cols;
    const long r0 = t * kHalfTile, w = std::min(kHalfTile, h.n - r0);
    for (int k = 0; k < h.rank; ++k) {
      // Column k's place: pairs first (2k, 2k + 1), then the rest.
      const long c = k < h.split ? 2 * k : k + h.split;
      for (long i = 0; i < w; ++i) {
        const float b = f.basis(r0 + i, k);
        const uint16_t hi = f16_from_f32(b);
        block[c * kHalfTile + i] = hi;
        if (k < h.split) block[(c + 1) * kHalfTile + i] = f16_from_f32(b - f16_to_f32(hi));
      }
    }
  }
}

Eigen::VectorXf bilinear_factor_half_eval(const BilinearFactorHalf& h, const Eigen::VectorXf& z, int threads) {
  const HalfTileKernel kernel = bilinear_factor_half_tile(bilinear_factor_half_level());
  const long tiles = h.tiles(), block = kHalfTile * long(h.columns());
  // A pair's two columns both take their column's coefficient.
  Eigen::VectorXf zz(h.columns());
  for (int k = 0; k < h.rank; ++k) {
    if (k < h.split) zz(2 * k) = zz(2 * k + 1) = z(k);
    else zz(k + h.split) = z(k);
  }
  // Padded to whole tiles so every kernel writes kHalfTile rows.
  Eigen::VectorXf y(tiles * kHalfTile);
  const auto run = [&](long t0, long t1) {
    for (long t = t0; t < t1; ++t) kernel(h.basis.data() + t * block, zz.data(), h.columns(), y.data() + t * kHalfTile);
  };
  threads = std::max(1, threads);
  if (threads == 1) {
    run(0, tiles);
  } else {
    run_threads(threads, [&](int i) { run(tiles * i / threads, tiles * (i + 1) / threads); });
  }
  y.conservativeResize(h.n);
  return y;
}

}  // namespace s2f::geom
