#include "engine/offline/face_sets.h"
#include "engine/offline/face_drawings_eval.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "base/file.h"
#include "engine/face_model.h"
#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/render_sketch.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::engine;

namespace {

FaceSet small_set(int count) {
  const geom::IctModel& ict = test_ict_model();
  geom::CurveHandles h;
  std::string error;
  REQUIRE(read_curve_handles(default_handles_path(), geom::ict_template_faces(ict), h, error));
  geom::FaceSampleSpec spec;
  spec.seed = kIndependentFacesSeed, spec.recipe_fraction = 0, spec.max_blendshapes = 3;
  spec.exaggerated_fraction = 0;  // the Poisson set-up is the slow part; face_sample's own tests cover it
  FaceSet set;
  REQUIRE(face_set_make(ict, h, spec, 5, count, 2, set, error));
  return set;
}

}  // namespace

TEST_CASE("a face set round-trips through its JSON and says where the landmarks are", "[face_sets]") {
  const FaceSet set = small_set(3);
  REQUIRE(set.faces.size() == 3);
  CHECK(set.faces[0].id == "face_005");
  const std::string path = test_temp_dir("face_sets") + "/faces.json";
  std::string error;
  REQUIRE(face_set_write(path, set, error));
  FaceSet back;
  REQUIRE(face_set_read(path, back, error));
  REQUIRE(back.faces.size() == 3);
  CHECK(back.spec.seed == kIndependentFacesSeed);
  for (size_t i = 0; i < 3; ++i) {
    const FaceSetFace &a = set.faces[i], &b = back.faces[i];
    CHECK(a.id == b.id);
    CHECK((a.sample.identity - b.sample.identity).cwiseAbs().maxCoeff() == 0);  // stored already rounded
    CHECK((a.sample.expression - b.sample.expression).cwiseAbs().maxCoeff() == 0);
    CHECK((a.landmarks - b.landmarks).cwiseAbs().maxCoeff() <= 0.0006);
    CHECK(a.outline.rows() == b.outline.rows());
    // Up to 3 blendshapes, no recipe.
    CHECK((b.sample.expression.array() != 0).count() <= 3);
    CHECK(b.sample.recipe == -1);
  }
  // The landmarks are the face's: the nose tip (30) below the eyes (36, 45), the
  // face's right eye on the picture's left, all on the canvas.
  const Eigen::MatrixX2d& L = back.faces[0].landmarks;
  CHECK(L(30, 1) > L(36, 1));
  CHECK(L(36, 0) < L(45, 0));
  CHECK(L.minCoeff() > 0);
  CHECK(L.maxCoeff() < geom::kSketchSize);
  // Rebuilding the meshes from the stored weights puts the landmarks back where they were.
  std::vector<Eigen::MatrixXd> meshes;
  REQUIRE(face_set_meshes(test_ict_model(), back, 2, meshes, error));
  CHECK((face_set_project(meshes[1], test_ict_model().landmarks68) - back.faces[1].landmarks).cwiseAbs().maxCoeff() <
        0.001);
}

