// A freehand sketch to a face (what `sketch2face infer` and the interactive
// engine run after a stroke). Freehand lines carry no labels, so the shape
// code comes from a first pass: PixelCNN reads the image alone, the curve
// handles of its face are projected, snapped onto the nearest drawn lines
// (which labels them) and encoded (shape_code_fit), and PixelShapeCNN reads
// the image with that code; further rounds snap from PixelShapeCNN's face.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/face_regressor.h"
#include "engine/face_model.h"
#include "geom/sketch/curve_handles.h"
#include "engine/pictures.h"
#include "geom/sketch/shape_code.h"
#include "geom/sketch/augment_sketch.h"

namespace s2f::engine {

struct FaceInfer {
  FaceModel model;
  geom::CurveHandles handles;
  geom::ShapeModel shape;           // loaded only with a second pass
  FaceRegressor pixel, full;  // full: not loaded for pixel-only inference
  bool two_pass = true;
  // The code PixelShapeCNN reads: the face's projected curve handles snapped
  // onto the sketch's lines within snap_radius_px, then encoded; snap_rounds
  // passes, each from the face of the one before. 0: one pass, the first
  // face's curves encoded as they are (no snapping). One pass: each further
  // one snaps from PixelShapeCNN's own face, which a turned or shifted
  // drawing leads astray, and the fit after it relabels the ink anyway (first
  // 300 of the own new-face split, infer with its fit, ICT mm: augmented 5.30
  // with 1 pass, 5.73 with 3; clean 3.33 and 3.32).
  int snap_rounds = 1;
  double snap_radius_px = 5;
  // The factored core's basis rows of the curve-handle vertices (x, y, z of
  // each, in handle_vertices order): the snap rounds need only those vertices.
  std::vector<int> handle_vertices;  // ascending, unique
  Eigen::MatrixXf handle_basis;      // 3 #handle_vertices by the factor's rank
};

// Loads the model folder `model_dir`, the committed curve handles and the two
// networks (`full_path` empty: PixelCNN only). Refuses a first-pass network
// that needs a shape code and a second-pass one that does not read images.
bool face_infer_load(const std::string& model_dir, const std::string& pixel_path, const std::string& full_path,
                     FaceInfer& fi, std::string& error);

struct FaceInferResult {
  Eigen::VectorXf u, v;       // identity and expression codes
  Eigen::MatrixXd V;          // #V by 3, template order, centimetres
  double shape_fit_rms_px = -1;  // the first pass's shape-code fit (-1: pixel only)
  // How well the face matches the drawing: ink_distance between the sketch
  // and the face's projected curve handles, and the same for the template
  // face (what the canvas shows before the first stroke), in pixels.
  double sketch_px = -1, template_px = -1;
};

// Milliseconds per stage of one face_infer_staged call (the session and the
// engine bench report them).
struct FaceInferStages {
  double input = 0;       // sketch image to network input
  double networks = 0;    // PixelCNN and PixelShapeCNN forward passes
  double bilinear = 0;    // C x2 u x3 v (the snap rounds' faces and the final one)
  double snap = 0;        // projected handles and snap_to_ink
  double shape_fit = 0;   // shape_code_fit
  double distance = 0;    // face_sketch_distance (skipped when not asked for)
};

// `sketch`: kSketchSize square, dark lines on white, the canvas convention.
// Refuses other sizes and sketches with fewer than 50 ink pixels.
bool face_infer(FaceInfer& fi, const geom::Image& sketch, FaceInferResult& out, std::string& error);

// face_infer with its stage times, and the last round's snapped curve handles
// (`snapped`, may be null; empty for pixel-only inference: they label the
// drawn strokes). `distances` false skips sketch_px / template_px (left -1),
// which a live session does not need per stroke. Same faces as face_infer.
bool face_infer_staged(FaceInfer& fi, const geom::Image& sketch, bool distances, FaceInferResult& out,
                       FaceInferStages& stages, geom::SketchLines* snapped, std::string& error);

// infer's first labels alone: PixelCNN on `x` (the sketch's network input,
// sketch_image_input), its face's curve handles projected and snapped onto
// `sketch`'s ink (snap_radius_px). What the first round encodes, so training
// can read the shape input infer makes instead of exactly labelled lines.
bool face_infer_first_labels(FaceInfer& fi, const geom::Image& sketch, const float* x, geom::SketchLines& lines,
                             std::string& error);
// Whether `sketch` (kSketchSize square, grey) plausibly is a line drawing,
// before any network sees it. Ink is a pixel darker than 128. More than half
// the canvas dark: taken as light lines on dark paper, inverted in place and
// said so in `note`. Refused, with the reason: a wrong size, fewer than 50 ink
// pixels (empty, or all dark), more than 35% ink (a filled or noise image), or
// less than 70% of the ink in connected pieces of at least 30 pixels (specks:
// noise, not lines). `note` is empty when nothing was changed.
bool sketch_check_plausible(geom::Image& sketch, std::string& note, std::string& error);

// ink_distance between `sketch` and the projected curve handles of V.
bool face_sketch_distance(const geom::CurveHandles& handles, const Eigen::MatrixXd& V, const geom::Image& sketch, double& px,
                          std::string& error);

// The picture `infer --picture` writes (1024 x 256): the sketch, the face's
// projected curve handles in red over it, the face from the front and the side.
bool face_infer_picture(const FaceInfer& fi, const Image& sketch, const FaceInferResult& r, Image& picture,
                        std::string& error);

}  // namespace s2f::engine
