#include "geom/sketch/rasterize_sketch.h"

#include <algorithm>
#include <cmath>

namespace s2f::geom {

Image sketch_canvas() { return Image(kSketchSize, kSketchSize, 1, kPaper); }

namespace {

// Inks every pixel whose centre is within r of segment ab.
void draw_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r, Image& image,
                  const uint8_t* color) {
  const int x0 = std::max(0, int(std::ceil(std::min(a.x(), b.x()) - r)));
  const int x1 = std::min(image.width - 1, int(std::floor(std::max(a.x(), b.x()) + r)));
  const int y0 = std::max(0, int(std::ceil(std::min(a.y(), b.y()) - r)));
  const int y1 = std::min(image.height - 1, int(std::floor(std::max(a.y(), b.y()) + r)));
  if (x0 > x1 || y0 > y1) return;
  const Eigen::Vector2d d = b - a;
  const double dd = d.squaredNorm();
  const double r2 = r * r;
  const int nc = image.channels;
  for (int y = y0; y <= y1; ++y) {
    uint8_t* row = image.pixels.data() + size_t(y) * image.width * nc;
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d p(x - a.x(), y - a.y());
      const double t = dd > 0 ? std::clamp(p.dot(d) / dd, 0.0, 1.0) : 0.0;
      if ((p - t * d).squaredNorm() <= r2)
        for (int c = 0; c < nc; ++c) row[x * nc + c] = color[c];
    }
  }
}

}  // namespace

void rasterize_polyline(const Eigen::MatrixX2d& P, bool closed, double width, Image& image,
                        const uint8_t* color) {
  const long n = P.rows();
  if (n == 0 || image.empty() || !(width > 0)) return;
  const double r = 0.5 * width;
  auto finite = [&](long i) { return std::isfinite(P(i, 0)) && std::isfinite(P(i, 1)); };
  // Far-away points would make huge bounding boxes only to be clipped: clamp
  // segments to a margin around the image first.
  const double lo = -4 * r - 2, hix = image.width + 4 * r + 2, hiy = image.height + 4 * r + 2;
  auto inside = [&](const Eigen::Vector2d& p) {
    return p.x() >= lo && p.x() <= hix && p.y() >= lo && p.y() <= hiy;
  };
  const long segments = closed && n > 2 ? n : n - 1;
  if (n == 1 && finite(0))
    draw_segment(P.row(0).transpose(), P.row(0).transpose(), r, image, color);
  for (long i = 0; i < segments; ++i) {
    const long j = (i + 1) % n;
    if (!finite(i) || !finite(j)) continue;
    Eigen::Vector2d a = P.row(i).transpose(), b = P.row(j).transpose();
    if (!inside(a) || !inside(b)) {
      // Liang-Barsky clip of ab to the margin box.
      // Points near +-DBL_MAX overflow b - a: then clip a + t (b / 2 - a / 2),
      // t in [0, 2], the same segment without overflow (else NaN reaches int()).
      double t0 = 0, t1 = 1;
      Eigen::Vector2d d = b - a;
      if (!d.allFinite()) d = 0.5 * b - 0.5 * a, t1 = 2;
      const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
      const double q[4] = {a.x() - lo, hix - a.x(), a.y() - lo, hiy - a.y()};
      bool keep = true;
      for (int k = 0; k < 4 && keep; ++k) {
        if (p[k] == 0) {
          if (q[k] < 0) keep = false;
        } else {
          const double t = q[k] / p[k];
          if (p[k] < 0)
            t0 = std::max(t0, t);
          else
            t1 = std::min(t1, t);
          if (t0 > t1) keep = false;
        }
      }
      if (!keep) continue;
      b = a + t1 * d;
      a = a + t0 * d;
      if (!a.allFinite() || !b.allFinite()) continue;
    }
    draw_segment(a, b, r, image, color);
  }
}

void rasterize_stroke(const Eigen::MatrixX2d& P, bool closed, Image& sketch) {
  const uint8_t ink[3] = {kInk, kInk, kInk};
  rasterize_polyline(P, closed, kSketchLineWidth, sketch, ink);
}

}  // namespace s2f::geom
