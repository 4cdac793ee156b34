#include "engine/session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "base/file.h"
#include "base/hash.h"
#include "base/timer.h"
#include "engine/session_file.h"
#include "geom/deform/handle_brush.h"
#include "geom/deform/handle_targets.h"
#include "geom/mesh/ortho_view.h"
#include "geom/mesh/per_vertex_normals.h"
#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/render_sketch.h"

namespace s2f::engine {

std::string session_label_name(int label) {
  if (label >= 0 && label < geom::kCurveCount) return geom::kCurveNames[label];
  return label == kLabelWrinkle ? "wrinkle" : "none";
}

namespace {

constexpr double kCanvas = geom::kSketchSize;

bool stroke_valid(const Stroke& st, int min_points, const char* what, std::string& error) {
  const Eigen::Index n = st.points.rows();
  if (n < min_points) {
    error = std::string(what) + ": needs at least " + std::to_string(min_points) + " points, got " + std::to_string(n);
    return false;
  }
  if (!st.points.allFinite()) {
    error = std::string(what) + ": non-finite point";
    return false;
  }
  if ((!st.times.empty() && Eigen::Index(st.times.size()) != n) ||
      (!st.pressure.empty() && Eigen::Index(st.pressure.size()) != n)) {
    error = std::string(what) + ": times and pressure need one value per point";
    return false;
  }
  return true;
}

double seg_distance2(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

// Distance from p to the polyline P (one point: the point).
double poly_distance(const Eigen::MatrixX2d& P, const Eigen::Vector2d& p) {
  if (P.rows() == 0) return std::numeric_limits<double>::infinity();
  double best = (P.row(0).transpose() - p).squaredNorm();
  for (Eigen::Index i = 0; i + 1 < P.rows(); ++i)
    best = std::min(best, seg_distance2(p, P.row(i).transpose(), P.row(i + 1).transpose()));
  return std::sqrt(best);
}

Stroke slice(const Stroke& s, Eigen::Index a, Eigen::Index n) {
  Stroke out;
  out.points = s.points.middleRows(a, n);
  if (!s.times.empty()) out.times.assign(s.times.begin() + a, s.times.begin() + a + n);
  if (!s.pressure.empty()) out.pressure.assign(s.pressure.begin() + a, s.pressure.begin() + a + n);
  out.label = s.label;
  return out;
}

void recompute_normals(Session& s) {
  s.N = s.state.V.rows() && s.engine ? geom::per_vertex_normals(s.state.V, s.engine->infer.model.F) : Eigen::MatrixXd();
}

// The autosave file as it will be with `op` logged (written first, so a
// failing write refuses the command). Each logged op's text is kept, so the
// write costs one op's serialising and the file's bytes, not the whole log's.
bool autosave_write(Session& s, const SessionOp& op, uint64_t mesh_hash, std::string& error) {
  if (s.autosave_path.empty()) return true;
  if (s.log_text.size() > s.log.size()) s.log_text.clear();
  while (s.log_text.size() < s.log.size()) s.log_text.push_back(session_op_text(s.log[s.log_text.size()]));
  s.log_text.push_back(session_op_text(op));
  if (write_file_atomically(s.autosave_path, session_file_compose(s.log_text, mesh_hash), error)) return true;
  s.log_text.pop_back();
  return false;
}

// The state moves on: the old one onto the undo stack, the op into the log,
// the autosave file rewritten first so a failing write refuses the command.
bool commit(Session& s, SessionState&& next, const SessionOp& op, std::string& error) {
  if (!autosave_write(s, op, session_mesh_hash(next.V), error)) return false;
  s.undo_stack.push_back(std::move(s.state));
  if (s.undo_stack.size() > s.history_depth) s.undo_stack.erase(s.undo_stack.begin());
  s.redo_stack.clear();
  s.state = std::move(next);
  s.log.push_back(op);
  Timer t;
  recompute_normals(s);
  s.timings.normals = t.ms();
  return true;
}

// ---- initial sketching ------------------------------------------------------

geom::Image strokes_image(const std::vector<Stroke>& strokes) {
  geom::Image img = geom::sketch_canvas();
  for (const Stroke& st : strokes) geom::rasterize_stroke(st.points, false, img);
  return img;
}

long ink_pixels(const geom::Image& img) {
  long n = 0;
  for (uint8_t p : img.pixels) n += p < 128;
  return n;
}

// The stroke nearest a pixel within a radius, over the strokes' segments
// bucketed by 16-pixel cells of the canvas: only the pixels the snapped
// points fall on are asked, so nothing is stamped over the whole drawing.
class NearestStroke {
 public:
  NearestStroke(const std::vector<Stroke>& strokes, double radius) : radius_(radius) {
    const int r = int(std::ceil(radius));
    for (size_t k = 0; k < strokes.size(); ++k) {
      const Eigen::MatrixX2d& P = strokes[k].points;
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        Segment g;
        g.stroke = int(k);
        g.a = P.row(i).transpose(), g.b = P.row(std::min(i + 1, P.rows() - 1)).transpose();
        g.x0 = std::max(0, int(std::floor(std::min(g.a.x(), g.b.x()))) - r);
        g.x1 = std::min(kS - 1, int(std::ceil(std::max(g.a.x(), g.b.x()))) + r);
        g.y0 = std::max(0, int(std::floor(std::min(g.a.y(), g.b.y()))) - r);
        g.y1 = std::min(kS - 1, int(std::ceil(std::max(g.a.y(), g.b.y()))) + r);
        if (g.x0 > g.x1 || g.y0 > g.y1) continue;
        const int id = int(segments_.size());
        segments_.push_back(g);
        for (int cy = g.y0 / kCell; cy <= g.y1 / kCell; ++cy)
          for (int cx = g.x0 / kCell; cx <= g.x1 / kCell; ++cx) cells_[size_t(cy * kCells + cx)].push_back(id);
      }
    }
  }

  // -1 for none. Segments are tried in stroke and point order and the first
  // of equal distances kept: what stamping them in that order gave.
  int at(int x, int y) const {
    float best = std::numeric_limits<float>::infinity();
    int owner = -1;
    for (int id : cells_[size_t((y / kCell) * kCells + x / kCell)]) {
      const Segment& g = segments_[size_t(id)];
      if (x < g.x0 || x > g.x1 || y < g.y0 || y > g.y1) continue;
      const float d = float(std::sqrt(seg_distance2({double(x), double(y)}, g.a, g.b)));
      if (d <= radius_ && d < best) best = d, owner = g.stroke;
    }
    return owner;
  }

 private:
  static constexpr int kS = geom::kSketchSize, kCell = 16, kCells = (kS + kCell - 1) / kCell;
  struct Segment {
    int stroke, x0, x1, y0, y1;
    Eigen::Vector2d a, b;
  };
  double radius_;
  std::vector<Segment> segments_;
  std::vector<std::vector<int>> cells_ = std::vector<std::vector<int>>(size_t(kCells) * kCells);
};

// Labels strokes by the snapped curve handles: each snapped point votes for
// the stroke nearest to it within `radius`; a stroke takes the curve with
// most votes, or is a wrinkle line.
void label_strokes(const geom::SketchLines& snapped, double radius, std::vector<Stroke>& strokes) {
  const int S = geom::kSketchSize;
  const NearestStroke nearest(strokes, radius);
  std::vector<std::vector<int>> votes(strokes.size(), std::vector<int>(geom::kCurveCount, 0));
  for (const geom::SketchCurve& c : snapped) {
    if (c.handle < 0 || c.handle >= geom::kCurveCount) continue;
    for (Eigen::Index i = 0; i < c.points.rows(); ++i) {
      const long x = std::lround(c.points(i, 0)), y = std::lround(c.points(i, 1));
      if (x < 0 || y < 0 || x >= S || y >= S) continue;
      const int k = nearest.at(int(x), int(y));
      if (k >= 0) ++votes[size_t(k)][size_t(c.handle)];
    }
  }
  for (size_t k = 0; k < strokes.size(); ++k) {
    int best = kLabelWrinkle, most = 0;
    for (int h = 0; h < geom::kCurveCount; ++h)
      if (votes[k][size_t(h)] > most) most = votes[k][size_t(h)], best = h;
    strokes[k].label = best;
  }
}

// A new face from the strokes (or the template when too little is drawn).
bool initial_face(SessionEngine& e, SessionState& st, SessionTimings& tm, std::string& error) {
  Timer t;
  const geom::Image img = strokes_image(st.strokes);
  tm.rasterise = t.ms();
  if (ink_pixels(img) < 50) {  // face_infer's minimum: the canvas shows the template
    st.has_face = false;
    st.u.resize(0), st.v.resize(0);
    st.V = e.infer.model.V_template;
    for (Stroke& s : st.strokes) s.label = kLabelWrinkle;
    return true;
  }
  std::lock_guard<std::mutex> lock(e.mutex);
  FaceInferResult r;
  FaceInferStages stages;
  geom::SketchLines snapped;
  if (!face_infer_staged(e.infer, img, false, r, stages, &snapped, error)) return false;
  t.reset();
  label_strokes(snapped, e.infer.snap_radius_px, st.strokes);
  tm.label_snap = stages.snap + t.ms();
  if (e.fit_drawing) {
    t.reset();
    Eigen::MatrixXd U;
    FaceFitReport fit;
    if (!face_fit_drawing(e.infer, e.fit, img, r, U, fit, error)) return false;
    r.V = std::move(U);
    tm.fit = t.ms();
  }
  tm.rasterise += stages.input;
  tm.shape_fit = stages.shape_fit;
  tm.networks = stages.networks;
  tm.bilinear = stages.bilinear;
  st.has_face = true;
  st.u = r.u, st.v = r.v, st.V = std::move(r.V);
  return true;
}

// Distance between segments ab and cd (0 when they cross).
double seg_seg_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                        const Eigen::Vector2d& d) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0;
  return std::sqrt(std::min({seg_distance2(a, c, d), seg_distance2(b, c, d), seg_distance2(c, a, b), seg_distance2(d, a, b)}));
}

