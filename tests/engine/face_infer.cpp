// Inference on sketches that are not the renderer's (freehand ones, and
// held-out faces redrawn in another hand): the committed networks through face_infer.
#include "engine/face_infer.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "engine/face_fit.h"
#include "engine/model_folder.h"
#include "engine/face_fixture.h"
#include "engine/offline/face_eval.h"
#include "geom/sketch/rasterize_sketch.h"
#include "base/rng.h"
#include "base/source_dirs.h"

using namespace s2f;
using namespace s2f::geom;
using s2f::face_test::committed;
using s2f::face_test::face_data;

namespace {

engine::FaceInfer& infer_models() {
  static engine::FaceInfer* fi = nullptr;
  if (!fi) {
    auto* p = new engine::FaceInfer;
    std::string error;
    if (!engine::face_infer_load(engine::model_folder(""), committed("pixel_cnn.s2fw"),
                                 committed("pixel_shape_cnn.s2fw"), *p, error))
      FAIL(error);
    fi = p;
  }
  return *fi;
}

Image read_sketch(const char* name) {
  Image img;
  std::string error;
  if (!read_png(s2f::source_dir() + "/docs/freehand/" + name, 1, img, error)) FAIL(error);
  return img;
}

// A curve redrawn by another hand than the renderer's: a wider pen, a slow
// sideways wobble along the line (the renderer deforms through a few random
// control points instead), and open lines drawn as two overlapping strokes.
void redraw_curve(const SketchCurve& c, Rng& rng, Image& img) {
  const Eigen::Index n = c.points.rows();
  if (n < 2) return;
  std::vector<double> s(size_t(n), 0.0);
  for (Eigen::Index i = 1; i < n; ++i) s[size_t(i)] = s[size_t(i - 1)] + (c.points.row(i) - c.points.row(i - 1)).norm();
  const double amplitude = rng.uniform(0.8, 1.8), wavelength = rng.uniform(30, 60), phase = rng.uniform(0, 6.2832);
  Eigen::MatrixX2d P = c.points;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d t = (c.points.row(std::min(i + 1, n - 1)) - c.points.row(std::max<Eigen::Index>(i - 1, 0))).transpose();
    if (t.norm() < 1e-9) continue;
    const Eigen::Vector2d normal(-t.y() / t.norm(), t.x() / t.norm());
    P.row(i) += (amplitude * std::sin(6.2832 * s[size_t(i)] / wavelength + phase) * normal).transpose();
  }
  const uint8_t ink = kInk;
  const double pen = 3.5;  // the renderer's is 2.5
  if (c.closed || n < 8) return rasterize_polyline(P, c.closed, pen, img, &ink);
  const Eigen::Index cut = n / 3 + rng.uniform_int(int(n / 3));
  rasterize_polyline(P.topRows(cut + 2), false, pen, img, &ink);
  rasterize_polyline(P.bottomRows(n - cut), false, pen, img, &ink);
}

}  // namespace

