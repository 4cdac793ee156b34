#include "geom/sketch/snap_to_ink.h"

#include <algorithm>
#include <cmath>

namespace s2f::geom {

int snap_to_ink(const Image& sketch, double radius, Eigen::MatrixX2d& P) {
  if (sketch.empty() || !(radius >= 0)) return 0;
  const int r = int(std::ceil(std::min(radius, double(sketch.width + sketch.height))));
  int snapped = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double x = P(i, 0), y = P(i, 1);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    const int cx = int(std::lround(x)), cy = int(std::lround(y));
    double best = radius * radius + 1e-9;
    int bx = -1, by = -1;
    for (int py = std::max(0, cy - r); py <= std::min(sketch.height - 1, cy + r); ++py)
      for (int px = std::max(0, cx - r); px <= std::min(sketch.width - 1, cx + r); ++px) {
        if (sketch.at(px, py)[0] >= 128) continue;
        const double d2 = (px - x) * (px - x) + (py - y) * (py - y);
        if (d2 < best) best = d2, bx = px, by = py;
      }
    if (bx < 0) continue;
    // The nearest ink is the stroke's near edge: two mean-shift steps over
    // the ink within 2 pixels move it to about the middle of the line.
    double mx = bx, my = by;
    for (int step = 0; step < 2; ++step) {
      double sx = 0, sy = 0;
      int n = 0;
      for (int py = std::max(0, int(my) - 2); py <= std::min(sketch.height - 1, int(my) + 3); ++py)
        for (int px = std::max(0, int(mx) - 2); px <= std::min(sketch.width - 1, int(mx) + 3); ++px)
          if (sketch.at(px, py)[0] < 128 && (px - mx) * (px - mx) + (py - my) * (py - my) <= 4) sx += px, sy += py, ++n;
      if (n) mx = sx / n, my = sy / n;
    }
    P(i, 0) = mx, P(i, 1) = my;
    ++snapped;
  }
  return snapped;
}

}  // namespace s2f::geom