// Distance from segment ab to the polyline P.
double seg_poly_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::MatrixX2d& P) {
  double best = std::sqrt(seg_distance2(P.row(0).transpose(), a, b));
  for (Eigen::Index i = 0; i + 1 < P.rows(); ++i)
    best = std::min(best, seg_seg_distance(a, b, P.row(i).transpose(), P.row(i + 1).transpose()));
  return best;
}

// Keeps the points of `s` farther than `radius` from `path`, and breaks the
// stroke between two kept points whose segment passes under the eraser (a
// quick stroke has points far apart); pieces of at least 2 points stay as
// strokes. Returns whether anything was cut.
bool erase_from(const Stroke& s, const Eigen::MatrixX2d& path, double radius, std::vector<Stroke>& pieces) {
  const Eigen::Index n = s.points.rows();
  std::vector<uint8_t> keep(static_cast<size_t>(n)), joined(static_cast<size_t>(n), 1);  // joined[i]: segment i, i+1 stays
  bool cut = false;
  for (Eigen::Index i = 0; i < n; ++i) {
    keep[size_t(i)] = poly_distance(path, s.points.row(i).transpose()) > radius;
    cut |= !keep[size_t(i)];
  }
  for (Eigen::Index i = 0; i + 1 < n; ++i)
    if (keep[size_t(i)] && keep[size_t(i) + 1] &&
        seg_poly_distance(s.points.row(i).transpose(), s.points.row(i + 1).transpose(), path) <= radius)
      joined[size_t(i)] = 0, cut = true;
  if (!cut) {
    pieces.push_back(s);
    return false;
  }
  for (Eigen::Index i = 0; i < n;) {
    if (!keep[size_t(i)]) {
      ++i;
      continue;
    }
    Eigen::Index j = i + 1;
    while (j < n && keep[size_t(j)] && joined[size_t(j) - 1]) ++j;
    if (j - i >= 2) pieces.push_back(slice(s, i, j - i));
    i = j;
  }
  return true;
}

// ---- follow-up sketching ----------------------------------------------------

const geom::CurveHandles& handles_of(const SessionEngine& e) { return e.infer.handles; }

void follow_enter(const SessionEngine& e, SessionState& st) {
  const geom::CurveHandles& H = handles_of(e);
  const bool fresh = st.curves.size() != H.curves.size();
  if (fresh) st.curves.assign(H.curves.size(), FollowUpCurve());
  for (size_t c = 0; c < H.curves.size(); ++c) {
    FollowUpCurve& fc = st.curves[c];
    const Eigen::MatrixX2d P = session_project(st.V, H.curves[c].vertices);
    if (fresh) {
      fc.points = P;
      fc.erased.assign(size_t(P.rows()), 0);
      fc.erased_from = P;
      continue;
    }
    for (Eigen::Index i = 0; i < P.rows(); ++i)  // the mesh may have been refined meanwhile
      if (!fc.erased[size_t(i)]) fc.points.row(i) = P.row(i);
  }
}