TEST_CASE("infer follows freehand sketches: each face's curves lie nearer its own drawing", "[face_infer]") {
  engine::FaceInfer& fi = infer_models();
  engine::FaceFit fit;
  std::string error;
  REQUIRE(engine::face_fit_precompute(fi, fit, error));
  const char* names[] = {"smile.png", "long_open.png", "wide_frown.png"};
  std::vector<Image> sketches;
  std::vector<engine::FaceInferResult> faces(3);
  std::vector<Eigen::MatrixXd> fitted(3);  // what infer gives by default
  for (int i = 0; i < 3; ++i) {
    sketches.push_back(read_sketch(names[i]));
    REQUIRE(engine::face_infer(fi, sketches.back(), faces[size_t(i)], error));
    engine::FaceFitReport report;
    REQUIRE(engine::face_fit_drawing(fi, fit, sketches.back(), faces[size_t(i)], fitted[size_t(i)], report, error));
  }
  // The fitted face clearly nearer its own drawing than the template and
  // the other drawings' faces; the networks' face alone (one snap pass)
  // nearer than the other drawings' networks' faces. Not always nearer than
  // the template: PixelShapeCNN trained on snapped inputs follows PixelCNN's
  // closed mouth on the smile (3.96 px against the template's 3.49; the
  // labelled-input network was at 3.38), which the fit takes to 2.22.
  for (int i = 0; i < 3; ++i) {
    const engine::FaceInferResult& f = faces[size_t(i)];
    double own_fit = 0;
    REQUIRE(engine::face_sketch_distance(fi.handles, fitted[size_t(i)], sketches[size_t(i)], own_fit, error));
    INFO(names[i] << ": its fitted face " << own_fit << " px, its networks' face " << f.sketch_px
                  << " px, the template face " << f.template_px << " px");
    CHECK(own_fit < 0.85 * f.template_px);
    for (int j = 0; j < 3; ++j) {  // another drawing's face on this drawing
      if (j == i) continue;
      double other = 0, other_fit = 0;
      REQUIRE(engine::face_sketch_distance(fi.handles, faces[size_t(j)].V, sketches[size_t(i)], other, error));
      REQUIRE(engine::face_sketch_distance(fi.handles, fitted[size_t(j)], sketches[size_t(i)], other_fit, error));
      INFO(names[j] << "'s face on it " << other << " px, fitted " << other_fit << " px");
      CHECK(own_fit < 0.85 * other_fit);
      CHECK(f.sketch_px < other);
    }
  }
}

TEST_CASE("infer on held-out faces redrawn in another hand comes close to them", "[face_infer]") {
  const engine::FaceData& d = face_data();
  engine::FaceInfer& fi = infer_models();
  const int n = 40;
  std::vector<int> models;
  Eigen::MatrixXf U(n, d.U.cols()), W(n, d.W.cols()), U0(n, d.U.cols()), W0(n, d.W.cols());
  Eigen::RowVectorXf u_mean = Eigen::RowVectorXf::Zero(d.U.cols()), w_mean = Eigen::RowVectorXf::Zero(d.W.cols());
  for (int m : d.train) u_mean += d.U.row(m), w_mean += d.W.row(m);
  u_mean /= float(d.train.size()), w_mean /= float(d.train.size());
  Rng rng(2026);
  std::vector<float> xyz(size_t(d.model.V_template.rows()) * 3);
  std::string error;
  std::vector<Image> sketches;
  for (int k = 0; k < n; ++k) {
    const int m = d.test[size_t(k) * d.test.size() / n];
    models.push_back(m);
    d.coords(m, xyz.data());
    SketchLines lines;
    REQUIRE(sketch_handle_lines(d.handles, engine::vertices_from_coords(xyz.data(), d.model.V_template.rows()), lines, error));
    sketches.push_back(sketch_canvas());
    for (const SketchCurve& c : lines) redraw_curve(c, rng, sketches.back());
    U0.row(k) = u_mean, W0.row(k) = w_mean;
  }
  engine::FaceFit fit;
  REQUIRE(engine::face_fit_precompute(fi, fit, error));
  // The networks' codes from the redrawn sketches with `snap_rounds` as
  // given (`out`), and their faces fitted to the drawings (`fitted`: what
  // infer gives).
  auto score = [&](int snap_rounds, engine::FaceEvalResult& out, engine::FaceEvalResult& fitted) {
    const int saved = fi.snap_rounds;
    fi.snap_rounds = snap_rounds;
    std::vector<Eigen::MatrixXd> meshes(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
      engine::FaceInferResult r;
      REQUIRE(engine::face_infer(fi, sketches[size_t(k)], r, error));
      U.row(k) = r.u.transpose(), W.row(k) = r.v.transpose();
      engine::FaceFitReport report;
      REQUIRE(engine::face_fit_drawing(fi, fit, sketches[size_t(k)], r, meshes[size_t(k)], report, error));
    }
    fi.snap_rounds = saved;
    engine::face_score_codes(d, models, U, W, 2, out);
    engine::face_score(d, models, [&](int i, Eigen::VectorXf& p) {
      const Eigen::MatrixXd& V = meshes[size_t(i)];
      for (Eigen::Index v = 0; v < V.rows(); ++v)
        for (int c = 0; c < 3; ++c) p[3 * v + c] = float(V(v, c));
    }, 2, fitted);
  };
  engine::FaceEvalResult got, got_fit, unsnapped, unsnapped_fit, mean_face;
  score(fi.snap_rounds, got, got_fit);
  score(0, unsnapped, unsnapped_fit);
  engine::face_score_codes(d, models, U0, W0, 2, mean_face);
  INFO("redrawn: " << got.mean_mm << " mm over all vertices, " << got.face_mm << " on the face (fitted "
                   << got_fit.mean_mm << ", " << got_fit.face_mm << "); without snapping " << unsnapped.mean_mm << ", "
                   << unsnapped.face_mm << " (fitted " << unsnapped_fit.mean_mm << "); mean face " << mean_face.mean_mm
                   << ", " << mean_face.face_mm);
  CHECK(got.mean_mm < 0.5 * mean_face.mean_mm);
  CHECK(got.face_mm < 0.5 * mean_face.face_mm);
  CHECK(got_fit.mean_mm < 0.4 * mean_face.mean_mm);
  CHECK(got_fit.mean_mm < got.mean_mm);  // the fit brings them nearer
  // Snapping the first face's curves onto the drawn lines is what labels them.
  CHECK(got.mean_mm < unsnapped.mean_mm);
  CHECK(got_fit.mean_mm < unsnapped_fit.mean_mm);
}

