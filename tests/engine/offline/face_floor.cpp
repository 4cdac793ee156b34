#include "engine/offline/face_floor.h"

#include <catch2/catch.hpp>

#include "engine/face_model.h"
#include "test_util.h"

using namespace s2f;

namespace {

engine::FloorOptions small_floor(engine::FloorExpressions e) {
  engine::FloorOptions o;
  o.ict_dir = test_ict_dir();
  o.handles_path = engine::default_handles_path();
  o.expressions = e;
  o.identities = 3;  // 12 identity rows: seconds, not minutes
  o.new_faces = 24;
  o.db_meshes = 12;
  return o;
}

}  // namespace

TEST_CASE("the floor of a full-rank model is zero on the meshes it was built from", "[floor]") {
  engine::FloorOptions o = small_floor(engine::FloorExpressions::recipes);
  o.r_id = {12}, o.r_ex = {25}, o.rounds = 30;
  engine::FloorReport r;
  std::string error;
  REQUIRE(engine::face_floor(o, r, error));
  REQUIRE(r.rows.size() == 1);
  CHECK(r.identities == 12);
  CHECK(r.expressions == 25);
  CHECK(r.rows[0].db_mm < 0.05);
  CHECK(r.rows[0].new_mm > 10 * r.rows[0].db_mm);  // new identities lie outside 3 identities' span
}

TEST_CASE("blendshape axis: the floor on new faces falls with the expression modes and beats the recipes", "[floor]") {
  engine::FloorOptions o = small_floor(engine::FloorExpressions::blendshapes);
  o.r_id = {12}, o.r_ex = {8, 16, 54};
  engine::FloorReport b;
  std::string error;
  REQUIRE(engine::face_floor(o, b, error));
  REQUIRE(b.rows.size() == 3);
  CHECK(b.expressions == 54);
  CHECK(b.rows[1].new_mm < b.rows[0].new_mm);
  CHECK(b.rows[2].new_mm < b.rows[1].new_mm);
  o.expressions = engine::FloorExpressions::recipes;
  o.r_ex = {16};
  engine::FloorReport rec;
  REQUIRE(engine::face_floor(o, rec, error));
  CHECK(b.rows[1].new_mm < rec.rows[0].new_mm);  // 16 modes of the blendshapes against 16 of the recipes
}

TEST_CASE("the floor refuses mode counts beyond the tensor", "[floor]") {
  engine::FloorOptions o = small_floor(engine::FloorExpressions::recipes);
  engine::FloorReport r;
  std::string error;
  o.r_id = {10}, o.r_ex = {26};
  CHECK_FALSE(engine::face_floor(o, r, error));
  CHECK(error.find("expression modes must be 1..25") != std::string::npos);
  CHECK(r.bad_options);  // a usage error, not a failed run
  o.r_ex = {16}, o.r_id = {13};
  CHECK_FALSE(engine::face_floor(o, r, error));
  CHECK(error.find("identity modes must be 1..12") != std::string::npos);
  CHECK(r.bad_options);
  o.r_id = {10}, o.identities = 0;
  CHECK_FALSE(engine::face_floor(o, r, error));
  CHECK(error.find("1..150 identities") != std::string::npos);
  CHECK(r.bad_options);
  o.identities = 3, o.ict_dir = "/nonexistent";  // the options are fine, the ICT data is missing
  CHECK_FALSE(engine::face_floor(o, r, error));
  CHECK_FALSE(r.bad_options);
}
