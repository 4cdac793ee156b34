#include "engine/offline/face_front_floor.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "engine/face_model.h"
#include "test_util.h"

using namespace s2f;

namespace {

engine::FrontFloorOptions small_front_floor() {
  engine::FrontFloorOptions o;
  o.ict_dir = test_ict_dir();
  o.handles_path = engine::default_handles_path();
  o.faces = 40;
  o.noise_px = {0.01, 1, 4, 1000};
  return o;
}

const engine::FrontFloorRow& row(const engine::FrontFloorReport& r, engine::FrontSeen seen, bool given, double noise) {
  for (const engine::FrontFloorRow& x : r.rows)
    if (x.seen == seen && x.expression_given == given && x.noise_px == noise) return x;
  FAIL("no row");
  return r.rows.front();
}

}  // namespace

TEST_CASE("what a front view tells: exact x, y of every face vertex give back a face of ICT's space", "[front_floor]") {
  const engine::FrontFloorOptions o = small_front_floor();
  engine::FrontFloorReport r;
  std::string error;
  REQUIRE(engine::face_front_floor(o, r, error));
  REQUIRE(r.faces == 40);
  REQUIRE(r.in_space > 10);
  REQUIRE(r.in_space < 40);  // the split's strong and exaggerated faces are there too
  REQUIRE(r.rows.size() == 3 * 2 * 4);
  CHECK(r.observations[0] > 500);                       // one number per curve point
  CHECK(r.observations[2] == 2 * 9409);                 // x and y of every face vertex
  CHECK(r.observations[1] < r.observations[2] / 10);
  using S = engine::FrontSeen;
  // 100 identity modes seen through 18,818 exact numbers: the posterior mean is the face.
  CHECK(row(r, S::all, true, 0.01).in_space_mm < 0.05);
  // Exaggerated faces lie outside ICT's linear space, so no linear reader gets them back.
  CHECK(row(r, S::all, true, 0.01).mm > 0.3);
  for (S seen : {S::curves, S::handles, S::all})
    for (bool given : {true, false}) {
      // Noisier drawings tell less.
      CHECK(row(r, seen, given, 0.01).in_space_mm < row(r, seen, given, 1).in_space_mm);
      CHECK(row(r, seen, given, 1).in_space_mm < row(r, seen, given, 4).in_space_mm);
      CHECK(row(r, seen, given, 4).in_space_mm < row(r, seen, given, 1000).in_space_mm);
      const engine::FrontFloorRow& x = row(r, seen, given, 1);
      CHECK(x.plane_mm < x.mm);
      CHECK(x.depth_mm < x.mm);
      CHECK(x.in_space_rms_mm >= x.in_space_mm);  // RMS is at least the mean
    }
  // More numbers seen, nearer; the expression handed over, nearer.
  for (double noise : {1.0, 4.0}) {
    CHECK(row(r, S::all, true, noise).in_space_mm < row(r, S::handles, true, noise).in_space_mm);
    CHECK(row(r, S::handles, true, noise).in_space_mm < row(r, S::curves, true, noise).in_space_mm);
    CHECK(row(r, S::curves, true, noise).in_space_mm < row(r, S::curves, false, noise).in_space_mm);
  }
  // Seen through 1000 px of noise, the answer is the prior's mean: ICT's mean face.
  const engine::FrontFloorRow& blind = row(r, S::curves, false, 1000);
  CHECK(std::abs(blind.in_space_mm - r.mean_face_in_space_mm) < 0.02 * r.mean_face_in_space_mm);
  CHECK(std::abs(blind.mm - r.mean_face_mm) < 0.02 * r.mean_face_mm);
}

TEST_CASE("what a front view tells: the same faces and noise give the same figures", "[front_floor]") {
  engine::FrontFloorOptions o = small_front_floor();
  o.faces = 6, o.noise_px = {1};
  engine::FrontFloorReport a, b;
  std::string error;
  REQUIRE(engine::face_front_floor(o, a, error));
  o.threads = 1;
  REQUIRE(engine::face_front_floor(o, b, error));
  REQUIRE(a.rows.size() == b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) CHECK(a.rows[i].mm == b.rows[i].mm);
}

TEST_CASE("what a front view tells: options out of range and a missing set are refused", "[front_floor]") {
  std::string error;
  engine::FrontFloorReport r;
  for (int bad = 0; bad < 4; ++bad) {
    engine::FrontFloorOptions o = small_front_floor();
    if (bad == 0) o.noise_px = {1, 0};
    if (bad == 1) o.noise_px = {};
    if (bad == 2) o.faces = 0;
    if (bad == 3) o.blendshape_sd = 0;
    CHECK_FALSE(engine::face_front_floor(o, r, error));
    CHECK(r.bad_options);
  }
  engine::FrontFloorOptions o = small_front_floor();
  o.faces_json = "/nonexistent/faces.json";
  CHECK_FALSE(engine::face_front_floor(o, r, error));
  CHECK_FALSE(r.bad_options);
  CHECK(error.find("/nonexistent/faces.json") != std::string::npos);
}

TEST_CASE("what a front view tells: curves left out are not seen, and tell nothing", "[front_floor]") {
  engine::FrontFloorOptions o = small_front_floor();
  o.faces = 12, o.noise_px = {1};
  engine::FrontFloorReport all, no_ears;
  std::string error;
  REQUIRE(engine::face_front_floor(o, all, error));
  o.leave_out = {"ear_left", "ear_right"};
  REQUIRE(engine::face_front_floor(o, no_ears, error));
  CHECK(no_ears.observations[0] < all.observations[0]);
  CHECK(no_ears.observations[1] < all.observations[1]);
  CHECK(no_ears.observations[2] == all.observations[2]);
  using S = engine::FrontSeen;
  CHECK(row(no_ears, S::curves, true, 1).in_space_mm > row(all, S::curves, true, 1).in_space_mm);
  CHECK(row(no_ears, S::all, true, 1).in_space_mm == row(all, S::all, true, 1).in_space_mm);
  o.leave_out = {"ear_left", "no_such_curve"};
  CHECK_FALSE(engine::face_front_floor(o, no_ears, error));
  CHECK(no_ears.bad_options);
  CHECK(error.find("no_such_curve") != std::string::npos);
}
