#include "engine/gesture_reading.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/gesture_classifier.h"

namespace s2f::engine {

namespace {

constexpr double kTwoPi = 6.283185307179586;

int sign_of(double v, double dead) { return v > dead ? 1 : v < -dead ? -1 : 0; }

}  // namespace

int gesture_kind(int cls) { return cls <= 1 ? cls : cls <= 3 ? 2 : 3; }

GestureReading gesture_read(const Eigen::MatrixX2d& stroke) {
  GestureReading g;
  // Points with y up (canvas rows grow downwards), repeated points dropped.
  std::vector<Eigen::Vector2d> p;
  p.reserve(size_t(stroke.rows()));
  for (long i = 0; i < stroke.rows(); ++i) {
    const Eigen::Vector2d q(stroke(i, 0), -stroke(i, 1));
    if (!q.allFinite()) return g;
    if (p.empty() || (q - p.back()).norm() > 1e-9) p.push_back(q);
  }
  if (p.size() < 2) return g;
  double length = 0;
  for (size_t i = 1; i < p.size(); ++i) length += (p[i] - p[i - 1]).norm();
  Eigen::Vector2d lo = p[0], hi = p[0];
  for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  g.length = length;
  g.extent = (hi - lo).maxCoeff();
  const Eigen::Vector2d a = p.front(), b = p.back(), chord = b - a;
  g.closure = g.extent > 0 ? chord.norm() / g.extent : 0;
  // A stroke far beyond any canvas (lengths overflow to inf) has no reading.
  if (g.extent < 1e-6 || !std::isfinite(length) || g.extent > 1e6) return g;
  // Resample by arc length (pen speed and sampling do not matter), at least
  // 3 px apart so pen jitter does not turn, then smooth twice ([1 2 1] / 4).
  const double h = std::max(3.0, length / 150);
  std::vector<Eigen::Vector2d> s = {p[0]};
  double carry = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    const Eigen::Vector2d d = p[i] - p[i - 1];
    const double len = d.norm();
    double t = h - carry;
    while (t <= len) s.push_back(p[i - 1] + d * (t / len)), t += h;
    carry = len - (t - h);
  }
  if ((s.back() - p.back()).norm() > 0.3 * h) s.push_back(p.back());
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Eigen::Vector2d> t = s;
    for (size_t i = 1; i + 1 < s.size(); ++i) t[i] = 0.25 * (s[i - 1] + 2 * s[i] + s[i + 1]);
    s.swap(t);
  }
  // Straightness on the smoothed stroke (pen jitter lengthens the raw one).
  double smooth_length = 0;
  for (size_t i = 1; i < s.size(); ++i) smooth_length += (s[i] - s[i - 1]).norm();
  g.straightness = smooth_length > 0 ? std::min(1.0, (s.back() - s.front()).norm() / smooth_length) : 0;
  // Net turning: the sum of the wrapped angles between successive segments.
  double turning = 0;
  for (size_t i = 1; i + 1 < s.size(); ++i) {
    const Eigen::Vector2d u = s[i] - s[i - 1], v = s[i + 1] - s[i];
    turning += std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
  }
  g.turning = turning;
  g.loops = int(std::floor(std::abs(turning) / kTwoPi + 0.5));
  // Side of the loops: a counter-clockwise loop drawn left to right lies
  // above the baseline ("e"), so the sign of the turning times the direction
  // of travel; checked against where the ink lies (its arc-length mean)
  // relative to the stroke's ends.
  if (g.loops > 0) {
    const int dir = sign_of(chord.x(), 0.25 * g.extent);
    const int by_turning = dir * sign_of(turning, 0);
    double mean_y = 0, w = 0;
    for (size_t i = 1; i < p.size(); ++i) {
      const double l = (p[i] - p[i - 1]).norm();
      mean_y += l * 0.5 * (p[i].y() + p[i - 1].y()), w += l;
    }
    mean_y /= std::max(w, 1e-9);
    const int by_ink = sign_of(mean_y - 0.5 * (a.y() + b.y()), 0.1 * g.extent);
    g.side = by_turning == 0 ? by_ink : (by_ink == 0 || by_ink == by_turning) ? by_turning : 0;
  }
  // Chevron apex: the point farthest from the chord.
  const double cl = chord.norm();
  if (cl > 1e-6) {
    const Eigen::Vector2d nrm(-chord.y() / cl, chord.x() / cl);
    double best = -1;
    Eigen::Vector2d apex = a;
    for (const auto& q : p) {
      const double d = std::abs((q - a).dot(nrm));
      if (d > best) best = d, apex = q;
    }
    g.apex_depth = best / cl;
    g.apex_side = sign_of(apex.x() - 0.5 * (a.x() + b.x()), 0.15 * g.extent);
    if (g.apex_side != 0) g.apex_gap = (g.apex_side < 0 ? apex.x() - lo.x() : hi.x() - apex.x()) / g.extent;
  }
  g.valid = true;
  return g;
}

