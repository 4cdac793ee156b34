#include "geom/sketch/snap_to_ink.h"

#include <algorithm>
#include <cmath>

#include "geom/sketch/outward_row.h"

namespace s2f::geom {

namespace {

// The nearest ink pixel to (x, y) within r pixels (ties to the first in
// row-major order), or false. Rows are visited from the point's outwards, so
// that once ink is found near it the farther rows are skipped; in a row only
// the ink nearest on either side of x can be nearest, and the row's bits give
// both at once. The choice is that of a row-major scan of the whole window.
bool nearest_ink(const InkMask& m, double radius, int r, double x, double y, int& bx, int& by) {
  const int cx = int(std::lround(x)), cy = int(std::lround(y));
  const int y0 = std::max(0, cy - r), y1 = std::min(m.height - 1, cy + r);
  const int x0 = std::max(0, cx - r), x1 = std::min(m.width - 1, cx + r);
  if (x0 > x1 || y0 > y1) return false;
  // Columns up to `split` lie at or left of x; clamped, so a far x converts safely.
  const int split = int(std::clamp(std::floor(x), double(x0 - 1), double(x1)));
  double best = radius * radius + 1e-9;
  bx = -1, by = -1;
  auto consider = [&](int px, int py, double dy2) {
    if (px < 0) return;
    const double d2 = (px - x) * (px - x) + dy2;
    if (d2 < best || (bx >= 0 && d2 == best && (py < by || (py == by && px < bx)))) best = d2, bx = px, by = py;
  };
  for (int step = 0; step <= 2 * r; ++step) {
    const int py = outward_row(cy, step);
    if (py < y0 || py > y1) continue;
    const double dy2 = (py - y) * (py - y);
    if (dy2 > best) continue;
    int left, right;
    ink_either_side(m, py, x0, x1, split, left, right);
    consider(left, py, dy2);
    consider(right, py, dy2);
  }
  return bx >= 0;
}

// Two mean-shift steps over the ink within 2 pixels, from the stroke's near
// edge (bx, by) to about the middle of the line. The first starts from a
// pixel, so its sums are of whole numbers: integers give the same bits.
void centre_on_stroke(const InkMask& m, int bx, int by, double& mx, double& my) {
  {
    int sx = 0, sy = 0, n = 0;
    const int lo = std::max(0, bx - 2), hi = std::min(m.width - 1, bx + 3);
    for (int py = std::max(0, by - 2); py <= std::min(m.height - 1, by + 2); ++py)
      for (uint64_t w = ink_columns(m, py, lo, hi); w; w &= w - 1) {
        const int px = lo + __builtin_ctzll(w), dx = px - bx, dy = py - by;
        if (dx * dx + dy * dy <= 4) sx += px, sy += py, ++n;
      }
    mx = bx, my = by;
    if (n) mx = double(sx) / n, my = double(sy) / n;
  }
  double sx = 0, sy = 0;
  int n = 0;
  const int lo = std::max(0, int(mx) - 2), hi = std::min(m.width - 1, int(mx) + 3);
  for (int py = std::max(0, int(my) - 2); py <= std::min(m.height - 1, int(my) + 3); ++py)
    for (uint64_t w = ink_columns(m, py, lo, hi); w; w &= w - 1) {
      const int px = lo + __builtin_ctzll(w);
      if ((px - mx) * (px - mx) + (py - my) * (py - my) <= 4) sx += px, sy += py, ++n;
    }
  if (n) mx = sx / n, my = sy / n;
}

}  // namespace

int snap_to_ink(const InkMask& ink, double radius, Eigen::MatrixX2d& P) {
  if (ink.empty() || !(radius >= 0)) return 0;
  const int r = int(std::ceil(std::min(radius, double(ink.width + ink.height))));
  int snapped = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double x = P(i, 0), y = P(i, 1);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    int bx, by;
    if (!nearest_ink(ink, radius, r, x, y, bx, by)) continue;
    double mx, my;
    centre_on_stroke(ink, bx, by, mx, my);
    P(i, 0) = mx, P(i, 1) = my;
    ++snapped;
  }
  return snapped;
}

int snap_to_ink(const Image& sketch, double radius, Eigen::MatrixX2d& P) {
  if (sketch.empty() || !(radius >= 0)) return 0;
  return snap_to_ink(ink_mask(sketch), radius, P);
}

}  // namespace s2f::geom