// Runs of kept vertices of a curve (cyclic for closed curves), as index lists.
std::vector<std::vector<int>> runs_of(const FollowUpCurve& fc, bool closed, bool erased) {
  const int n = int(fc.erased.size());
  std::vector<std::vector<int>> runs;
  auto in = [&](int i) { return bool(fc.erased[size_t(i)]) == erased; };
  int start = 0;
  if (closed) {
    int all = 0;
    for (int i = 0; i < n; ++i) all += in(i);
    if (all == n) {
      runs.emplace_back();
      for (int i = 0; i < n; ++i) runs.back().push_back(i);
      return runs;
    }
    if (all == 0) return runs;
    while (in(start)) start = (start + 1) % n;  // begin just after a run ends
  }
  std::vector<int> cur;
  for (int k = 0; k < n; ++k) {
    const int i = (start + k) % n;
    if (in(i)) {
      cur.push_back(i);
    } else if (!cur.empty()) {
      runs.push_back(cur);
      cur.clear();
    }
  }
  if (!cur.empty()) runs.push_back(cur);
  return runs;
}

// Upper <-> lower contour partner of eye and mouth curves (shared corners), or -1.
int partner_of(const std::string& name) {
  static const char* pairs[][2] = {{"eye_left_upper", "eye_left_lower"},
                                   {"eye_right_upper", "eye_right_lower"},
                                   {"mouth_upper", "mouth_lower"}};
  for (auto& p : pairs)
    for (int k = 0; k < 2; ++k)
      if (name == p[k])
        for (int i = 0; i < geom::kCurveCount; ++i)
          if (std::string(geom::kCurveNames[i]) == p[1 - k]) return i;
  return -1;
}

struct Gap {
  int curve = -1;
  std::vector<int> run;       // erased vertex indices in curve order
  int n_cuts = 0;             // kept neighbours: 0, 1 (before or after) or 2
  Eigen::Vector2d a, b;       // cut points before run[0] / after run.back()
  bool has_a = false, has_b = false;
  bool corner = false;        // whole eye/mouth contour: the stroke's ends become the corners
};

std::vector<Gap> gaps_of(const SessionEngine& e, const SessionState& st) {
  const geom::CurveHandles& H = handles_of(e);
  std::vector<Gap> gaps;
  for (size_t c = 0; c < st.curves.size(); ++c) {
    const FollowUpCurve& fc = st.curves[c];
    const bool closed = H.curves[c].closed;
    const int n = int(fc.erased.size());
    for (const std::vector<int>& run : runs_of(fc, closed, true)) {
      Gap g;
      g.curve = int(c);
      g.run = run;
      if (int(run.size()) < n) {
        const int before = closed ? (run.front() + n - 1) % n : run.front() - 1;
        const int after = closed ? (run.back() + 1) % n : run.back() + 1;
        if (before >= 0) g.a = fc.points.row(before).transpose(), g.has_a = true;
        if (after < n) g.b = fc.points.row(after).transpose(), g.has_b = true;
      } else {
        const int p = partner_of(H.curves[c].name);
        if (p >= 0 && !st.curves[size_t(p)].erased.front() && !st.curves[size_t(p)].erased.back()) {
          const FollowUpCurve& pc = st.curves[size_t(p)];
          g.a = pc.points.row(0).transpose(), g.b = pc.points.row(pc.points.rows() - 1).transpose();
          g.has_a = g.has_b = g.corner = true;
        }
      }
      g.n_cuts = int(g.has_a) + int(g.has_b);
      gaps.push_back(g);
    }
  }
  return gaps;
}

// How well the stroke fits gap g (lower is better; infinity: it does not).
// Sets `reversed` when the stroke runs from b to a.
double gap_fit(const Session& s, const Gap& g, const SessionState& st, const Eigen::MatrixX2d& P, bool& reversed) {
  const Eigen::Vector2d p0 = P.row(0).transpose(), p1 = P.row(P.rows() - 1).transpose();
  const double inf = std::numeric_limits<double>::infinity();
  reversed = false;
  if (g.n_cuts == 2) {
    const double fwd = std::max((p0 - g.a).norm(), (p1 - g.b).norm());
    const double rev = std::max((p0 - g.b).norm(), (p1 - g.a).norm());
    reversed = rev < fwd;
    const double d = std::min(fwd, rev);
    return d <= s.snap_gap_px ? d : inf;
  }
  if (g.n_cuts == 1) {
    const Eigen::Vector2d c = g.has_a ? g.a : g.b;
    const double d0 = (p0 - c).norm(), d1 = (p1 - c).norm();
    // Cut before the run: the stroke should start there; after: end there.
    reversed = g.has_a ? d1 < d0 : d0 < d1;
    const double d = std::min(d0, d1);
    return d <= s.snap_gap_px ? d : inf;
  }
  // No kept neighbour: the stroke must lie along the erased curve.
  const FollowUpCurve& fc = st.curves[size_t(g.curve)];
  Eigen::MatrixX2d old(Eigen::Index(g.run.size()), 2);
  for (size_t k = 0; k < g.run.size(); ++k) old.row(Eigen::Index(k)) = fc.erased_from.row(g.run[k]);
  double sum = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) sum += poly_distance(old, P.row(i).transpose());
  const double mean = sum / double(P.rows());
  const Eigen::Vector2d o0 = old.row(0).transpose(), o1 = old.row(old.rows() - 1).transpose();
  reversed = (p0 - o1).norm() + (p1 - o0).norm() < (p0 - o0).norm() + (p1 - o1).norm();
  return mean <= s.fill_curve_px ? mean : inf;
}

// Point at arc-length fraction t of the polyline P (cum: cumulative lengths).
Eigen::Vector2d at_fraction(const Eigen::MatrixX2d& P, const std::vector<double>& cum, double t) {
  const double L = cum.back();
  if (L <= 0) return P.row(0).transpose();
  const double target = t * L;
  size_t i = size_t(std::upper_bound(cum.begin(), cum.end(), target) - cum.begin());
  if (i == 0) return P.row(0).transpose();
  if (i >= cum.size()) return P.row(P.rows() - 1).transpose();
  const double seg = cum[i] - cum[i - 1];
  const double w = seg > 0 ? (target - cum[i - 1]) / seg : 0;
  return ((1 - w) * P.row(Eigen::Index(i) - 1) + w * P.row(Eigen::Index(i))).transpose();
}

std::vector<double> cumulative(const Eigen::MatrixX2d& P) {
  std::vector<double> cum(size_t(P.rows()), 0.0);
  for (Eigen::Index i = 1; i < P.rows(); ++i) cum[size_t(i)] = cum[size_t(i) - 1] + (P.row(i) - P.row(i - 1)).norm();
  return cum;
}

