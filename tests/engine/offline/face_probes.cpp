// Linear probes of the shape inputs (engine/offline/face_probes.h).
#include <catch2/catch.hpp>

#include "engine/model_folder.h"
#include "engine/offline/face_probes.h"

using namespace s2f;

TEST_CASE("linear probes: the handles' exact positions hold the face, the shape code least", "[face_probes]") {
  engine::FaceDataOptions o;
  o.model_dir = engine::model_folder("");
  o.cache_interpolated = false;
  o.train_interpolated = false;
  o.fresh_train = 400;
  o.new_faces = 60;
  engine::FaceData d;
  std::string error;
  REQUIRE(engine::face_data_load(o, d, error));
  engine::FaceEvalResult mean;
  engine::face_score_mean_face(d, d.test_new, 2, mean);
  std::vector<engine::FaceProbe> probes;
  REQUIRE(engine::face_probes(d, engine::FaceProbeOptions{}, probes, error));
  REQUIRE(probes.size() == 6);
  auto mm = [&](const std::string& input, const std::string& lines) {
    for (const engine::FaceProbe& p : probes)
      if (p.input == input && p.lines == lines) return p.result.ict_face_mm;
    FAIL("no probe " + input + " / " + lines);
    return 0.0;
  };
  for (const engine::FaceProbe& p : probes) {
    INFO(p.result.name << ": " << p.result.ict_face_mm << " mm, the mean face " << mean.ict_face_mm);
    CHECK(p.result.models == 60);
    CHECK(p.result.ict_face_mm < mean.ict_face_mm);  // every input says something of the face
  }
  CHECK(probes[0].features == 1204);  // x, y of the 602 handle vertices
  CHECK(mm("handles_xy", "exact") < mm("handles_xy", "exact+0.5mm"));
  CHECK(mm("handles_xy", "exact+0.5mm") < mm("curve_samples", "clean"));
  CHECK(mm("curve_samples", "clean") < mm("shape_code", "clean"));
  CHECK(mm("curve_samples", "augmented") < mm("shape_code", "augmented"));
  // Without fresh faces there is nothing to fit on.
  engine::FaceData empty;
  std::vector<engine::FaceProbe> none;
  CHECK_FALSE(engine::face_probes(empty, engine::FaceProbeOptions{}, none, error));
  CHECK(error.find("fresh training faces") != std::string::npos);
}
