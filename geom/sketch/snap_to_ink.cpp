#include "geom/sketch/snap_to_ink.h"

#include <algorithm>
#include <cmath>

#include "geom/sketch/outward_row.h"

namespace s2f::geom {

int snap_to_ink(const Image& sketch, double radius, Eigen::MatrixX2d& P) {
  if (sketch.empty() || !(radius >= 0)) return 0;
  const int r = int(std::ceil(std::min(radius, double(sketch.width + sketch.height))));
  int snapped = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double x = P(i, 0), y = P(i, 1);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    const int cx = int(std::lround(x)), cy = int(std::lround(y));
    // The nearest ink pixel, ties to the first in row-major order. Rows are
    // visited from the point's outwards, so that once ink is found near it
    // the rows farther than that are skipped: the choice is the same as a
    // row-major scan of the whole window, in about half the reads.
    double best = radius * radius + 1e-9;
    int bx = -1, by = -1;
    const int y0 = std::max(0, cy - r), y1 = std::min(sketch.height - 1, cy + r);
    const int x0 = std::max(0, cx - r), x1 = std::min(sketch.width - 1, cx + r);
    for (int step = 0; step <= 2 * r; ++step) {
      const int py = outward_row(cy, step);
      if (py < y0 || py > y1) continue;
      const double dy2 = (py - y) * (py - y);
      if (dy2 > best) continue;
      for (int px = x0; px <= x1; ++px) {
        if (sketch.at(px, py)[0] >= 128) continue;
        const double d2 = (px - x) * (px - x) + dy2;
        if (d2 < best || (bx >= 0 && d2 == best && (py < by || (py == by && px < bx)))) best = d2, bx = px, by = py;
      }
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