// Resamples the stroke onto the gap's vertices: the path is [a,] stroke [, b]
// (ends joined to the cut points), and vertex k lands at the arc-length
// fraction it has along the template's projected curve over the same span.
void fill_gap(const SessionEngine& e, const Gap& g, Eigen::MatrixX2d P, bool reversed, SessionState& st) {
  const geom::CurveHandle& h = handles_of(e).curves[size_t(g.curve)];
  if (reversed) P = P.colwise().reverse().eval();
  const bool join_a = g.has_a && !g.corner, join_b = g.has_b && !g.corner;
  Eigen::MatrixX2d path(P.rows() + join_a + join_b, 2);
  Eigen::Index r = 0;
  if (join_a) path.row(r++) = g.a.transpose();
  path.middleRows(r, P.rows()) = P;
  r += P.rows();
  if (join_b) path.row(r++) = g.b.transpose();
  // The template's spacing over [cut a,] run [, cut b].
  const int n = int(h.vertices.size());
  std::vector<int> span;
  if (join_a) span.push_back(h.vertices[size_t((g.run.front() + n - 1) % n)]);
  for (int i : g.run) span.push_back(h.vertices[size_t(i)]);
  if (join_b) span.push_back(h.vertices[size_t((g.run.back() + 1) % n)]);
  const Eigen::MatrixX2d T = session_project(e.infer.model.V_template, span);
  const std::vector<double> tcum = cumulative(T), pcum = cumulative(path);
  FollowUpCurve& fc = st.curves[size_t(g.curve)];
  for (size_t k = 0; k < g.run.size(); ++k) {
    const size_t span_k = k + (join_a ? 1 : 0);
    const double t = tcum.back() > 0 ? tcum[span_k] / tcum.back() : double(span_k) / double(span.size() - 1);
    fc.points.row(g.run[k]) = at_fraction(path, pcum, t).transpose();
    fc.erased[size_t(g.run[k])] = 0;
  }
  if (g.corner) {  // the partner's corners follow the new stroke's ends
    FollowUpCurve& pc = st.curves[size_t(partner_of(h.name))];
    pc.points.row(0) = fc.points.row(g.run.front());
    pc.points.row(pc.points.rows() - 1) = fc.points.row(g.run.back());
  }
}

// The follow-up canvas: kept runs of the curves and the wrinkle lines, and
// the labelled runs the shape code reads.
void follow_image(const SessionEngine& e, const SessionState& st, geom::Image& img, geom::SketchLines& lines) {
  const geom::CurveHandles& H = handles_of(e);
  img = geom::sketch_canvas();
  lines.clear();
  for (size_t c = 0; c < st.curves.size(); ++c) {
    const FollowUpCurve& fc = st.curves[c];
    const bool closed = H.curves[c].closed;
    for (const std::vector<int>& run : runs_of(fc, closed, false)) {
      geom::SketchCurve sc;
      sc.kind = H.curves[c].kind;
      sc.handle = sc.kind == geom::CurveKind::wrinkle ? -1 : int(c);
      sc.closed = closed && run.size() == fc.erased.size();
      sc.points.resize(Eigen::Index(run.size()), 2);
      for (size_t k = 0; k < run.size(); ++k) sc.points.row(Eigen::Index(k)) = fc.points.row(run[k]);
      geom::rasterize_stroke(sc.points, sc.closed, img);
      if (sc.handle >= 0) lines.push_back(std::move(sc));
    }
  }
  for (const Stroke& w : st.wrinkles) geom::rasterize_stroke(w.points, false, img);
}

// Network on the segments + wrinkles image with the segments' shape code,
// then the Laplacian deformation putting the handles on the drawing.
bool follow_update(SessionEngine& e, SessionState& st, SessionTimings& tm, std::string& error) {
  Timer t;
  geom::Image img;
  geom::SketchLines lines;
  follow_image(e, st, img, lines);
  std::vector<float> x(size_t(geom::kSketchSize) * geom::kSketchSize);
  sketch_image_input(img, x.data());
  tm.rasterise = t.ms();
  std::lock_guard<std::mutex> lock(e.mutex);
  t.reset();
  FaceRegressor& net = e.infer.two_pass ? e.infer.full : e.infer.pixel;
  std::vector<float> shape_in;
  if (net.shape() && !face_shape_input(net, e.infer.shape, lines, shape_in, nullptr, error)) return false;
  tm.shape_fit = t.ms();
  t.reset();
  Eigen::VectorXf u, v;
  if (!face_regress(net, x.data(), net.shape() ? shape_in.data() : nullptr, u, v, error)) return false;
  tm.networks = t.ms();
  t.reset();
  const Eigen::MatrixXd Vn = face_model_vertices(e.infer.model, u, v);
  tm.bilinear = t.ms();
  t.reset();
  // Screen targets: drawn segments where present, the network's face in gaps.
  const geom::CurveHandles& H = handles_of(e);
  const std::vector<int>& hv = e.fit.handle_vertices;
  Eigen::MatrixXd xy(Eigen::Index(hv.size()), 2);
  std::vector<uint8_t> set(hv.size(), 0);
  for (Eigen::Index k = 0; k < xy.rows(); ++k) xy.row(k) = Vn.row(hv[size_t(k)]).leftCols(2);
  for (size_t c = 0; c < st.curves.size(); ++c)
    for (size_t i = 0; i < H.curves[c].vertices.size(); ++i) {
      if (st.curves[c].erased[i]) continue;
      const size_t k = size_t(std::lower_bound(hv.begin(), hv.end(), H.curves[c].vertices[i]) - hv.begin());
      if (set[k]) continue;  // shared corners: the first curve's point (partners agree after a fill)
      set[k] = 1;
      xy.row(Eigen::Index(k)) = geom::model_from_canvas(st.curves[c].points(Eigen::Index(i), 0),
                                                        st.curves[c].points(Eigen::Index(i), 1)).transpose();
    }
  Eigen::MatrixXd targets, U;
  if (!geom::follow_up_targets(Vn, hv, xy, Eigen::Matrix3d::Identity(), targets, error) ||
      !geom::laplacian_deform_solve(e.fit.deform, Vn, targets, 0, U, error))
    return false;
  tm.deform = t.ms();
  st.has_face = true;
  st.u = u, st.v = v, st.V = std::move(U);
  return true;
}

