#include "geom/sketch/shape_code.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <memory>

#include "geom/sketch/render_sketch.h"
#include "base/rng.h"
#include "geom/sketch_fixture.h"

using namespace s2f;
using namespace s2f::geom;
using s2f::sketch_test::face;
using s2f::sketch_test::fixture;

namespace {

// A small database on the template: `I` random identities x 5 expressions.
const FaceDatabase& small_db() {
  static std::unique_ptr<FaceDatabase> db;
  if (!db) {
    db = std::make_unique<FaceDatabase>();
    const char* expr[] = {"neutral", "smile", "surprise", "frown", "jaw_open"};
    const int I = 6, E = 5;
    db->n_rows = I;
    db->n_expressions = E;
    db->n_coords = 3L * kTemplateVertices;
    db->vertices.resize(size_t(I) * E * db->n_coords);
    Rng rng(11);
    for (int i = 0; i < I; ++i) {
      Eigen::VectorXd id(test_ict_model().n_identity);
      for (long k = 0; k < id.size(); ++k) id(k) = rng.normal();
      for (int e = 0; e < E; ++e) {
        const Eigen::MatrixXd V = face(expr[e], id);
        float* out = db->vertices.data() + (long(i) * E + e) * db->n_coords;
        for (long v = 0; v < V.rows(); ++v)
          for (int j = 0; j < 3; ++j) out[3 * v + j] = float(V(v, j));
      }
    }
  }
  return *db;
}

Eigen::MatrixXd db_mesh(const FaceDatabase& db, int i, int e) {
  Eigen::MatrixXd V(kTemplateVertices, 3);
  const float* m = db.mesh(i, e);
  for (long v = 0; v < V.rows(); ++v)
    for (int j = 0; j < 3; ++j) V(v, j) = m[3 * v + j];
  return V;
}

}  // namespace

TEST_CASE("shape samples: fixed count, independent of stroke direction and start", "[shape]") {
  const auto& fx = fixture();
  SketchLines lines;
  std::string error;
  REQUIRE(sketch_handle_lines(fx.handles, face("smile"), lines, error));
  Eigen::VectorXf s, present;
  REQUIRE(shape_samples(fx.handles, lines, s, present, error));
  CHECK(s.size() == 2 * (kShapeSamplesSilhouette + 11 * kShapeSamplesFeature));
  CHECK(present.minCoeff() == 1);
  // Redraw every stroke backwards, the silhouette from another start.
  SketchLines r = lines;
  for (auto& c : r) c.points = Eigen::MatrixX2d(c.points.colwise().reverse());
  const long n0 = r[0].points.rows();
  Eigen::MatrixX2d rot(n0, 2);
  for (long i = 0; i < n0; ++i) rot.row(i) = r[0].points.row((i + 17) % n0);
  r[0].points = rot;
  Eigen::VectorXf s2, p2;
  REQUIRE(shape_samples(fx.handles, r, s2, p2, error));
  CHECK((s2 - s).cwiseAbs().maxCoeff() < 1e-3);
  // A missing curve is marked, not invented.
  SketchLines m = lines;
  m.erase(m.begin() + 9);  // ear_left
  REQUIRE(shape_samples(fx.handles, m, s2, p2, error));
  CHECK(p2.sum() == Approx(double(s.size() - 2 * kShapeSamplesFeature)));
}

