#include "geom/sketch/drawing_conventions.h"

#include <catch2/catch.hpp>

#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/render_sketch.h"
#include "geom/sketch_fixture.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

SketchLines template_lines(const SketchRenderData& data) {
  SketchOptions o;
  SketchLines lines;
  std::string error;
  REQUIRE(sketch_lines(data, sketch_test::fixture().V0, o, lines, error));
  return lines;
}

const SketchCurve* named(const SketchRenderData& d, const SketchLines& lines, const std::string& name) {
  for (const SketchCurve& c : lines)
    if (c.handle >= 0 && d.handles.curves[size_t(c.handle)].name == name) return &c;
  return nullptr;
}

}  // namespace

TEST_CASE("drawing_conventions: face-only silhouette, no ears, nose base, single-line eyes and lips", "[conventions]") {
  const SketchRenderData& data = sketch_test::fixture().render;
  const SketchLines plain = template_lines(data);
  ConventionParams all;
  all.face_only = all.drop_ears = all.nose_base_only = all.single_line_eyes = all.single_line_lips = 1;
  SketchLines lines = plain;
  Rng rng(1);
  drawing_conventions(all, data.handles, Eigen::MatrixX2d(), rng, lines);
  const SketchCurve* s0 = named(data, plain, "silhouette");
  const SketchCurve* s1 = named(data, lines, "silhouette");
  REQUIRE(s0);
  REQUIRE(s1);
  CHECK(s0->closed);
  CHECK_FALSE(s1->closed);
  CHECK(s1->points.rows() < s0->points.rows());
  CHECK(s1->points.col(1).minCoeff() > s0->points.col(1).minCoeff() + 5);  // the crown left out
  CHECK(s1->points.col(1).maxCoeff() == s0->points.col(1).maxCoeff());    // the chin kept
  CHECK_FALSE(named(data, lines, "ear_left"));
  CHECK_FALSE(named(data, lines, "ear_right"));
  CHECK_FALSE(named(data, lines, "eye_left_lower"));
  CHECK(named(data, lines, "eye_left_upper"));
  CHECK_FALSE(named(data, lines, "lip_outer"));
  const SketchCurve* n0 = named(data, plain, "nose");
  const SketchCurve* n1 = named(data, lines, "nose");
  REQUIRE(n1);
  CHECK(n1->points.rows() < n0->points.rows());
  CHECK(n1->points.col(1).minCoeff() > n0->points.col(1).minCoeff());  // the bridge left out
  // Nothing asked: nothing changes.
  ConventionParams none;
  none.face_only = none.drop_ears = none.nose_base_only = none.single_line_eyes = none.single_line_lips = 0;
  SketchLines same = plain;
  drawing_conventions(none, data.handles, Eigen::MatrixX2d(), rng, same);
  REQUIRE(same.size() == plain.size());
  for (size_t i = 0; i < same.size(); ++i) CHECK(same[i].points == plain[i].points);
}

TEST_CASE("drawing_strokes: one pen width, pieces and extra lines for the picture, seeded", "[conventions]") {
  const SketchRenderData& data = sketch_test::fixture().render;
  const SketchLines plain = template_lines(data);
  ConventionParams p;
  p.broken = 1, p.overdrawn = 1, p.eye_creases = 1, p.nostrils = 1;
  SketchLines a = plain, b = plain;
  Rng ra(5), rb(5);
  drawing_strokes(p, data.handles, ra, a);
  drawing_strokes(p, data.handles, rb, b);
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) CHECK(a[i].points == b[i].points);
  CHECK(a.size() > 2 * plain.size());  // each curve broken and drawn again, plus creases and nostrils
  const double w = a[0].width;
  CHECK(w >= p.width[0]);
  CHECK(w <= p.width[1]);
  for (const SketchCurve& c : a) {
    CHECK(c.width == w);
    CHECK(c.points.allFinite());
  }
  // The picture has ink where the template's lines are, in the chosen width.
  Image img = sketch_canvas();
  rasterize_sketch_lines(a, img);
  long ink = 0;
  for (uint8_t px : img.pixels) ink += px == kInk;
  CHECK(ink > 500);
}

TEST_CASE("render with conventions: the augmentation's own draws are unchanged", "[conventions]") {
  const SketchRenderData& data = sketch_test::fixture().render;
  SketchOptions o;
  o.augment = true;
  o.seed = 77;
  SketchLines without, with;
  std::string error;
  REQUIRE(sketch_lines(data, sketch_test::fixture().V0, o, without, error));
  o.conventions = true;
  o.convention_params.face_only = o.convention_params.drop_ears = o.convention_params.nose_base_only = 0;
  o.convention_params.single_line_eyes = o.convention_params.single_line_lips = 0;
  REQUIRE(sketch_lines(data, sketch_test::fixture().V0, o, with, error));
  REQUIRE(with.size() == without.size());
  for (size_t i = 0; i < with.size(); ++i) CHECK(with[i].points == without[i].points);
}