bool follow_draw(const Session& s, const Stroke& stroke, SessionState& st, SessionTimings& tm, std::string& error) {
  SessionEngine& e = *s.engine;
  Timer t;
  const std::vector<Gap> gaps = gaps_of(e, st);
  int best = -1;
  bool best_rev = false;
  double best_fit = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < gaps.size(); ++k) {
    bool rev = false;
    const double f = gap_fit(s, gaps[k], st, stroke.points, rev);
    if (f < best_fit) best_fit = f, best = int(k), best_rev = rev;
  }
  if (best >= 0) {
    fill_gap(e, gaps[size_t(best)], stroke.points, best_rev, st);
  } else {
    Stroke w = stroke;
    w.label = kLabelWrinkle;
    st.wrinkles.push_back(std::move(w));
  }
  const double snap_ms = t.ms();
  if (!follow_update(e, st, tm, error)) return false;
  tm.label_snap = snap_ms;
  return true;
}

bool follow_erase(const Session& s, const Eigen::MatrixX2d& path, double radius, SessionState& st, std::string& error) {
  const geom::CurveHandles& H = handles_of(*s.engine);
  // The nearest item under the eraser: a wrinkle (-1 - k) or a curve vertex.
  double best = std::numeric_limits<double>::infinity();
  int best_wrinkle = -1, best_curve = -1, best_vertex = -1;
  for (size_t k = 0; k < st.wrinkles.size(); ++k)
    for (Eigen::Index i = 0; i < st.wrinkles[k].points.rows(); ++i) {
      const double d = poly_distance(path, st.wrinkles[k].points.row(i).transpose());
      if (d <= radius && d < best) best = d, best_wrinkle = int(k), best_curve = -1;
    }
  for (size_t c = 0; c < st.curves.size(); ++c)
    for (Eigen::Index i = 0; i < st.curves[c].points.rows(); ++i) {
      if (st.curves[c].erased[size_t(i)]) continue;
      const double d = poly_distance(path, st.curves[c].points.row(i).transpose());
      if (d <= radius && d < best) best = d, best_curve = int(c), best_vertex = int(i), best_wrinkle = -1;
    }
  if (best_wrinkle >= 0) {
    st.wrinkles.erase(st.wrinkles.begin() + best_wrinkle);
    return true;
  }
  if (best_curve < 0) {
    error = "session_erase: nothing under the eraser";
    return false;
  }
  FollowUpCurve& fc = st.curves[size_t(best_curve)];
  const int n = int(fc.erased.size());
  if (H.curves[size_t(best_curve)].kind != geom::CurveKind::silhouette) {
    for (int i = 0; i < n; ++i) fc.erased_from.row(i) = fc.points.row(i), fc.erased[size_t(i)] = 1;
    return true;
  }
  // Silhouette: the connected run of vertices under the eraser around the nearest one.
  auto under = [&](int i) {
    return !fc.erased[size_t(i)] && poly_distance(path, fc.points.row(i).transpose()) <= radius;
  };
  const bool closed = H.curves[size_t(best_curve)].closed;
  std::vector<int> run{best_vertex};
  for (int i = best_vertex;;) {  // forwards
    const int j = closed ? (i + 1) % n : i + 1;
    if (j >= n || j == best_vertex || !under(j)) break;
    run.push_back(j), i = j;
  }
  for (int i = best_vertex;;) {  // backwards
    const int j = closed ? (i + n - 1) % n : i - 1;
    if (j < 0 || std::find(run.begin(), run.end(), j) != run.end() || !under(j)) break;
    run.push_back(j), i = j;
  }
  for (int i : run) fc.erased_from.row(i) = fc.points.row(i), fc.erased[size_t(i)] = 1;
  return true;
}

// ---- refinement -------------------------------------------------------------

// Canvas pixels to view centimetres (the canvas map, in any view).
Eigen::MatrixXd view_stroke(const Eigen::MatrixX2d& P) {
  Eigen::MatrixXd Q(P.rows(), 2);
  for (Eigen::Index i = 0; i < P.rows(); ++i) Q.row(i) = geom::model_from_canvas(P(i, 0), P(i, 1)).transpose();
  return Q;
}

void refine_load(Session& s, const SessionState& st) {
  RefineState& r = s.refine;
  r.V = st.V;
  r.F = s.engine->infer.model.F;
  if (r.V_ref.rows() == 0) r.V_ref = s.engine->infer.model.V_template;
  r.view = geom::ortho_view(st.yaw);
  r.handles = st.refine_handles;
  r.region = st.refine_region;
  r.history = EditHistory();  // the session keeps the one history
}

bool refine_apply(Session& s, Gesture g, const Stroke& stroke, SessionState& next, SessionTimings& tm,
                  std::string& error) {
  refine_load(s, next);
  Timer t;
  if (!gesture_apply(g, view_stroke(stroke.points), s.refine, error)) return false;
  tm.deform = t.ms();
  next.V = s.refine.V;
  next.refine_handles = s.refine.handles;
  next.refine_region = s.refine.region;
  return true;
}

bool need_engine(const Session& s, std::string& error) {
  if (!s.engine) {
    error = "session: not started (session_start)";
    return false;
  }
  return true;
}

bool in_canvas(const Eigen::MatrixX2d& P, std::string& error) {
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (P(i, 0) < -kCanvas || P(i, 0) > 2 * kCanvas || P(i, 1) < -kCanvas || P(i, 1) > 2 * kCanvas) {
      error = "session: point (" + std::to_string(P(i, 0)) + ", " + std::to_string(P(i, 1)) +
              ") is far outside the canvas";
      return false;
    }
  return true;
}

// The strokes a mode draws and erases whole: the sketch's in initial mode,
// the wrinkle lines in follow-up; none in refinement.
std::vector<Stroke>* own_strokes(SessionState& st) {
  return st.mode == SessionMode::initial ? &st.strokes : st.mode == SessionMode::follow_up ? &st.wrinkles : nullptr;
}

bool within_stroke_cap(const Session& s, size_t strokes, std::string& error) {
  if (strokes <= s.max_strokes) return true;
  error = "session_draw: the sketch holds at most " + std::to_string(s.max_strokes) +
          " strokes; erase some or start a new sketch (nothing changed)";
  return false;
}

// Applies a stroke to a copy of the state (what draw and preview share).
bool draw_on(const Session& s, const Stroke& stroke, SessionState& next, SessionTimings& tm, std::string& error) {
  if (!within_stroke_cap(s, next.strokes.size() + next.wrinkles.size() + 1, error)) return false;
  if (next.mode == SessionMode::initial) {
    Stroke st = stroke;
    st.label = kLabelNone;
    next.strokes.push_back(std::move(st));
    return initial_face(*s.engine, next, tm, error);
  }
  return follow_draw(s, stroke, next, tm, error);
}

}  // namespace

