#include "engine/offline/gesture_strokes.h"

#include <algorithm>
#include <cmath>

#include "geom/sketch/random_xy.h"
#include "geom/sketch/rasterize_sketch.h"

namespace s2f::engine {

using geom::normal_xy;
using geom::uniform_xy;

const std::vector<GestureStyle>& gesture_training_styles() {
  static const std::vector<GestureStyle> styles = {
      // name        size        aspect      slant        rot  jitter wobble spacing
      {"neat", 60, 150, 0.9, 1.1, -0.05, 0.05, 8, 0.3, 0.01, 2, 4},
      {"quick", 80, 180, 0.7, 1.2, 0.0, 0.25, 15, 0.6, 0.03, 6, 12},
      {"shaky", 50, 130, 0.8, 1.3, -0.1, 0.1, 12, 1.6, 0.02, 1.5, 3},
      {"big_loose", 120, 220, 0.8, 1.4, -0.15, 0.15, 20, 1.0, 0.06, 3, 8},
      {"small_tight", 30, 90, 0.8, 1.2, -0.1, 0.2, 10, 0.4, 0.02, 1.5, 3},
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

// Normalises the larger extent of p to [-1, 1], keeping proportions.
void fit_unit(std::vector<Eigen::Vector2d>& p) {
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const double sc = 2 / std::max(1e-9, (hi - lo).maxCoeff());
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  for (auto& q : p) q = (q - mid) * sc;
}

// Appends the straight segment from p.back() to q (n samples).
void segment_to(std::vector<Eigen::Vector2d>& p, const Eigen::Vector2d& q, int n) {
  const Eigen::Vector2d a = p.back();
  for (int i = 1; i <= n; ++i) p.push_back(a + (q - a) * (double(i) / n));
}

// Quadratic Bezier from p.back() through control c to q.
void bezier_to(std::vector<Eigen::Vector2d>& p, const Eigen::Vector2d& c, const Eigen::Vector2d& q, int n) {
  const Eigen::Vector2d a = p.back();
  for (int i = 1; i <= n; ++i) {
    const double t = double(i) / n;
    p.push_back((1 - t) * (1 - t) * a + 2 * t * (1 - t) * c + t * t * q);
  }
}

// Rolls, family "cycloid": one prolate cycloid x = t - b sin t, y = b cos t - 1
// (loops where cos t ~ 1), like a written "e" chain.
void roll_cycloid(int loops, Rng& r, std::vector<Eigen::Vector2d>& p) {
  const double b = r.uniform(1.5, 3.0);
  const double t0 = -kPi * r.uniform(0.6, 1.0), t1 = 2 * kPi * (loops - 1) + kPi * r.uniform(0.6, 1.0);
  const int m = 400 * loops;
  for (int i = 0; i <= m; ++i) {
    const double t = t0 + (t1 - t0) * i / m;
    p.emplace_back(t - b * std::sin(t), b * std::cos(t) - 1);
  }
}

// Rolls, family "baseline": loops of their own size, roundness and aspect,
// each sitting on a flat baseline (y = 0), joined by straight connectors of
// their own length (none to long), with lead-in and exit tails (none to
// several loop widths). One loop is one cycloid arch t in [-pi, pi],
// starting and ending at its bottom with a horizontal tangent.
void roll_baseline(int loops, Rng& r, std::vector<Eigen::Vector2d>& p) {
  const double aspect = std::exp(r.uniform(std::log(0.5), std::log(2.5)));  // height / width of a loop
  const double unequal = r.uniform(0, 0.35);
  double x = 0;
  p.emplace_back(0, 0);
  const double lead = r.uniform() < 0.25 ? 0 : r.uniform(0.1, loops == 1 ? 2.5 : 1.2);
  x += lead;
  if (lead > 0) segment_to(p, Eigen::Vector2d(x, 0), 40);
  for (int k = 0; k < loops; ++k) {
    const double b = r.uniform(1.4, 3.2), size = 1 + unequal * r.uniform(-1, 1);
    // Unit arch: width ~ 2 pi, height 2b; scale to width `size` and height aspect*size.
    const double sx = size / (2 * kPi), sy = aspect * size / (2 * b);
    for (int i = 1; i <= 300; ++i) {
      const double t = -kPi + 2 * kPi * i / 300;
      p.emplace_back(x + sx * (t + kPi - b * std::sin(t)), sy * (b * std::cos(t) + b));
    }
    x += size;
    if (k + 1 < loops) {
      const double conn = r.uniform() < 0.3 ? 0 : r.uniform(0.05, 0.8) * size;
      if (conn > 0) x += conn, segment_to(p, Eigen::Vector2d(x, 0), 30);
    }
  }
  const double tail = r.uniform() < 0.25 ? 0 : r.uniform(0.1, loops == 1 ? 2.5 : 1.2);
  if (tail > 0) segment_to(p, Eigen::Vector2d(x + tail, r.uniform(-0.1, 0.2)), 40);
  // Baseline y = 0 is the bottom: centre vertically for fit_unit later.
}

// The class's shape in a unit frame (x right, y UP), roughly within [-1, 1]^2,
// densely sampled; `r` draws the curve family and the shape's own variation.
// Several families per class, written from the class definitions
// (docs/gestures.md, "What people draw").
std::vector<Eigen::Vector2d> unit_shape(Gesture g, Rng& r) {
  std::vector<Eigen::Vector2d> p;
  const int n = 400;
  switch (g) {
    case Gesture::line: {
      const int fam = r.uniform_int(3);
      const double bow = r.uniform(-0.08, 0.08), freq = r.uniform(1.5, 3), amp = fam == 1 ? r.uniform(0.01, 0.03) : 0;
      for (int i = 0; i <= n; ++i) {
        const double t = double(i) / n;
        // fam 1: a slight waver along the line.
        p.emplace_back(2 * t - 1, bow * std::sin(kPi * t) + amp * std::sin(2 * kPi * freq * t));
      }
      if (fam == 2) {
        // A hook: the pen flicks at the end.
        const double hl = r.uniform(0.04, 0.1), ha_deg = r.uniform(20, 60);
        const double ha = ha_deg * kPi / 180 * (r.uniform() < 0.5 ? -1 : 1);
        const Eigen::Vector2d ctl = p.back() + Eigen::Vector2d(0.5 * hl, 0);
        bezier_to(p, ctl, ctl + 0.5 * hl * Eigen::Vector2d(std::cos(ha), std::sin(ha)), 20);
      }
      break;
    }
    case Gesture::region: {
      const int fam = r.uniform_int(4);
      const double sweep = 2 * kPi * r.uniform(0.93, 1.15), ph = r.uniform(0, 2 * kPi);
      if (fam == 0) {
        // A blob: radius with low harmonics.
        const double a2 = r.uniform(-0.15, 0.15), a3 = r.uniform(-0.08, 0.08);
        for (int i = 0; i <= n; ++i) {
          const double t = sweep * i / n;
          const double rad = 1 + a2 * std::cos(2 * t + ph) + a3 * std::cos(3 * t + 2 * ph);
          p.emplace_back(rad * std::cos(t), rad * std::sin(t));
        }
      } else if (fam == 1) {
        // An ellipse of any proportion and tilt.
        const double ax = 1, ay = r.uniform(0.4, 1.0), tilt = r.uniform(0, kPi);
        for (int i = 0; i <= n; ++i) {
          const double t = sweep * i / n + ph;
          const Eigen::Vector2d e(ax * std::cos(t), ay * std::sin(t));
          p.emplace_back(std::cos(tilt) * e.x() - std::sin(tilt) * e.y(), std::sin(tilt) * e.x() + std::cos(tilt) * e.y());
        }
      } else if (fam == 2) {
        // Irregular: radii at 5-8 control angles, interpolated by cosines.
        const int m = 5 + r.uniform_int(4);
        std::vector<double> rad(static_cast<size_t>(m));
        for (double& v : rad) v = r.uniform(0.65, 1.1);
        for (int i = 0; i <= n; ++i) {
          const double t = sweep * i / n;
          const double u = std::fmod(t / (2 * kPi) * m, double(m));
          const int a = int(u) % m, b = (a + 1) % m;
          const double f = 0.5 - 0.5 * std::cos(kPi * (u - std::floor(u)));
          const double rr = rad[size_t(a)] * (1 - f) + rad[size_t(b)] * f;
          p.emplace_back(rr * std::cos(t + ph), rr * std::sin(t + ph));
        }
      } else {
        // A lasso that closes by crossing its start and runs on a little.
        const double shrink = r.uniform(0.0, 0.15);
        const double s2 = 2 * kPi * r.uniform(1.08, 1.3);
        for (int i = 0; i <= n; ++i) {
          const double t = s2 * i / n;
          const double rad = 1 - shrink * t / s2;
          p.emplace_back(rad * std::cos(t + ph), 0.8 * rad * std::sin(t + ph));
        }
      }
      break;
    }
    case Gesture::left_arrow:
    case Gesture::right_arrow: {
      const int fam = r.uniform_int(3);
      const double half = r.uniform(15, 62) * kPi / 180, l1 = r.uniform(0.7, 1.2), l2 = r.uniform(0.7, 1.2);
      const double s = g == Gesture::left_arrow ? 1 : -1;  // apex on the left for "<"
      const double tilt = r.uniform(-0.15, 0.15);
      const Eigen::Vector2d apex(-s, 0), a = apex + l1 * 2 * Eigen::Vector2d(s * std::cos(half + tilt), std::sin(half + tilt)),
                            b = apex + l2 * 2 * Eigen::Vector2d(s * std::cos(half - tilt), -std::sin(half - tilt));
      p.push_back(a);
      if (fam == 0) {
        // Straight arms, sharp apex.
        segment_to(p, apex, n / 2);
        segment_to(p, b, n / 2);
      } else if (fam == 1) {
        // Rounded apex.
        const double cut = r.uniform(0.1, 0.3);
        const Eigen::Vector2d a1 = apex + (a - apex) * cut / l1 / 2 * 2, b1 = apex + (b - apex) * cut / l2 / 2 * 2;
        segment_to(p, a1, n / 2);
        bezier_to(p, apex, b1, 30);
        segment_to(p, b, n / 2);
      } else {
        // Bowed arms (each a slight arc).
        const auto bow = [&](const Eigen::Vector2d& u, const Eigen::Vector2d& v) -> Eigen::Vector2d {
          const Eigen::Vector2d d = v - u, nrm(-d.y(), d.x());
          return 0.5 * (u + v) + r.uniform(-0.12, 0.12) * nrm;
        };
        bezier_to(p, bow(a, apex), apex, n / 2);
        bezier_to(p, bow(apex, b), b, n / 2);
      }
      break;
    }
    default: {
      // Rolls: k loops above (up) or below (down) the baseline, from one of
      // two families; the reversal in gesture_stroke draws either way.
      const int idx = int(g);
      const int loops = idx <= 6 ? idx - 3 : idx - 6;
      const double sign = idx <= 6 ? 1 : -1;
      if (r.uniform() < 0.4)
        roll_cycloid(loops, r, p);
      else
        roll_baseline(loops, r, p);
      // A cursive slant of its own (beyond the style's).
      const double slant = r.uniform(-0.35, 0.35);
      for (auto& q : p) q = Eigen::Vector2d(q.x() + slant * q.y(), sign * q.y());
      fit_unit(p);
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

// Resamples p as a pen of uneven speed: the spacing swings around `spacing`
// by up to +-`swing` along the stroke (bursts and hesitations).
std::vector<Eigen::Vector2d> resample_uneven(const std::vector<Eigen::Vector2d>& p, double spacing, double swing,
                                             Rng& r) {
  std::vector<Eigen::Vector2d> out;
  if (p.empty()) return out;
  double total = 0;
  for (size_t i = 1; i < p.size(); ++i) total += (p[i] - p[i - 1]).norm();
  const double f = r.uniform(0.5, 3), ph = r.uniform(0, 2 * kPi);
  auto gap_at = [&](double s) { return spacing * (1 + swing * std::sin(2 * kPi * f * s / std::max(1e-9, total) + ph)); };
  out.push_back(p[0]);
  double walked = 0, next = gap_at(0);
  for (size_t i = 1; i < p.size(); ++i) {
    const Eigen::Vector2d d = p[i] - p[i - 1];
    const double len = d.norm();
    while (next <= walked + len && len > 0) {
      out.push_back(p[i - 1] + d * ((next - walked) / len));
      next += gap_at(next);
    }
    walked += len;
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

// Net turning of a stroke in full turns, measured on points at least `gap`
// pixels apart (the generator's own check, independent of the engine's reading).
static double net_turns(const Eigen::MatrixX2d& s, double gap) {
  std::vector<Eigen::Vector2d> q;
  for (long i = 0; i < s.rows(); ++i)
    if (q.empty() || (Eigen::Vector2d(s.row(i)) - q.back()).norm() >= gap) q.emplace_back(s.row(i));
  double total = 0;
  for (size_t i = 1; i + 1 < q.size(); ++i) {
    const Eigen::Vector2d a = q[i] - q[i - 1], b = q[i + 1] - q[i];
    total += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  return std::abs(total) / (2 * kPi);
}

static Eigen::MatrixX2d gesture_stroke_once(Gesture g, const GestureStyle& st, Rng& rng) {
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
  const Eigen::Vector2d centre = Eigen::Vector2d(128, 128) + uniform_xy(rng, -30, 30);
  for (auto& q : p) {
    Eigen::Vector2d u(q.x() + slant * q.y(), q.y() * aspect);
    u += w * Eigen::Vector2d(std::sin(kPi * f1 * u.y() + p1), std::sin(kPi * f2 * u.x() + p2));
    u = Eigen::Vector2d(c * u.x() - s * u.y(), s * u.x() + c * u.y()) * (0.5 * size);
    q = centre + Eigen::Vector2d(u.x(), -u.y());  // canvas rows grow downwards
  }
  // Keep the stroke on the canvas (a person draws inside the window), placed
  // anywhere on it.
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const double extent = (hi - lo).maxCoeff(), limit = 0.92 * geom::kSketchSize;
  if (extent > limit) {
    for (auto& q : p) q = centre + (q - centre) * (limit / extent);
    lo = centre + (lo - centre) * (limit / extent), hi = centre + (hi - centre) * (limit / extent);
  }
  Eigen::Vector2d at;
  for (int k = 0; k < 2; ++k) {
    const double room = geom::kSketchSize - 8 - (hi[k] - lo[k]);
    at[k] = 4 + (room > 0 ? rng.uniform(0, room) : 0.5 * room) - lo[k];
  }
  for (auto& q : p) q += at;
  // Some people draw from the other end; the image must not care.
  if (rng.uniform() < 0.5) std::reverse(p.begin(), p.end());
  // Half the strokes come from a pen of uneven speed.
  const double spacing = rng.uniform(st.spacing_lo, st.spacing_hi);
  p = rng.uniform() < 0.5 ? resample(p, spacing) : resample_uneven(p, spacing, rng.uniform(0.2, 0.6), rng);
  // Pen noise grows with the hand's movement, not beyond 1.2% of the size.
  const double jitter = std::min(st.jitter, 0.012 * size);
  for (auto& q : p) q += jitter * normal_xy(rng);
  return to_matrix(p);
}

Eigen::MatrixX2d gesture_stroke(Gesture g, const GestureStyle& st, Rng& rng) {
  // A roll whose warps undid a loop (or made one) is not a roll of its class,
  // nor one whose ends meet (a roll runs along its baseline; one closed loop
  // is a lasso): drawn again, up to 20 times, until its shape turns k times
  // (+-0.3) with its ends at least 0.4 of its extent apart.
  Eigen::MatrixX2d s;
  for (int attempt = 0; attempt < 20; ++attempt) {
    s = gesture_stroke_once(g, st, rng);
    if (int(g) < int(Gesture::up_roll_1)) break;
    const int k = int(g) <= int(Gesture::up_roll_3) ? int(g) - 3 : int(g) - 6;
    const Eigen::Vector2d ext = s.colwise().maxCoeff() - s.colwise().minCoeff();
    const double ends = (s.row(s.rows() - 1) - s.row(0)).norm() / std::max(1e-9, ext.maxCoeff());
    if (std::abs(net_turns(s, 4) - k) < 0.3 && ends >= 0.4) break;
  }
  return s;
}

Eigen::MatrixX2d non_gesture_stroke(NonGesture kind, Rng& rng) {
  std::vector<Eigen::Vector2d> p;
  const Eigen::Vector2d centre = Eigen::Vector2d(128, 128) + uniform_xy(rng, -20, 20);
  switch (kind) {
    case NonGesture::scribble: {
      // Dense random back-and-forth hatching over a patch.
      Eigen::Vector2d q = centre;
      const double reach = rng.uniform(30, 80);
      const int n = 20 + rng.uniform_int(30);
      for (int i = 0; i < n; ++i) {
        p.push_back(q);
        q = centre + reach * uniform_xy(rng, -1, 1);
      }
      p = resample(p, 3);
      break;
    }
    case NonGesture::dot: {
      const int n = 1 + rng.uniform_int(5);
      for (int i = 0; i < n; ++i) p.push_back(centre + 1.5 * normal_xy(rng));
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
    case NonGesture::wave: {
      // A wave of 1.5-4 periods with no loops.
      const double len = rng.uniform(50, 200), amp = len * rng.uniform(0.06, 0.25), per = rng.uniform(1.5, 4);
      const double a = rng.uniform(0, kPi), ph = rng.uniform(0, 2 * kPi);
      for (int i = 0; i <= 200; ++i) {
        const double t = double(i) / 200, x = (t - 0.5) * len, y = amp * std::sin(2 * kPi * per * t + ph);
        p.push_back(centre + Eigen::Vector2d(std::cos(a) * x - std::sin(a) * y, std::sin(a) * x + std::cos(a) * y));
      }
      break;
    }
    case NonGesture::zigzag: {
      // Letters and hatching: 3-7 straight strokes with sharp turns (Z, N, M, W,
      // zigzags); two would be a chevron, an arrow.
      const int m = 4 + rng.uniform_int(5);
      const double reach = rng.uniform(25, 90);
      p.push_back(centre + reach * uniform_xy(rng, -1, 1));
      for (int k = 1; k < m; ++k) {
        std::vector<Eigen::Vector2d> seg = {p.back()};
        segment_to(seg, centre + reach * uniform_xy(rng, -1, 1), 30);
        p.insert(p.end(), seg.begin() + 1, seg.end());
      }
      break;
    }
    case NonGesture::spiral: {
      // A spiral of 1.5-3.5 turns, inwards or outwards.
      const double turns = rng.uniform(1.5, 3.5), r0 = rng.uniform(30, 90), r1 = r0 * rng.uniform(0.05, 0.4);
      for (int i = 0; i <= 400; ++i) {
        const double t = double(i) / 400, a = 2 * kPi * turns * t, rr = r0 + (r1 - r0) * t;
        p.push_back(centre + rr * Eigen::Vector2d(std::cos(a), 0.9 * std::sin(a)));
      }
      break;
    }
    case NonGesture::s_curve: {
      // An S (or its mirror): two opposite arcs.
      const double rad = rng.uniform(15, 50), side = rng.uniform() < 0.5 ? 1 : -1;
      for (int i = 0; i <= 200; ++i) {
        const double t = double(i) / 200;
        const double a = t < 0.5 ? kPi * 0.25 + 1.5 * kPi * 2 * t : kPi * 0.75 - 1.5 * kPi * 2 * (t - 0.5);
        const Eigen::Vector2d c = centre + Eigen::Vector2d(0, t < 0.5 ? -rad : rad);
        p.push_back(c + rad * Eigen::Vector2d(side * std::cos(a), -std::sin(a)));
      }
      break;
    }
    case NonGesture::open_arc: {
      // The curves of a face sketch that are no gesture: a "C" of 180-280
      // degrees (an ear, a cheek, a letter), any way round, 40-220 px.
      const double span = rng.uniform(180, 280) * kPi / 180, a0 = rng.uniform(0, 2 * kPi);
      const double rad = 0.5 * rng.uniform(40, 220), sq = rng.uniform(0.6, 1.0);
      for (int i = 0; i <= 200; ++i) {
        const double a = a0 + span * i / 200;
        p.push_back(centre + rad * Eigen::Vector2d(std::cos(a), sq * std::sin(a)));
      }
      break;
    }
    case NonGesture::jaw: {
      // A face outline from ear to ear under the chin: a wide U, 120-230 px.
      const double w = 0.5 * rng.uniform(120, 230), h = w * rng.uniform(0.8, 1.5), flat = rng.uniform(2, 4);
      for (int i = 0; i <= 200; ++i) {
        const double t = -1 + 2.0 * i / 200;  // across the face
        p.push_back(centre + Eigen::Vector2d(w * t, h * (1 - std::pow(std::abs(t), flat)) - 0.5 * h));
      }
      break;
    }
    case NonGesture::hook: {
      // A nose: down the bridge, round the tip and back to the nostril (a "J").
      const double len = rng.uniform(40, 120), side = rng.uniform() < 0.5 ? 1 : -1, tip = len * rng.uniform(0.15, 0.3);
      std::vector<Eigen::Vector2d> seg = {centre};
      segment_to(seg, centre + Eigen::Vector2d(side * 0.15 * len, len), 40);
      bezier_to(seg, seg.back() + Eigen::Vector2d(side * tip, tip), seg.back() + Eigen::Vector2d(-side * tip, 0.6 * tip), 30);
      p = seg;
      break;
    }
    case NonGesture::short_mark: {
      // A tick or dash under 30 px: too small to be a gesture.
      const double len = rng.uniform(6, 20), a = rng.uniform(0, 2 * kPi);
      std::vector<Eigen::Vector2d> seg = {centre};
      segment_to(seg, centre + len * Eigen::Vector2d(std::cos(a), std::sin(a)), 12);
      if (rng.uniform() < 0.5)
        segment_to(seg, seg.back() + rng.uniform(1, 1.5) * len * Eigen::Vector2d(std::cos(a - 1.8), std::sin(a - 1.8)), 20);
      p = seg;
      break;
    }
  }
  for (auto& q : p) q += 0.5 * normal_xy(rng);
  return to_matrix(p);
}

}  // namespace s2f::engine
