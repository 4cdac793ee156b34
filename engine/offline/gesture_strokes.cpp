#include "engine/offline/gesture_strokes.h"

#include <algorithm>
#include <cmath>

#include "geom/sketch/rasterize_sketch.h"

namespace s2f::engine {

const std::vector<GestureStyle>& gesture_training_styles() {
  static const std::vector<GestureStyle> styles = {
      // name        size        aspect      slant        rot  jitter wobble spacing
      {"neat", 110, 160, 0.9, 1.1, -0.05, 0.05, 8, 0.3, 0.01, 2, 4},
      {"quick", 120, 200, 0.7, 1.2, 0.0, 0.25, 15, 0.6, 0.03, 6, 12},
      {"shaky", 90, 150, 0.8, 1.3, -0.1, 0.1, 12, 1.6, 0.02, 1.5, 3},
      {"big_loose", 170, 230, 0.8, 1.4, -0.15, 0.15, 20, 1.0, 0.06, 3, 8},
      {"small_tight", 60, 100, 0.8, 1.2, -0.1, 0.2, 10, 0.4, 0.02, 1.5, 3},
  };
  return styles;
}

const GestureStyle& gesture_unseen_style() {
  // Left-handed and hurried: back-slanted, squashed, sparse samples.
  static const GestureStyle style = {"left_hand_hurried", 100, 190, 0.6, 1.0, -0.35, -0.1,
                                     18, 0.8, 0.04, 5, 10};
  return style;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// The class's shape in a unit frame (x right, y UP), roughly within [-1, 1]^2,
// densely sampled; `r` draws the shape's own variation.
std::vector<Eigen::Vector2d> unit_shape(Gesture g, Rng& r) {
  std::vector<Eigen::Vector2d> p;
  const int n = 400;
  switch (g) {
    case Gesture::line: {
      const double bow = r.uniform(-0.06, 0.06);
      for (int i = 0; i <= n; ++i) {
        const double t = double(i) / n;
        p.emplace_back(2 * t - 1, bow * std::sin(kPi * t));
      }
      break;
    }
    case Gesture::region: {
      // A blob: radius with low harmonics, closing with a small overlap or gap.
      const double a2 = r.uniform(-0.15, 0.15), a3 = r.uniform(-0.08, 0.08), ph = r.uniform(0, 2 * kPi);
      const double sweep = 2 * kPi * r.uniform(0.95, 1.12);
      for (int i = 0; i <= n; ++i) {
        const double t = sweep * i / n;
        const double rad = 1 + a2 * std::cos(2 * t + ph) + a3 * std::cos(3 * t + 2 * ph);
        p.emplace_back(rad * std::cos(t), rad * std::sin(t));
      }
      break;
    }
    case Gesture::left_arrow:
    case Gesture::right_arrow: {
      const double half = r.uniform(25, 50) * kPi / 180, l1 = r.uniform(0.85, 1.15), l2 = r.uniform(0.85, 1.15);
      const double s = g == Gesture::left_arrow ? 1 : -1;  // apex on the left for "<"
      const Eigen::Vector2d apex(-s, 0), a = apex + l1 * 2 * Eigen::Vector2d(s * std::cos(half), std::sin(half)),
                            b = apex + l2 * 2 * Eigen::Vector2d(s * std::cos(half), -std::sin(half));
      for (int i = 0; i <= n / 2; ++i) p.push_back(a + (apex - a) * (double(i) / (n / 2)));
      for (int i = 1; i <= n / 2; ++i) p.push_back(apex + (b - apex) * (double(i) / (n / 2)));
      break;
    }
    default: {
      // Cursive loops like a written "e" (up) or its mirror (down): a prolate
      // cycloid x = t - b sin t, y = b cos t - 1, loops where cos t ~ 1.
      const int idx = int(g);
      const int loops = idx <= 6 ? idx - 3 : idx - 6;
      const double sign = idx <= 6 ? 1 : -1;
      const double b = r.uniform(1.8, 2.6);
      const double t0 = -kPi * r.uniform(0.7, 1.0), t1 = 2 * kPi * (loops - 1) + kPi * r.uniform(0.7, 1.0);
      const int m = n * loops;
      for (int i = 0; i <= m; ++i) {
        const double t = t0 + (t1 - t0) * i / m;
        p.emplace_back(t - b * std::sin(t), sign * (b * std::cos(t) - 1));
      }
      // Normalise the larger extent to [-1, 1], keeping proportions.
      Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
      for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
      const double sc = 2 / std::max(1e-9, (hi - lo).maxCoeff());
      const Eigen::Vector2d mid = 0.5 * (lo + hi);
      for (auto& q : p) q = (q - mid) * sc;
      break;
    }
  }
  return p;
}

// Resamples polyline p at roughly `spacing` apart (pen speed).
std::vector<Eigen::Vector2d> resample(const std::vector<Eigen::Vector2d>& p, double spacing) {
  std::vector<Eigen::Vector2d> out;
  if (p.empty()) return out;
  out.push_back(p[0]);
  double carry = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    const Eigen::Vector2d d = p[i] - p[i - 1];
    const double len = d.norm();
    double t = spacing - carry;
    while (t <= len) {
      out.push_back(p[i - 1] + d * (t / len));
      t += spacing;
    }
    carry = len - (t - spacing);
  }
  if ((out.back() - p.back()).norm() > 0.25 * spacing) out.push_back(p.back());
  return out;
}

Eigen::MatrixX2d to_matrix(const std::vector<Eigen::Vector2d>& p) {
  Eigen::MatrixX2d M(long(p.size()), 2);
  for (size_t i = 0; i < p.size(); ++i) M.row(long(i)) = p[i].transpose();
  return M;
}

}  // namespace

