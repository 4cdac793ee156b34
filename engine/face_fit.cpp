#include "engine/face_fit.h"

#include <algorithm>
#include <cmath>

#include "base/timer.h"
#include "geom/deform/handle_targets.h"
#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/render_sketch.h"

namespace s2f::engine {

namespace {

// An ink pixel (darker than 128) within one pixel of p.
bool near_ink(const geom::Image& s, const Eigen::Vector2d& p) {
  const int cx = int(std::lround(p.x())), cy = int(std::lround(p.y()));
  for (int y = std::max(0, cy - 1); y <= std::min(s.height - 1, cy + 1); ++y)
    for (int x = std::max(0, cx - 1); x <= std::min(s.width - 1, cx + 1); ++x)
      if (s.at(x, y)[0] < 128) return true;
  return false;
}

double median(std::vector<double>& v) {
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

}  // namespace

bool face_fit_precompute(const FaceInfer& fi, FaceFit& fit, std::string& error) {
  fit.handle_vertices = fi.handle_vertices;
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

bool face_fit(const FaceFit& fit, const geom::CurveHandles& handles, const geom::Image& sketch,
              const geom::SketchLines& snapped, const Eigen::MatrixXd& V, Eigen::MatrixXd& U, FaceFitReport& report,
              std::string& error) {
  report = FaceFitReport();
  const Timer timer;
  const FaceFitParams& p = fit.params;
  if (sketch.width != geom::kSketchSize || sketch.height != geom::kSketchSize || sketch.channels != 1)
    return error = "face_fit: the sketch must be " + std::to_string(geom::kSketchSize) + " square grey", false;
  if (V.rows() != fit.deform.n_vertices || V.cols() != 3 || handles.n_vertices != fit.deform.n_vertices)
    return error = "face_fit: the face and the fit's template differ in size", false;
  if (!V.allFinite()) return error = "face_fit: the face has non-finite vertices", false;
  // The face's own projected handles, smoothed as the snapped ones were.
  geom::SketchLines own;
  if (!geom::sketch_handle_lines(handles, V, own, error)) return error = "face_fit: " + error, false;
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
      const bool ok = pk.allFinite() && c.d.row(k).norm() <= p.max_move_px && near_ink(sketch, pk);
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
        const double dp = std::hypot(pts[i].x - pts[j].x, pts[i].y - pts[j].y);
        const double dq = std::hypot(pts[i].qx - pts[j].qx, pts[i].qy - pts[j].qy);
        if (dp <= p.collide_px && dq >= p.apart_px) bad[i] = bad[j] = 1;
      }
    for (size_t i = 0; i < pts.size(); ++i)
      if (bad[i]) curves[size_t(pts[i].curve)].trust[size_t(pts[i].k)] = 0;
  }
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
  if (!report.trusted) {
    U = V;
    report.ms = timer.ms();
    return true;
  }

  // Per handle vertex: the mean displacement over its curves, trusted ones
  // first (corners are shared by two curves).
  const std::vector<int>& hv = fit.handle_vertices;
  Eigen::MatrixX2d sum_t = Eigen::MatrixX2d::Zero(Eigen::Index(hv.size()), 2), sum_f = sum_t;
  std::vector<int> n_t(hv.size(), 0), n_f(hv.size(), 0);
  for (const CurveFit& c : curves) {
    const std::vector<int>& vs = handles.curves[size_t(c.handle)].vertices;
    for (Eigen::Index k = 0; k < c.P.rows(); ++k) {
      const auto it = std::lower_bound(hv.begin(), hv.end(), vs[size_t(k)]);
      if (it == hv.end() || *it != vs[size_t(k)]) return error = "face_fit: a handle vertex outside the fit's handles", false;
      const size_t h = size_t(it - hv.begin());
      if (c.trust[size_t(k)]) sum_t.row(Eigen::Index(h)) += c.d.row(k), n_t[h]++;
      else sum_f.row(Eigen::Index(h)) += c.d.row(k), n_f[h]++;
    }
  }
  Eigen::MatrixXd xy(Eigen::Index(hv.size()), 2);
  for (size_t h = 0; h < hv.size(); ++h) {
    Eigen::RowVector2d d = Eigen::RowVector2d::Zero();
    if (n_t[h]) d = sum_t.row(Eigen::Index(h)) / n_t[h];
    else if (n_f[h]) d = sum_f.row(Eigen::Index(h)) / n_f[h];
    report.vertices_moved += d.squaredNorm() > 0;
    // Canvas pixels to model centimetres: rows grow downwards, y upwards.
    xy(Eigen::Index(h), 0) = V(hv[h], 0) + d(0) / geom::kSketchPixelsPerCm;
    xy(Eigen::Index(h), 1) = V(hv[h], 1) - d(1) / geom::kSketchPixelsPerCm;
  }
  Eigen::MatrixXd targets;
  if (!geom::follow_up_targets(V, hv, xy, Eigen::Matrix3d::Identity(), targets, error) ||
      !geom::laplacian_deform_solve(fit.deform, V, targets, 0, U, error))
    return error = "face_fit: " + error, false;
  report.ms = timer.ms();
  return true;
}

}  // namespace s2f::engine
