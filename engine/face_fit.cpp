#include "engine/face_fit.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "base/timer.h"
#include "geom/deform/handle_targets.h"
#include "geom/face/linear_fit_lines.h"
#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/ink_distance.h"
#include "geom/sketch/render_sketch.h"
#include "geom/sketch/snap_to_ink.h"

namespace s2f::engine {

namespace {

constexpr double kOutlineCapPx = 20;  // an outline point farther from any ink counts this far

// The row of `vertex` among the fit's handle vertices, -1 if it is none of them.
long handle_row(const FaceFit& fit, int vertex) {
  return vertex >= 0 && size_t(vertex) < fit.handle_row_of.size() ? fit.handle_row_of[size_t(vertex)] : -1;
}

// An ink pixel (darker than 128) within one pixel of p.
bool near_ink(const geom::InkMask& m, const Eigen::Vector2d& p) {
  const int cx = int(std::lround(p.x())), cy = int(std::lround(p.y()));
  const int x0 = std::max(0, cx - 1), x1 = std::min(m.width - 1, cx + 1);
  for (int y = std::max(0, cy - 1); y <= std::min(m.height - 1, cy + 1); ++y)
    if (geom::ink_at_or_after(m, y, x0, x1, x0) >= 0) return true;
  return false;
}

// Up to nine values sorted by a fixed network of 25 compare-exchanges (min
// and max, no branches: the trend test's windows are this small), padded at
// both ends so that the values' middle stays at the middle.
double median_of_few(const std::vector<double>& v) {
  static constexpr int kNet[25][2] = {{0, 3}, {1, 7}, {2, 5}, {4, 8}, {0, 7}, {2, 4}, {3, 8}, {5, 6}, {0, 2},
                                      {1, 3}, {4, 5}, {7, 8}, {1, 4}, {3, 6}, {5, 7}, {0, 1}, {2, 4}, {3, 5},
                                      {6, 8}, {2, 3}, {4, 5}, {6, 7}, {1, 2}, {3, 4}, {5, 6}};
  const int n = int(v.size()), below = (9 - n) / 2;
  double a[9];
  for (int i = 0; i < 9; ++i)
    a[i] = i < below ? -HUGE_VAL : i < below + n ? v[size_t(i - below)] : HUGE_VAL;
  for (const auto& c : kNet) {
    const double lo = std::min(a[c[0]], a[c[1]]), hi = std::max(a[c[0]], a[c[1]]);
    a[c[0]] = lo, a[c[1]] = hi;
  }
  const double hi = a[below + n / 2];
  return n % 2 ? hi : 0.5 * (hi + a[below + n / 2 - 1]);
}

// The median (of an even count, the mean of the middle two); a v of more
// than nine values is reordered.
double median(std::vector<double>& v) {
  if (v.size() <= 9) return median_of_few(v);
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  const double hi = v[v.size() / 2];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + long(v.size() / 2)));
}

// One snapped curve: its points' displacement from the face's own projected
// curve (pixels) and which of them are trusted.
struct CurveFit {
  int handle = -1;
  bool closed = false;
  Eigen::MatrixX2d P, Q;       // snapped points, the face's projected curve
  Eigen::MatrixX2d d;          // P - Q where trusted, filled or 0 elsewhere
  std::vector<uint8_t> trust;  // 1: a target
};

// Local median displacement over trusted points within the window: a point
// far from it jumped onto another line.
void reject_off_trend(const FaceFitParams& p, CurveFit& c) {
  const int n = int(c.P.rows()), w = std::max(0, p.trend_window);
  std::vector<uint8_t> keep = c.trust;
  std::vector<double> dx, dy;
  for (int k = 0; k < n; ++k) {
    if (!c.trust[size_t(k)]) continue;
    dx.clear(), dy.clear();
    for (int o = -w; o <= w; ++o) {
      int j = k + o;
      if (c.closed) j = (j % n + n) % n;
      else if (j < 0 || j >= n) continue;
      if (c.trust[size_t(j)]) dx.push_back(c.d(j, 0)), dy.push_back(c.d(j, 1));
    }
    const Eigen::Vector2d m(median(dx), median(dy));
    if ((c.d.row(k).transpose() - m).norm() > p.outlier_px) keep[size_t(k)] = 0;
  }
  c.trust = std::move(keep);
}

// Trusted runs shorter than min_run are refused.
void reject_short_runs(const FaceFitParams& p, CurveFit& c) {
  const int n = int(c.P.rows());
  if (std::all_of(c.trust.begin(), c.trust.end(), [](uint8_t t) { return t; })) return;
  // A closed curve is walked from an untrusted point, so no run wraps apart.
  int start = 0;
  if (c.closed)
    while (c.trust[size_t(start)]) ++start;
  for (int i = 0; i < n;) {
    if (!c.trust[size_t((start + i) % n)]) {
      ++i;
      continue;
    }
    int len = 0;
    while (i + len < n && c.trust[size_t((start + i + len) % n)]) ++len;
    if (len < p.min_run)
      for (int j = 0; j < len; ++j) c.trust[size_t((start + i + j) % n)] = 0;
    i += len;
  }
}

