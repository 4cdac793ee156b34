#include "geom/sketch/render_sketch.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "geom/sketch/rasterize_sketch.h"
#include "base/rng.h"
#include "geom/sketch_fixture.h"

using namespace s2f;
using namespace s2f::geom;
using s2f::sketch_test::face;
using s2f::sketch_test::fixture;

namespace {

long wrinkle_segments(const SketchLines& lines) {
  long n = 0;
  for (const auto& l : lines)
    if (l.handle < 0) n += l.points.rows() - 1;
  return n;
}

long ink(const Image& im) {
  long n = 0;
  for (uint8_t p : im.pixels) n += p == kInk;
  return n;
}

}  // namespace

TEST_CASE("sketch of the template: handles projected onto the fixed canvas", "[sketch]") {
  const auto& fx = fixture();
  SketchLines lines;
  std::string error;
  SketchOptions o;
  o.wrinkles = false;
  REQUIRE(sketch_lines(fx.render, fx.V0, o, lines, error));
  REQUIRE(lines.size() == size_t(kCurveCount - 1));  // no outer lip contour without wrinkles
  for (const auto& l : lines) CHECK(l.handle >= 0);
  // The silhouette spans the head: about 7.5 to 8 cm either side of x = 0.
  const Eigen::MatrixX2d& S = lines[0].points;
  CHECK(S.col(0).minCoeff() == Approx(128 - 9 * 7.9).margin(5));
  CHECK(S.col(0).maxCoeff() == Approx(128 + 9 * 7.9).margin(5));
  CHECK(S.col(1).minCoeff() > 0);
  CHECK(S.col(1).maxCoeff() < kSketchSize);
  Image sk;
  REQUIRE(render_sketch(fx.render, fx.V0, o, sk, error));
  CHECK(sk.width == kSketchSize);
  CHECK(sk.channels == 1);
  for (uint8_t p : sk.pixels) CHECK((p == kInk || p == kPaper));
  CHECK(ink(sk) > 1500);
}

TEST_CASE("rendering a translated mesh translates the sketch", "[sketch]") {
  const auto& fx = fixture();
  const Eigen::MatrixXd V = face("surprise");
  Eigen::MatrixXd Vt = V;
  Vt.col(0).array() += 2.0;  // 18 pixels right
  Vt.col(1).array() -= 1.0;  // 9 pixels down
  Vt.col(2).array() += 3.0;  // depth does not show
  Image a, b;
  std::string error;
  SketchOptions o;  // with wrinkles: curvature does not change under translation
  REQUIRE(render_sketch(fx.render, V, o, a, error));
  REQUIRE(render_sketch(fx.render, Vt, o, b, error));
  long total = 0, same = 0;
  for (int y = 0; y + 9 < kSketchSize; ++y)
    for (int x = 0; x + 18 < kSketchSize; ++x)
      if (*a.at(x, y) == kInk) {
        ++total;
        same += *b.at(x + 18, y + 9) == kInk;
      }
  CHECK(total > 1500);
  CHECK(double(same) / double(total) > 0.995);
  CHECK(ink(a) != 0);
}

TEST_CASE("wrinkle lines: few on the neutral template, more where expressions fold skin",
          "[sketch]") {
  const auto& fx = fixture();
  std::string error;
  SketchOptions o;
  SketchLines lines;
  REQUIRE(sketch_lines(fx.render, fx.V0, o, lines, error));
  const long neutral = wrinkle_segments(lines);
  CHECK(neutral == fx.render.neutral_segments);
  long expressive = 0;
  for (const char* e : {"smile", "surprise", "frown", "brow_up_left", "squint_grin_right"}) {
    REQUIRE(sketch_lines(fx.render, face(e), o, lines, error));
    const long n = wrinkle_segments(lines);
    INFO(e << ": " << n << " wrinkle segments, neutral " << neutral);
    CHECK(n > neutral);
    expressive += n;
  }
  CHECK(neutral <= 10);
  CHECK(expressive >= 100);
  // Another identity's neutral face: fewer than its expressive faces, on average.
  Eigen::VectorXd id(test_ict_model().n_identity);
  Rng rng(5);
  for (long k = 0; k < id.size(); ++k) id(k) = rng.normal();
  REQUIRE(sketch_lines(fx.render, face("neutral", id), o, lines, error));
  const long other_neutral = wrinkle_segments(lines);
  long other = 0;
  for (const char* e : {"smile", "surprise", "frown"}) {
    REQUIRE(sketch_lines(fx.render, face(e, id), o, lines, error));
    other += wrinkle_segments(lines);
  }
  INFO("other identity: neutral " << other_neutral << ", three expressions " << other);
  CHECK(other_neutral * 3 < other);
  // Raised brows fold the forehead: wrinkle lines above the brows.
  REQUIRE(sketch_lines(fx.render, face("surprise"), o, lines, error));
  const double brow_row = canvas_from_model(0, 6.2).y();
  int forehead = 0;
  for (const auto& l : lines)
    if (l.handle < 0 && l.points.col(1).mean() < brow_row - 4) ++forehead;
  CHECK(forehead >= 1);
  // --no-wrinkles: none at all, nor the outer lip contour.
  o.wrinkles = false;
  REQUIRE(sketch_lines(fx.render, face("surprise"), o, lines, error));
  for (const auto& l : lines) CHECK(l.kind != CurveKind::wrinkle);
}

