// geom/sketch/ink_components: 8-connected pieces of ink, counted in pixels.
#include "geom/sketch/ink_components.h"

#include <catch2/catch.hpp>

using namespace s2f::geom;

TEST_CASE("ink_component_sizes: diagonal neighbours join, paper apart splits, other channels are not read", "[ink_components]") {
  Image im(8, 6, 3, 255);
  auto dot = [&](int x, int y, uint8_t v) { im.pixels[(size_t(y) * 8 + size_t(x)) * 3] = v; };
  dot(0, 0, 0), dot(1, 1, 0), dot(2, 2, 100);  // a diagonal: one piece of 3
  dot(6, 0, 0), dot(7, 0, 0);                  // a piece of 2, apart from it
  dot(5, 5, 127);                              // just dark enough
  dot(3, 5, 128);                              // paper
  im.pixels[(size_t(4) * 8 + 4) * 3 + 1] = 0;  // dark only in the second channel: paper
  CHECK(ink_component_sizes(im) == std::vector<int>{3, 2, 1});
  CHECK(ink_component_sizes(Image(4, 4, 1, 255)).empty());
  CHECK(ink_component_sizes(Image(3, 2, 1, 0)) == std::vector<int>{6});
}