// The trusted displacements less the best 2D rigid or similarity map of the
// face's curve points onto the snapped ones (Umeyama 1991, without
// reflection): the part of the drawing's offset that only moves the face.
void remove_pose(FitPose pose, std::vector<CurveFit>& curves) {
  if (pose == FitPose::follow) return;
  Eigen::Vector2d mq = Eigen::Vector2d::Zero(), mp = mq;
  int n = 0;
  for (const CurveFit& c : curves)
    for (Eigen::Index k = 0; k < c.P.rows(); ++k)
      if (c.trust[size_t(k)]) mq += c.Q.row(k).transpose(), mp += c.P.row(k).transpose(), ++n;
  if (n < 3) return;
  mq /= n, mp /= n;
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  double vq = 0;
  for (const CurveFit& c : curves)
    for (Eigen::Index k = 0; k < c.P.rows(); ++k)
      if (c.trust[size_t(k)]) {
        const Eigen::Vector2d q = c.Q.row(k).transpose() - mq, p = c.P.row(k).transpose() - mp;
        C += p * q.transpose(), vq += q.squaredNorm();
      }
  // 2D: the rotation angle maximising trace(R^T C) in closed form.
  const double a = std::atan2(C(1, 0) - C(0, 1), C(0, 0) + C(1, 1));
  Eigen::Matrix2d R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  const double scale = pose == FitPose::keep_similarity && vq > 0 ? (R.transpose() * C).trace() / vq : 1.0;
  for (CurveFit& c : curves)
    for (Eigen::Index k = 0; k < c.P.rows(); ++k)
      if (c.trust[size_t(k)]) {
        const Eigen::Vector2d q = c.Q.row(k).transpose();
        c.d.row(k) = (c.P.row(k).transpose() - (scale * R * (q - mq) + mp)).transpose();
      }
}

// Trusted displacements averaged over trusted neighbours within the window,
// then shortened by dead_px.
void smooth_trusted(const FaceFitParams& p, CurveFit& c) {
  const int n = int(c.P.rows()), w = std::max(0, p.smooth_window);
  Eigen::MatrixX2d s = c.d;
  for (int k = 0; k < n; ++k) {
    if (!c.trust[size_t(k)]) continue;
    Eigen::RowVector2d sum = Eigen::RowVector2d::Zero();
    int m = 0;
    for (int o = -w; o <= w; ++o) {
      int j = k + o;
      if (c.closed) j = (j % n + n) % n;
      else if (j < 0 || j >= n) continue;
      if (c.trust[size_t(j)]) sum += c.d.row(j), ++m;
    }
    const Eigen::RowVector2d a = sum / double(m);
    const double len = a.norm();
    s.row(k) = len > p.dead_px ? Eigen::RowVector2d(a * (1 - p.dead_px / len)) : Eigen::RowVector2d::Zero();
  }
  c.d = s;
}

// Untrusted points: linear between the trusted neighbours along the curve
// when both are near, else each neighbour's displacement fading over
// fade_points; no trusted neighbour: 0.
void fill_untrusted(const FaceFitParams& p, CurveFit& c) {
  const int n = int(c.P.rows()), g = std::max(1, p.fade_points);
  for (int k = 0; k < n; ++k) {
    if (c.trust[size_t(k)]) continue;
    int da = -1, db = -1;  // steps back / forward to the nearest trusted point
    for (int s = 1; s < n && da < 0; ++s) {
      const int j = k - s;
      if (!c.closed && j < 0) break;
      if (c.trust[size_t((j % n + n) % n)]) da = s;
    }
    for (int s = 1; s < n && db < 0; ++s) {
      const int j = k + s;
      if (!c.closed && j >= n) break;
      if (c.trust[size_t(j % n)]) db = s;
    }
    Eigen::RowVector2d a = Eigen::RowVector2d::Zero(), b = a;
    if (da > 0) a = c.d.row((k - da + n) % n);
    if (db > 0) b = c.d.row((k + db) % n);
    if (da > 0 && db > 0 && da + db <= 2 * g) {
      c.d.row(k) = (double(db) * a + double(da) * b) / double(da + db);
    } else {
      const double wa = da > 0 ? std::max(0.0, 1.0 - double(da) / g) : 0.0;
      const double wb = db > 0 ? std::max(0.0, 1.0 - double(db) / g) : 0.0;
      c.d.row(k) = wa * a + wb * b;
    }
  }
}

// y of the polyline Q at column x (its first segment spanning x); false
// when no segment spans it.
bool polyline_y_at(const Eigen::MatrixX2d& Q, double x, double& y) {
  for (Eigen::Index i = 0; i + 1 < Q.rows(); ++i) {
    const double x0 = Q(i, 0), x1 = Q(i + 1, 0);
    if ((x - x0) * (x - x1) > 0 || x0 == x1) continue;
    y = Q(i, 1) + (x - x0) / (x1 - x0) * (Q(i + 1, 1) - Q(i, 1));
    return true;
  }
  return false;
}

// The runs of ink in column x, rows y0..y1 (clipped to the canvas), and
// (when asked) the middle row of the first.
int column_runs(const geom::InkMask& m, int x, int y0, int y1, double* middle = nullptr) {
  if (x < 0 || x >= m.width) return 0;
  y0 = std::max(0, y0), y1 = std::min(m.height - 1, y1);
  int runs = 0;
  for (int y = y0; y <= y1;) {
    if (!m.ink(x, y)) {
      ++y;
      continue;
    }
    const int top = y;
    while (y <= y1 && m.ink(x, y)) ++y;
    if (!runs++ && middle) *middle = 0.5 * (top + y - 1);
  }
  return runs;
}

// Whether the ink connected to `seeds` (8-neighbours, within 20 px of them
// across and 30 along the rows) lies in one layer: at least `share` of its
// columns hold one run of it. A mouth drawn open is a loop, or two lines
// meeting at the corners, and holds two along most of its width.
bool one_layer(const geom::InkMask& m, const std::vector<Eigen::Vector2i>& seeds, double share) {
  if (seeds.empty()) return false;
  int x0 = m.width, x1 = -1, y0 = m.height, y1 = -1;
  for (const Eigen::Vector2i& s : seeds)
    x0 = std::min(x0, s.x()), x1 = std::max(x1, s.x()), y0 = std::min(y0, s.y()), y1 = std::max(y1, s.y());
  x0 = std::max(0, x0 - 20), x1 = std::min(m.width - 1, x1 + 20);
  y0 = std::max(0, y0 - 30), y1 = std::min(m.height - 1, y1 + 30);
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  if (w <= 0 || h <= 0) return false;
  std::vector<uint8_t> in(size_t(w) * size_t(h), 0);
  std::vector<Eigen::Vector2i> todo;
  auto visit = [&](int x, int y) {
    if (x < x0 || x > x1 || y < y0 || y > y1 || !m.ink(x, y)) return;
    uint8_t& v = in[size_t(y - y0) * size_t(w) + size_t(x - x0)];
    if (!v) v = 1, todo.emplace_back(x, y);
  };
  for (const Eigen::Vector2i& s : seeds) visit(s.x(), s.y());
  while (!todo.empty()) {
    const Eigen::Vector2i q = todo.back();
    todo.pop_back();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) visit(q.x() + dx, q.y() + dy);
  }
  int columns = 0, single = 0;
  for (int x = 0; x < w; ++x) {
    int runs = 0;
    for (int y = 0; y < h; ++y)
      if (in[size_t(y) * size_t(w) + size_t(x)] && (y == 0 || !in[size_t(y - 1) * size_t(w) + size_t(x)])) ++runs;
    columns += runs > 0, single += runs == 1;
  }
  return columns > 0 && single >= share * columns;
}

