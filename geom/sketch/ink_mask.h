// A sketch's ink as one bit per pixel (ink: darker than 128 in the first
// channel, rasterize_sketch.h), so that a search for the nearest ink reads a
// row's pixels as a few 64-bit words: what snap_to_ink and the fit read
// many times over one drawing.
#pragma once
#include <cstdint>
#include <vector>

#include "geom/mesh/image.h"

namespace s2f::geom {

struct InkMask {
  int width = 0, height = 0;
  int words = 0;                // 64-bit words per row
  std::vector<uint64_t> bits;   // row y, pixel x: bit x % 64 of word y * words + x / 64

  bool empty() const { return bits.empty(); }
  bool ink(int x, int y) const { return (bits[size_t(y) * words + size_t(x >> 6)] >> (x & 63)) & 1; }
  const uint64_t* row(int y) const { return bits.data() + size_t(y) * words; }
};

InkMask ink_mask(const Image& sketch);

// The 64 pixels of row y from column lo (0 <= lo < width) as bits, bit i
// column lo + i; columns past the row's end read as paper.
inline uint64_t ink_window(const InkMask& m, int y, int lo) {
  const uint64_t* row = m.row(y);
  const int i = lo >> 6, s = lo & 63;
  uint64_t w = row[i] >> s;
  if (s && i + 1 < m.words) w |= row[i + 1] << (64 - s);
  return w;
}

// Columns lo..hi of row y (hi - lo < 64) as bits, bit i column lo + i.
inline uint64_t ink_columns(const InkMask& m, int y, int lo, int hi) {
  const uint64_t w = ink_window(m, y, lo);
  return hi - lo == 63 ? w : w & ((1ULL << (hi - lo + 1)) - 1);
}

// The ink pixel of row y in columns lo..hi (inclusive, within the row)
// nearest below or at `at` (the highest such column), -1 if none; and the
// nearest above or at it (the lowest), -1 if none.
int ink_at_or_before(const InkMask& m, int y, int lo, int hi, int at);
int ink_at_or_after(const InkMask& m, int y, int lo, int hi, int at);

// Both at once about a point between columns split and split + 1: the ink
// in lo..hi at or left of split and right of it, nearest it (-1 for none).
// In a row only these two can be nearest the point. A window of up to 64
// columns is one word's bits.
inline void ink_either_side(const InkMask& m, int y, int lo, int hi, int split, int& left, int& right) {
  left = right = -1;
  if (lo > hi) return;
  if (hi - lo >= 64) {
    left = ink_at_or_before(m, y, lo, hi, split), right = ink_at_or_after(m, y, lo, hi, split + 1);
    return;
  }
  const uint64_t w = ink_columns(m, y, lo, hi);
  const uint64_t at_or_left = split < lo ? 0 : split - lo >= 63 ? ~0ULL : (2ULL << (split - lo)) - 1;
  if (const uint64_t l = w & at_or_left) left = lo + 63 - __builtin_clzll(l);
  if (const uint64_t r = w & ~at_or_left) right = lo + __builtin_ctzll(r);
}

}  // namespace s2f::geom
