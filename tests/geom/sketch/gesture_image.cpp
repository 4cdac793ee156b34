// geom/sketch/gesture_image: the one normalisation of strokes and pictures.
#include "geom/sketch/gesture_image.h"

#include <catch2/catch.hpp>

#include "geom/sketch/rasterize_sketch.h"

using namespace s2f::geom;

namespace {

Eigen::MatrixX2d arc(double cx, double cy) {
  Eigen::MatrixX2d m(60, 2);
  for (int i = 0; i < 60; ++i) m.row(i) << cx + 30 * std::cos(0.1 * i), cy + 20 * std::sin(0.1 * i);
  return m;
}

}  // namespace

TEST_CASE("gesture_image_normalize centres the ink by whole pixels and keeps its size", "[gesture]") {
  std::string error;
  Image a = sketch_canvas(), b = sketch_canvas(), na, nb, ns;
  rasterize_stroke(arc(40, 50), false, a);    // drawn near the top left corner
  rasterize_stroke(arc(190, 200), false, b);  // and near the bottom right
  REQUIRE(gesture_image_normalize(a, na, error));
  REQUIRE(gesture_image_normalize(b, nb, error));
  CHECK(na.pixels == nb.pixels);
  long ink_a = 0, ink_n = 0;
  int x0 = 256, x1 = -1, y0 = 256, y1 = -1;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      ink_a += *a.at(x, y) < 128;
      if (*na.at(x, y) < 128) ++ink_n, x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  CHECK(ink_a == ink_n);  // moved, not scaled
  CHECK(std::abs(x0 + x1 - 255) <= 1);
  CHECK(std::abs(y0 + y1 - 255) <= 1);
  // The stroke's own picture is the same as its drawn picture's.
  REQUIRE(gesture_image(arc(40, 50), ns, error));
  CHECK(ns.pixels == na.pixels);
  // Idempotent.
  Image again;
  REQUIRE(gesture_image_normalize(na, again, error));
  CHECK(again.pixels == na.pixels);
  CHECK_FALSE(gesture_image_normalize(sketch_canvas(), again, error));
  CHECK(error.find("no ink") != std::string::npos);
  CHECK_FALSE(gesture_image_normalize(Image(64, 64, 1, 255), again, error));
}

TEST_CASE("gesture_ink_components counts separate strokes", "[gesture]") {
  Image im = sketch_canvas();
  rasterize_stroke(arc(60, 60), false, im);
  CHECK(gesture_ink_components(im, 15) == 1);
  rasterize_stroke(arc(160, 160), false, im);
  Eigen::MatrixX2d dot(1, 2);
  dot << 20, 230;
  rasterize_stroke(dot, false, im);  // a speck under 15 px is not counted
  CHECK(gesture_ink_components(im, 15) == 2);
  CHECK(gesture_ink_components(im, 1) == 3);
}
