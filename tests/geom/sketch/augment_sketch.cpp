#include "geom/sketch/augment_sketch.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace s2f;
using namespace s2f::geom;

namespace {

SketchLines sample_lines() {
  SketchLines lines;
  for (int i = 0; i < 40; ++i) {
    SketchCurve c;
    c.kind = i == 0 ? CurveKind::silhouette : i < 13 ? CurveKind::feature : CurveKind::wrinkle;
    c.handle = i < 13 ? i : -1;
    c.closed = i == 0;
    c.points.resize(50, 2);
    for (int k = 0; k < 50; ++k) c.points.row(k) << 30 + 3 * k, 20 + 5 * i + 0.1 * k;
    lines.push_back(c);
  }
  return lines;
}

}  // namespace

TEST_CASE("view noise stays within its bounds and is seeded", "[augment]") {
  AugmentParams p;
  for (uint64_t seed = 0; seed < 50; ++seed) {
    Rng r1(seed), r2(seed);
    const ViewNoise a = random_view_noise(p, r1), b = random_view_noise(p, r2);
    CHECK(a.rotation == b.rotation);
    CHECK(a.scale == b.scale);
    CHECK(std::abs(a.scale - 1) <= p.scale);
    CHECK(a.shift.cwiseAbs().maxCoeff() <= p.shift_pixels);
    const double angle = std::acos(std::clamp((a.rotation.trace() - 1) / 2, -1.0, 1.0));
    CHECK(angle < (p.yaw_degrees + p.pitch_degrees + p.roll_degrees) * M_PI / 180);
    CHECK((a.rotation * a.rotation.transpose()).isIdentity(1e-12));
  }
  // The canvas centre's model point only moves by the shift.
  ViewNoise n;
  n.shift = Eigen::Vector2d(9, -18);
  n.scale = 1.1;
  Eigen::MatrixXd P(1, 3);
  P << 0, 2, 0;
  const Eigen::MatrixXd Q = apply_view_noise(n, P);
  CHECK(Q(0, 0) == Approx(1.0));
  CHECK(Q(0, 1) == Approx(4.0));
}

TEST_CASE("line removal and stroke deformation: seeded, bounded, never all lines", "[augment]") {
  AugmentParams p;
  long kept_wrinkles = 0, kept_features = 0, cut = 0;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    SketchLines a = sample_lines(), b = sample_lines();
    Rng r1(seed), r2(seed);
    augment_lines(p, r1, a);
    augment_lines(p, r2, b);
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i) CHECK(a[i].points == b[i].points);
    REQUIRE(!a.empty());
    CHECK(a[0].kind == CurveKind::silhouette);  // the silhouette is cut, never dropped
    cut += !a[0].closed;
    for (const auto& c : a) {
      kept_wrinkles += c.kind == CurveKind::wrinkle;
      kept_features += c.kind == CurveKind::feature;
      // Deformation is local: a few pixels, not a jump across the canvas.
      const SketchLines orig = sample_lines();
      const auto& o = orig[size_t(c.handle >= 0 ? c.handle : 13)];
      if (c.handle >= 1 && c.points.rows() == o.points.rows())
        CHECK((c.points - o.points).cwiseAbs().maxCoeff() < 10 * p.deform_pixels);
    }
  }
  // Removal rates near their probabilities (27 wrinkles, 12 features per sketch).
  CHECK(double(kept_wrinkles) / (200 * 27) == Approx(1 - p.drop_wrinkle).margin(0.05));
  CHECK(double(kept_features) / (200 * 12) == Approx(1 - p.drop_feature).margin(0.04));
  CHECK(double(cut) / 200 == Approx(p.cut_silhouette).margin(0.1));
}
