#include "geom/sketch/drawing_conventions.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace s2f::geom {

namespace {

const std::string& name_of(const CurveHandles& h, const SketchCurve& c) {
  static const std::string none;
  return c.handle >= 0 && c.handle < int(h.curves.size()) ? h.curves[size_t(c.handle)].name : none;
}

SketchCurve* find_line(const CurveHandles& h, SketchLines& lines, const std::string& name) {
  for (SketchCurve& c : lines)
    if (name_of(h, c) == name) return &c;
  return nullptr;
}

// The longest run of points with keep[i] (circular when `closed`), as an open line.
void keep_longest_run(const std::vector<bool>& keep, SketchCurve& c) {
  const long n = c.points.rows();
  long best_start = 0, best_len = 0;
  const long span = c.closed ? 2 * n : n;
  for (long i = 0, run = 0; i < span; ++i) {
    run = keep[size_t(i % n)] ? run + 1 : 0;
    if (run > best_len && run <= n) best_len = run, best_start = i - run + 1;
  }
  Eigen::MatrixX2d kept(best_len, 2);
  for (long i = 0; i < best_len; ++i) kept.row(i) = c.points.row((best_start + i) % n);
  c.points = kept;
  c.closed = false;
}

void cut_face_only(const CurveHandles& h, SketchLines& lines, double depth) {
  SketchCurve* s = find_line(h, lines, "silhouette");
  if (!s || s->points.rows() < 8) return;
  double top = s->points.col(1).minCoeff(), chin = s->points.col(1).maxCoeff(), brow = 1e30;
  for (const char* b : {"brow_left", "brow_right"})
    if (const SketchCurve* c = find_line(h, lines, b)) brow = std::min(brow, c->points.col(1).minCoeff());
  if (brow > chin) brow = top + 0.4 * (chin - top);  // no brows drawn: about where they sit
  const double hairline = brow - depth * (chin - brow);
  if (hairline <= top) return;
  std::vector<bool> keep(static_cast<size_t>(s->points.rows()));
  for (long i = 0; i < s->points.rows(); ++i) keep[size_t(i)] = s->points(i, 1) >= hairline;
  keep_longest_run(keep, *s);
}

void nose_base_only(const CurveHandles& h, SketchLines& lines) {
  SketchCurve* c = find_line(h, lines, "nose");
  if (!c || c->points.rows() < 6) return;
  const double lo = c->points.col(1).minCoeff(), hi = c->points.col(1).maxCoeff();
  std::vector<bool> keep(static_cast<size_t>(c->points.rows()));
  for (long i = 0; i < c->points.rows(); ++i) keep[size_t(i)] = c->points(i, 1) >= lo + 0.6 * (hi - lo);
  keep_longest_run(keep, *c);
}

void remove_named(const CurveHandles& h, SketchLines& lines, const std::vector<std::string>& names) {
  lines.erase(std::remove_if(lines.begin(), lines.end(), [&](const SketchCurve& c) {
                return std::find(names.begin(), names.end(), name_of(h, c)) != names.end();
              }),
              lines.end());
}

SketchCurve wrinkle_line(Eigen::MatrixX2d points) {
  SketchCurve c;
  c.kind = CurveKind::wrinkle;
  c.points = std::move(points);
  return c;
}

// An arc from a to b bulging `bulge` pixels up (towards row 0).
Eigen::MatrixX2d arc(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double bulge, int n = 16) {
  const Eigen::Vector2d mid = 0.5 * (a + b) - Eigen::Vector2d(0, 2 * bulge);
  Eigen::MatrixX2d P(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = double(i) / (n - 1);
    P.row(i) = ((1 - t) * (1 - t) * a + 2 * t * (1 - t) * mid + t * t * b).transpose();
  }
  return P;
}

// Pieces of c with `cuts` gaps of gap pixels at random places along it.
std::vector<SketchCurve> break_line(const SketchCurve& c, Rng& rng, int cuts, double gap) {
  const long n = c.points.rows();
  std::vector<double> s(static_cast<size_t>(n), 0.0);
  for (long i = 1; i < n; ++i) s[size_t(i)] = s[size_t(i - 1)] + (c.points.row(i) - c.points.row(i - 1)).norm();
  std::vector<double> at(static_cast<size_t>(cuts));
  for (double& x : at) x = rng.uniform(0.15, 0.85) * s.back();
  std::vector<SketchCurve> pieces;
  SketchCurve cur = c;
  cur.closed = false;
  std::vector<long> idx;
  auto flush = [&] {
    if (idx.size() >= 2) {
      cur.points.resize(long(idx.size()), 2);
      for (size_t k = 0; k < idx.size(); ++k) cur.points.row(long(k)) = c.points.row(idx[k]);
      pieces.push_back(cur);
    }
    idx.clear();
  };
  for (long i = 0; i < n; ++i) {
    bool in_gap = false;
    for (double x : at) in_gap = in_gap || std::abs(s[size_t(i)] - x) < 0.5 * gap;
    if (in_gap) flush();
    else idx.push_back(i);
  }
  flush();
  return pieces;
}

}  // namespace