Eigen::MatrixX2d gesture_stroke(Gesture g, const GestureStyle& st, Rng& rng) {
  std::vector<Eigen::Vector2d> p = unit_shape(g, rng);
  const double size = rng.uniform(st.size_lo, st.size_hi), aspect = rng.uniform(st.aspect_lo, st.aspect_hi);
  const double slant = rng.uniform(st.slant_lo, st.slant_hi);
  const double rot = rng.uniform(-st.rotate_deg, st.rotate_deg) * kPi / 180;
  // Lines may point any way; the other classes keep their orientation.
  const double turn = g == Gesture::line ? rng.uniform(0, kPi) : rot;
  // Sloppiness: two low-frequency sine warps across the stroke.
  const double w = st.wobble, f1 = rng.uniform(0.5, 1.5), f2 = rng.uniform(0.5, 1.5);
  const double p1 = rng.uniform(0, 2 * kPi), p2 = rng.uniform(0, 2 * kPi);
  const double c = std::cos(turn), s = std::sin(turn);
  const Eigen::Vector2d centre(128 + rng.uniform(-30, 30), 128 + rng.uniform(-30, 30));
  for (auto& q : p) {
    Eigen::Vector2d u(q.x() + slant * q.y(), q.y() * aspect);
    u += w * Eigen::Vector2d(std::sin(kPi * f1 * u.y() + p1), std::sin(kPi * f2 * u.x() + p2));
    u = Eigen::Vector2d(c * u.x() - s * u.y(), s * u.x() + c * u.y()) * (0.5 * size);
    q = centre + Eigen::Vector2d(u.x(), -u.y());  // canvas rows grow downwards
  }
  // Keep the stroke on the canvas (a person draws inside the window).
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const double extent = (hi - lo).maxCoeff(), limit = 0.92 * geom::kSketchSize;
  if (extent > limit)
    for (auto& q : p) q = centre + (q - centre) * (limit / extent);
  // Some people draw from the other end; the image must not care.
  if (rng.uniform() < 0.5) std::reverse(p.begin(), p.end());
  p = resample(p, rng.uniform(st.spacing_lo, st.spacing_hi));
  for (auto& q : p) q += st.jitter * Eigen::Vector2d(rng.normal(), rng.normal());
  return to_matrix(p);
}

Eigen::MatrixX2d non_gesture_stroke(NonGesture kind, Rng& rng) {
  std::vector<Eigen::Vector2d> p;
  const Eigen::Vector2d centre(128 + rng.uniform(-20, 20), 128 + rng.uniform(-20, 20));
  switch (kind) {
    case NonGesture::scribble: {
      // Dense random back-and-forth hatching over a patch.
      Eigen::Vector2d q = centre;
      const double reach = rng.uniform(30, 80);
      const int n = 20 + rng.uniform_int(30);
      for (int i = 0; i < n; ++i) {
        p.push_back(q);
        q = centre + reach * Eigen::Vector2d(rng.uniform(-1, 1), rng.uniform(-1, 1));
      }
      p = resample(p, 3);
      break;
    }
    case NonGesture::dot: {
      const int n = 1 + rng.uniform_int(5);
      for (int i = 0; i < n; ++i) p.push_back(centre + 1.5 * Eigen::Vector2d(rng.normal(), rng.normal()));
      break;
    }
    case NonGesture::huge_loop: {
      const double rad = rng.uniform(100, 180);  // mostly off the canvas
      for (int i = 0; i <= 200; ++i) {
        const double t = 2 * kPi * i / 200;
        p.push_back(centre + rad * Eigen::Vector2d(std::cos(t), 0.8 * std::sin(t)));
      }
      break;
    }
  }
  for (auto& q : p) q += 0.5 * Eigen::Vector2d(rng.normal(), rng.normal());
  return to_matrix(p);
}

}  // namespace s2f::engine
