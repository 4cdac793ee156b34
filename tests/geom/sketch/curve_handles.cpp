#include "geom/sketch/curve_handles.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <set>
#include <sstream>

#include "geom/sketch_fixture.h"
#include "base/source_dirs.h"

using namespace s2f;
using namespace s2f::geom;
using s2f::sketch_test::fixture;

namespace {

std::set<std::pair<int, int>> edges(const Eigen::MatrixXi& F) {
  std::set<std::pair<int, int>> e;
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      e.insert({std::min(a, b), std::max(a, b)});
    }
  return e;
}

std::string committed_text() {
  std::ifstream in(s2f::source_dir() + "/weights/curve_handles.txt");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("curve handles are connected vertex paths of the template", "[handles]") {
  const auto& fx = fixture();
  const CurveHandles& h = fx.handles;
  REQUIRE(h.curves.size() == size_t(kCurveCount));
  CHECK(h.n_vertices == kTemplateVertices);
  const auto E = edges(fx.F);
  for (const CurveHandle& c : h.curves) {
    INFO(c.name);
    CHECK(c.vertices.size() >= 5);
    const size_t n = c.vertices.size();
    for (size_t k = 0; k + 1 < n + (c.closed ? 1 : 0); ++k) {
      const int a = c.vertices[k], b = c.vertices[(k + 1) % n];
      CHECK(E.count({std::min(a, b), std::max(a, b)}) == 1);
    }
  }
  // Corners shared by the upper and lower contours of the eyes and the mouth.
  for (const char* part : {"eye_left", "eye_right", "mouth"}) {
    const auto& up = h.curves[h.find(std::string(part) + "_upper")].vertices;
    const auto& lo = h.curves[h.find(std::string(part) + "_lower")].vertices;
    CHECK(up.front() == lo.front());
    CHECK(up.back() == lo.back());
    CHECK(up.size() > 2);
  }
  // Left is the face's left (+X); the silhouette encloses both eyes.
  const Eigen::MatrixXd& V = fx.V0;
  auto mean_x = [&](const char* name) {
    double s = 0;
    for (int v : h.curves[h.find(name)].vertices) s += V(v, 0);
    return s / double(h.curves[h.find(name)].vertices.size());
  };
  CHECK(mean_x("eye_left_upper") > 1);
  CHECK(mean_x("eye_right_upper") < -1);
  CHECK(mean_x("ear_left") > 6);
  CHECK(mean_x("brow_right") < -1);
  double sx0 = 1e9, sx1 = -1e9;
  for (int v : h.curves[0].vertices) {
    sx0 = std::min(sx0, V(v, 0));
    sx1 = std::max(sx1, V(v, 0));
  }
  CHECK(sx0 < -6.5);
  CHECK(sx1 > 6.5);
}

TEST_CASE("the committed handles are what the generator makes", "[handles]") {
  const auto& fx = fixture();
  const IctModel& m = test_ict_model();
  CurveHandles g;
  std::string error;
  REQUIRE(curve_handles_generate(fx.V0, fx.F, m.landmarks68, g, error));
  REQUIRE(g.curves.size() == fx.handles.curves.size());
  for (size_t i = 0; i < g.curves.size(); ++i)
    CHECK(g.curves[i].vertices == fx.handles.curves[i].vertices);
}

TEST_CASE("handle loader refuses malformed files", "[handles]") {
  const auto& fx = fixture();
  const std::string dir = test_temp_dir("handles_bad");
  const std::string good = committed_text();
  REQUIRE(!good.empty());
  auto try_load = [&](const std::string& text, std::string& error) {
    std::ofstream(dir + "/h.txt") << text;
    CurveHandles h;
    return read_curve_handles(dir + "/h.txt", fx.F, h, error);
  };
  std::string error;
  REQUIRE(try_load(good, error));
  SECTION("truncated") {
    CHECK_FALSE(try_load(good.substr(0, good.size() * 2 / 3), error));
    CHECK(error.find("h.txt") != std::string::npos);
  }
  SECTION("empty") {
    CHECK_FALSE(try_load("", error));
    CHECK(error.find("empty") != std::string::npos);
  }
  SECTION("vertex out of range") {
    std::string b = good;
    const size_t p = b.find("brow_left feature open ");
    REQUIRE(p != std::string::npos);
    const size_t q = b.find(' ', b.find(' ', p + 23) + 1);  // after the count, first id
    b.insert(q + 1, "99999");
    CHECK_FALSE(try_load(b, error));
    CHECK(error.find("out of range") != std::string::npos);
  }
  SECTION("not an edge path") {
    std::string b = good;
    const size_t p = b.find("nose feature open ");
    REQUIRE(p != std::string::npos);
    // Swap the first id for a far-away vertex (the top of the silhouette).
    const size_t q = b.find(' ', p + 18) + 1;
    const size_t e = b.find(' ', q);
    b.replace(q, e - q, std::to_string(fx.handles.curves[0].vertices[0]));
    CHECK_FALSE(try_load(b, error));
    CHECK(error.find("not joined by an edge") != std::string::npos);
  }
  SECTION("corners not shared") {
    CurveHandles h = fx.handles;
    std::swap(h.curves[3].vertices.front(), h.curves[3].vertices.back());
    CHECK_FALSE(curve_handles_validate(h, Eigen::MatrixXi(), error));
  }
}

TEST_CASE("curve_handle_vertices: every curve's vertices, ascending, each once", "[handles]") {
  CurveHandles h;
  h.curves = {{"a", CurveKind::silhouette, true, {5, 3, 9}}, {"b", CurveKind::feature, false, {9, 1, 3}}};
  CHECK(curve_handle_vertices(h) == std::vector<int>{1, 3, 5, 9});
  CHECK(curve_handle_vertices(CurveHandles{}).empty());
}

TEST_CASE("curve_handle_normal: the neighbours' chord turned a quarter left, one-sided at open ends", "[handles]") {
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(4, 3);
  V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 2, 1, 0;
  const CurveHandle open{"a", CurveKind::feature, false, {0, 1, 2, 3}};
  CHECK(curve_handle_normal(open, V, 1).isApprox(Eigen::Vector2d(0, 1)));   // chord 0 -> 2 along +x
  CHECK(curve_handle_normal(open, V, 0).isApprox(Eigen::Vector2d(0, 1)));   // one-sided: 0 -> 1
  CHECK(curve_handle_normal(open, V, 3).isApprox(Eigen::Vector2d(-1, 0)));  // one-sided: 2 -> 3 along +y
  const CurveHandle closed{"b", CurveKind::silhouette, true, {0, 1, 3}};
  CHECK(curve_handle_normal(closed, V, 0).isApprox(Eigen::Vector2d(1, -1).normalized()));  // chord 3 -> 1
  const CurveHandle flat{"c", CurveKind::feature, false, {1, 1, 1}};
  CHECK(curve_handle_normal(flat, V, 1).isZero());
}
