#include "geom/sketch/snap_to_ink.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "geom/sketch/rasterize_sketch.h"

using namespace s2f;
using namespace s2f::geom;

TEST_CASE("snap_to_ink moves points onto the middle of the nearest line within the radius", "[snap_to_ink]") {
  Image img = sketch_canvas();
  Eigen::MatrixX2d line(2, 2);
  line << 100, 20, 100, 236;  // inks columns 99 to 101
  rasterize_stroke(line, false, img);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixX2d P(5, 2);
  P << 104, 120,  // 3 px from the line's near edge
      95.5, 60,   // the other side
      110, 120,   // 9 px away: beyond a radius of 5
      100, 130,   // already on it
      nan, 50;
  CHECK(snap_to_ink(img, 5, P) == 3);
  CHECK(P(0, 0) == Approx(100).margin(0.35));
  CHECK(P(0, 1) == Approx(120).margin(0.35));
  CHECK(P(1, 0) == Approx(100).margin(0.35));
  CHECK(P(2, 0) == 110);  // left where it was
  CHECK(P(3, 0) == Approx(100).margin(0.35));
  CHECK(std::isnan(P(4, 0)));
  Eigen::MatrixX2d Q(1, 2);
  Q << 104, 120;
  CHECK(snap_to_ink(sketch_canvas(), 5, Q) == 0);  // no ink: nothing moves
  CHECK(Q(0, 0) == 104);
  CHECK(snap_to_ink(img, 1e300, Q) == 1);  // a huge radius is clamped to the image
}
