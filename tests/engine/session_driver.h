// The synthetic test driver of the session tests: the engine loaded once per
// process, strokes drawn along a face's projected curve handles with a small
// deterministic wobble (a hand, not a renderer), and the three recorded
// sessions of tests/data/sessions/ (one per mode), made by script here.
#pragma once
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "engine/model_folder.h"
#include "engine/session.h"
#include "engine/session_file.h"
#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/render_sketch.h"
#include "base/source_dirs.h"

namespace s2f::session_test {

using namespace s2f::engine;

inline SessionEngine& test_engine() {
  static SessionEngine* e = nullptr;
  if (!e) {
    auto* p = new SessionEngine;
    std::string error;
    if (!session_engine_load(model_folder(""), s2f::source_dir() + "/weights", *p, error))
      FAIL(error + " -- run scripts/model.sh first");
    e = p;
  }
  return *e;
}

inline std::string sessions_dir() { return s2f::source_dir() + "/tests/data/sessions"; }

// A polyline resampled every `step` px, with a wobble of `amp` px across it,
// as a stroke drawn at 120 points per second from time t0.
inline Stroke hand_stroke(const Eigen::MatrixX2d& P, bool closed, double t0, double amp = 0.6, double step = 2.0) {
  Eigen::MatrixX2d Q = P;
  if (closed) {
    Q.conservativeResize(P.rows() + 1, 2);
    Q.row(P.rows()) = P.row(0);
  }
  std::vector<double> cum(size_t(Q.rows()), 0.0);
  for (Eigen::Index i = 1; i < Q.rows(); ++i) cum[size_t(i)] = cum[size_t(i) - 1] + (Q.row(i) - Q.row(i - 1)).norm();
  const int n = std::max(2, int(cum.back() / step) + 1);
  Stroke s;
  s.points.resize(n, 2);
  size_t j = 1;
  for (int k = 0; k < n; ++k) {
    const double t = cum.back() * k / (n - 1);
    while (j + 1 < cum.size() && cum[j] < t) ++j;
    const double seg = cum[j] - cum[j - 1];
    const double w = seg > 0 ? std::clamp((t - cum[j - 1]) / seg, 0.0, 1.0) : 0;
    const Eigen::RowVector2d a = Q.row(Eigen::Index(j) - 1), b = Q.row(Eigen::Index(j));
    Eigen::RowVector2d d = b - a;
    const Eigen::RowVector2d nrm = d.norm() > 0 ? Eigen::RowVector2d(-d.y(), d.x()) / d.norm() : Eigen::RowVector2d(0, 0);
    s.points.row(k) = (1 - w) * a + w * b + amp * std::sin(0.35 * k) * nrm;
    s.times.push_back(t0 + k / 120.0);
    s.pressure.push_back(0.5 + 0.3 * std::sin(0.1 * k));
  }
  return s;
}

// The face's curve handles as strokes (all 13, in handle order).
inline std::vector<Stroke> face_strokes(const Eigen::MatrixXd& V) {
  geom::SketchLines lines;
  std::string error;
  if (!geom::sketch_handle_lines(test_engine().infer.handles, V, lines, error)) FAIL(error);
  std::vector<Stroke> out;
  double t = 0;
  for (const geom::SketchCurve& c : lines) {
    out.push_back(hand_stroke(c.points, c.closed, t));
    t = out.back().times.back() + 0.4;
  }
  return out;
}

inline Stroke line_stroke(double x0, double y0, double x1, double y1, int n, double t0 = 0) {
  Stroke s;
  s.points.resize(n, 2);
  for (int k = 0; k < n; ++k) {
    const double t = double(k) / (n - 1);
    s.points.row(k) << x0 + t * (x1 - x0), y0 + t * (y1 - y0);
    s.times.push_back(t0 + k / 120.0);
  }
  return s;
}

inline Eigen::MatrixX2d dab(double x, double y) {
  Eigen::MatrixX2d P(1, 2);
  P << x, y;
  return P;
}

inline int curve_index(const char* name) { return test_engine().infer.handles.find(name); }

// Runs `ok` and fails the test with `error` when it is false.
inline void require_ok(bool ok, const std::string& error) {
  if (!ok) FAIL(error);
}

// Initial sketching: the template's curves drawn one by one, a cut with the
// eraser, one stroke erased whole, undo and redo.
inline void drive_initial(Session& s) {
  std::string error;
  const std::vector<Stroke> strokes = face_strokes(test_engine().infer.model.V_template);
  for (const Stroke& st : strokes) require_ok(session_draw(s, st, error), error);
  // Cut the nose stroke (index 11) in the middle, then erase a brow.
  const Stroke& nose = strokes[11];
  const Eigen::RowVector2d mid = nose.points.row(nose.points.rows() / 2);
  require_ok(session_erase(s, dab(mid.x(), mid.y()), 3.0, error), error);
  require_ok(session_erase_stroke(s, 1, error), error);
  require_ok(session_undo(s, error), error);
  require_ok(session_undo(s, error), error);
  require_ok(session_redo(s, error), error);
}

// The silhouette point with the largest row (the chin) of the follow-up curves.
inline Eigen::Index chin_vertex(const Session& s) {
  Eigen::Index i;
  s.state.curves[0].points.col(1).maxCoeff(&i);
  return i;
}

// Follow-up sketching on the initial face: the chin erased and redrawn 6 px
// lower, the left eye's upper contour erased and redrawn 2 px higher, a
// wrinkle line on the forehead, a mode round trip, undo, redo.
inline void drive_follow_up(Session& s) {
  std::string error;
  const std::vector<Stroke> strokes = face_strokes(test_engine().infer.model.V_template);
  for (int k : {0, 3, 4, 5, 6, 7, 8, 11}) require_ok(session_draw(s, strokes[size_t(k)], error), error);
  require_ok(session_set_mode(s, SessionMode::follow_up, error), error);
  // Chin: erase around the lowest silhouette point, redraw lower between the cuts.
  const Eigen::RowVector2d chin = s.state.curves[0].points.row(chin_vertex(s));
  require_ok(session_erase(s, dab(chin.x(), chin.y()), 12.0, error), error);
  const FollowUpCurve& sil = s.state.curves[0];
  Eigen::Index a = -1, b = -1;
  for (Eigen::Index i = 0; i < sil.points.rows(); ++i)
    if (sil.erased[size_t(i)]) {
      if (a < 0) a = i;
      b = i;
    }
  const int n = int(sil.points.rows());
  const Eigen::RowVector2d ca = sil.points.row((a + n - 1) % n), cb = sil.points.row((b + 1) % n);
  Eigen::MatrixX2d chin_path(3, 2);
  chin_path << ca.x() + 1, ca.y(), 0.5 * (ca.x() + cb.x()), chin.y() + 6, cb.x() - 1, cb.y();
  require_ok(session_draw(s, hand_stroke(chin_path, false, 20.0, 0.4, 1.5), error), error);
  // Left eye's upper contour, redrawn higher with the corners 2 px apart.
  const int eye = curve_index("eye_left_upper");
  const Eigen::MatrixX2d eye_pts = s.state.curves[size_t(eye)].points;
  const Eigen::RowVector2d em = eye_pts.row(eye_pts.rows() / 2);
  require_ok(session_erase(s, dab(em.x(), em.y()), 2.0, error), error);
  Eigen::MatrixX2d up = eye_pts;
  for (Eigen::Index i = 1; i + 1 < up.rows(); ++i) up(i, 1) -= 2.5;
  up(0, 0) -= 2, up(up.rows() - 1, 0) += 2;
  require_ok(session_draw(s, hand_stroke(up, false, 25.0, 0.2, 1.0), error), error);
  require_ok(session_draw(s, hand_stroke(line_stroke(100, 70, 156, 70, 2).points, false, 30.0), error), error);
  require_ok(session_set_mode(s, SessionMode::refine, error), error);
  require_ok(session_set_mode(s, SessionMode::follow_up, error), error);
  require_ok(session_undo(s, error), error);
  require_ok(session_redo(s, error), error);
}

// Refinement on the initial face: a side view, the nose tip brushed as
// handles, bulges, a lasso, a line gesture, undo and redo.
inline void drive_refine(Session& s) {
  std::string error;
  const std::vector<Stroke> strokes = face_strokes(test_engine().infer.model.V_template);
  for (int k : {0, 1, 2, 3, 4, 5, 6, 7, 8, 11}) require_ok(session_draw(s, strokes[size_t(k)], error), error);
  require_ok(session_set_mode(s, SessionMode::refine, error), error);
  Eigen::Index tip;
  s.state.V.col(2).maxCoeff(&tip);
  const Eigen::Vector2d c = geom::canvas_from_model(s.state.V(tip, 0), s.state.V(tip, 1));
  Stroke brush;
  brush.points = dab(c.x(), c.y());
  require_ok(session_brush(s, brush, 5.0, false, error), error);
  require_ok(session_bulge(s, 2, error), error);
  Stroke lasso;
  lasso.points.resize(24, 2);
  for (int k = 0; k < 24; ++k) lasso.points.row(k) << c.x() + 30 * std::cos(k * M_PI / 12), c.y() + 30 * std::sin(k * M_PI / 12);
  require_ok(session_lasso(s, lasso, error), error);
  require_ok(session_bulge(s, -1, error), error);
  require_ok(session_gesture(s, Gesture::line, line_stroke(c.x(), c.y(), c.x() + 4, c.y() - 3, 10), error), error);
  require_ok(session_set_view(s, 30, error), error);
  require_ok(session_undo(s, error), error);
  require_ok(session_undo(s, error), error);
  require_ok(session_redo(s, error), error);
}

}  // namespace s2f::session_test