TEST_CASE("drawing_conventions: the jaw as the outline, closed by a hairline, silhouette and ears leave the labels",
          "[conventions]") {
  SketchRenderData data = sketch_test::fixture().render;
  const std::vector<int>& lm = test_ict_model().landmarks68;
  REQUIRE(lm.size() == 68);
  SketchOptions o;
  o.augment = true;
  o.conventions = true;
  o.seed = 3;
  REQUIRE(convention_params_only("none_of_them", o.convention_params) == false);
  ConventionParams off;
  REQUIRE(convention_params_only("thin_pen", off));  // every structural convention off
  o.convention_params = off;
  SketchLines plain, jawed, no_jaw_ids;
  std::string error;
  const Eigen::MatrixXd& V = sketch_test::fixture().V0;
  REQUIRE(sketch_lines(data, V, o, plain, error));
  data.jaw = jaw_landmarks(lm);
  REQUIRE(data.jaw.size() == 17);
  CHECK(jaw_landmarks({1, 2, 3}).empty());
  SketchLines off_with_ids;
  REQUIRE(sketch_lines(data, V, o, off_with_ids, error));  // the ids alone change nothing
  REQUIRE(off_with_ids.size() == plain.size());
  for (size_t i = 0; i < plain.size(); ++i) CHECK(off_with_ids[i].points == plain[i].points);
  REQUIRE(convention_params_only("jaw_outline", o.convention_params));
  REQUIRE(sketch_lines(data, V, o, jawed, error));
  CHECK_FALSE(named(data, jawed, "silhouette"));
  CHECK_FALSE(named(data, jawed, "ear_left"));
  CHECK_FALSE(named(data, jawed, "ear_right"));
  CHECK(named(data, jawed, "nose"));
  const SketchCurve* s = named(data, plain, "silhouette");
  REQUIRE(s);
  const SketchCurve* ring = nullptr;
  for (const SketchCurve& c : jawed)
    if (c.handle < 0 && c.closed) ring = &c;
  REQUIRE(ring);
  CHECK(ring->kind == CurveKind::wrinkle);
  CHECK(ring->points.allFinite());
  const double sw = s->points.col(0).maxCoeff() - s->points.col(0).minCoeff();
  const double rw = ring->points.col(0).maxCoeff() - ring->points.col(0).minCoeff();
  CHECK(rw < 0.97 * sw);  // the jaw lies inside the head's outline
  CHECK(rw > 0.6 * sw);
  // The jaw's chin (landmark 8) sits on the chin, a little above the outline's lowest point.
  CHECK(ring->points.col(1).maxCoeff() <= s->points.col(1).maxCoeff());
  CHECK(ring->points.col(1).maxCoeff() > s->points.col(1).maxCoeff() - 15);
  const SketchCurve* brow = named(data, jawed, "brow_left");
  REQUIRE(brow);
  CHECK(ring->points.col(1).minCoeff() < brow->points.col(1).minCoeff() - 10);  // the hairline above the brows
  CHECK(ring->points.col(1).minCoeff() > s->points.col(1).minCoeff());         // below the crown
  // Without the landmarks the convention cannot draw: the outline stays the head's.
  data.jaw.clear();
  REQUIRE(sketch_lines(data, V, o, no_jaw_ids, error));
  CHECK(named(data, no_jaw_ids, "silhouette"));
}

namespace {

// `plain` drawn by `draw(params, rng, lines)` with the convention `name`
// alone, and the same with its probability 0, both from `seed`; the two
// random streams as the draws left them.
struct OnOff {
  SketchLines with, without;
  Rng rng_on, rng_off;
};
template <class Draw>
OnOff alone_and_off(const SketchLines& plain, const std::string& name, double ConventionParams::*p, uint64_t seed,
                    Draw draw) {
  ConventionParams on;
  REQUIRE(convention_params_only(name, on));
  ConventionParams off = on;
  off.*p = 0;
  OnOff r{plain, plain, Rng(seed), Rng(seed)};
  draw(on, r.rng_on, r.with);
  draw(off, r.rng_off, r.without);
  return r;
}

}  // namespace