// A mouth drawn as one line is a closed mouth (the drawing convention
// training teaches, geom/sketch/drawing_conventions.h). When the face's
// inner lips lie apart, that line sits near one lip and the other finds no
// ink within the snap radius, so the snapping alone would keep the face's
// open mouth. Where the columns across both inner lips (and one_line_margin_px
// beyond) hold that one line, both lips' points take it as their target.
// A mouth drawn open (two lines across most columns) is left to the snapping.
void close_one_line_mouth(const FaceFitParams& p, const geom::CurveHandles& handles, const geom::InkMask& ink,
                          std::vector<CurveFit>& curves) {
  if (!p.one_line_mouth) return;
  const int hu = handles.find("mouth_upper"), hl = handles.find("mouth_lower");
  CurveFit *upper = nullptr, *lower = nullptr;
  for (CurveFit& c : curves) {
    if (c.handle == hu) upper = &c;
    if (c.handle == hl) lower = &c;
  }
  if (!upper || !lower) return;
  struct Column { CurveFit* c; Eigen::Index k; double middle; };
  std::vector<Column> one;
  int looked = 0, inked = 0;
  double widest = 0;
  for (CurveFit* c : {upper, lower}) {
    const CurveFit* other = c == upper ? lower : upper;
    for (Eigen::Index k = 1; k + 1 < c->Q.rows(); ++k) {  // the corners are both lips'
      const double x = c->Q(k, 0), y = c->Q(k, 1);
      double yo = 0, middle = 0;
      // A non-finite snap is the caller's "no target here".
      if (!c->P.row(k).allFinite() || !std::isfinite(x) || !polyline_y_at(other->Q, x, yo)) continue;
      ++looked;
      widest = std::max(widest, std::abs(y - yo));
      const int y0 = int(std::floor(std::min(y, yo) - p.one_line_margin_px));
      const int y1 = int(std::ceil(std::max(y, yo) + p.one_line_margin_px));
      const int col = int(std::lround(x));
      int runs = column_runs(ink, col, y0, y1, &middle);
      inked += runs > 0;
      // The other line of a mouth drawn open may lie beyond the face's
      // lips: any more ink within the face's opening of this line's middle
      // counts as that.
      const double reach = std::max(std::abs(y - yo), p.one_line_margin_px);
      if (runs == 1) runs = column_runs(ink, col, int(std::floor(middle - reach)), int(std::ceil(middle + reach)));
      if (runs == 1) one.push_back({c, k, middle});
    }
  }
  // Open, drawn as one line along at least half its width, and nearly
  // nowhere as two.
  if (widest < p.apart_px || 2 * inked < looked || double(one.size()) < p.one_line_share * inked) return;
  std::vector<Eigen::Vector2i> seeds;
  for (const Column& col : one) seeds.emplace_back(int(std::lround(col.c->Q(col.k, 0))), int(std::floor(col.middle)));
  if (!one_layer(ink, seeds, p.one_line_share)) return;
  for (const Column& col : one) {
    CurveFit& c = *col.c;
    c.P(col.k, 1) = col.middle, c.P(col.k, 0) = c.Q(col.k, 0);
    c.d.row(col.k) = c.P.row(col.k) - c.Q.row(col.k);
    c.trust[size_t(col.k)] = 1;
  }
}

}  // namespace

