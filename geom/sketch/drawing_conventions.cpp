#include "geom/sketch/drawing_conventions.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geom/sketch/random_xy.h"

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

// The highest row of the drawn brows; 1e30 when neither is drawn.
double brows_top(const CurveHandles& h, SketchLines& lines) {
  double brow = 1e30;
  for (const char* b : {"brow_left", "brow_right"})
    if (const SketchCurve* c = find_line(h, lines, b)) brow = std::min(brow, c->points.col(1).minCoeff());
  return brow;
}

void cut_face_only(const CurveHandles& h, SketchLines& lines, double depth) {
  SketchCurve* s = find_line(h, lines, "silhouette");
  if (!s || s->points.rows() < 8) return;
  double top = s->points.col(1).minCoeff(), chin = s->points.col(1).maxCoeff(), brow = brows_top(h, lines);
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

SketchCurve wrinkle_line(Eigen::MatrixX2d points, bool closed = false) {
  SketchCurve c;
  c.kind = CurveKind::wrinkle;
  c.points = std::move(points);
  c.closed = closed;
  return c;
}

// The quadratic Bezier curve from a to b with control point `mid`, n points.
Eigen::MatrixX2d bezier(const Eigen::Vector2d& a, const Eigen::Vector2d& mid, const Eigen::Vector2d& b, int n) {
  Eigen::MatrixX2d P(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = double(i) / (n - 1);
    P.row(i) = ((1 - t) * (1 - t) * a + 2 * t * (1 - t) * mid + t * t * b).transpose();
  }
  return P;
}

// An arc from a to b bulging `bulge` pixels up (towards row 0).
Eigen::MatrixX2d arc(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double bulge, int n = 16) {
  return bezier(a, 0.5 * (a + b) - Eigen::Vector2d(0, 2 * bulge), b, n);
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

// A smooth polyline through P (Catmull-Rom, `per` points per span).
Eigen::MatrixX2d smooth_through(const Eigen::MatrixX2d& P, int per = 4) {
  const long n = P.rows();
  Eigen::MatrixX2d out((n - 1) * per + 1, 2);
  for (long i = 0; i + 1 < n; ++i) {
    const Eigen::RowVector2d p0 = P.row(std::max(0L, i - 1)), p1 = P.row(i), p2 = P.row(i + 1),
                             p3 = P.row(std::min(n - 1, i + 2));
    for (int k = 0; k < per; ++k) {
      const double t = double(k) / per, t2 = t * t, t3 = t2 * t;
      out.row(i * per + k) = 0.5 * (2 * p1 + (p2 - p0) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t2 +
                                    (3 * p1 - p0 - 3 * p2 + p3) * t3);
    }
  }
  out.row(out.rows() - 1) = P.row(n - 1);
  return out;
}

// The outline as the jaw from temple to temple, closed over the top by a
// hairline arc `depth` x brow-to-chin above the brows; the labelled
// silhouette and ears leave the labels (the picture's outline is not the head's).
void jaw_outline(const CurveHandles& h, const Eigen::MatrixX2d& jaw, double depth, SketchLines& lines) {
  const double chin = jaw.col(1).maxCoeff();
  double brow = brows_top(h, lines);
  const Eigen::Vector2d a = jaw.row(0).transpose(), b = jaw.row(jaw.rows() - 1).transpose();
  if (brow > chin) brow = std::min(a.y(), b.y());  // no brows drawn: the temples' height
  const double top = brow - depth * (chin - brow);
  const double bulge = std::max(0.0, 0.5 * (a.y() + b.y()) - top);  // the arc's apex reaches `top`
  remove_named(h, lines, {"silhouette", "ear_left", "ear_right"});
  const Eigen::MatrixX2d J = smooth_through(jaw), H = arc(b, a, bulge, 24);
  Eigen::MatrixX2d ring(J.rows() + H.rows() - 2, 2);
  ring << J, H.middleRows(1, H.rows() - 2);
  lines.push_back(wrinkle_line(ring, true));
}

// Ears by the common rule: a C-shaped arc on each side against the outline,
// from the brows' height to the nose base's (each end moved by its jitter in
// rows), bulging outwards by `bulge` of its height.
void rule_ears(const CurveHandles& h, double jitter_top, double jitter_bottom, double bulge, SketchLines& lines) {
  const SketchCurve* s = find_line(h, lines, "silhouette");
  const SketchCurve* nose = find_line(h, lines, "nose");
  double brow = 0;
  int brows = 0;
  for (const char* b : {"brow_left", "brow_right"})
    if (const SketchCurve* c = find_line(h, lines, b)) brow += c->points.col(1).mean(), ++brows;
  if (!s || !nose || brows == 0 || s->points.rows() < 8) return;
  const double top = brow / brows + jitter_top, bottom = nose->points.col(1).maxCoeff() + jitter_bottom;
  if (bottom - top < 8) return;
  double left = 1e30, right = -1e30;
  for (long i = 0; i < s->points.rows(); ++i)
    if (s->points(i, 1) >= top && s->points(i, 1) <= bottom)
      left = std::min(left, s->points(i, 0)), right = std::max(right, s->points(i, 0));
  if (!(left < right)) return;
  Eigen::MatrixX2d ears[2];
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? left : right, out = side == 0 ? -1 : 1;
    const Eigen::Vector2d a(x, top), b(x, bottom), mid(x + out * 2 * bulge * (bottom - top), 0.5 * (top + bottom) - 0.1 * (bottom - top));
    ears[side] = bezier(a, mid, b, 16);
  }
  remove_named(h, lines, {"ear_left", "ear_right"});
  for (Eigen::MatrixX2d& e : ears) lines.push_back(wrinkle_line(std::move(e)));
}

// The mean of the middle third of a curve's points.
Eigen::Vector2d middle(const SketchCurve& c) {
  const long n = c.points.rows(), a = n / 3, len = std::max(1L, n - 2 * a);
  return c.points.middleRows(a, len).colwise().mean().transpose();
}

Eigen::MatrixX2d circle(const Eigen::Vector2d& centre, double r, int n = 12) {
  Eigen::MatrixX2d P(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 6.283185307179586 * i / n;
    P.row(i) << centre.x() + r * std::cos(t), centre.y() + r * std::sin(t);
  }
  return P;
}

// Where the extra lines go, read off the labelled lines before any stroke
// convention moves them.
struct ExtraAnchors {
  std::vector<std::pair<Eigen::Vector2d, double>> eyes;  // centre, lid-to-lid height
  std::vector<Eigen::MatrixX2d> brows;
  bool folds = false;
  Eigen::Vector2d wing[2], corner[2];  // left and right (smaller column first)
};

ExtraAnchors extra_anchors(const CurveHandles& h, SketchLines& lines) {
  ExtraAnchors a;
  for (const char* side : {"left", "right"}) {
    const SketchCurve* up = find_line(h, lines, std::string("eye_") + side + "_upper");
    const SketchCurve* lo = find_line(h, lines, std::string("eye_") + side + "_lower");
    if (up && up->points.rows() >= 3) {
      const double width = up->points.col(0).maxCoeff() - up->points.col(0).minCoeff();
      const Eigen::Vector2d top = middle(*up);
      const Eigen::Vector2d bottom = lo && lo->points.rows() >= 3 ? middle(*lo) : top + Eigen::Vector2d(0, 0.35 * width);
      a.eyes.push_back({0.5 * (top + bottom), std::max(2.0, (bottom - top).norm())});
    }
    if (const SketchCurve* b = find_line(h, lines, std::string("brow_") + side); b && b->points.rows() >= 4)
      a.brows.push_back(b->points);
  }
  const SketchCurve* nose = find_line(h, lines, "nose");
  const SketchCurve* mouth = find_line(h, lines, "lip_outer");
  if (!mouth) mouth = find_line(h, lines, "mouth_upper");
  if (nose && mouth && nose->points.rows() >= 3 && mouth->points.rows() >= 3) {
    Eigen::Index l, r;
    nose->points.col(0).minCoeff(&l), nose->points.col(0).maxCoeff(&r);
    a.wing[0] = nose->points.row(l).transpose(), a.wing[1] = nose->points.row(r).transpose();
    mouth->points.col(0).minCoeff(&l), mouth->points.col(0).maxCoeff(&r);
    a.corner[0] = mouth->points.row(l).transpose(), a.corner[1] = mouth->points.row(r).transpose();
    a.folds = a.corner[0].y() > a.wing[0].y() && a.corner[1].y() > a.wing[1].y();
  }
  return a;
}

// Pupils, double brows and nasolabial folds, each with probability p (from
// rng only here, after every other draw).
void extra_lines(double p, const ExtraAnchors& a, Rng& rng, SketchLines& extra) {
  const double u_pupils = rng.uniform(), u_brows = rng.uniform(), u_folds = rng.uniform();
  const bool dot = rng.uniform() < 0.5, closed_brows = rng.uniform() < 0.5;
  const double pupil = rng.uniform(0.25, 0.45), look = rng.uniform(-0.15, 0.15), brow_gap = rng.uniform(2.0, 4.0);
  const double fold_out = rng.uniform(2.0, 5.0), fold_len = rng.uniform(0.6, 1.0), fold_bulge = rng.uniform(1.0, 4.0);
  if (u_pupils < p)
    for (const auto& [centre, height] : a.eyes) {
      const Eigen::Vector2d c = centre + Eigen::Vector2d(look * 2 * height, 0);
      const double r = pupil * height;
      extra.push_back(wrinkle_line(circle(c, r), true));
      if (dot) extra.push_back(wrinkle_line(circle(c, 0.5 * r, 8), true));
    }
  if (u_brows < p)
    for (const Eigen::MatrixX2d& b : a.brows) {
      Eigen::MatrixX2d edge = b;
      edge.col(1).array() -= brow_gap;
      if (!closed_brows) {
        extra.push_back(wrinkle_line(edge));
        continue;
      }
      Eigen::MatrixX2d ring(2 * b.rows(), 2);
      ring << b, edge.colwise().reverse();
      extra.push_back(wrinkle_line(ring, true));
    }
  if (u_folds < p && a.folds)
    for (int s = 0; s < 2; ++s) {
      const double out = s == 0 ? -1 : 1;
      const Eigen::Vector2d from = a.wing[s] + Eigen::Vector2d(out * fold_out, 0);
      const Eigen::Vector2d corner = a.corner[s] + Eigen::Vector2d(out * fold_out, 2);
      const Eigen::Vector2d to = from + 1.15 * fold_len * (corner - from);  // up to 15% past the corner
      const Eigen::Vector2d mid = 0.5 * (from + to) + Eigen::Vector2d(out * fold_bulge, 0);  // bulging outwards
      extra.push_back(wrinkle_line(bezier(from, mid, to, 12)));
    }
}

}  // namespace