TEST_CASE("sketch rendering refuses bad meshes", "[sketch]") {
  const auto& fx = fixture();
  Image sk;
  std::string error;
  Eigen::MatrixXd V = fx.V0;
  V(5000, 1) = NAN;
  CHECK_FALSE(render_sketch(fx.render, V, SketchOptions(), sk, error));
  CHECK(error.find("non-finite") != std::string::npos);
  CHECK_FALSE(render_sketch(fx.render, fx.V0.topRows(1000), SketchOptions(), sk, error));
  CHECK(error.find("vertices") != std::string::npos);
  CHECK_FALSE(render_sketch(fx.render, Eigen::MatrixXd(), SketchOptions(), sk, error));
  SketchRenderData d;
  CHECK_FALSE(render_sketch_precompute(fx.V0.topRows(1000), fx.F, fx.handles, d, error));
}

TEST_CASE("sketch_handle_lines refuses a non-finite handle vertex and reads no other", "[sketch]") {
  const auto& fx = fixture();
  std::string error;
  SketchLines want, lines;
  REQUIRE(sketch_handle_lines(fx.handles, fx.V0, want, error));
  const std::vector<int> hv = curve_handle_vertices(fx.handles);
  int other = 0;  // a vertex on no curve handle
  while (std::binary_search(hv.begin(), hv.end(), other)) ++other;
  Eigen::MatrixXd V = fx.V0;
  V(other, 0) = NAN;
  REQUIRE(sketch_handle_lines(fx.handles, V, lines, error));
  REQUIRE(lines.size() == want.size());
  for (size_t i = 0; i < lines.size(); ++i) CHECK(lines[i].points == want[i].points);
  V = fx.V0;
  V(fx.handles.curves[size_t(fx.handles.find("silhouette"))].vertices[3], 1) = INFINITY;
  CHECK_FALSE(sketch_handle_lines(fx.handles, V, lines, error));
  CHECK(error.find("non-finite") != std::string::npos);
  CHECK(lines.empty());
  CHECK_FALSE(sketch_handle_lines(fx.handles, fx.V0.topRows(1000), lines, error));
  CHECK(error.find("vertices") != std::string::npos);
}

TEST_CASE("augmented sketches are deterministic per seed and differ between seeds",
          "[sketch][augment]") {
  const auto& fx = fixture();
  const Eigen::MatrixXd V = face("smile");
  std::string error;
  SketchOptions o;
  Image plain, a1, a2, b;
  REQUIRE(render_sketch(fx.render, V, o, plain, error));
  o.augment = true;
  o.seed = 7;
  REQUIRE(render_sketch(fx.render, V, o, a1, error));
  REQUIRE(render_sketch(fx.render, V, o, a2, error));
  o.seed = 8;
  REQUIRE(render_sketch(fx.render, V, o, b, error));
  CHECK(a1.pixels == a2.pixels);
  CHECK(a1.pixels != b.pixels);
  CHECK(a1.pixels != plain.pixels);
  // Still a face: the ink stays within 40% of the plain sketch's.
  CHECK(std::abs(ink(a1) - ink(plain)) < 0.4 * ink(plain));
}