Eigen::MatrixX2d session_project(const Eigen::MatrixXd& V, const std::vector<int>& vertices) {
  Eigen::MatrixX2d P(Eigen::Index(vertices.size()), 2);
  for (size_t k = 0; k < vertices.size(); ++k)
    P.row(Eigen::Index(k)) = geom::canvas_from_model(V(vertices[k], 0), V(vertices[k], 1)).transpose();
  return P;
}

bool session_engine_load(const std::string& model_dir, const std::string& weights_dir, SessionEngine& e,
                         std::string& error) {
  if (!face_infer_load(model_dir, weights_dir + "/pixel_cnn.s2fw", weights_dir + "/pixel_shape_cnn.s2fw", e.infer,
                       error))
    return false;
  // The fit's factor doubles as the follow-up one: the handle set is all
  // curve vertices (gaps are held where the network puts them), the region
  // the whole mesh (region_cm 0).
  e.fit.params.region_cm = 0;
  // A user sees the face after each stroke: a mouth drawn as one line is
  // closed, both lips drawn open it (face_fit.h).
  e.fit.params.one_line_mouth = true;
  if (!face_fit_precompute(e.infer, e.fit, error)) return false;
  const std::string gpath = weights_dir + "/gesture_cnn.s2fw";
  e.has_gestures = file_exists(gpath) && gesture_classifier_load(gpath, e.gestures, error);
  return true;
}

void session_start(SessionEngine& e, Session& s) {
  s = Session();
  s.engine = &e;
  s.state.V = e.infer.model.V_template;
  recompute_normals(s);
}

bool session_draw(Session& s, const Stroke& stroke, std::string& error) {
  if (!need_engine(s, error) || !stroke_valid(stroke, 2, "session_draw", error) || !in_canvas(stroke.points, error))
    return false;
  Timer total;
  SessionTimings tm;
  SessionState next = s.state;
  SessionOp op;
  op.kind = SessionOpKind::stroke;
  op.stroke = stroke;
  if (next.mode == SessionMode::refine) {
    if (!s.engine->has_gestures) {
      error = "session_draw: no gesture classifier loaded (weights/gesture_cnn.s2fw)";
      return false;
    }
    GestureResult r;
    Timer t;
    {
      std::lock_guard<std::mutex> lock(s.engine->mutex);
      if (!gesture_classify_stroke(s.engine->gestures, stroke.points, r, error)) return false;
    }
    if (r.cls < 0) {
      // Say which of the two tests refused it: the kind's confidence, or the stroke's shape.
      const GestureClassifier& gc = s.engine->gestures;
      const double needed = r.clear ? gc.clear_kind_threshold : gc.kind_threshold;
      char b[240];
      if (r.confidence < needed)
        std::snprintf(b, sizeof b, "not a gesture: the classifier is unsure (most like %s, confidence %.2f, needs %.2f)",
                      gesture_name(Gesture(r.best)), r.confidence, needed);
      else
        std::snprintf(b, sizeof b,
                      "not a gesture: most like %s (confidence %.2f), but the stroke lacks that gesture's shape "
                      "(its loops, turns or closure)",
                      gesture_name(Gesture(r.best)), r.confidence);
      error = std::string("session_draw: ") + b + "; ignored, nothing changed";
      return false;
    }
    const Gesture g = Gesture(r.cls);
    const double classify_ms = t.ms();
    if (g == Gesture::left_arrow) return session_undo(s, error);
    if (g == Gesture::right_arrow) return session_redo(s, error);
    if (!session_gesture(s, g, stroke, error)) return false;
    s.timings.classify = classify_ms;
    return true;
  }
  if (!draw_on(s, stroke, next, tm, error)) return false;
  if (!commit(s, std::move(next), op, error)) return false;
  tm.normals = s.timings.normals;
  tm.total = total.ms();
  s.timings = tm;
  return true;
}

std::vector<SessionGap> session_gaps(const Session& s) {
  std::vector<SessionGap> out;
  if (!s.engine || s.state.mode != SessionMode::follow_up) return out;
  for (const Gap& g : gaps_of(*s.engine, s.state)) {
    SessionGap o;
    o.curve = g.curve, o.a = g.a, o.b = g.b, o.has_a = g.has_a, o.has_b = g.has_b;
    out.push_back(o);
  }
  return out;
}

bool session_preview(const Session& s, const Stroke& partial, SessionPreview& out, std::string& error) {
  if (!need_engine(s, error) || !stroke_valid(partial, 2, "session_preview", error) || !in_canvas(partial.points, error))
    return false;
  if (s.state.mode == SessionMode::refine) {
    error = "session_preview: refinement strokes act when finished (gestures)";
    return false;
  }
  Timer total;
  SessionState next = s.state;
  SessionTimings tm;
  if (!draw_on(s, partial, next, tm, error)) return false;
  tm.total = total.ms();
  out.V = std::move(next.V);
  out.timings = tm;
  return true;
}

bool session_erase(Session& s, const Eigen::MatrixX2d& path, double radius, std::string& error) {
  if (!need_engine(s, error)) return false;
  Stroke p;
  p.points = path;
  if (!stroke_valid(p, 1, "session_erase", error) || !in_canvas(path, error)) return false;
  if (!(radius > 0 && radius <= kCanvas)) {
    error = "session_erase: the radius must be in (0, 256] pixels";
    return false;
  }
  SessionOp op;
  op.kind = SessionOpKind::erase;
  op.stroke = p;
  op.radius = radius;
  SessionState next = s.state;
  SessionTimings tm;
  Timer total;
  if (next.mode == SessionMode::initial) {
    std::vector<Stroke> kept;
    bool cut = false;
    for (const Stroke& st : next.strokes) cut |= erase_from(st, path, radius, kept);
    if (!cut) {
      error = "session_erase: nothing under the eraser";
      return false;
    }
    // Cutting strokes in two can grow the sketch past its cap; removing never does.
    if (kept.size() > next.strokes.size() && kept.size() + next.wrinkles.size() > s.max_strokes) {
      error = "session_erase: this cut would leave more than " + std::to_string(s.max_strokes) +
              " strokes; erase whole strokes first (nothing changed)";
      return false;
    }
    next.strokes = std::move(kept);
    if (!initial_face(*s.engine, next, tm, error)) return false;
  } else if (next.mode == SessionMode::follow_up) {
    if (!follow_erase(s, path, radius, next, error)) return false;
  } else {
    error = "session_erase: nothing to erase in refinement (use undo)";
    return false;
  }
  if (!commit(s, std::move(next), op, error)) return false;
  tm.normals = s.timings.normals;
  tm.total = total.ms();
  s.timings = tm;
  return true;
}