const std::vector<std::string>& convention_names() {
  static const std::vector<std::string> names = {"face_only", "hairline", "no_ears", "nose_base", "nostrils",
                                                 "single_line_eyes", "eye_creases", "single_line_lips", "broken",
                                                 "overdrawn", "misplaced", "thin_pen", "thick_pen", "jaw_outline", "extra_lines",
                                                 "rule_ears"};
  return names;
}

bool convention_params_only(const std::string& name, ConventionParams& p) {
  ConventionParams q;
  q.face_only = q.hairline_drawn = q.drop_ears = q.nose_base_only = q.nostrils = q.single_line_eyes = 0;
  q.eye_creases = q.single_line_lips = q.broken = q.overdrawn = q.misplaced_px = 0;
  q.width[0] = q.width[1] = 2.5;  // the renderer's own width
  if (name == "face_only") q.face_only = 1;
  else if (name == "hairline") q.face_only = q.hairline_drawn = 1;
  else if (name == "no_ears") q.drop_ears = 1;
  else if (name == "nose_base") q.nose_base_only = 1;
  else if (name == "nostrils") q.nostrils = 1;
  else if (name == "single_line_eyes") q.single_line_eyes = 1;
  else if (name == "eye_creases") q.eye_creases = 1;
  else if (name == "single_line_lips") q.single_line_lips = 1;
  else if (name == "broken") q.broken = 1;
  else if (name == "overdrawn") q.overdrawn = 1;
  else if (name == "misplaced") q.misplaced_px = 3;
  else if (name == "thin_pen") q.width[0] = q.width[1] = 1.2;
  else if (name == "thick_pen") q.width[0] = q.width[1] = 4.2;
  else if (name == "jaw_outline") q.jaw_outline = 1;
  else if (name == "extra_lines") q.extra_lines = 1;
  else if (name == "rule_ears") q.rule_ears = 1;
  else return false;
  p = q;
  return true;
}

