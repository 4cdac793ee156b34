#include "geom/sketch/rasterize_sketch.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

TEST_CASE("canvas convention maps model centimetres to pixels", "[sketch]") {
  CHECK(canvas_from_model(0, 2).isApprox(Eigen::Vector2d(128, 128)));
  CHECK(canvas_from_model(1, 2).isApprox(Eigen::Vector2d(137, 128)));
  CHECK(canvas_from_model(0, 3).isApprox(Eigen::Vector2d(128, 119)));
  CHECK(model_from_canvas(137, 119).isApprox(Eigen::Vector2d(1, 3)));
  const Image c = sketch_canvas();
  CHECK(c.width == kSketchSize);
  CHECK(c.height == kSketchSize);
  CHECK(test_ink_pixels(c) == 0);
}

TEST_CASE("strokes are 2 to 3 pixels wide, hard-edged", "[sketch]") {
  for (double y : {100.0, 100.25, 100.5}) {
    Image im = sketch_canvas();
    Eigen::MatrixX2d P(2, 2);
    P << 20, y, 220, y;
    rasterize_stroke(P, false, im);
    for (uint8_t p : im.pixels) CHECK((p == kInk || p == kPaper));
    // Column 120: count inked rows.
    int rows = 0;
    for (int r = 0; r < kSketchSize; ++r) rows += *im.at(120, r) == kInk;
    CHECK(rows >= 2);
    CHECK(rows <= 3);
  }
  // Diagonal strokes are as thick across as straight ones (within a pixel).
  Image d = sketch_canvas();
  Eigen::MatrixX2d P(2, 2);
  P << 40, 40, 200, 200;
  rasterize_stroke(P, false, d);
  const double length = std::sqrt(2.0) * 160;
  CHECK(test_ink_pixels(d) / length > 2.0);
  CHECK(test_ink_pixels(d) / length < 3.6);
}

TEST_CASE("stroke rasteriser clips, skips non-finite points and translates exactly", "[sketch]") {
  Image im = sketch_canvas();
  Eigen::MatrixX2d P(4, 2);
  P << -1e9, 50, 300, 50, NAN, 10, 100, 100;
  rasterize_stroke(P, false, im);  // first segment clipped; segments touching NaN skipped
  CHECK(test_ink_pixels(im) > 0);
  CHECK(*im.at(128, 50) == kInk);
  CHECK(*im.at(100, 100) == kPaper);
  // An integer shift of the polyline shifts the pixels.
  Eigen::MatrixX2d Q(3, 2);
  Q << 30.3, 40.7, 90.1, 120.4, 150.8, 60.2;
  Image a = sketch_canvas(), b = sketch_canvas();
  rasterize_stroke(Q, true, a);
  Eigen::MatrixX2d Qs = Q.rowwise() + Eigen::RowVector2d(7, -5);
  rasterize_stroke(Qs, true, b);
  long same = 0, total = 0;
  for (int y = 10; y < 246; ++y)
    for (int x = 10; x < 246; ++x)
      if (*a.at(x, y) == kInk) {
        ++total;
        same += *b.at(x + 7, y - 5) == kInk;
      }
  CHECK(total > 100);
  CHECK(same == total);
}

TEST_CASE("a segment between points near +-DBL_MAX is clipped, not NaN", "[sketch]") {
  // b - a overflows to inf: the clip made NaN and converted it to int
  // (undefined; the sanitizer build aborts on it) and drew nothing. Now the
  // clip runs on b / 2 - a / 2. Its parameter cannot resolve the canvas on a
  // segment 3.4e308 long, so what is drawn is where the line meets the canvas
  // to within the clip's precision: on row 128, inside the canvas.
  Image im = sketch_canvas();
  Eigen::MatrixX2d P(2, 2);
  P << -1.7e308, 128, 1.7e308, 128;
  rasterize_stroke(P, false, im);
  CHECK(test_ink_pixels(im) > 0);
  for (int y = 0; y < kSketchSize; ++y)
    for (int x = 0; x < kSketchSize; ++x)
      if (*im.at(x, y) == kInk) CHECK(std::abs(y - 128) <= 1);
  Image d = sketch_canvas();
  P << -1.7e308, -1.7e308, 1.7e308, 1.7e308;
  rasterize_stroke(P, false, d);  // the diagonal: no NaN reaches int()
  for (uint8_t p : d.pixels) CHECK((p == kInk || p == kPaper));
}