TEST_CASE("drawing_conventions: rule ears replace the ears' labels by arcs from the brows' to the nose base's height",
          "[conventions]") {
  const SketchRenderData& data = sketch_test::fixture().render;
  const SketchLines plain = template_lines(data);
  const auto draw = [&](const ConventionParams& c, Rng& r, SketchLines& l) {
    drawing_conventions(c, data.handles, Eigen::MatrixX2d(), r, l);
  };
  const auto [with, without, ra, rb] = alone_and_off(plain, "rule_ears", &ConventionParams::rule_ears, 5, draw);
  REQUIRE(without.size() == plain.size());  // off: nothing changes
  CHECK_FALSE(named(data, with, "ear_left"));
  CHECK_FALSE(named(data, with, "ear_right"));
  REQUIRE(with.size() == plain.size());  // two ears out, two arcs in
  const SketchCurve* s = named(data, plain, "silhouette");
  const SketchCurve* nose = named(data, plain, "nose");
  const SketchCurve* brow = named(data, plain, "brow_left");
  const SketchCurve* ear = named(data, plain, "ear_left");
  REQUIRE((s && nose && brow && ear));
  const double brow_y = brow->points.col(1).mean(), nose_y = nose->points.col(1).maxCoeff();
  int arcs = 0;
  for (const SketchCurve& c : with) {
    if (c.handle >= 0) continue;
    ++arcs;
    CHECK(c.kind == CurveKind::wrinkle);
    CHECK_FALSE(c.closed);
    CHECK(c.points.allFinite());
    CHECK(std::abs(c.points(0, 1) - brow_y) <= 4.01);  // the common rule's heights, up to the jitter
    CHECK(std::abs(c.points(c.points.rows() - 1, 1) - nose_y) <= 4.01);
    const double mid_x = c.points(c.points.rows() / 2, 0), centre = s->points.col(0).mean();
    CHECK(std::abs(mid_x - centre) > std::abs(c.points(0, 0) - centre));  // bulging outwards
  }
  CHECK(arcs == 2);
  // ICT's own ear hangs lower than the rule puts it.
  CHECK(ear->points.col(1).minCoeff() > brow_y + 8);
}

TEST_CASE("drawing_strokes: extra lines (pupils, double brows, folds) for the picture only, drawn after the rest",
          "[conventions]") {
  const SketchRenderData& data = sketch_test::fixture().render;
  const SketchLines plain = template_lines(data);
  const auto draw = [&](const ConventionParams& c, Rng& r, SketchLines& l) { drawing_strokes(c, data.handles, r, l); };
  auto [with, without, ra, rb] = alone_and_off(plain, "extra_lines", &ConventionParams::extra_lines, 9, draw);
  // Every other draw is as it was: the lines without come first, unchanged.
  REQUIRE(with.size() >= without.size() + 6);  // two pupils, two brows, two folds at least
  for (size_t i = 0; i < without.size(); ++i) CHECK(with[i].points == without[i].points);
  for (size_t i = without.size(); i < with.size(); ++i) {
    CHECK(with[i].handle < 0);  // no label: the shape code never reads them
    CHECK(with[i].kind == CurveKind::wrinkle);
    CHECK(with[i].points.allFinite());
  }
  // A pupil in each eye: a closed line centred between its lids.
  for (const char* eye : {"eye_left", "eye_right"}) {
    const SketchCurve* up = named(data, plain, std::string(eye) + "_upper");
    const SketchCurve* lo = named(data, plain, std::string(eye) + "_lower");
    REQUIRE(up);
    REQUIRE(lo);
    const double x0 = up->points.col(0).minCoeff(), x1 = up->points.col(0).maxCoeff();
    const double y0 = up->points.col(1).minCoeff(), y1 = lo->points.col(1).maxCoeff();
    int pupils = 0;
    for (size_t i = without.size(); i < with.size(); ++i) {
      const Eigen::RowVector2d c = with[i].points.colwise().mean();
      const double r = (with[i].points.col(0).maxCoeff() - with[i].points.col(0).minCoeff()) / 2;
      pupils += with[i].closed && c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1 && r < 0.3 * (x1 - x0);
    }
    CHECK(pupils >= 1);
  }
  // Folds: open lines from the nose's rows down past the mouth's top.
  const SketchCurve* nose = named(data, plain, "nose");
  const SketchCurve* lips = named(data, plain, "lip_outer");
  REQUIRE(nose);
  REQUIRE(lips);
  int folds = 0;
  for (size_t i = without.size(); i < with.size(); ++i) {
    const auto& P = with[i].points;
    folds += !with[i].closed && P.col(1).minCoeff() <= nose->points.col(1).maxCoeff() + 1 &&
             P.col(1).maxCoeff() > lips->points.col(1).minCoeff();
  }
  CHECK(folds == 2);
  // Off, the stream is not touched: the same seed gives the same draws after it.
  CHECK(ra.uniform() != rb.uniform());
}