namespace {

// Each linear weight's prior spread: identity_sd for ICT's identity modes, expression_sd for its blendshapes.
Eigen::VectorXd prior_sd(const FaceFitParams& p, const geom::LinearFaceModel& m) {
  Eigen::VectorXd sd(m.k());
  for (int j = 0; j < m.k(); ++j) sd(j) = j < m.n_identity ? p.identity_sd : p.expression_sd;
  return sd;
}

// The placement columns: how each handle point moves per unit of shift,
// scale, roll, yaw and pitch about the canvas centre's model point (0, y0, 0),
// at the mean face; their spreads those of the augmentation's uniform view
// noise (half-range / sqrt 3).
void add_placement(FaceFit& fit) {
  geom::LinearFaceModel& h = fit.handle_linear;
  const int k = h.k();
  const long rows = h.n();
  h.basis.conservativeResize(rows, k + kPlacementWeights);
  h.basis.rightCols(kPlacementWeights).setZero();
  for (long i = 0; i < rows / 3; ++i) {
    const double x = h.mean(3 * i), y = h.mean(3 * i + 1) - geom::kSketchModelY0, z = h.mean(3 * i + 2);
    const long rx = 3 * i, ry = rx + 1;
    h.basis(rx, k) = 1, h.basis(ry, k + 1) = 1;                   // shift
    h.basis(rx, k + 2) = float(x), h.basis(ry, k + 2) = float(y);  // scale
    h.basis(rx, k + 3) = float(-y), h.basis(ry, k + 3) = float(x); // roll
    h.basis(rx, k + 4) = float(z);                                 // yaw turns depth into x
    h.basis(ry, k + 5) = float(-z);                                // pitch into y
  }
  const geom::AugmentParams a;
  const double deg = 3.14159265358979323846 / 180, r3 = std::sqrt(3.0);
  fit.placement_sd.resize(kPlacementWeights);
  fit.placement_sd << a.shift_pixels / geom::kSketchPixelsPerCm / r3, a.shift_pixels / geom::kSketchPixelsPerCm / r3,
      a.scale / r3, a.roll_degrees * deg / r3, a.yaw_degrees * deg / r3, a.pitch_degrees * deg / r3;
}

// fit.handle_vertices' rows of the linear model (and the placement columns
// after them, with params.placement).
bool reading_rows(const geom::LinearFaceModel& lin, FaceFit& fit, std::string& error) {
  const long nh = long(fit.handle_vertices.size());
  fit.handle_row_of.assign(size_t(lin.n() / 3), -1);
  fit.handle_linear.n_identity = lin.n_identity;
  fit.handle_linear.mean.resize(3 * nh);
  fit.handle_linear.basis.resize(3 * nh, lin.k());
  for (long k = 0; k < nh; ++k)
    for (int c = 0; c < 3; ++c) {
      const long row = 3L * fit.handle_vertices[size_t(k)] + c;
      if (row < 0 || row >= lin.n()) return error = "face_fit_precompute: a handle vertex outside the linear model", false;
      fit.handle_row_of[size_t(fit.handle_vertices[size_t(k)])] = int(k);
      fit.handle_linear.mean(3 * k + c) = lin.mean(row);
      fit.handle_linear.basis.row(3 * k + c) = lin.basis.row(row);
    }
  fit.placement_sd.resize(0);
  if (fit.params.placement) add_placement(fit);
  return true;
}

// The jaw reading: fi's handles with the outline handle's vertices the jaw
// contour (open, ear to ear through the chin).
bool jaw_reading(const FaceInfer& fi, const FaceFit& main, FaceFit& jaw, std::string& error) {
  jaw.params = main.params;
  jaw.handles = fi.handles;
  const int outline = jaw.handles.find("silhouette");
  if (outline < 0) return error = "face_fit_precompute: the handles have no silhouette", false;
  geom::CurveHandle& c = jaw.handles.curves[size_t(outline)];
  c.vertices = fi.model.jaw;
  c.closed = false;
  jaw.handle_vertices = geom::curve_handle_vertices(jaw.handles);
  return reading_rows(fi.model.linear, jaw, error);
}

}  // namespace

bool face_fit_precompute(const FaceInfer& fi, FaceFit& fit, std::string& error) {
  fit.handles = fi.handles;
  fit.handle_vertices = fi.handle_vertices;
  const geom::LinearFaceModel& lin = fi.model.linear;
  if (!reading_rows(lin, fit, error)) return false;
  fit.jaw.reset();
  if (fit.params.jaw_reading && fi.model.jaw.size() >= 3) {
    auto jaw = std::make_shared<FaceFit>();
    if (!jaw_reading(fi, fit, *jaw, error)) return false;
    fit.jaw = jaw;
  }
  if (fit.params.network_kappa > 0) {
    if (lin.n() != fi.model.factor.n()) return error = "face_fit_precompute: the linear and bilinear models differ in size", false;
    const Eigen::MatrixXd Bt = lin.basis.transpose().cast<double>();
    Eigen::MatrixXd normal = Bt * lin.basis.cast<double>();
    normal.diagonal() += prior_sd(fit.params, lin).array().square().inverse().matrix();
    fit.project_factor.compute(normal);
    fit.project_basis = Bt * fi.model.factor.basis.cast<double>();
    fit.project_mean = Bt * lin.mean.cast<double>();
  }
  const Eigen::MatrixXd& T = fi.model.V_template;
  std::vector<int> region;  // empty: the whole mesh
  if (fit.params.region_cm > 0) {
    const double r2 = fit.params.region_cm * fit.params.region_cm;
    for (Eigen::Index v = 0; v < T.rows(); ++v)
      for (int h : fit.handle_vertices)
        if ((T.row(v) - T.row(h)).squaredNorm() <= r2) {
          region.push_back(int(v));
          break;
        }
  }
  if (!geom::laplacian_deform_precompute(T, fi.model.F, fit.handle_vertices, region, fit.deform, error)) {
    error = "face_fit_precompute: " + error;
    return false;
  }
  return true;
}

