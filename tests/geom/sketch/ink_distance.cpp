#include "geom/sketch/ink_distance.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "geom/sketch/rasterize_sketch.h"
#include "base/rng.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

// Nearest ink by looking at every ink pixel.
float brute_distance(const Image& img, int x, int y) {
  float best = std::numeric_limits<float>::infinity();
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i)
      if (img.at(i, j)[0] < 128) best = std::min(best, std::hypot(float(i - x), float(j - y)));
  return best;
}

Image vertical_line(int column) {
  Image img = sketch_canvas();
  Eigen::MatrixX2d P(2, 2);
  P << column, 20, column, 236;
  rasterize_stroke(P, false, img);
  return img;
}

}  // namespace

TEST_CASE("distance_to_ink matches a brute-force search", "[ink_distance]") {
  Image img(61, 47, 1, kPaper);
  Rng rng(7);
  for (int n = 0; n < 25; ++n) img.at(rng.uniform_int(61), rng.uniform_int(47))[0] = kInk;
  img.at(60, 46)[0] = kInk;  // a corner, so the far side is reached too
  const Eigen::MatrixXf d = distance_to_ink(img);
  REQUIRE(d.rows() == 47);
  REQUIRE(d.cols() == 61);
  float worst = 0;
  for (int y = 0; y < 47; ++y)
    for (int x = 0; x < 61; ++x) worst = std::max(worst, std::abs(d(y, x) - brute_distance(img, x, y)));
  CHECK(worst < 1e-4f);
}

TEST_CASE("distance_to_ink of a single dot is the Euclidean distance", "[ink_distance]") {
  Image img(40, 30, 1, kPaper);
  img.at(3, 25)[0] = kInk;
  const Eigen::MatrixXf d = distance_to_ink(img);
  CHECK(d(25, 3) == 0.0f);
  CHECK(d(0, 39) == Approx(std::hypot(36.0, 25.0)).epsilon(1e-6));
  CHECK(d(25, 10) == Approx(7.0));
}

TEST_CASE("distance_to_ink without ink is infinite", "[ink_distance]") {
  const Eigen::MatrixXf d = distance_to_ink(sketch_canvas());
  CHECK(std::isinf(d(0, 0)));
  CHECK(std::isinf(d(255, 255)));
  CHECK(std::isinf(ink_distance(sketch_canvas(), vertical_line(100))));
}

TEST_CASE("ink_distance is zero for the same lines and grows with a shift", "[ink_distance]") {
  const Image a = vertical_line(100);
  CHECK(ink_distance(a, a) == 0.0);
  const double d3 = ink_distance(a, vertical_line(103)), d10 = ink_distance(a, vertical_line(110));
  // Lines are 3 pixels wide: their ink pixels lie shift - 2, - 1 and - 0 away.
  CHECK(d3 == Approx(2.0).margin(0.05));
  CHECK(d10 == Approx(9.0).margin(0.05));
  CHECK(ink_distance(vertical_line(110), a) == d10);  // symmetric
  CHECK(std::isinf(ink_distance(a, Image(10, 10, 1, kPaper))));  // sizes differ
}

TEST_CASE("polyline_ink_distance: the mean distance to the ink along a line, capped, as the distance transform gives it", "[ink_distance]") {
  Image img = sketch_canvas();
  Eigen::MatrixX2d ink(2, 2);
  ink << 40, 100, 200, 100;  // a horizontal line at row 100
  const uint8_t black[3] = {0, 0, 0};
  rasterize_polyline(ink, false, 1.0, img, black);
  Eigen::MatrixX2d along(2, 2);
  along << 60, 100, 180, 100;  // on the line
  CHECK(polyline_ink_distance(img, along, false, 20) == 0.0);
  along << 60, 106, 180, 106;  // 6 px below it
  CHECK(polyline_ink_distance(img, along, false, 20) == Approx(6.0));
  CHECK(polyline_ink_distance(img, along, false, 4) == Approx(4.0));  // capped
  along << 60, 140, 180, 140;  // 40 px away: every sample at the cap
  CHECK(polyline_ink_distance(img, along, false, 20) == Approx(20.0));
  // Half on the line, half far off: the mean of both.
  Eigen::MatrixX2d bent(3, 2);
  bent << 100, 100, 200, 100, 200, 200;
  const double m = polyline_ink_distance(img, bent, false, 20);
  CHECK(m > 8.0);
  CHECK(m < 12.0);
  // Each sample's distance is the distance transform's there.
  const Eigen::MatrixXf d = distance_to_ink(img);
  Eigen::MatrixX2d probe(2, 2);
  probe << 120, 93, 121, 93;
  CHECK(polyline_ink_distance(img, probe, false, 20) == Approx(0.5 * (d(93, 120) + d(93, 121))));
  // Off the canvas counts as the cap; too few or non-finite points: -1.
  along << -50, 100, -10, 100;
  CHECK(polyline_ink_distance(img, along, false, 20) == Approx(20.0));
  CHECK(polyline_ink_distance(img, Eigen::MatrixX2d(1, 2), false, 20) == -1);
  along(0, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(polyline_ink_distance(img, along, false, 20) == -1);
}

TEST_CASE("polyline_ink_distance: each sample is the nearest ink within the cap, as a scan of the whole window gives it", "[ink_distance]") {
  // Scattered ink and two-point lines at fractional positions: every sample's
  // distance (the rows read from the point outwards, each only as far across
  // as could come nearer) must be the full window's minimum, bit for bit.
  Image img = sketch_canvas();
  Rng rng(7);
  for (int i = 0; i < 300; ++i) {
    const int x = int(rng.uniform() * img.width), y = int(rng.uniform() * img.height);
    img.at(std::min(x, img.width - 1), std::min(y, img.height - 1))[0] = 0;
  }
  auto window_min = [&](double x, double y, double cap) {
    const int r = int(std::ceil(cap)), cx = int(std::lround(x)), cy = int(std::lround(y));
    double best = cap * cap;
    for (int py = std::max(0, cy - r); py <= std::min(img.height - 1, cy + r); ++py)
      for (int px = std::max(0, cx - r); px <= std::min(img.width - 1, cx + r); ++px)
        if (img.at(px, py)[0] < 128) best = std::min(best, (px - x) * (px - x) + (py - y) * (py - y));
    return std::sqrt(best);
  };
  for (double cap : {3.0, 7.5, 20.0})
    for (int t = 0; t < 200; ++t) {
      Eigen::MatrixX2d P(2, 2);
      P << rng.uniform() * 280 - 12, rng.uniform() * 280 - 12, 0, 0;
      P.row(1) = P.row(0) + Eigen::RowVector2d(rng.uniform() * 0.7, rng.uniform() * 0.7);  // under 1 px: one sample and the end
      const double want = 0.5 * (window_min(P(0, 0), P(0, 1), cap) + window_min(P(1, 0), P(1, 1), cap));
      INFO("cap " << cap << " at " << P.row(0));
      CHECK(polyline_ink_distance(img, P, false, cap) == want);
    }
}
