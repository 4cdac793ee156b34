#include "geom/sketch/ink_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "geom/sketch/outward_row.h"

namespace s2f::geom {

namespace {

constexpr float kFar = 1e20f;  // squared distance standing in for "no ink"

bool is_ink(const Image& img, int x, int y) { return img.at(x, y)[0] < 128; }

// 1D squared distance transform of f (n samples) into d: min over q of
// (p - q)^2 + f[q], from the lower envelope of the parabolas rooted at q.
void squared_transform_1d(const float* f, int n, float* d, std::vector<int>& v, std::vector<float>& z) {
  const float inf = std::numeric_limits<float>::infinity();
  v.assign(size_t(n), 0);
  z.assign(size_t(n) + 1, inf);
  int k = 0;
  z[0] = -inf;
  auto meet = [&](int q, int p) {  // where the parabolas rooted at q and p cross
    return ((f[q] + float(q) * q) - (f[p] + float(p) * p)) / (2.0f * float(q - p));
  };
  for (int q = 1; q < n; ++q) {
    float s = meet(q, v[size_t(k)]);
    while (s <= z[size_t(k)]) s = meet(q, v[size_t(--k)]);  // z[0] = -inf stops it
    ++k;
    v[size_t(k)] = q, z[size_t(k)] = s, z[size_t(k) + 1] = inf;
  }
  k = 0;
  for (int p = 0; p < n; ++p) {
    while (z[size_t(k) + 1] < float(p)) ++k;
    const float dq = float(p - v[size_t(k)]);
    d[p] = dq * dq + f[v[size_t(k)]];
  }
}

double mean_distance_from(const Image& from, const Eigen::MatrixXf& to_dist) {
  double sum = 0;
  long n = 0;
  for (int y = 0; y < from.height; ++y)
    for (int x = 0; x < from.width; ++x)
      if (is_ink(from, x, y)) sum += to_dist(y, x), ++n;
  return n ? sum / double(n) : std::numeric_limits<double>::infinity();
}

}  // namespace

Eigen::MatrixXf distance_to_ink(const Image& sketch) {
  const int w = sketch.width, h = sketch.height;
  Eigen::MatrixXf out(h, w);
  if (w <= 0 || h <= 0 || sketch.channels < 1) return out;
  bool any = false;
  // Row-major work buffer: columns first (down each column), then rows.
  std::vector<float> g(size_t(w) * h), f(size_t(std::max(w, h))), d(f.size());
  std::vector<int> v;
  std::vector<float> z;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool ink = is_ink(sketch, x, y);
      any |= ink;
      g[size_t(y) * w + x] = ink ? 0.0f : kFar;
    }
  if (!any) {
    out.setConstant(std::numeric_limits<float>::infinity());
    return out;
  }
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h; ++y) f[size_t(y)] = g[size_t(y) * w + x];
    squared_transform_1d(f.data(), h, d.data(), v, z);
    for (int y = 0; y < h; ++y) g[size_t(y) * w + x] = d[size_t(y)];
  }
  for (int y = 0; y < h; ++y) {
    squared_transform_1d(g.data() + size_t(y) * w, w, d.data(), v, z);
    for (int x = 0; x < w; ++x) out(y, x) = std::sqrt(d[size_t(x)]);
  }
  return out;
}

double ink_distance(const Image& a, const Image& b) {
  const double inf = std::numeric_limits<double>::infinity();
  if (a.width != b.width || a.height != b.height || a.empty() || b.empty()) return inf;
  const double ab = mean_distance_from(a, distance_to_ink(b)), ba = mean_distance_from(b, distance_to_ink(a));
  return 0.5 * (ab + ba);
}

namespace {

// Distance from (x, y) to the nearest ink pixel centre, at most `cap`. Rows
// are visited from the point's outwards, so that once ink is found near it
// the farther rows are skipped unread, and a row is read only as far across
// as could come nearer, where only the ink nearest on either side of x can
// (the minimum is the same in any order).
double ink_near(const InkMask& m, double x, double y, double cap) {
  const int r = int(std::ceil(cap)), cx = int(std::lround(x)), cy = int(std::lround(y));
  const int y0 = std::max(0, cy - r), y1 = std::min(m.height - 1, cy + r);
  const int x0 = std::max(0, cx - r), x1 = std::min(m.width - 1, cx + r);
  double best = cap * cap;
  if (x0 > x1) return std::sqrt(best);
  const int split = int(std::clamp(std::floor(x), double(x0 - 1), double(x1)));  // columns at or left of x
  for (int step = 0; step <= 2 * r; ++step) {
    const int py = outward_row(cy, step);
    if (py < y0 || py > y1) continue;
    const double dy2 = (py - y) * (py - y);
    if (dy2 >= best) continue;
    // Columns farther across than best allows cannot come nearer (one more
    // either side for the square root's rounding).
    const double span = std::sqrt(best - dy2);
    const int a = std::max(x0, int(std::ceil(x - span)) - 1), b = std::min(x1, int(std::floor(x + span)) + 1);
    int left, right;
    ink_either_side(m, py, a, b, split, left, right);
    for (const int px : {left, right})
      if (px >= 0) best = std::min(best, (px - x) * (px - x) + dy2);
  }
  return std::sqrt(best);
}

}  // namespace

double polyline_ink_distance(const Image& sketch, const Eigen::MatrixX2d& P, bool closed, double cap) {
  if (P.rows() < 2 || !P.allFinite() || sketch.empty()) return -1;
  return polyline_ink_distance(ink_mask(sketch), P, closed, cap);
}

double polyline_ink_distance(const InkMask& sketch, const Eigen::MatrixX2d& P, bool closed, double cap) {
  const Eigen::Index n = P.rows();
  if (n < 2 || !P.allFinite() || sketch.empty()) return -1;
  double sum = 0;
  long samples = 0;
  for (Eigen::Index k = 0; k + 1 < n + (closed ? 1 : 0); ++k) {
    const Eigen::RowVector2d a = P.row(k), b = P.row((k + 1) % n);
    const int steps = std::max(1, int(std::ceil((b - a).norm())));
    for (int j = 0; j < steps; ++j) {
      const Eigen::RowVector2d x = a + (b - a) * (double(j) / steps);
      sum += ink_near(sketch, x(0), x(1), cap), ++samples;
    }
  }
  if (!closed) sum += ink_near(sketch, P(n - 1, 0), P(n - 1, 1), cap), ++samples;  // the last point
  return sum / double(samples);
}

}  // namespace s2f::geom