namespace {

// The sketch and the face a fit can read.
bool sketch_ok(const geom::Image& sketch, std::string& error) {
  if (sketch.width != geom::kSketchSize || sketch.height != geom::kSketchSize || sketch.channels != 1)
    return error = "face_fit: the sketch must be " + std::to_string(geom::kSketchSize) + " square grey", false;
  return true;
}

bool fit_inputs_ok(const FaceFit& fit, const geom::CurveHandles& handles, const geom::Image& sketch,
                   const Eigen::MatrixXd& V, std::string& error) {
  if (!sketch_ok(sketch, error)) return false;
  if (V.rows() != fit.deform.n_vertices || V.cols() != 3 || handles.n_vertices != fit.deform.n_vertices)
    return error = "face_fit: the face and the fit's template differ in size", false;
  if (!V.allFinite()) return error = "face_fit: the face has non-finite vertices", false;
  return true;
}

// face_fit_targets on checked inputs under the tests and target settings of
// p, with the face's own projected curves given (`own`: sketch_handle_lines
// of V), which face_fit_model has already made to snap.
bool targets_from(const FaceFit& fit, const FaceFitParams& p, const geom::CurveHandles& handles,
                  const geom::InkMask& ink, const geom::SketchLines& snapped, const geom::SketchLines& own,
                  const Eigen::MatrixXd& V, FaceFitTargets& out, FaceFitReport& report, std::string& error) {
  report = FaceFitReport();
  out = FaceFitTargets();
  std::vector<int> own_of(handles.curves.size(), -1);
  for (size_t i = 0; i < own.size(); ++i) own_of[size_t(own[i].handle)] = int(i);

  std::vector<CurveFit> curves;
  for (const geom::SketchCurve& s : snapped) {
    if (s.handle < 0 || size_t(s.handle) >= handles.curves.size() || own_of[size_t(s.handle)] < 0)
      return error = "face_fit: a snapped curve names no silhouette or feature handle", false;
    const geom::SketchCurve& o = own[size_t(own_of[size_t(s.handle)])];
    if (s.points.rows() != o.points.rows())
      return error = "face_fit: snapped curve '" + handles.curves[size_t(s.handle)].name + "' has " +
                     std::to_string(s.points.rows()) + " points, its handle " + std::to_string(o.points.rows()),
             false;
    CurveFit c;
    c.handle = s.handle, c.closed = o.closed, c.P = s.points, c.Q = o.points;
    c.d = c.P - c.Q;
    c.trust.assign(size_t(c.P.rows()), 0);
    for (Eigen::Index k = 0; k < c.P.rows(); ++k) {
      const Eigen::Vector2d pk = c.P.row(k).transpose();
      const bool ok = pk.allFinite() && c.d.row(k).norm() <= p.max_move_px && near_ink(ink, pk);
      c.trust[size_t(k)] = ok;
      if (!ok) c.d.row(k).setZero();
      report.points++, report.on_ink += ok;
    }
    curves.push_back(std::move(c));
  }
  for (CurveFit& c : curves) reject_off_trend(p, c);
  // Two distinct handle points snapped onto the same spot although the face
  // had them apart: which line belongs to which is ambiguous, trust neither.
  {
    struct Pt { double x, y, qx, qy; int curve, k, vertex; };
    std::vector<Pt> pts;
    for (size_t ci = 0; ci < curves.size(); ++ci) {
      const CurveFit& c = curves[ci];
      const std::vector<int>& vs = handles.curves[size_t(c.handle)].vertices;
      for (int k = 0; k < int(c.P.rows()); ++k)
        if (c.trust[size_t(k)]) pts.push_back({c.P(k, 0), c.P(k, 1), c.Q(k, 0), c.Q(k, 1), int(ci), k, vs[size_t(k)]});
    }
    std::sort(pts.begin(), pts.end(), [](const Pt& a, const Pt& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    std::vector<uint8_t> bad(pts.size(), 0);
    for (size_t i = 0; i < pts.size(); ++i)
      for (size_t j = i + 1; j < pts.size() && pts[j].x - pts[i].x <= p.collide_px; ++j) {
        if (pts[i].vertex == pts[j].vertex) continue;
        // Squared distances: hypot's care for overflow costs more than the whole test.
        const double px = pts[i].x - pts[j].x, py = pts[i].y - pts[j].y;
        if (px * px + py * py > p.collide_px * p.collide_px) continue;
        const double qx = pts[i].qx - pts[j].qx, qy = pts[i].qy - pts[j].qy;
        if (qx * qx + qy * qy >= p.apart_px * p.apart_px) bad[i] = bad[j] = 1;
      }
    for (size_t i = 0; i < pts.size(); ++i)
      if (bad[i]) curves[size_t(pts[i].curve)].trust[size_t(pts[i].k)] = 0;
  }
  close_one_line_mouth(p, handles, ink, curves);
  for (CurveFit& c : curves) reject_short_runs(p, c);
  remove_pose(p.pose, curves);
  for (CurveFit& c : curves) {
    for (Eigen::Index k = 0; k < c.P.rows(); ++k)
      if (c.trust[size_t(k)]) {
        const double m = c.d.row(k).norm();
        report.trusted++, report.mean_move_px += m, report.max_move_px = std::max(report.max_move_px, m);
      } else {
        c.d.row(k).setZero();
      }
    smooth_trusted(p, c);
    fill_untrusted(p, c);
  }
  if (report.trusted) report.mean_move_px /= report.trusted;
  if (!report.trusted) return true;

  // Per handle vertex: the mean displacement over its curves, trusted ones
  // first (corners are shared by two curves).
  const std::vector<int>& hv = fit.handle_vertices;
  Eigen::MatrixX2d sum_t = Eigen::MatrixX2d::Zero(Eigen::Index(hv.size()), 2), sum_f = sum_t;
  std::vector<int> n_t(hv.size(), 0), n_f(hv.size(), 0);
  for (const CurveFit& c : curves) {
    const std::vector<int>& vs = handles.curves[size_t(c.handle)].vertices;
    for (Eigen::Index k = 0; k < c.P.rows(); ++k) {
      const long row = handle_row(fit, vs[size_t(k)]);
      if (row < 0) return error = "face_fit: a handle vertex outside the fit's handles", false;
      const size_t h = size_t(row);
      if (c.trust[size_t(k)]) sum_t.row(Eigen::Index(h)) += c.d.row(k), n_t[h]++;
      else sum_f.row(Eigen::Index(h)) += c.d.row(k), n_f[h]++;
    }
  }
  out.xy.resize(Eigen::Index(hv.size()), 2);
  out.trusted.assign(hv.size(), 0);
  for (size_t h = 0; h < hv.size(); ++h) {
    Eigen::RowVector2d d = Eigen::RowVector2d::Zero();
    if (n_t[h]) d = sum_t.row(Eigen::Index(h)) / n_t[h];
    else if (n_f[h]) d = sum_f.row(Eigen::Index(h)) / n_f[h];
    out.trusted[h] = n_t[h] > 0;
    report.vertices_moved += d.squaredNorm() > 0;
    // Canvas pixels to model centimetres: rows grow downwards, y upwards.
    out.xy(Eigen::Index(h), 0) = V(hv[h], 0) + d(0) / geom::kSketchPixelsPerCm;
    out.xy(Eigen::Index(h), 1) = V(hv[h], 1) - d(1) / geom::kSketchPixelsPerCm;
  }
  return true;
}

}  // namespace

bool face_fit_targets(const FaceFit& fit, const geom::CurveHandles& handles, const geom::Image& sketch,
                      const geom::SketchLines& snapped, const Eigen::MatrixXd& V, FaceFitTargets& out,
                      FaceFitReport& report, std::string& error) {
  report = FaceFitReport();
  out = FaceFitTargets();
  if (!fit_inputs_ok(fit, handles, sketch, V, error)) return false;
  // The face's own projected handles, smoothed as the snapped ones were.
  geom::SketchLines own;
  if (!geom::sketch_handle_lines(handles, V, own, error)) return error = "face_fit: " + error, false;
  return targets_from(fit, fit.params, handles, geom::ink_mask(sketch), snapped, own, V, out, report, error);
}

bool face_fit(const FaceFit& fit, const geom::CurveHandles& handles, const geom::Image& sketch,
              const geom::SketchLines& snapped, const Eigen::MatrixXd& V, Eigen::MatrixXd& U, FaceFitReport& report,
              std::string& error) {
  const Timer timer;
  FaceFitTargets t;
  if (!face_fit_targets(fit, handles, sketch, snapped, V, t, report, error)) return false;
  if (!report.trusted) {
    U = V;
    report.ms = timer.ms();
    return true;
  }
  Eigen::MatrixXd targets;
  if (!geom::follow_up_targets(V, fit.handle_vertices, t.xy, Eigen::Matrix3d::Identity(), targets, error) ||
      !geom::laplacian_deform_solve(fit.deform, V, targets, 0, U, error))
    return error = "face_fit: " + error, false;
  report.ms = timer.ms();
  return true;
}

namespace {

// The linear face of w plus `residual` (3 per handle vertex) at the handle
// vertices only (the other rows: V's), which is all the snapping and the
// trust tests read.
void linear_handle_face(const FaceFit& fit, const Eigen::VectorXd& w, const Eigen::VectorXf& residual, Eigen::MatrixXd& V) {
  const Eigen::VectorXf x = fit.handle_linear.mean + fit.handle_linear.basis * w.cast<float>() + residual;
  for (size_t k = 0; k < fit.handle_vertices.size(); ++k)
    for (int c = 0; c < 3; ++c) V(fit.handle_vertices[k], c) = double(x(Eigen::Index(3 * k + c)));
}

// One constraint per trusted point of every curve: its target across the
// face's own curve there (the normal of V's projected curve at the vertex),
// on the vertex's row in fit.handle_linear.
std::vector<geom::LineConstraint> line_constraints(const FaceInfer& fi, const FaceFit& fit, const FaceFitTargets& t,
                                                   const Eigen::MatrixXd& V, const Eigen::VectorXf& residual,
                                                   double weight, double outline_weight) {
  std::vector<geom::LineConstraint> out;
  const int outline = fit.handles.find("silhouette");
  for (size_t ci = 0; ci < fit.handles.curves.size(); ++ci) {
    const geom::CurveHandle& c = fit.handles.curves[ci];
    const double curve_weight = int(ci) == outline ? weight * outline_weight : weight;
    const int n = int(c.vertices.size());
    for (int k = 0; k < n; ++k) {
      const long h = handle_row(fit, c.vertices[size_t(k)]);
      if (h < 0 || !t.trusted[size_t(h)]) continue;
      const Eigen::Vector2d normal = geom::curve_handle_normal(c, V, k);
      if (normal.isZero()) continue;
      geom::LineConstraint lc;
      lc.vertex = int(h);
      lc.normal = normal;
      // The residual is part of the face, not of the fit: its share of the target comes off.
      lc.offset = lc.normal.dot(t.xy.row(h).transpose()) -
                  (lc.normal.x() * residual(3 * h) + lc.normal.y() * residual(3 * h + 1));
      lc.weight = curve_weight;
      out.push_back(lc);
    }
  }
  return out;
}

}  // namespace

Eigen::VectorXd face_fit_network_weights(const FaceInfer& fi, const FaceFit& fit, const Eigen::VectorXf& u,
                                         const Eigen::VectorXf& v) {
  const Eigen::VectorXd z = geom::bilinear_factor_code(fi.model.factor, u, v).cast<double>();
  return fit.project_factor.solve(fit.project_basis * z - fit.project_mean);
}

namespace {

bool is_ear(const geom::CurveHandle& c) { return c.name == "ear_left" || c.name == "ear_right"; }

// The drawing's placement read with the face held at H (prealign_*): the six
// placement weights (fit.handle_linear's last columns) fitted to every
// prealign_stride-th handle point snapped within prealign_radius_px, point to
// line, each weighted down by its distance (Cauchy, prealign_cauchy_px), the
// outline's by prealign_outline_weight and the ears' by prealign_ear_weight,
// under the placement prior.
// H's handle vertices are moved by the placement read, which is returned.
Eigen::VectorXd read_placement(const FaceFit& fit, const FaceFitParams& p, const geom::InkMask& ink,
                               Eigen::MatrixXd& H) {
  using Vec = Eigen::Matrix<double, kPlacementWeights, 1>;
  using Mat = Eigen::Matrix<double, kPlacementWeights, kPlacementWeights>;
  const int k0 = fit.handle_linear.k() - kPlacementWeights;
  const Vec precision = fit.placement_sd.array().square().inverse();
  const std::vector<int>& hv = fit.handle_vertices;
  auto column = [&](long h, int axis) -> Vec {  // the placement columns' x or y row of handle vertex h
    return fit.handle_linear.basis.row(3 * h + axis).segment(k0, kPlacementWeights).cast<double>().transpose();
  };
  Eigen::MatrixX2d held(Eigen::Index(hv.size()), 2);  // H's handle rows, x and y, as given
  for (size_t i = 0; i < hv.size(); ++i) held.row(Eigen::Index(i)) = H.row(hv[i]).head<2>();
  const double ppc = geom::kSketchPixelsPerCm, c2 = std::pow(p.prealign_cauchy_px / ppc, 2);
  const int stride = std::max(1, p.prealign_stride), outline = fit.handles.find("silhouette");
  Vec place = Vec::Zero();
  Eigen::MatrixX2d P(1, 2);  // the point being snapped, one allocation for all
  for (int round = 0; round < p.prealign_rounds; ++round) {
    geom::SketchLines own;
    std::string error;
    if (!geom::sketch_handle_lines(fit.handles, H, own, error)) break;
    Mat N = precision.asDiagonal();
    Vec rhs = -precision.cwiseProduct(place);
    int used = 0;
    for (const geom::SketchCurve& o : own) {
      const geom::CurveHandle& c = fit.handles.curves[size_t(o.handle)];
      const double curve_weight = o.handle == outline ? p.prealign_outline_weight
                                  : is_ear(c)           ? p.prealign_ear_weight
                                                        : 1.0;
      if (!(curve_weight > 0)) continue;
      for (int k = 0; k < int(o.points.rows()); k += stride) {
        P = o.points.row(k);
        if (geom::snap_to_ink(ink, p.prealign_radius_px, P) == 0) continue;  // no ink near
        const Eigen::Vector2d d_px = (P.row(0) - o.points.row(k)).transpose();
        const long h = handle_row(fit, c.vertices[size_t(k)]);
        if (d_px.norm() > p.prealign_radius_px || h < 0) continue;
        const Eigen::Vector2d n = geom::curve_handle_normal(c, H, k);
        if (n.isZero()) continue;
        const double e = (n.x() * d_px.x() - n.y() * d_px.y()) / ppc;  // cm across the line (rows grow downwards)
        const Vec J = n.x() * column(h, 0) + n.y() * column(h, 1);
        const double w = curve_weight / (1 + e * e / c2);
        N.selfadjointView<Eigen::Lower>().rankUpdate(J, w);
        rhs += (w * e) * J;
        ++used;
      }
    }
    if (used < p.model_min_points) break;
    place += N.selfadjointView<Eigen::Lower>().ldlt().solve(rhs);
    for (size_t i = 0; i < hv.size(); ++i)
      for (int a = 0; a < 2; ++a) H(hv[i], a) = held(Eigen::Index(i), a) + column(long(i), a).dot(place);
  }
  return place;
}

// What a model fit found: its weights (empty: no round ran), and the face
// of its last round at the reading's handle vertices (V elsewhere), which is
// all a reading's outline test reads.
struct ModelFit {
  Eigen::VectorXd w;
  Eigen::MatrixXd H;
  bool keep = false;  // the networks' residual kept
};

// The whole face of a model fit of V: the linear face of w, or (keep) V
// moved by the fit, B (w - centre) added.
void model_face(const FaceInfer& fi, const Eigen::MatrixXd& V, const Eigen::VectorXd& centre, const ModelFit& f,
                Eigen::MatrixXd& U) {
  const long k = fi.model.linear.k();
  if (!f.w.size()) U = V;
  else if (f.keep) U = V + geom::linear_face_half_offsets(fi.model.linear_half, f.w.head(k) - centre);
  else U = geom::linear_face_half_vertices(fi.model.linear_half, f.w.head(k));
}

// face_fit_model of the reading `fit` (its handles and rows) under params p,
// but for its whole face (model_face).
bool model_fit(const FaceInfer& fi, const FaceFit& fit, const FaceFitParams& p, const geom::Image& sketch,
               const geom::InkMask& ink, const Eigen::MatrixXd& V, const Eigen::VectorXd& centre, ModelFit& out,
               FaceFitReport& report, std::string& error) {
  out = ModelFit();
  const geom::LinearFaceModel& m = fi.model.linear;
  if (m.n() != 3 * V.rows() || V.cols() != 3) return error = "face_fit_model: the face and the linear model differ in size", false;
  if (!V.allFinite()) return error = "face_fit_model: the face has non-finite vertices", false;
  if (p.model_rounds > 0) {
    if (!sketch_ok(sketch, error)) return false;
    if (fit.handles.n_vertices != V.rows()) return error = "face_fit: the face and the fit's handles differ in size", false;
  }
  report = FaceFitReport();
  Eigen::VectorXd sd = prior_sd(p, m);
  if (!(sd.array() > 0).all()) return error = "face_fit_model: the prior spreads must be positive", false;
  if (centre.size() && (centre.size() != m.k() || !centre.allFinite()))
    return error = "face_fit_model: the prior's centre does not fit the linear model", false;
  if (centre.size()) sd *= p.network_kappa > 0 ? p.network_kappa : 1.0;
  const double weight = std::pow(geom::kSketchPixelsPerCm / p.model_sigma_px, 2);  // per cm^2
  Eigen::MatrixXd H = V;  // the round's face at the handle vertices (the rest: V)
  // The placement weights (if any) follow the face's, centred on none.
  const long extra = fit.placement_sd.size();
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(m.k() + extra);
  if (centre.size()) mean.head(m.k()) = centre;
  sd.conservativeResize(m.k() + extra);
  sd.tail(extra) = fit.placement_sd;
  if (fit.handle_linear.k() != m.k() + extra) return error = "face_fit_model: the fit was not precomputed for this model", false;
  // What of V the linear space does not hold, kept (keep_residual, with a centre).
  const bool keep = centre.size() && p.keep_residual;
  Eigen::VectorXf residual = Eigen::VectorXf::Zero(fit.handle_linear.n());
  if (keep) {
    const Eigen::VectorXf at_centre =
        fit.handle_linear.mean + fit.handle_linear.basis.leftCols(m.k()) * centre.cast<float>();
    for (size_t k = 0; k < fit.handle_vertices.size(); ++k)
      for (int c = 0; c < 3; ++c)
        residual(Eigen::Index(3 * k + c)) = float(V(fit.handle_vertices[k], c)) - at_centre(Eigen::Index(3 * k + c));
  }
  FaceFitParams targets = p;  // the model fit's own targets and trust tests
  targets.smooth_window = p.model_smooth_window, targets.dead_px = p.model_dead_px;
  targets.outlier_px = p.model_outlier_px, targets.min_run = p.model_min_run;
  // The first round's curves moved onto a drawing off the canvas convention;
  // the placement weights' prior stays centred on none (centred on what was
  // read, the face absorbed less of a drawing in place: 3.30 against 3.13
  // ICT mm on the own clean sketches).
  Eigen::VectorXd placed;
  if (p.prealign_radius_px > 0 && extra == kPlacementWeights && p.model_rounds > 0)
    placed = read_placement(fit, p, ink, H);
  Eigen::VectorXd w;
  for (int round = 0; round < p.model_rounds; ++round) {
    geom::SketchLines own;
    if (!geom::sketch_handle_lines(fit.handles, H, own, error)) return error = "face_fit_model: " + error, false;
    geom::SketchLines lines = own;
    for (geom::SketchCurve& c : lines) geom::snap_to_ink(ink, fi.snap_radius_px, c.points);
    FaceFitTargets t;
    FaceFitReport r;
    if (!targets_from(fit, targets, fit.handles, ink, lines, own, H, t, r, error)) return false;
    if (r.trusted < p.model_min_points) break;
    w = geom::linear_fit_lines(fit.handle_linear, line_constraints(fi, fit, t, H, residual, weight, p.model_outline_weight), mean, sd);
    linear_handle_face(fit, w, residual, H);
    report = r;
    report.model_rounds = round + 1;
  }
  report.prealign = placed;
  out.w = std::move(w);
  out.H = std::move(H);
  out.keep = keep;
  return true;
}

// Mean distance to the ink (capped, px) along the whole projected outline of
// U under `handles`. Measured on the project's own sketches, the whole
// outline tells the readings apart and its stretch below the jaw's ends
// does not: the silhouette reading pulls its lower part onto a drawn jaw,
// and a drawn jaw outline leaves the top of the head without ink.
double outline_ink_px(const geom::CurveHandles& handles, const geom::InkMask& sketch, const Eigen::MatrixXd& U) {
  geom::SketchLines lines;
  std::string error;
  const int outline = handles.find("silhouette");
  if (outline < 0 || !geom::sketch_handle_lines(handles, U, lines, error)) return -1;
  for (const geom::SketchCurve& c : lines)
    if (c.handle == outline) return geom::polyline_ink_distance(sketch, c.points, c.closed, kOutlineCapPx);
  return -1;
}

}  // namespace

bool face_fit_placement_read(const Eigen::VectorXd& p, PlacementRead& out) {
  if (p.size() != kPlacementWeights) return false;
  const double px = geom::kSketchPixelsPerCm, deg = 180 / 3.14159265358979323846;
  out.shift_px[0] = p(0) * px, out.shift_px[1] = -p(1) * px;
  out.scale = 1 + p(2), out.roll_deg = p(3) * deg, out.yaw_deg = p(4) * deg, out.pitch_deg = p(5) * deg;
  return true;
}

bool face_fit_model(const FaceInfer& fi, const FaceFit& fit, const geom::Image& sketch, const Eigen::MatrixXd& V,
                    const Eigen::VectorXd& centre, Eigen::MatrixXd& U, FaceFitReport& report, std::string& error) {
  ModelFit f;
  if (!model_fit(fi, fit, fit.params, sketch, geom::ink_mask(sketch), V, centre, f, report, error)) return false;
  model_face(fi, V, centre, f, U);
  return true;
}

bool face_fit_drawing(const FaceInfer& fi, const FaceFit& fit, const geom::Image& sketch, const FaceInferResult& r,
                      Eigen::MatrixXd& U, FaceFitReport& report, std::string& error) {
  const Timer timer;
  const bool centred = fit.params.network_kappa > 0 && fit.project_factor.rows() == fi.model.linear.k() &&
                       r.u.size() == fi.model.bilinear.r_id() && r.v.size() == fi.model.bilinear.r_ex();
  const Eigen::VectorXd centre = centred ? face_fit_network_weights(fi, fit, r.u, r.v) : Eigen::VectorXd();
  const geom::InkMask ink = geom::ink_mask(sketch);  // read by every snap below
  ModelFit main, jaw_fit;
  if (!model_fit(fi, fit, fit.params, sketch, ink, r.V, centre, main, report, error)) return false;
  if (fit.jaw && fit.params.jaw_reading && report.model_rounds > 0) {
    // Each reading's outline is its last round's, as placed on the drawing
    // (the handle rows, with the placement weights): what the reading made
    // of the ink. Only the kept reading's whole face is made, after.
    const double outline = outline_ink_px(fit.handles, ink, main.H);
    report.outline_px = outline;
    if (outline > fit.params.jaw_margin_px) {  // else the jaw reading cannot lie nearer by the margin
      FaceFitReport jr;
      FaceFitParams jp = fit.params;
      jp.model_rounds = fit.params.jaw_rounds;
      if (!model_fit(fi, *fit.jaw, jp, sketch, ink, r.V, centre, jaw_fit, jr, error)) return false;
      const double jaw = jr.model_rounds > 0 ? outline_ink_px(fit.jaw->handles, ink, jaw_fit.H) : -1;
      report.jaw_outline_px = jaw;
      if (jaw >= 0 && jaw < outline - fit.params.jaw_margin_px) {
        jr.outline_px = outline, jr.jaw_outline_px = jaw, jr.jaw_outline = true;
        report = jr;
      }
    }
  }
  Eigen::MatrixXd M;
  model_face(fi, r.V, centre, report.jaw_outline ? jaw_fit : main, M);
  const int rounds = report.model_rounds;
  if (fit.params.deform && !report.jaw_outline) {  // the deformation's handles are the silhouette reading's
    geom::SketchLines lines;
    if (!geom::sketch_handle_lines(fi.handles, M, lines, error)) return error = "face_fit_drawing: " + error, false;
    for (geom::SketchCurve& c : lines) geom::snap_to_ink(ink, fi.snap_radius_px, c.points);
    if (!face_fit(fit, fi.handles, sketch, lines, M, U, report, error)) return false;
  } else {
    U = std::move(M);
  }
  report.model_rounds = rounds;
  report.ms = timer.ms();
  return true;
}

}  // namespace s2f::engine
