// engine/face_fit: the face deformed so its snapped curve handles land on the
// drawing, x, y only, with untrusted snaps left out.
#include "engine/face_fit.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "engine/face_fixture.h"
#include "engine/model_folder.h"
#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/render_sketch.h"
#include "geom/sketch/snap_to_ink.h"

using namespace s2f;
using namespace s2f::geom;
using s2f::face_test::committed;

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