bool gesture_reading_clear(const GestureReading& g, int kind) {
  if (!g.valid || g.extent < kGestureMinExtent) return false;
  const double turns = std::abs(g.turning) / kTwoPi;
  switch (kind) {
    case 0: return g.loops == 0 && g.straightness >= 0.97;
    case 1: return g.loops == 1 && std::abs(turns - 1) <= 0.2 && g.closure <= 0.25;
    case 2: return g.loops == 0 && g.apex_depth >= 0.3 && g.apex_side != 0 && g.apex_gap <= 0.1;
    case 3:
      return g.loops >= 1 && g.loops <= 3 && std::abs(turns - g.loops) <= 0.2 && g.side != 0 && g.closure > 0.8;
    default: return false;
  }
}

void gesture_reading_combine(const GestureReading& g, double kind_threshold, GestureResult& r) {
  gesture_reading_combine(g, kind_threshold, kind_threshold, r);
}

namespace {

// Where the reading decides the kind over the picture: an open stroke (ends
// at its extremes) with loops on one side is a roll, one loop whose ends
// meet a lasso (a roll runs along its baseline). Between lasso and roll the
// reading decides, so the picture only has to show a loop: their
// probabilities pool into the confidence.
void reading_decides_kind(const GestureReading& g, const double kind_p[4], int& kind, double& conf) {
  const bool open_loops = g.loops >= 1 && g.loops <= 3 && g.side != 0 && g.closure > 0.8;
  const bool closed_loop = g.loops == 1 && g.closure <= 0.25;
  const bool loop_picture = kind == 1 || kind == 3;
  if (loop_picture && (open_loops || closed_loop)) conf = kind_p[1] + kind_p[3];
  if (kind != 3 && open_loops) kind = 3;
  if (kind == 3 && closed_loop) kind = 1;
}

// Whether the stroke has its kind's geometry. Not gestures whatever the
// picture: marks smaller than any gesture, a line that is not roughly
// straight or loops, a lasso that is not one loop, a chevron that loops,
// has no apex or points neither left nor right, a roll without 1-3 loops
// (waves; spirals and coils). A loop is a full turn: a roll or lasso whose
// turning lies more than 0.35 turns from its loop count is not one.
bool has_kind_geometry(const GestureReading& g, int kind) {
  const double turns = std::abs(g.turning) / kTwoPi;
  if (g.extent < kGestureMinExtent) return false;
  switch (kind) {
    case 0: return g.loops == 0 && g.straightness >= 0.9;
    case 1: return g.loops == 1 && std::abs(turns - 1) <= 0.35;
    case 2: return g.loops == 0 && g.apex_depth >= 0.15 && g.apex_side != 0;
    default: return g.loops >= 1 && g.loops <= 3 && std::abs(turns - g.loops) <= 0.35;
  }
}

// The class inside a kind: the reading's apex side or loops and side, else the CNN's.
int class_of_kind(const GestureReading& g, const float* p, int kind) {
  switch (kind) {
    case 0: return int(Gesture::line);
    case 1: return int(Gesture::region);
    case 2: {
      const int side = g.valid && g.apex_depth > 0.15 ? g.apex_side : 0;
      return side < 0 ? int(Gesture::left_arrow) : side > 0 ? int(Gesture::right_arrow) : p[2] >= p[3] ? 2 : 3;
    }
    default: {
      const double up = double(p[4]) + p[5] + p[6], down = double(p[7]) + p[8] + p[9];
      int cnn_k = 1;
      for (int k = 2; k <= 3; ++k)
        if (p[3 + k] + p[6 + k] > p[3 + cnn_k] + p[6 + cnn_k]) cnn_k = k;
      const int k = g.valid && g.loops >= 1 && g.loops <= 3 ? g.loops : cnn_k;
      const int side = g.valid && g.side != 0 ? g.side : up >= down ? 1 : -1;
      return side > 0 ? 3 + k : 6 + k;
    }
  }
}

}  // namespace

void gesture_reading_combine(const GestureReading& g, double kind_threshold, double clear_kind_threshold,
                             GestureResult& r) {
  const float* p = r.probs;
  const double kind_p[4] = {p[0], p[1], double(p[2]) + p[3], double(p[4]) + p[5] + p[6] + p[7] + p[8] + p[9]};
  int kind = int(std::max_element(kind_p, kind_p + 4) - kind_p);
  double conf = kind_p[kind];
  if (g.valid) reading_decides_kind(g, kind_p, kind, conf);
  r.best = class_of_kind(g, p, kind);
  r.confidence = conf;
  r.clear = gesture_reading_clear(g, kind);
  const bool confident = conf >= (r.clear ? clear_kind_threshold : kind_threshold);
  r.cls = confident && (!g.valid || has_kind_geometry(g, kind)) ? r.best : -1;
}

}  // namespace s2f::engine