void drawing_conventions(const ConventionParams& p, const CurveHandles& handles, const Eigen::MatrixX2d& jaw,
                         Rng& rng, SketchLines& lines) {
  const double u_face = rng.uniform(), depth = rng.uniform(0.15, 0.45), u_ears = rng.uniform(),
               u_nose = rng.uniform(), u_eyes = rng.uniform(), u_lips = rng.uniform();
  if (u_face < p.face_only) cut_face_only(handles, lines, depth);
  if (u_ears < p.drop_ears) remove_named(handles, lines, {"ear_left", "ear_right"});
  if (u_nose < p.nose_base_only) nose_base_only(handles, lines);
  if (u_eyes < p.single_line_eyes) remove_named(handles, lines, {"eye_left_lower", "eye_right_lower"});
  if (u_lips < p.single_line_lips) remove_named(handles, lines, {"lip_outer"});
  if (p.jaw_outline > 0 && jaw.rows() >= 3) {  // drawn last: the draws above stay as they were
    const double u_jaw = rng.uniform(), jaw_depth = rng.uniform(0.3, 0.6);
    if (u_jaw < p.jaw_outline) jaw_outline(handles, jaw, jaw_depth, lines);
  }
  if (p.rule_ears > 0) {  // drawn last: the draws above stay as they were
    const double u_ears_rule = rng.uniform(), jt = rng.uniform(-4.0, 4.0), jb = rng.uniform(-4.0, 4.0),
                 bulge = rng.uniform(0.12, 0.22);
    if (u_ears_rule < p.rule_ears) rule_ears(handles, jt, jb, bulge, lines);
  }
}

