#include "geom/sketch/ink_mask.h"

#include <algorithm>
#include <cstring>

namespace s2f::geom {

namespace {

// Bit i set where byte i of the 8 grey pixels in w is ink (its top bit clear):
// each byte's flag moved to bit 8i, then one multiply gathers the eight into
// the top byte without carries.
uint64_t ink_bits8(const uint8_t* p) {
  uint64_t w;
  std::memcpy(&w, p, 8);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  w = __builtin_bswap64(w);
#endif
  const uint64_t flags = (~w & 0x8080808080808080ULL) >> 7;
  return (flags * 0x0102040810204080ULL) >> 56;
}

int count_trailing(uint64_t w) { return __builtin_ctzll(w); }
int highest_bit(uint64_t w) { return 63 - __builtin_clzll(w); }

// Word `i` of row y with only columns lo..hi kept.
uint64_t masked_word(const InkMask& m, int y, int i, int lo, int hi) {
  uint64_t w = m.row(y)[i];
  const int base = i * 64;
  if (lo > base) w &= ~0ULL << (lo - base);
  if (hi < base + 63) w &= ~0ULL >> (base + 63 - hi);
  return w;
}

}  // namespace

InkMask ink_mask(const Image& sketch) {
  InkMask m;
  if (sketch.empty() || sketch.width <= 0 || sketch.height <= 0 || sketch.channels < 1) return m;
  m.width = sketch.width, m.height = sketch.height, m.words = (sketch.width + 63) / 64;
  m.bits.assign(size_t(m.words) * size_t(m.height), 0);
  for (int y = 0; y < m.height; ++y) {
    uint64_t* row = m.bits.data() + size_t(y) * m.words;
    int x = 0;
    if (sketch.channels == 1) {
      const uint8_t* p = sketch.at(0, y);
      for (; x + 8 <= m.width; x += 8) row[x >> 6] |= ink_bits8(p + x) << (x & 63);
    }
    for (; x < m.width; ++x)
      if (sketch.at(x, y)[0] < 128) row[x >> 6] |= 1ULL << (x & 63);
  }
  return m;
}

int ink_at_or_before(const InkMask& m, int y, int lo, int hi, int at) {
  hi = std::min(hi, at);
  if (lo > hi) return -1;
  for (int i = hi >> 6; i >= lo >> 6; --i)
    if (const uint64_t w = masked_word(m, y, i, lo, hi)) return i * 64 + highest_bit(w);
  return -1;
}

int ink_at_or_after(const InkMask& m, int y, int lo, int hi, int at) {
  lo = std::max(lo, at);
  if (lo > hi) return -1;
  for (int i = lo >> 6; i <= hi >> 6; ++i)
    if (const uint64_t w = masked_word(m, y, i, lo, hi)) return i * 64 + count_trailing(w);
  return -1;
}

}  // namespace s2f::geom