TEST_CASE("face_set_read refuses malformed sets with the reason", "[face_sets]") {
  const std::string dir = test_temp_dir("face_sets_bad");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  FaceSet s;
  std::string error;
  CHECK_FALSE(face_set_read(dir + "/missing.json", s, error));
  CHECK_FALSE(face_set_read(write("a.json", "{\"format\": "), s, error));
  CHECK(error.find("not valid JSON") != std::string::npos);
  CHECK_FALSE(face_set_read(write("a2.json", R"({"format": "sketch2face face set", "format": "x"})"), s, error));
  CHECK(error.find("appears twice") != std::string::npos);
  CHECK_FALSE(face_set_read(write("a3.json", "[1, 2]"), s, error));
  CHECK(error.find("not a JSON object") != std::string::npos);
  CHECK_FALSE(face_set_read(write("b.json", R"({"format": "sketch2face face set", "version": 9})"), s, error));
  CHECK(error.find("version") != std::string::npos);
  const std::string head = R"({"format": "sketch2face face set", "version": 1, "n_identity": 2, "n_expression": 1, )";
  CHECK_FALSE(face_set_read(write("c.json", head + R"("faces": []})"), s, error));
  CHECK(error.find("non-empty") != std::string::npos);
  std::string pts = "[";
  for (int i = 0; i < 68; ++i) pts += std::string(i ? ", " : "") + "[1, 2]";
  pts += "]";
  const std::string good = R"({"id": "f", "sigma": 1, "exaggeration": 1, "identity": [0.5, 1], "expression": [0],
                                "landmarks": )" + pts + R"(, "outline": [[1, 1], [2, 2], [3, 1]]})";
  REQUIRE(face_set_read(write("ok.json", head + "\"faces\": [" + good + "]}"), s, error));
  CHECK(s.faces[0].sample.identity(1) == 1.0);
  // Wrong counts, a path as id, a repeated id, a string for a number.
  std::string bad = good;
  bad.replace(bad.find("[0.5, 1]"), 8, "[0.5]");
  CHECK_FALSE(face_set_read(write("d.json", head + "\"faces\": [" + bad + "]}"), s, error));
  CHECK(error.find("face 0") != std::string::npos);
  bad = good;
  bad.replace(bad.find("\"f\""), 3, "\"../x\"");
  CHECK_FALSE(face_set_read(write("e.json", head + "\"faces\": [" + bad + "]}"), s, error));
  CHECK(error.find("plain file name") != std::string::npos);
  CHECK_FALSE(face_set_read(write("f.json", head + "\"faces\": [" + good + ", " + good + "]}"), s, error));
  CHECK(error.find("used twice") != std::string::npos);
  bad = good;
  bad.replace(bad.find("\"sigma\": 1"), 10, "\"sigma\": \"1\"");
  CHECK_FALSE(face_set_read(write("g.json", head + "\"faces\": [" + bad + "]}"), s, error));
  bad = good;
  bad.replace(bad.find(pts), pts.size(), "[[1, 2]]");
  CHECK_FALSE(face_set_read(write("h.json", head + "\"faces\": [" + bad + "]}"), s, error));
  CHECK(error.find("68") != std::string::npos);
}

TEST_CASE("mesh_error: a uniform shift is its length in each unit", "[face_sets]") {
  FaceMetric m;
  m.mm_per_unit = 8.0;
  m.face_region.assign(kIctFrontVertices + 10, 0);
  m.face_region[3] = 1, m.region_count = 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(kIctFrontVertices + 10, 3), B = A;
  B.col(0).setConstant(0.3);  // 0.3 cm
  B.bottomRows(10).col(0).setConstant(1.3);  // beyond the front vertices
  const MeshError e = mesh_error(m, B, A);
  CHECK(e.ict_mm == Approx(3.0));
  CHECK(e.face_mm == Approx(2.4));
  CHECK(e.mm == Approx(8.0 * (0.3 * kIctFrontVertices + 13.0) / (kIctFrontVertices + 10)));
}

TEST_CASE("truth_to_ink_px: 0 for the face's own lines, the shift for lines drawn a few pixels off", "[face_sets]") {
  const geom::IctModel& ict = test_ict_model();
  geom::CurveHandles h;
  std::string error;
  REQUIRE(read_curve_handles(default_handles_path(), geom::ict_template_faces(ict), h, error));
  const Eigen::MatrixXd V =
      geom::ict_synthesize(ict, Eigen::VectorXd::Zero(ict.n_identity), Eigen::VectorXd::Zero(ict.n_expression));
  geom::SketchLines lines;
  REQUIRE(geom::sketch_handle_lines(h, V, lines, error));
  geom::Image own = geom::sketch_canvas();
  geom::rasterize_sketch_lines(lines, own);
  double px = -1;
  std::vector<double> by_curve;
  REQUIRE(truth_to_ink_px(h, V, own, px, error, &by_curve));
  CHECK(px == 0.0);
  REQUIRE(by_curve.size() == h.curves.size());
  for (size_t c = 0; c < h.curves.size(); ++c)
    CHECK(by_curve[c] == (h.curves[c].kind == geom::CurveKind::wrinkle ? -1.0 : 0.0));
  // The same lines 4 px to the right: the true lines' pixels lie about 4 px from
  // the ink, less where a line runs along the shift.
  for (geom::SketchCurve& c : lines) c.points.col(0).array() += 4.0;
  geom::Image moved = geom::sketch_canvas();
  geom::rasterize_sketch_lines(lines, moved);
  REQUIRE(truth_to_ink_px(h, V, moved, px, error, &by_curve));
  CHECK(px > 1.5);
  CHECK(px < 4.0);
  // A curve drawn alone is scored on its own pixels: the silhouette's steep
  // sides are about 4 px off, its top and chin less.
  const int sil = h.find("silhouette");
  REQUIRE(sil >= 0);
  CHECK(by_curve[size_t(sil)] > 2.0);
  CHECK(by_curve[size_t(sil)] < 4.0);
  CHECK_FALSE(truth_to_ink_px(h, V, geom::sketch_canvas(), px, error));  // no ink at all
}
