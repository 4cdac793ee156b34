#include "geom/sketch/augment_sketch.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "geom/sketch/random_xy.h"
#include "geom/sketch/rasterize_sketch.h"

namespace s2f::geom {

ViewNoise random_view_noise(const AugmentParams& p, Rng& rng) {
  const double deg = M_PI / 180;
  const double yaw = rng.uniform(-p.yaw_degrees, p.yaw_degrees) * deg;
  const double pitch = rng.uniform(-p.pitch_degrees, p.pitch_degrees) * deg;
  const double roll = rng.uniform(-p.roll_degrees, p.roll_degrees) * deg;
  ViewNoise n;
  n.rotation = (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  n.scale = 1 + rng.uniform(-p.scale, p.scale);
  n.shift.x() = rng.uniform(-p.shift_pixels, p.shift_pixels);
  n.shift.y() = rng.uniform(-p.shift_pixels, p.shift_pixels);
  return n;
}

Eigen::MatrixXd apply_view_noise(const ViewNoise& noise, const Eigen::MatrixXd& V) {
  const Eigen::RowVector3d pivot(0, kSketchModelY0, 0);
  // Canvas rows grow downwards: a shift of +1 row is -1/9 cm in y.
  const Eigen::RowVector3d shift(noise.shift.x() / kSketchPixelsPerCm,
                                 -noise.shift.y() / kSketchPixelsPerCm, 0);
  Eigen::MatrixXd out = (V.rowwise() - pivot) * (noise.scale * noise.rotation.transpose());
  out.rowwise() += pivot + shift;
  return out;
}

namespace {

// Offsets a polyline by a smooth random field along its arc length:
// control offsets ~ N(0, sigma) every `spacing` pixels, linearly blended.
void deform_curve(Rng& rng, double sigma, double spacing, SketchCurve& c) {
  const long n = c.points.rows();
  if (n < 2 || sigma <= 0) return;
  std::vector<double> s(size_t(n), 0.0);
  for (long i = 1; i < n; ++i)
    s[size_t(i)] = s[size_t(i - 1)] + (c.points.row(i) - c.points.row(i - 1)).norm();
  double total = s.back();
  if (c.closed) total += (c.points.row(0) - c.points.row(n - 1)).norm();
  const int k = std::max(2, int(std::ceil(total / std::max(1.0, spacing))) + 1);
  std::vector<Eigen::Vector2d> ctrl(static_cast<size_t>(k));
  for (auto& q : ctrl) q = sigma * normal_xy(rng);
  if (c.closed) ctrl.back() = ctrl.front();  // no seam
  for (long i = 0; i < n; ++i) {
    const double t = total > 0 ? s[size_t(i)] / total * (k - 1) : 0.0;
    const int j = std::min(k - 2, int(t));
    const double f = t - j;
    c.points.row(i) += ((1 - f) * ctrl[size_t(j)] + f * ctrl[size_t(j + 1)]).transpose();
  }
}

}  // namespace

void augment_lines(const AugmentParams& p, Rng& rng, SketchLines& lines) {
  SketchLines out;
  for (SketchCurve& c : lines) {
    // The same draws for every curve kind keep the sequence easy to follow.
    const double u_drop = rng.uniform();
    const double u_cut = rng.uniform(), u_where = rng.uniform(), u_len = rng.uniform();
    if (c.kind == CurveKind::feature && u_drop < p.drop_feature) continue;
    if (c.kind == CurveKind::wrinkle && u_drop < p.drop_wrinkle) continue;
    if (c.kind == CurveKind::silhouette && c.closed && u_cut < p.cut_silhouette &&
        c.points.rows() > 8) {
      // Leave out a piece: the rest becomes one open line starting after it.
      const long n = c.points.rows();
      const long len = std::max<long>(1, long(u_len * p.cut_fraction * n));
      const long start = long(u_where * n) % n;
      Eigen::MatrixX2d kept(n - len, 2);
      for (long i = 0; i < n - len; ++i) kept.row(i) = c.points.row((start + len + i) % n);
      c.points = kept;
      c.closed = false;
    }
    deform_curve(rng, p.deform_pixels, p.deform_spacing, c);
    out.push_back(std::move(c));
  }
  lines = std::move(out);
}

}  // namespace s2f::geom