TEST_CASE("the shape fit recovers the code of a rendered sketch", "[shape]") {
  const auto& fx = fixture();
  const FaceDatabase& db = small_db();
  ShapeModel model;
  std::string error;
  REQUIRE(shape_model_build(db, fx.handles, model, error, db.n_rows, db.n_expressions, 1));
  CHECK(model.bilinear.n() == 2 * shape_sample_total(fx.handles));
  for (auto [i, e] : {std::pair{0, 0}, {3, 2}, {5, 4}, {2, 1}}) {
    SketchLines lines;
    REQUIRE(sketch_handle_lines(fx.handles, db_mesh(db, i, e), lines, error));
    ShapeFitResult fit;
    REQUIRE(shape_code_fit(model, lines, fit, error, 40, 0.0));
    REQUIRE(fit.code.size() == db.n_rows + db.n_expressions);
    CHECK(fit.rms_pixels < 0.05);
    CHECK(fit.curves_present == 12);
    // Full-rank model: the code is the database row up to u s, v / s.
    const Eigen::VectorXf u = fit.code.head(db.n_rows), v = fit.code.tail(db.n_expressions);
    const Eigen::MatrixXf got = u * v.transpose();
    const Eigen::MatrixXf want = model.bilinear.mode_id.row(i).transpose().cast<float>() *
                                 model.bilinear.mode_ex.row(e).cast<float>();
    CHECK((got - want).norm() < 1e-3 * want.norm() + 1e-4);
    CHECK(v.norm() == Approx(model.v_mean.norm()).epsilon(1e-4));
  }
}

TEST_CASE("truncated shape model: small 2D error on rendered and augmented sketches", "[shape]") {
  const auto& fx = fixture();
  const FaceDatabase& db = small_db();
  ShapeModel model;
  std::string error;
  REQUIRE(shape_model_build(db, fx.handles, model, error, 4, 3, 1));
  SketchLines lines;
  REQUIRE(sketch_handle_lines(fx.handles, db_mesh(db, 1, 1), lines, error));
  ShapeFitResult fit;
  REQUIRE(shape_code_fit(model, lines, fit, error));
  CHECK(fit.code.size() == 7);
  CHECK(fit.rms_pixels < 3.0);
  // With lines missing (an eye, the ears) the fit still places the others.
  SketchLines part;
  for (const auto& l : lines)
    if (l.handle != 3 && l.handle != 9 && l.handle != 10) part.push_back(l);
  ShapeFitResult fit2;
  REQUIRE(shape_code_fit(model, part, fit2, error));
  CHECK(fit2.curves_present == 9);
  CHECK(fit2.rms_pixels < 3.0);
}

TEST_CASE("shape fit and model files refuse bad input", "[shape]") {
  const auto& fx = fixture();
  const FaceDatabase& db = small_db();
  ShapeModel model;
  std::string error;
  REQUIRE(shape_model_build(db, fx.handles, model, error, 3, 2, 1));
  ShapeFitResult fit;
  CHECK_FALSE(shape_code_fit(model, SketchLines(), fit, error));
  CHECK(error.find("no silhouette or feature") != std::string::npos);
  SketchLines lines;
  REQUIRE(sketch_handle_lines(fx.handles, db_mesh(db, 0, 0), lines, error));
  lines[2].points(3, 0) = NAN;
  CHECK_FALSE(shape_code_fit(model, lines, fit, error));
  CHECK(error.find("non-finite") != std::string::npos);
  lines[2].points(3, 0) = 10;
  lines[2].handle = 99;
  CHECK_FALSE(shape_code_fit(model, lines, fit, error));
  // Ranks larger than the database.
  CHECK_FALSE(shape_model_build(db, fx.handles, model, error, 50, 16, 1));
  FaceDatabase empty;
  CHECK_FALSE(shape_model_build(empty, fx.handles, model, error));
  // Round trip through a file gives the same fit.
  REQUIRE(shape_model_build(db, fx.handles, model, error, 3, 2, 1));
  const std::string dir = test_temp_dir("shape_model");
  REQUIRE(write_shape_model(dir + "/m.bin", model, error));
  ShapeModel back;
  REQUIRE(read_shape_model(dir + "/m.bin", fx.handles, back, error));
  REQUIRE(sketch_handle_lines(fx.handles, db_mesh(db, 2, 3), lines, error));
  ShapeFitResult f1, f2;
  REQUIRE(shape_code_fit(model, lines, f1, error));
  REQUIRE(shape_code_fit(back, lines, f2, error));
  CHECK(f1.code == f2.code);
  { std::ofstream(dir + "/bad.bin") << "garbage"; }
  CHECK_FALSE(read_shape_model(dir + "/bad.bin", fx.handles, back, error));
}