bool session_erase_stroke(Session& s, int index, std::string& error) {
  if (!need_engine(s, error)) return false;
  SessionState next = s.state;
  std::vector<Stroke>* list = own_strokes(next);
  if (!list || index < 0 || index >= int(list->size())) {
    error = "session_erase_stroke: no stroke " + std::to_string(index) + " to erase in " +
            session_mode_name(next.mode) + " mode";
    return false;
  }
  list->erase(list->begin() + index);
  SessionTimings tm;
  Timer total;
  if (next.mode == SessionMode::initial && !initial_face(*s.engine, next, tm, error)) return false;
  SessionOp op;
  op.kind = SessionOpKind::erase_stroke;
  op.index = index;
  if (!commit(s, std::move(next), op, error)) return false;
  tm.normals = s.timings.normals;
  tm.total = total.ms();
  s.timings = tm;
  return true;
}

bool session_clear(Session& s, std::string& error) {
  if (!need_engine(s, error)) return false;
  SessionState next = s.state;
  std::vector<Stroke>* list = own_strokes(next);
  if (!list) {
    error = "session_clear: nothing to clear in refine mode (undo, or start from the template)";
    return false;
  }
  if (list->empty()) {
    error = std::string("session_clear: no ") + (next.mode == SessionMode::initial ? "strokes" : "wrinkle lines") +
            " to clear";
    return false;
  }
  list->clear();
  SessionTimings tm;
  Timer total;
  if (next.mode == SessionMode::initial && !initial_face(*s.engine, next, tm, error)) return false;
  SessionOp op;
  op.kind = SessionOpKind::clear;
  if (!commit(s, std::move(next), op, error)) return false;
  tm.normals = s.timings.normals;
  tm.total = total.ms();
  s.timings = tm;
  return true;
}

bool session_set_mode(Session& s, SessionMode mode, std::string& error) {
  if (!need_engine(s, error)) return false;
  if (mode == s.state.mode) {
    error = std::string("session_set_mode: already in ") + session_mode_name(mode) + " mode";
    return false;
  }
  SessionState next = s.state;
  next.mode = mode;
  if (mode == SessionMode::follow_up) follow_enter(*s.engine, next);
  SessionOp op;
  op.kind = SessionOpKind::mode;
  op.mode = mode;
  return commit(s, std::move(next), op, error);
}

bool session_set_view(Session& s, double yaw, std::string& error) {
  if (!need_engine(s, error)) return false;
  if (!std::isfinite(yaw) || yaw < -180 || yaw > 180) {
    error = "session_set_view: yaw must be in [-180, 180] degrees";
    return false;
  }
  if (yaw == s.state.yaw) {
    error = "session_set_view: the view is already at that yaw";
    return false;
  }
  SessionState next = s.state;
  next.yaw = yaw;
  SessionOp op;
  op.kind = SessionOpKind::view;
  op.yaw = yaw;
  return commit(s, std::move(next), op, error);
}

bool session_gesture(Session& s, Gesture g, const Stroke& stroke, std::string& error) {
  if (!need_engine(s, error)) return false;
  if (s.state.mode != SessionMode::refine) {
    error = "session_gesture: gestures apply in refine mode";
    return false;
  }
  if (int(g) < 0 || int(g) >= kGestureClasses) {
    error = "session_gesture: unknown gesture class";
    return false;
  }
  if (g == Gesture::left_arrow) return session_undo(s, error);
  if (g == Gesture::right_arrow) return session_redo(s, error);
  if (!stroke_valid(stroke, 1, "session_gesture", error) || !in_canvas(stroke.points, error)) return false;
  Timer total;
  SessionState next = s.state;
  SessionTimings tm;
  if (!refine_apply(s, g, stroke, next, tm, error)) return false;
  SessionOp op;
  op.kind = SessionOpKind::gesture;
  op.gesture = int(g);
  op.stroke = stroke;
  if (!commit(s, std::move(next), op, error)) return false;
  tm.normals = s.timings.normals;
  tm.total = total.ms();
  s.timings = tm;
  return true;
}

bool session_brush(Session& s, const Stroke& stroke, double radius, bool erase, std::string& error) {
  if (!need_engine(s, error)) return false;
  if (s.state.mode != SessionMode::refine) {
    error = "session_brush: the handle brush works in refine mode";
    return false;
  }
  if (!stroke_valid(stroke, 1, "session_brush", error) || !in_canvas(stroke.points, error)) return false;
  if (!(radius > 0 && radius <= kCanvas)) {
    error = "session_brush: the radius must be in (0, 256] pixels";
    return false;
  }
  SessionState next = s.state;
  std::vector<int> sel = next.refine_handles;
  if (!geom::handle_brush(next.V, s.engine->infer.model.F, geom::ortho_view(next.yaw), view_stroke(stroke.points),
                          radius / geom::kSketchPixelsPerCm, erase, sel, error))
    return false;
  if (sel == next.refine_handles) {
    error = "session_brush: the brush changed no selection";
    return false;
  }
  next.refine_handles = std::move(sel);
  SessionOp op;
  op.kind = SessionOpKind::brush;
  op.stroke = stroke;
  op.radius = radius;
  op.erase_selection = erase;
  return commit(s, std::move(next), op, error);
}

bool session_lasso(Session& s, const Stroke& stroke, std::string& error) {
  if (!need_engine(s, error)) return false;
  if (s.state.mode != SessionMode::refine) {
    error = "session_lasso: the lasso works in refine mode";
    return false;
  }
  if (!stroke_valid(stroke, 3, "session_lasso", error) || !in_canvas(stroke.points, error)) return false;
  SessionState next = s.state;
  SessionTimings tm;
  if (!refine_apply(s, Gesture::region, stroke, next, tm, error)) return false;
  SessionOp op;
  op.kind = SessionOpKind::lasso;
  op.stroke = stroke;
  return commit(s, std::move(next), op, error);
}

