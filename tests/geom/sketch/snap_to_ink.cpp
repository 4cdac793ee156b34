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

namespace {

// The nearest ink pixel as a plain row-major scan of the whole window finds
// it (the first of equal distances), then the same two mean-shift steps:
// the reference that snap_to_ink's row order must agree with.
Eigen::Vector2d snap_reference(const Image& s, double radius, Eigen::Vector2d p) {
  const int r = int(std::ceil(radius)), cx = int(std::lround(p.x())), cy = int(std::lround(p.y()));
  double best = radius * radius + 1e-9;
  int bx = -1, by = -1;
  for (int py = std::max(0, cy - r); py <= std::min(s.height - 1, cy + r); ++py)
    for (int px = std::max(0, cx - r); px <= std::min(s.width - 1, cx + r); ++px) {
      const double d2 = (px - p.x()) * (px - p.x()) + (py - p.y()) * (py - p.y());
      if (s.at(px, py)[0] < 128 && d2 < best) best = d2, bx = px, by = py;
    }
  if (bx < 0) return p;
  double mx = bx, my = by;
  for (int step = 0; step < 2; ++step) {
    double sx = 0, sy = 0;
    int n = 0;
    for (int py = std::max(0, int(my) - 2); py <= std::min(s.height - 1, int(my) + 3); ++py)
      for (int px = std::max(0, int(mx) - 2); px <= std::min(s.width - 1, int(mx) + 3); ++px)
        if (s.at(px, py)[0] < 128 && (px - mx) * (px - mx) + (py - my) * (py - my) <= 4) sx += px, sy += py, ++n;
    if (n) mx = sx / n, my = sy / n;
  }
  return {mx, my};
}

}  // namespace

TEST_CASE("snap_to_ink picks the pixel a row-major scan of its window picks, ties included", "[snap_to_ink]") {
  // Specks and crossing lines, and points at pixel centres and halfway
  // between them, where several ink pixels lie at one distance; on the
  // canvas and on an image whose rows end inside a 64-pixel word of the mask.
  const int width = GENERATE(256, 150);
  Image img(width, 256, 1, 255);
  uint64_t h = 12345;
  auto next = [&h](int n) { return int((h = h * 6364136223846793005ULL + 1442695040888963407ULL) >> 33) % n; };
  for (int k = 0; k < 400; ++k) img.at(next(width), next(256))[0] = 0;
  for (int k = 0; k < 12; ++k) {
    Eigen::MatrixX2d line(2, 2);
    line << next(width), next(256), next(width), next(256);
    rasterize_stroke(line, false, img);
  }
  Eigen::MatrixX2d P(3000, 2);
  for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i) << 0.5 * next(2 * width + 20) - 5, 0.5 * next(532) - 5;
  const InkMask mask = ink_mask(img);
  // The rounds' 5 px, the placement read's 10, and 40: a window wider than a
  // 64-pixel word of the mask, which is searched word by word.
  for (double radius : {1.5, 5.0, 7.0, 10.0, 40.0}) {
    Eigen::MatrixX2d Q = P, R = P;
    snap_to_ink(img, radius, Q);
    snap_to_ink(mask, radius, R);
    CHECK(Q == R);
    int moved = 0;
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const Eigen::Vector2d want = snap_reference(img, radius, P.row(i).transpose());
      INFO("radius " << radius << " point " << P(i, 0) << ", " << P(i, 1));
      REQUIRE(Q(i, 0) == want.x());
      REQUIRE(Q(i, 1) == want.y());
      moved += Q.row(i) != P.row(i);
    }
    CHECK(moved > 100);  // the points did reach ink
  }
}