void drawing_conventions(const ConventionParams& p, const CurveHandles& handles, Rng& rng, SketchLines& lines) {
  const double u_face = rng.uniform(), depth = rng.uniform(0.15, 0.45), u_ears = rng.uniform(),
               u_nose = rng.uniform(), u_eyes = rng.uniform(), u_lips = rng.uniform();
  if (u_face < p.face_only) cut_face_only(handles, lines, depth);
  if (u_ears < p.drop_ears) remove_named(handles, lines, {"ear_left", "ear_right"});
  if (u_nose < p.nose_base_only) nose_base_only(handles, lines);
  if (u_eyes < p.single_line_eyes) remove_named(handles, lines, {"eye_left_lower", "eye_right_lower"});
  if (u_lips < p.single_line_lips) remove_named(handles, lines, {"lip_outer"});
}

void drawing_strokes(const ConventionParams& p, const CurveHandles& handles, Rng& rng, SketchLines& lines) {
  const double u_hair = rng.uniform(), u_crease = rng.uniform(), u_nostrils = rng.uniform();
  const double width = rng.uniform(p.width[0], p.width[1]);
  SketchLines extra;
  // A hairline across a silhouette left open at the top.
  if (const SketchCurve* s = find_line(handles, lines, "silhouette"); s && !s->closed && s->points.rows() > 8) {
    const Eigen::Vector2d a = s->points.row(0).transpose(), b = s->points.row(s->points.rows() - 1).transpose();
    const double top = s->points.col(1).minCoeff();
    if (u_hair < p.hairline_drawn && std::max(a.y(), b.y()) < top + 0.5 * (s->points.col(1).maxCoeff() - top))
      extra.push_back(wrinkle_line(arc(a, b, rng.uniform(0.05, 0.2) * (b - a).norm())));
  }
  if (u_crease < p.eye_creases)
    for (const char* e : {"eye_left_upper", "eye_right_upper"})
      if (const SketchCurve* c = find_line(handles, lines, e); c && c->points.rows() >= 6) {
        const long n = c->points.rows(), a = n / 6, len = n - 2 * a;
        Eigen::MatrixX2d P = c->points.middleRows(a, len);
        P.col(1).array() -= rng.uniform(2.0, 4.0);
        extra.push_back(wrinkle_line(P));
      }
  if (const SketchCurve* c = find_line(handles, lines, "nose"); c && u_nostrils < p.nostrils) {
    const double lo = c->points.col(0).minCoeff(), hi = c->points.col(0).maxCoeff(), bottom = c->points.col(1).maxCoeff();
    const double mid = 0.5 * (lo + hi), half = 0.3 * (hi - lo), r = std::max(1.5, 0.12 * (hi - lo));
    for (int side : {-1, 1}) {
      const Eigen::Vector2d a(mid + side * (half - r), bottom - 1), b(mid + side * (half + r), bottom - 1);
      extra.push_back(wrinkle_line(arc(a, b, 0.7 * r, 8)));
    }
  }
  SketchLines out;
  for (SketchCurve& c : lines) {
    const double u_break = rng.uniform(), u_over = rng.uniform();
    const Eigen::RowVector2d shift(p.misplaced_px * rng.normal(), p.misplaced_px * rng.normal());
    const Eigen::RowVector2d over(rng.normal(), rng.normal());
    const int cuts = 1 + rng.uniform_int(2);
    const double gap = rng.uniform(2.0, 6.0);
    c.points.rowwise() += shift;
    if (u_over < p.overdrawn) {
      SketchCurve again = wrinkle_line(c.points.rowwise() + over);
      again.closed = c.closed;
      extra.push_back(again);
    }
    if (u_break < p.broken && c.points.rows() >= 8) {
      for (SketchCurve& piece : break_line(c, rng, cuts, gap)) out.push_back(std::move(piece));
      continue;
    }
    out.push_back(std::move(c));
  }
  for (SketchCurve& c : extra) out.push_back(std::move(c));
  for (SketchCurve& c : out) c.width = width;
  lines = std::move(out);
}

}  // namespace s2f::geom