bool session_bulge(Session& s, int strength, std::string& error) {
  if (!need_engine(s, error)) return false;
  if (s.state.mode != SessionMode::refine) {
    error = "session_bulge: bulge and depress work in refine mode";
    return false;
  }
  if (strength == 0 || strength < -3 || strength > 3) {
    error = "session_bulge: strength must be 1..3 (bulge) or -1..-3 (depress)";
    return false;
  }
  const Gesture g = strength > 0 ? Gesture(int(Gesture::up_roll_1) + strength - 1)
                                 : Gesture(int(Gesture::down_roll_1) - strength - 1);
  Stroke dab;
  dab.points = Eigen::MatrixX2d::Constant(1, 2, kCanvas / 2);  // bulges ignore the stroke
  Timer total;
  SessionState next = s.state;
  SessionTimings tm;
  if (!refine_apply(s, g, dab, next, tm, error)) return false;
  SessionOp op;
  op.kind = SessionOpKind::bulge;
  op.strength = strength;
  if (!commit(s, std::move(next), op, error)) return false;
  tm.normals = s.timings.normals;
  tm.total = total.ms();
  s.timings = tm;
  return true;
}

bool session_undo(Session& s, std::string& error) {
  if (!need_engine(s, error)) return false;
  if (s.undo_stack.empty()) {
    error = "session_undo: nothing to undo";
    return false;
  }
  SessionOp op;
  op.kind = SessionOpKind::undo;
  if (!autosave_write(s, op, session_mesh_hash(s.undo_stack.back().V), error)) return false;
  s.redo_stack.push_back(std::move(s.state));
  s.state = std::move(s.undo_stack.back());
  s.undo_stack.pop_back();
  s.log.push_back(op);
  recompute_normals(s);
  return true;
}

bool session_redo(Session& s, std::string& error) {
  if (!need_engine(s, error)) return false;
  if (s.redo_stack.empty()) {
    error = "session_redo: nothing to redo";
    return false;
  }
  SessionOp op;
  op.kind = SessionOpKind::redo;
  if (!autosave_write(s, op, session_mesh_hash(s.redo_stack.back().V), error)) return false;
  s.undo_stack.push_back(std::move(s.state));
  s.state = std::move(s.redo_stack.back());
  s.redo_stack.pop_back();
  s.log.push_back(op);
  recompute_normals(s);
  return true;
}

bool session_apply(Session& s, const SessionOp& op, std::string& error) {
  switch (op.kind) {
    case SessionOpKind::stroke: return session_draw(s, op.stroke, error);
    case SessionOpKind::erase: return session_erase(s, op.stroke.points, op.radius, error);
    case SessionOpKind::erase_stroke: return session_erase_stroke(s, op.index, error);
    case SessionOpKind::mode: return session_set_mode(s, op.mode, error);
    case SessionOpKind::view: return session_set_view(s, op.yaw, error);
    case SessionOpKind::gesture: return session_gesture(s, Gesture(op.gesture), op.stroke, error);
    case SessionOpKind::brush: return session_brush(s, op.stroke, op.radius, op.erase_selection, error);
    case SessionOpKind::lasso: return session_lasso(s, op.stroke, error);
    case SessionOpKind::bulge: return session_bulge(s, op.strength, error);
    case SessionOpKind::undo: return session_undo(s, error);
    case SessionOpKind::redo: return session_redo(s, error);
    case SessionOpKind::clear: return session_clear(s, error);
  }
  error = "session_apply: unknown operation";
  return false;
}

Image session_drawing(const Session& s) {
  if (s.state.curves.empty() || !s.engine) return strokes_image(s.state.strokes);
  geom::Image img;
  geom::SketchLines lines;
  follow_image(*s.engine, s.state, img, lines);
  return img;
}

bool session_sketch_distance(const Session& s, double& px, std::string& error) {
  if (!need_engine(s, error)) return false;
  return face_sketch_distance(s.engine->infer.handles, s.state.V, session_drawing(s), px, error);
}

uint64_t session_mesh_hash(const Eigen::MatrixXd& V) {
  std::vector<float> f(size_t(V.size()));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (Eigen::Index j = 0; j < V.cols(); ++j) f[size_t(i * V.cols() + j)] = float(V(i, j));
  return hash64(f.data(), f.size() * sizeof(float));
}

namespace {

struct Bytes {
  Hash64State h;
  Bytes() { hash64_init(h); }
  template <class T>
  void pod(const T& x) { hash64_update(h, &x, sizeof x); }
  void doubles(const double* p, size_t n) { pod(n), hash64_update(h, p, n * sizeof(double)); }
  void mat(const Eigen::MatrixXd& M) { pod(M.rows()), pod(M.cols()), hash64_update(h, M.data(), size_t(M.size()) * 8); }
  void mat2(const Eigen::MatrixX2d& M) { pod(M.rows()), hash64_update(h, M.data(), size_t(M.size()) * 8); }
  void vecf(const Eigen::VectorXf& v) { pod(v.size()), hash64_update(h, v.data(), size_t(v.size()) * 4); }
  void ints(const std::vector<int>& v) { pod(v.size()), hash64_update(h, v.data(), v.size() * 4); }
  void stroke(const Stroke& s) {
    mat2(s.points), doubles(s.times.data(), s.times.size()), doubles(s.pressure.data(), s.pressure.size());
    pod(s.label);
  }
  void state(const SessionState& st) {
    pod(int(st.mode)), pod(st.yaw), pod(st.has_face);
    pod(st.strokes.size());
    for (const Stroke& s : st.strokes) stroke(s);
    vecf(st.u), vecf(st.v), mat(st.V);
    pod(st.curves.size());
    for (const FollowUpCurve& c : st.curves) {
      mat2(c.points), mat2(c.erased_from);
      pod(c.erased.size()), hash64_update(h, c.erased.data(), c.erased.size());
    }
    pod(st.wrinkles.size());
    for (const Stroke& s : st.wrinkles) stroke(s);
    ints(st.refine_handles), ints(st.refine_region);
  }
  void op(const SessionOp& o) {
    pod(int(o.kind)), stroke(o.stroke), pod(o.radius), pod(o.index), pod(int(o.mode)), pod(o.yaw), pod(o.gesture);
    pod(o.erase_selection), pod(o.strength);
  }
};

}  // namespace

uint64_t session_state_hash(const SessionState& st) {
  Bytes b;
  b.state(st);
  return hash64_final(b.h);
}

uint64_t session_fingerprint(const Session& s) {
  Bytes b;
  b.state(s.state);
  b.pod(s.undo_stack.size());
  for (const SessionState& st : s.undo_stack) b.state(st);
  b.pod(s.redo_stack.size());
  for (const SessionState& st : s.redo_stack) b.state(st);
  b.pod(s.log.size());
  for (const SessionOp& o : s.log) b.op(o);
  b.mat(s.N);
  return hash64_final(b.h);
}

}  // namespace s2f::engine