TEST_CASE("infer refuses empty and wrongly sized sketches", "[face_infer]") {
  engine::FaceInfer& fi = infer_models();
  engine::FaceInferResult r;
  std::string error;
  CHECK_FALSE(engine::face_infer(fi, sketch_canvas(), r, error));
  CHECK(error.find("empty") != std::string::npos);
  CHECK_FALSE(engine::face_infer(fi, Image(100, 80, 1, kPaper), r, error));
  CHECK(error.find("256 x 256") != std::string::npos);
}

TEST_CASE("sketch_check_plausible refuses black, noise and specks, inverts light lines on dark", "[infer]") {
  std::string note, error;
  Image black(kSketchSize, kSketchSize, 1, 0);
  CHECK_FALSE(engine::sketch_check_plausible(black, note, error));
  CHECK(error.find("all dark") != std::string::npos);
  Image white = sketch_canvas();
  CHECK_FALSE(engine::sketch_check_plausible(white, note, error));
  CHECK(error.find("empty") != std::string::npos);
  Rng rng(3);
  Image noise = sketch_canvas(), specks = sketch_canvas();
  for (size_t i = 0; i < noise.pixels.size(); ++i) {
    noise.pixels[i] = rng.uniform() < 0.5 ? kInk : kPaper;
    specks.pixels[i] = rng.uniform() < 0.03 ? kInk : kPaper;
  }
  CHECK_FALSE(engine::sketch_check_plausible(noise, note, error));
  CHECK(error.find("not a line drawing") != std::string::npos);
  CHECK_FALSE(engine::sketch_check_plausible(specks, note, error));
  CHECK(error.find("connected lines") != std::string::npos);
  // A face-like drawing passes untouched; its negative is inverted, and said so.
  Image lines = sketch_canvas();
  Eigen::MatrixX2d ring(64, 2);
  for (int k = 0; k < 64; ++k) ring.row(k) << 128 + 80 * std::cos(k * M_PI / 32), 128 + 100 * std::sin(k * M_PI / 32);
  rasterize_stroke(ring, true, lines);
  Image same = lines;
  REQUIRE(engine::sketch_check_plausible(same, note, error));
  CHECK(note.empty());
  CHECK(same.pixels == lines.pixels);
  Image negative = lines;
  for (uint8_t& p : negative.pixels) p = uint8_t(255 - p);
  REQUIRE(engine::sketch_check_plausible(negative, note, error));
  CHECK(note.find("inverted") != std::string::npos);
  CHECK(negative.pixels == lines.pixels);
  Image small(64, 64, 1, 255);
  CHECK_FALSE(engine::sketch_check_plausible(small, note, error));
  CHECK(error.find("256 x 256") != std::string::npos);
}
