// engine/face_fit: the face deformed so its snapped curve handles land on the
// drawing, x, y only, with untrusted snaps left out.
#include "engine/face_fit.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "base/rng.h"
#include "engine/face_fixture.h"
#include "engine/model_folder.h"
#include "engine/mouth_gap.h"
#include "geom/sketch/ink_distance.h"
#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/render_sketch.h"
#include "geom/sketch/snap_to_ink.h"

using namespace s2f;
using namespace s2f::geom;
using s2f::face_test::committed;
using s2f::face_test::mouth_gap_px;

namespace {

struct Fixture {
  engine::FaceInfer fi;
  engine::FaceFit fit;
  Eigen::MatrixXd other;  // a face unlike the template: the network's face of a freehand sketch
};

Fixture& fixture() {
  static Fixture* f = nullptr;
  if (!f) {
    auto* p = new Fixture;
    std::string error;
    if (!engine::face_infer_load(engine::model_folder(""), committed("pixel_cnn.s2fw"), committed("pixel_shape_cnn.s2fw"),
                                 p->fi, error) ||
        !engine::face_fit_precompute(p->fi, p->fit, error))
      FAIL(error);
    Image smile;
    if (!read_png(s2f::source_dir() + "/docs/freehand/smile.png", 1, smile, error)) FAIL(error);
    engine::FaceInferResult r;
    if (!engine::face_infer(p->fi, smile, r, error)) FAIL(error);
    p->other = r.V;
    f = p;
  }
  return *f;
}

// The sketch of V's own silhouette and feature curves.
Image curves_sketch(const Fixture& f, const Eigen::MatrixXd& V) {
  SketchLines lines;
  std::string error;
  REQUIRE(sketch_handle_lines(f.fi.handles, V, lines, error));
  Image img = sketch_canvas();
  rasterize_sketch_lines(lines, img);
  return img;
}

// V's projected curves snapped onto `sketch`, as face_infer_staged returns them.
SketchLines snapped_onto(const Fixture& f, const Eigen::MatrixXd& V, const Image& sketch) {
  SketchLines lines;
  std::string error;
  REQUIRE(sketch_handle_lines(f.fi.handles, V, lines, error));
  for (SketchCurve& c : lines) snap_to_ink(sketch, f.fi.snap_radius_px, c.points);
  return lines;
}

// Mean canvas distance between the handle vertices of A and B (x, y).
double handle_px(const Fixture& f, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  double sum = 0;
  for (int v : f.fi.handle_vertices) sum += (A.row(v).leftCols(2) - B.row(v).leftCols(2)).norm();
  return kSketchPixelsPerCm * sum / double(f.fi.handle_vertices.size());
}

double sketch_px(const Fixture& f, const Eigen::MatrixXd& V, const Image& sketch) {
  double px = -1;
  std::string error;
  REQUIRE(engine::face_sketch_distance(f.fi.handles, V, sketch, px, error));
  return px;
}

}  // namespace

