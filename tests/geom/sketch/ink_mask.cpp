#include "geom/sketch/ink_mask.h"

#include <algorithm>
#include <catch2/catch.hpp>

using namespace s2f::geom;

namespace {

uint64_t lcg(uint64_t& h) { return (h = h * 6364136223846793005ULL + 1442695040888963407ULL) >> 33; }

// Random grey pixels, a quarter of them ink, some at the ink threshold's edges.
Image random_image(int w, int h, int channels, uint64_t seed) {
  Image img(w, h, channels, 255);
  const uint8_t levels[] = {0, 127, 128, 255};
  for (uint8_t& p : img.pixels) p = lcg(seed) % 4 == 0 ? levels[lcg(seed) % 2] : levels[2 + lcg(seed) % 2];
  return img;
}

}  // namespace

TEST_CASE("ink_mask holds a bit for every pixel darker than 128, any width, grey or RGB", "[ink_mask]") {
  for (int w : {1, 7, 8, 63, 64, 65, 130, 256})
    for (int channels : {1, 3}) {
      const Image img = random_image(w, 5, channels, uint64_t(w * 10 + channels));
      const InkMask m = ink_mask(img);
      REQUIRE(m.width == w);
      REQUIRE(m.words == (w + 63) / 64);
      int ink = 0;
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < w; ++x) {
          INFO("width " << w << " channels " << channels << " pixel " << x << ", " << y);
          REQUIRE(m.ink(x, y) == (img.at(x, y)[0] < 128));
          ink += m.ink(x, y);
        }
      // No bit beyond the row's last pixel.
      for (int y = 0; y < img.height; ++y)
        if (w % 64) CHECK((m.row(y)[m.words - 1] >> (w % 64)) == 0);
      if (w >= 64) CHECK(ink > 0);
    }
  CHECK(ink_mask(Image()).empty());
}

TEST_CASE("ink_at_or_before / after find the nearest ink column within bounds", "[ink_mask]") {
  const Image img = random_image(200, 3, 1, 99);
  const InkMask m = ink_mask(img);
  uint64_t h = 7;
  for (int trial = 0; trial < 5000; ++trial) {
    const int y = int(lcg(h) % 3), lo = int(lcg(h) % 200), hi = int(lcg(h) % 200), at = int(lcg(h) % 220) - 10;
    int before = -1, after = -1;
    for (int x = lo; x <= hi; ++x)
      if (img.at(x, y)[0] < 128) {
        if (x <= at) before = x;
        if (x >= at && after < 0) after = x;
      }
    INFO("row " << y << " columns " << lo << ".." << hi << " at " << at);
    REQUIRE(ink_at_or_before(m, y, lo, hi, at) == before);
    REQUIRE(ink_at_or_after(m, y, lo, hi, at) == after);
  }
}

TEST_CASE("ink_either_side finds the nearest ink at or left of a split and right of it, in one word or many", "[ink_mask]") {
  const Image img = random_image(200, 3, 1, 42);
  const InkMask m = ink_mask(img);
  uint64_t h = 11;
  for (int trial = 0; trial < 20000; ++trial) {
    const int y = int(lcg(h) % 3), lo = int(lcg(h) % 200);
    const int hi = trial % 2 ? std::min(199, lo + int(lcg(h) % 64)) : int(lcg(h) % 200);  // narrow, or any
    const int split = int(lcg(h) % 220) - 10;
    int want_left = -1, want_right = -1;
    for (int x = lo; x <= hi; ++x)
      if (img.at(x, y)[0] < 128) {
        if (x <= split) want_left = x;
        if (x > split && want_right < 0) want_right = x;
      }
    int left, right;
    ink_either_side(m, y, lo, hi, split, left, right);
    INFO("row " << y << " columns " << lo << ".." << hi << " split " << split);
    REQUIRE(left == want_left);
    REQUIRE(right == want_right);
  }
}