void drawing_strokes(const ConventionParams& p, const CurveHandles& handles, Rng& rng, SketchLines& lines) {
  const double u_hair = rng.uniform(), u_crease = rng.uniform(), u_nostrils = rng.uniform();
  const double width = rng.uniform(p.width[0], p.width[1]);
  SketchLines extra;
  const ExtraAnchors anchors = p.extra_lines > 0 ? extra_anchors(handles, lines) : ExtraAnchors();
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
    const Eigen::RowVector2d shift = p.misplaced_px * normal_xy(rng).transpose();
    const Eigen::RowVector2d over = normal_xy(rng).transpose();
    const int cuts = 1 + rng.uniform_int(2);
    const double gap = rng.uniform(2.0, 6.0);
    c.points.rowwise() += shift;
    if (u_over < p.overdrawn) {
      extra.push_back(wrinkle_line(c.points.rowwise() + over, c.closed));
    }
    if (u_break < p.broken && c.points.rows() >= 8) {
      for (SketchCurve& piece : break_line(c, rng, cuts, gap)) out.push_back(std::move(piece));
      continue;
    }
    out.push_back(std::move(c));
  }
  if (p.extra_lines > 0) extra_lines(p.extra_lines, anchors, rng, extra);
  for (SketchCurve& c : extra) out.push_back(std::move(c));
  for (SketchCurve& c : out) c.width = width;
  lines = std::move(out);
}

}  // namespace s2f::geom