TEST_CASE("face_fit moves a face's curves onto the drawing of a wider face, depth kept", "[face_fit]") {
  Fixture& f = fixture();
  const Eigen::MatrixXd& V = f.other;
  // The drawing: the same face 4% wider and taller about the canvas centre,
  // so every handle has a known place on it (up to about 4 px away).
  Eigen::MatrixXd W = V;
  W.col(0) *= 1.04;
  W.col(1) = (W.col(1).array() - kSketchModelY0) * 1.04 + kSketchModelY0;
  const Image sketch = curves_sketch(f, W);
  const SketchLines snapped = snapped_onto(f, V, sketch);
  Eigen::MatrixXd U;
  engine::FaceFitReport rep;
  std::string error;
  REQUIRE(engine::face_fit(f.fit, f.fi.handles, sketch, snapped, V, U, rep, error));
  const double before = sketch_px(f, V, sketch), after = sketch_px(f, U, sketch);
  INFO("sketch distance " << before << " -> " << after << " px; handles " << handle_px(f, V, W) << " -> "
                          << handle_px(f, U, W) << " px; trusted " << rep.trusted << " of " << rep.points);
  CHECK(before > 1.0);
  CHECK(after < 0.6 * before);
  CHECK(handle_px(f, U, W) < 0.7 * handle_px(f, V, W));
  CHECK(rep.trusted > rep.points / 2);
  CHECK(rep.trusted <= rep.on_ink);
  CHECK(rep.max_move_px <= f.fit.params.max_move_px);
  // Depth: the targets keep each handle's z, and the Laplacian coordinates'
  // z column has nothing else to move it.
  CHECK((U.col(2) - V.col(2)).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((U.leftCols(2) - V.leftCols(2)).cwiseAbs().maxCoeff() > 0.1);
}

TEST_CASE("face_fit leaves a face on a sketch of its own curves as it is", "[face_fit]") {
  Fixture& f = fixture();
  for (const Eigen::MatrixXd* V : {&f.fi.model.V_template, &f.other}) {
    const Image sketch = curves_sketch(f, *V);
    const SketchLines snapped = snapped_onto(f, *V, sketch);
    Eigen::MatrixXd U;
    engine::FaceFitReport rep;
    std::string error;
    REQUIRE(engine::face_fit(f.fit, f.fi.handles, sketch, snapped, *V, U, rep, error));
    const Eigen::VectorXd moved_px = kSketchPixelsPerCm * (U - *V).rowwise().norm();
    INFO("vertex moves: mean " << moved_px.mean() << " px, largest " << moved_px.maxCoeff() << " px; trusted "
                               << rep.trusted << " of " << rep.points);
    CHECK(rep.trusted > 0.9 * rep.points);
    // Snapping finds a stroke's middle to about half a pixel; the dead zone
    // takes most of that out.
    CHECK(rep.mean_move_px < 0.5);
    CHECK(moved_px.mean() < 0.05);
    CHECK(moved_px.maxCoeff() < 1.5);
  }
}

TEST_CASE("face_fit refuses a point that jumped onto another line", "[face_fit]") {
  Fixture& f = fixture();
  const Eigen::MatrixXd& V = f.fi.model.V_template;
  Image sketch = curves_sketch(f, V);
  SketchLines snapped = snapped_onto(f, V, sketch);
  // One silhouette point is made to land on a speck of ink 4 px to the side
  // of the drawn line: on ink and within reach, but against its neighbours.
  const int s = f.fi.handles.find("silhouette");
  REQUIRE(s >= 0);
  SketchCurve* sil = nullptr;
  for (SketchCurve& c : snapped)
    if (c.handle == s) sil = &c;
  REQUIRE(sil);
  const Eigen::Index k = sil->points.rows() / 4;
  const Eigen::RowVector2d t = sil->points.row(k + 1) - sil->points.row(k - 1);
  const Eigen::RowVector2d normal = Eigen::RowVector2d(-t.y(), t.x()).normalized();
  const Eigen::RowVector2d speck = sil->points.row(k) + 4.0 * normal;
  const uint8_t ink = kInk;
  Eigen::MatrixX2d dot(1, 2);
  dot.row(0) = speck;
  rasterize_polyline(dot, false, 2.5, sketch, &ink);
  sil->points.row(k) = speck;
  const int vertex = f.fi.handles.curves[size_t(s)].vertices[size_t(k)];
  std::string error;
  Eigen::MatrixXd U, loose_U;
  engine::FaceFitReport rep, loose_rep;
  REQUIRE(engine::face_fit(f.fit, f.fi.handles, sketch, snapped, V, U, rep, error));
  engine::FaceFit loose = f.fit;  // no rejection and no smoothing: the jump is followed
  loose.params.outlier_px = 1e9, loose.params.collide_px = -1, loose.params.min_run = 1;
  loose.params.smooth_window = 0, loose.params.dead_px = 0;
  REQUIRE(engine::face_fit(loose, f.fi.handles, sketch, snapped, V, loose_U, loose_rep, error));
  const double moved = kSketchPixelsPerCm * (U.row(vertex) - V.row(vertex)).norm();
  const double loose_moved = kSketchPixelsPerCm * (loose_U.row(vertex) - V.row(vertex)).norm();
  INFO("the jumped vertex moves " << moved << " px with rejection, " << loose_moved << " px without");
  CHECK(loose_moved > 3.0);
  CHECK(moved < 1.0);
  CHECK(rep.trusted < loose_rep.trusted);
}

TEST_CASE("face_fit refuses bad input and handles empty or NaN snaps", "[face_fit]") {
  Fixture& f = fixture();
  const Eigen::MatrixXd& V = f.other;
  const Image sketch = curves_sketch(f, f.fi.model.V_template);
  const SketchLines snapped = snapped_onto(f, V, sketch);
  std::string error;
  engine::FaceFitReport rep;
  const Eigen::MatrixXd untouched = Eigen::MatrixXd::Constant(2, 2, 7.0);
  Eigen::MatrixXd U = untouched;
  Eigen::MatrixXd bad = V;
  bad(5, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(engine::face_fit(f.fit, f.fi.handles, sketch, snapped, bad, U, rep, error));
  CHECK(error.find("non-finite") != std::string::npos);
  CHECK(U == untouched);
  CHECK_FALSE(engine::face_fit(f.fit, f.fi.handles, sketch, snapped, V.topRows(100), U, rep, error));
  CHECK_FALSE(engine::face_fit(f.fit, f.fi.handles, Image(128, 128, 1, 255), snapped, V, U, rep, error));
  SketchLines short_curve = snapped;
  short_curve[0].points.conservativeResize(short_curve[0].points.rows() - 1, 2);
  CHECK_FALSE(engine::face_fit(f.fit, f.fi.handles, sketch, short_curve, V, U, rep, error));
  CHECK(U == untouched);
  // No snaps at all, or all of them NaN: nothing to fit, the face stays.
  REQUIRE(engine::face_fit(f.fit, f.fi.handles, sketch, SketchLines(), V, U, rep, error));
  CHECK(rep.trusted == 0);
  CHECK(U == V);
  SketchLines nan_snaps = snapped;
  for (SketchCurve& c : nan_snaps) c.points.setConstant(std::numeric_limits<double>::quiet_NaN());
  REQUIRE(engine::face_fit(f.fit, f.fi.handles, sketch, nan_snaps, V, U, rep, error));
  CHECK(rep.points > 0);
  CHECK(rep.on_ink == 0);
  CHECK(U == V);
  // A blank page: nothing is on ink.
  REQUIRE(engine::face_fit(f.fit, f.fi.handles, sketch_canvas(), snapped, V, U, rep, error));
  CHECK(rep.on_ink == 0);
  CHECK(U == V);
}

TEST_CASE("face_fit is deterministic", "[face_fit]") {
  Fixture& f = fixture();
  const Image sketch = curves_sketch(f, f.other);
  const SketchLines snapped = snapped_onto(f, f.fi.model.V_template, sketch);
  Eigen::MatrixXd A, B;
  engine::FaceFitReport ra, rb;
  std::string error;
  REQUIRE(engine::face_fit(f.fit, f.fi.handles, sketch, snapped, f.fi.model.V_template, A, ra, error));
  REQUIRE(engine::face_fit(f.fit, f.fi.handles, sketch, snapped, f.fi.model.V_template, B, rb, error));
  CHECK(A == B);
  CHECK(ra.trusted == rb.trusted);
  CHECK(ra.mean_move_px == rb.mean_move_px);
}

TEST_CASE("face_fit follows a moved drawing, or keeps the face's placement when asked", "[face_fit]") {
  Fixture& f = fixture();
  const Eigen::MatrixXd& V = f.other;
  Eigen::MatrixXd W = V;  // the same face drawn 3 px to the right and 2 px up
  W.col(0).array() += 3.0 / kSketchPixelsPerCm;
  W.col(1).array() += 2.0 / kSketchPixelsPerCm;
  const Image sketch = curves_sketch(f, W);
  const SketchLines snapped = snapped_onto(f, V, sketch);
  std::string error;
  Eigen::MatrixXd follow, rigid, similar;
  engine::FaceFitReport rep;
  engine::FaceFit keep = f.fit;
  REQUIRE(engine::face_fit(f.fit, f.fi.handles, sketch, snapped, V, follow, rep, error));
  keep.params.pose = engine::FitPose::keep_rigid;
  REQUIRE(engine::face_fit(keep, f.fi.handles, sketch, snapped, V, rigid, rep, error));
  keep.params.pose = engine::FitPose::keep_similarity;
  REQUIRE(engine::face_fit(keep, f.fi.handles, sketch, snapped, V, similar, rep, error));
  const double shift = std::hypot(3.0, 2.0);
  INFO("handles move " << handle_px(f, follow, V) << " px following, " << handle_px(f, rigid, V) << " rigid kept, "
                       << handle_px(f, similar, V) << " similarity kept; the drawing is " << shift << " px away");
  // Snapping sees only the shift across each line (along a line it finds
  // nothing to move to), so the face follows part of it, and the pose it
  // takes out is estimated from those parts: less, not none, remains.
  CHECK(handle_px(f, follow, V) > 0.3 * shift);
  CHECK(handle_px(f, rigid, V) < 0.8 * handle_px(f, follow, V));
  CHECK(handle_px(f, similar, V) < 0.8 * handle_px(f, follow, V));
}

namespace {

// An ICT face of seeded random identity weights (N(0, 1)) in the model's
// linear space: a face the networks never saw, with its true depth.
Eigen::MatrixXd random_linear_face(const Fixture& f, uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(f.fi.model.linear.k());
  for (int j = 0; j < f.fi.model.linear.n_identity; ++j) w(j) = rng.normal();
  return linear_face_vertices(f.fi.model.linear, w);
}

// Mean 3D and mean depth distance (cm) over the face, ears and front of the neck (ICT vertices 0..9408).
void front_error(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double& all, double& depth) {
  all = depth = 0;
  const long n = 9409;
  for (long v = 0; v < n; ++v) all += (A.row(v) - B.row(v)).norm(), depth += std::abs(A(v, 2) - B(v, 2));
  all /= n, depth /= n;
}

}  // namespace

TEST_CASE("face_fit_model refits a face to a drawing of another face's curves, depth included", "[face_fit]") {
  Fixture& f = fixture();
  for (uint64_t seed : {11, 12}) {
    const Eigen::MatrixXd truth = random_linear_face(f, seed);
    const Image sketch = curves_sketch(f, truth);
    for (const Eigen::MatrixXd* start : {&f.fi.model.V_template, &f.other}) {
      engine::FaceFit fit = f.fit;
      fit.params.model_rounds = 8;
      fit.params.network_kappa = 0;  // the drawing alone, under ICT's prior
      Eigen::MatrixXd U;
      engine::FaceFitReport rep;
      std::string error;
      REQUIRE(engine::face_fit_model(f.fi, fit, sketch, *start, Eigen::VectorXd(), U, rep, error));
      double before, before_z, after, after_z;
      front_error(*start, truth, before, before_z);
      front_error(U, truth, after, after_z);
      INFO("seed " << seed << ": " << 10 * before << " -> " << 10 * after << " mm, depth " << 10 * before_z << " -> "
                   << 10 * after_z << " mm; " << rep.model_rounds << " rounds, " << rep.trusted << " of " << rep.points
                   << " points trusted");
      CHECK(rep.model_rounds >= 1);
      // Exact curves still leave depth partly open (2.2-2.5 mm here), but
      // what the drawn x, y say of it comes through the model.
      CHECK(after < 0.8 * before);
      CHECK(after_z < 0.9 * before_z);
      CHECK(sketch_px(f, U, sketch) < sketch_px(f, *start, sketch));
    }
  }
}

TEST_CASE("face_fit_model pulls to where the points snapped: a dead zone would leave it short of the ink", "[face_fit]") {
  Fixture& f = fixture();
  for (uint64_t seed : {13, 14}) {
    const Eigen::MatrixXd truth = random_linear_face(f, seed);
    const Image sketch = curves_sketch(f, truth);
    double err[2], depth[2], px[2];
    for (int shortened = 0; shortened < 2; ++shortened) {
      engine::FaceFit fit = f.fit;
      fit.params.model_rounds = 8;
      fit.params.network_kappa = 0;  // the drawing alone, under ICT's prior
      if (shortened) fit.params.model_smooth_window = 3, fit.params.model_dead_px = 0.5;  // the deformation's targets
      Eigen::MatrixXd U;
      engine::FaceFitReport rep;
      std::string error;
      // Started on the true face: every round's fixed point should stay near it.
      REQUIRE(engine::face_fit_model(f.fi, fit, sketch, truth, Eigen::VectorXd(), U, rep, error));
      front_error(U, truth, err[shortened], depth[shortened]);
      px[shortened] = sketch_px(f, U, sketch);
    }
    INFO("seed " << seed << ": targets as snapped " << 10 * err[0] << " mm, " << px[0] << " px; averaged and shortened "
                 << 10 * err[1] << " mm, " << px[1] << " px");
    CHECK(px[0] < px[1]);
    CHECK(err[0] < err[1]);
  }
}

TEST_CASE("face_fit_model: no rounds, no ink or bad input leave the face or refuse", "[face_fit]") {
  Fixture& f = fixture();
  const Eigen::MatrixXd& V = f.other;
  std::string error;
  Eigen::MatrixXd U;
  engine::FaceFitReport rep;
  engine::FaceFit none = f.fit;
  none.params.model_rounds = 0;
  REQUIRE(engine::face_fit_model(f.fi, none, curves_sketch(f, V), V, {}, U, rep, error));
  CHECK(U == V);
  REQUIRE(engine::face_fit_model(f.fi, f.fit, sketch_canvas(), V, {}, U, rep, error));  // nothing to snap to
  CHECK(rep.model_rounds == 0);
  CHECK(U == V);
  Eigen::MatrixXd bad = V;
  bad(7, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(engine::face_fit_model(f.fi, f.fit, curves_sketch(f, V), bad, {}, U, rep, error));
  CHECK(error.find("non-finite") != std::string::npos);
  CHECK_FALSE(engine::face_fit_model(f.fi, f.fit, curves_sketch(f, V), V.topRows(50), {}, U, rep, error));
  engine::FaceFit zero = f.fit;
  zero.params.identity_sd = 0;
  CHECK_FALSE(engine::face_fit_model(f.fi, zero, curves_sketch(f, V), V, {}, U, rep, error));
  CHECK_FALSE(engine::face_fit_model(f.fi, f.fit, curves_sketch(f, V), V, Eigen::VectorXd::Zero(3), U, rep, error));
}

TEST_CASE("face_fit_drawing: the network's codes centre the prior, and a face of them projects onto itself", "[face_fit]") {
  Fixture& f = fixture();
  // The projection of a bilinear face into the linear space comes back near it.
  const Eigen::VectorXf u = f.fi.model.bilinear.mode_id.colwise().mean().transpose().cast<float>();
  const Eigen::VectorXf v = f.fi.model.bilinear.mode_ex.row(0).transpose().cast<float>();
  const Eigen::MatrixXd B = engine::face_model_vertices(f.fi.model, u, v);
  const Eigen::MatrixXd P = linear_face_vertices(f.fi.model.linear, engine::face_fit_network_weights(f.fi, f.fit, u, v));
  double err, err_z, to_template, z0;
  front_error(P, B, err, err_z);
  front_error(f.fi.model.V_template, B, to_template, z0);
  INFO("the database's mean neutral face, projected: " << 10 * err << " mm from itself; the template is " << 10 * to_template << " mm away");
  // (The database's faces include exaggerated ones, not all in ICT's linear space.)
  CHECK(err < 0.3 * to_template);
  // On a drawing of another face's curves the whole fit moves the network's
  // face towards it; a tighter prior around the network moves it less.
  const Eigen::MatrixXd truth = random_linear_face(f, 13);
  const Image sketch = curves_sketch(f, truth);
  engine::FaceInferResult r;
  r.u = u, r.v = v, r.V = B;
  Eigen::MatrixXd U, tight_U;
  engine::FaceFitReport rep;
  std::string error;
  REQUIRE(engine::face_fit_drawing(f.fi, f.fit, sketch, r, U, rep, error));
  engine::FaceFit tight = f.fit;
  tight.params.network_kappa = 0.05;
  REQUIRE(engine::face_fit_precompute(f.fi, tight, error));
  REQUIRE(engine::face_fit_drawing(f.fi, tight, sketch, r, tight_U, rep, error));
  double before, after, after_tight, z;
  front_error(B, truth, before, z);
  front_error(U, truth, after, z);
  front_error(tight_U, truth, after_tight, z);
  INFO(10 * before << " mm -> " << 10 * after << " mm (kappa " << f.fit.params.network_kappa << "), " << 10 * after_tight << " mm (kappa 0.05)");
  CHECK(after < 0.7 * before);
  CHECK(after < after_tight);
}

TEST_CASE("the fit's half-precision faces match the linear model's", "[face_fit]") {
  Fixture& f = fixture();
  Rng rng(21);
  const geom::LinearFaceModel& m = f.fi.model.linear;
  Eigen::VectorXd w(m.k());
  for (int j = 0; j < m.k(); ++j) w(j) = (j < m.n_identity ? 2.0 : 0.5) * rng.normal();
  const Eigen::MatrixXd exact = linear_face_vertices(m, w), half = linear_face_half_vertices(f.fi.model.linear_half, w);
  const double worst_mm = 10 * (exact - half).rowwise().norm().maxCoeff();
  INFO("largest difference " << worst_mm << " mm");
  CHECK(worst_mm < 0.05);
}

TEST_CASE("face_fit_model: the drawing's placement is fitted beside the face, not into it", "[face_fit]") {
  Fixture& f = fixture();
  const Eigen::MatrixXd truth = random_linear_face(f, 14);
  Eigen::MatrixXd moved = truth;  // the same face drawn 4 px to the right and 3% larger
  moved.col(0) = moved.col(0) * 1.03 + Eigen::VectorXd::Constant(moved.rows(), 4.0 / kSketchPixelsPerCm);
  moved.col(1) = (moved.col(1).array() - kSketchModelY0) * 1.03 + kSketchModelY0;
  const Image sketch = curves_sketch(f, moved);
  std::string error;
  Eigen::MatrixXd with, without;
  engine::FaceFitReport rep;
  engine::FaceFit off = f.fit;
  off.params.placement = false;
  REQUIRE(engine::face_fit_precompute(f.fi, off, error));
  REQUIRE(f.fit.params.placement);
  REQUIRE(engine::face_fit_model(f.fi, f.fit, sketch, truth, {}, with, rep, error));
  REQUIRE(engine::face_fit_model(f.fi, off, sketch, truth, {}, without, rep, error));
  Eigen::MatrixXd still;  // the drawing in place: what the fit alone costs
  REQUIRE(engine::face_fit_model(f.fi, f.fit, curves_sketch(f, truth), truth, {}, still, rep, error));
  double e_with, e_without, e_still, z;
  front_error(with, truth, e_with, z);
  front_error(without, truth, e_without, z);
  front_error(still, truth, e_still, z);
  INFO("from the true face: " << 10 * e_with << " mm off with the placement fitted, " << 10 * e_without
                              << " mm without; " << 10 * e_still << " mm on the drawing in place");
  CHECK(e_with - e_still < 0.5 * (e_without - e_still));
}

TEST_CASE("face_fit_model: prealign_ear_weight 0 leaves the ears out of the placement read", "[face_fit]") {
  Fixture& f = fixture();
  const Eigen::MatrixXd truth = random_linear_face(f, 16);
  // The face's curves in place, its ears drawn 15 px higher (as the common rule puts them).
  SketchLines lines;
  std::string error;
  REQUIRE(sketch_handle_lines(f.fi.handles, truth, lines, error));
  int ears = 0;
  for (SketchCurve& c : lines) {
    const std::string& name = f.fi.handles.curves[size_t(c.handle)].name;
    if (name == "ear_left" || name == "ear_right") c.points.col(1).array() -= 15, ++ears;
  }
  REQUIRE(ears == 2);
  Image sketch = sketch_canvas();
  rasterize_sketch_lines(lines, sketch);
  auto read_shift_px = [&](double ear_weight) {
    engine::FaceFit fit = f.fit;
    fit.params.prealign_ear_weight = ear_weight;
    engine::FaceFitReport rep;
    Eigen::MatrixXd U;
    REQUIRE(engine::face_fit_model(f.fi, fit, sketch, truth, {}, U, rep, error));
    REQUIRE(rep.prealign.size() == engine::kPlacementWeights);
    return std::hypot(rep.prealign(0), rep.prealign(1)) * kSketchPixelsPerCm + 100 * std::abs(rep.prealign(2));
  };
  const double with = read_shift_px(1), without = read_shift_px(0);
  INFO("the read's shift plus 100 x its scale change: " << with << " with the ears, " << without << " without");
  CHECK(without < 0.5);       // the rest of the face is in place: nothing to read
  CHECK(with > without + 0.3);  // the raised ears pull the read
}

TEST_CASE("face_fit_model: a drawing's placement is read before the rounds, none from one in place", "[face_fit]") {
  Fixture& f = fixture();
  const Eigen::MatrixXd truth = random_linear_face(f, 15);
  Eigen::MatrixXd moved = truth;  // drawn 6 px right, 4 px up and 4% larger
  moved.col(0) = moved.col(0) * 1.04 + Eigen::VectorXd::Constant(moved.rows(), 6.0 / kSketchPixelsPerCm);
  moved.col(1) = (moved.col(1).array() - kSketchModelY0) * 1.04 + kSketchModelY0 + 4.0 / kSketchPixelsPerCm;
  std::string error;
  engine::FaceFitReport rep;
  Eigen::MatrixXd U;
  REQUIRE(f.fit.params.prealign_radius_px > 0);  // on by default
  REQUIRE(engine::face_fit_model(f.fi, f.fit, curves_sketch(f, moved), truth, {}, U, rep, error));
  REQUIRE(rep.prealign.size() == engine::kPlacementWeights);
  const Eigen::VectorXd read = rep.prealign;
  INFO("read: shift " << read(0) * kSketchPixelsPerCm << ", " << read(1) * kSketchPixelsPerCm << " px, scale "
                      << read(2) << ", roll " << read(3) << ", yaw " << read(4) << ", pitch " << read(5));
  CHECK(read(0) * kSketchPixelsPerCm > 3.0);
  CHECK(read(0) * kSketchPixelsPerCm < 7.5);
  CHECK(read(1) * kSketchPixelsPerCm > 2.0);
  CHECK(read(1) * kSketchPixelsPerCm < 5.0);
  CHECK(read(2) > 0.02);
  CHECK(read(2) < 0.06);
  // In canvas terms: right (+x) and up (rows grow downwards: -y), larger.
  engine::PlacementRead canvas;
  REQUIRE(engine::face_fit_placement_read(read, canvas));
  CHECK(canvas.shift_px[0] == Approx(read(0) * kSketchPixelsPerCm));
  CHECK(canvas.shift_px[1] == Approx(-read(1) * kSketchPixelsPerCm));
  CHECK(canvas.scale == Approx(1 + read(2)));
  CHECK(canvas.roll_deg == Approx(read(3) * 180 / 3.14159265358979323846));
  // In place: (nearly) nothing is read.
  REQUIRE(engine::face_fit_model(f.fi, f.fit, curves_sketch(f, truth), truth, {}, U, rep, error));
  REQUIRE(rep.prealign.size() == engine::kPlacementWeights);
  CHECK(std::abs(rep.prealign(0)) * kSketchPixelsPerCm < 0.5);
  CHECK(std::abs(rep.prealign(1)) * kSketchPixelsPerCm < 0.5);
  CHECK(std::abs(rep.prealign(2)) < 0.005);
  // Off: nothing read, and a blank canvas reads nothing either.
  engine::FaceFit off = f.fit;
  off.params.prealign_radius_px = 0;
  REQUIRE(engine::face_fit_precompute(f.fi, off, error));
  REQUIRE(engine::face_fit_model(f.fi, off, curves_sketch(f, moved), truth, {}, U, rep, error));
  CHECK(rep.prealign.size() == 0);
  CHECK_FALSE(engine::face_fit_placement_read(rep.prealign, canvas));
  REQUIRE(engine::face_fit_model(f.fi, f.fit, sketch_canvas(), truth, {}, U, rep, error));
  CHECK(rep.prealign.isZero());
}

namespace {

// V's silhouette and feature curves with the outline drawn as V's jaw
// contour instead (as the jaw_outline convention draws it, without the
// hairline arc over the top).
Image jaw_outline_sketch(const Fixture& f, const Eigen::MatrixXd& V) {
  SketchLines lines;
  std::string error;
  REQUIRE(sketch_handle_lines(f.fi.handles, V, lines, error));
  const int outline = f.fi.handles.find("silhouette");
  for (SketchCurve& c : lines)
    if (c.handle == outline) {
      c.points.resize(long(f.fi.model.jaw.size()), 2);
      for (size_t k = 0; k < f.fi.model.jaw.size(); ++k)
        c.points.row(long(k)) = canvas_from_model(V(f.fi.model.jaw[k], 0), V(f.fi.model.jaw[k], 1)).transpose();
      c.closed = false;
    }
  Image img = sketch_canvas();
  rasterize_sketch_lines(lines, img);
  return img;
}

}  // namespace

TEST_CASE("face_fit_drawing reads an outline drawn as the jaw as the jaw, and a silhouette as the silhouette", "[face_fit]") {
  Fixture& f = fixture();
  REQUIRE(f.fi.model.jaw.size() == size_t(engine::kJawContourPoints));
  REQUIRE(f.fit.jaw);
  engine::FaceFit off = f.fit;
  off.params.jaw_reading = false;
  std::string error;
  double on_sum = 0, off_sum = 0;
  for (uint64_t seed : {21, 22, 23}) {
    const Eigen::MatrixXd truth = random_linear_face(f, seed);
    for (int jaw_drawn = 0; jaw_drawn < 2; ++jaw_drawn) {
      const Image sketch = jaw_drawn ? jaw_outline_sketch(f, truth) : curves_sketch(f, truth);
      engine::FaceInferResult r;
      REQUIRE(engine::face_infer(f.fi, sketch, r, error));
      Eigen::MatrixXd U_on, U_off;
      engine::FaceFitReport on, none;
      REQUIRE(engine::face_fit_drawing(f.fi, f.fit, sketch, r, U_on, on, error));
      REQUIRE(engine::face_fit_drawing(f.fi, off, sketch, r, U_off, none, error));
      double e_on, e_off, z;
      front_error(U_on, truth, e_on, z);
      front_error(U_off, truth, e_off, z);
      INFO("seed " << seed << (jaw_drawn ? ", jaw drawn" : ", silhouette drawn") << ": outline " << on.outline_px
                   << " px, jaw reading " << on.jaw_outline_px << " px; " << 10 * e_off << " -> " << 10 * e_on << " mm");
      CHECK(on.outline_px >= 0);
      CHECK(none.outline_px == -1);  // the reading off: not measured
      if (jaw_drawn) {
        CHECK(on.jaw_outline);
        CHECK(on.jaw_outline_px < on.outline_px - f.fit.params.jaw_margin_px);
        on_sum += e_on, off_sum += e_off;
      } else {
        CHECK_FALSE(on.jaw_outline);
        CHECK((U_on - U_off).cwiseAbs().maxCoeff() == 0.0);  // the silhouette reading, bit for bit
      }
    }
  }
  INFO("jaw drawn, mean over 3 faces: silhouette reading " << 10 * off_sum / 3 << " mm, with the jaw reading " << 10 * on_sum / 3);
  CHECK(on_sum < 0.95 * off_sum);  // measured 3.42 -> 3.14 mm
}

TEST_CASE("face_fit_drawing judges a reading's outline as placed on the drawing: a moved silhouette is no jaw", "[face_fit]") {
  Fixture& f = fixture();
  REQUIRE(f.fit.jaw);
  std::string error;
  for (uint64_t seed : {31, 32}) {
    Eigen::MatrixXd moved = random_linear_face(f, seed);  // drawn 6 px right, 4 px up and 4% larger
    moved.col(0) = moved.col(0) * 1.04 + Eigen::VectorXd::Constant(moved.rows(), 6.0 / kSketchPixelsPerCm);
    moved.col(1) = (moved.col(1).array() - kSketchModelY0) * 1.04 + kSketchModelY0 + 4.0 / kSketchPixelsPerCm;
    const Image sketch = curves_sketch(f, moved);
    engine::FaceInferResult r;
    REQUIRE(engine::face_infer(f.fi, sketch, r, error));
    Eigen::MatrixXd U;
    engine::FaceFitReport rep;
    REQUIRE(engine::face_fit_drawing(f.fi, f.fit, sketch, r, U, rep, error));
    // The face itself stays on the canvas convention, its outline off the moved ink.
    SketchLines lines;
    REQUIRE(sketch_handle_lines(f.fi.handles, U, lines, error));
    double unplaced = -1;
    for (const SketchCurve& c : lines)
      if (c.handle == f.fi.handles.find("silhouette")) unplaced = polyline_ink_distance(sketch, c.points, c.closed, 20);
    INFO("seed " << seed << ": placed outline " << rep.outline_px << " px, unplaced " << unplaced << " px, jaw reading "
                 << rep.jaw_outline_px << " px");
    CHECK(unplaced > f.fit.params.jaw_margin_px);  // judged so, the jaw reading would run
    CHECK(rep.outline_px >= 0);
    CHECK(rep.outline_px < f.fit.params.jaw_margin_px);
    CHECK(rep.jaw_outline_px == -1);  // not run
    CHECK_FALSE(rep.jaw_outline);
  }
}

namespace {

// The linear weights of a random face (as random_linear_face) with its jaw
// opened by `jaw`.
Eigen::VectorXd jaw_weights(const Fixture& f, uint64_t seed, double jaw) {
  Rng rng(seed);
  const geom::LinearFaceModel& m = f.fi.model.linear;
  REQUIRE(m.k() == m.n_identity + 53);  // ICT's 53 expression shapes follow the identity modes
  Eigen::VectorXd w = Eigen::VectorXd::Zero(m.k());
  for (int j = 0; j < m.n_identity; ++j) w(j) = rng.normal();
  w(m.n_identity + 26) = jaw;  // jawOpen
  return w;
}

}  // namespace

TEST_CASE("face_fit_model closes an open mouth onto a mouth drawn as one line, and leaves one drawn open", "[face_fit]") {
  Fixture& f = fixture();
  engine::FaceFit on = f.fit, off = f.fit;
  on.params.one_line_mouth = true;
  off.params.one_line_mouth = false;
  std::string error;
  for (uint64_t seed : {31, 32}) {
    // Drawn closed: the truth's inner lips are one line. The start (and the
    // prior's centre, as infer's network face is) has the mouth wide open.
    const Eigen::VectorXd w_open = jaw_weights(f, seed, 0.8);
    const Eigen::MatrixXd closed = linear_face_vertices(f.fi.model.linear, jaw_weights(f, seed, 0));
    const Eigen::MatrixXd open = linear_face_vertices(f.fi.model.linear, w_open);
    REQUIRE(mouth_gap_px(f.fi.handles, closed) < 1.5);
    REQUIRE(mouth_gap_px(f.fi.handles, open) > 8);
    const Image one_line = curves_sketch(f, closed);
    Eigen::MatrixXd U_on, U_off;
    engine::FaceFitReport rep_on, rep_off;
    REQUIRE(engine::face_fit_model(f.fi, on, one_line, open, w_open, U_on, rep_on, error));
    REQUIRE(engine::face_fit_model(f.fi, off, one_line, open, w_open, U_off, rep_off, error));
    double e_on, e_off, z;
    front_error(U_on, closed, e_on, z);
    front_error(U_off, closed, e_off, z);
    INFO("seed " << seed << ", drawn closed: mouth " << mouth_gap_px(f.fi.handles, U_off) << " -> " << mouth_gap_px(f.fi.handles, U_on)
                 << " px open, " << 10 * e_off << " -> " << 10 * e_on << " mm");
    CHECK(mouth_gap_px(f.fi.handles, U_on) < 3);
    CHECK(mouth_gap_px(f.fi.handles, U_off) > 6);
    CHECK(e_on < 0.8 * e_off);

    // Drawn open (two lines), the face opened wider still: the rule stays out.
    const Image two_lines = curves_sketch(f, linear_face_vertices(f.fi.model.linear, jaw_weights(f, seed, 0.5)));
    Eigen::MatrixXd W_on, W_off;
    REQUIRE(engine::face_fit_model(f.fi, on, two_lines, open, w_open, W_on, rep_on, error));
    REQUIRE(engine::face_fit_model(f.fi, off, two_lines, open, w_open, W_off, rep_off, error));
    CHECK((W_on - W_off).cwiseAbs().maxCoeff() == 0.0);
  }
}
