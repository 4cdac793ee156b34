// `eval --drawings`: the product path (face_infer on the PNG) on drawings of
// new faces made outside the project (docs/independent_faces.md), one figure
// per drawing style, beside the mean face and the bilinear model's floor.
//
// A drawings folder holds faces.json (engine/offline/face_sets.h) and one
// subfolder per style with <face id>.png for every face.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/face_fit.h"
#include "engine/face_infer.h"
#include "engine/offline/face_data.h"
#include "engine/offline/face_sets.h"

namespace s2f::engine {

// Real ICT millimetres are taken over template vertices 0 .. kIctFrontVertices - 1
// (face, ears and the front of the neck; ICT's own ordering).
constexpr int kIctFrontVertices = 9409;

// One face's mean vertex distance to its true mesh.
struct MeshError {
  double mm = 0;       // eval millimetres (FaceMetric: face 200 mm tall), all template vertices
  double face_mm = 0;  // eval millimetres, the face region
  double ict_mm = 0;   // ICT millimetres (cm x 10), vertices 0 .. kIctFrontVertices - 1
  // ict_mm's vertices: mean in-plane (x, y) and depth (|z|) distance (depth
  // is what a front-view drawing shows least).
  double ict_plane_mm = 0, ict_depth_mm = 0;
};
MeshError mesh_error(const FaceMetric& metric, const Eigen::MatrixXd& V, const Eigen::MatrixXd& truth);

struct DrawingsFace {
  std::string id;
  bool strong = false;          // identity sigma > 1
  MeshError mean_face, floor;   // ICT neutral; bilinear model with u, v fitted to the true mesh
  std::vector<MeshError> infer;       // per style: infer's face (fitted to the drawing, its default)
  std::vector<MeshError> no_fit;      // per style: the networks' face (infer --no-fit)
  std::vector<double> sketch_px;      // per style: the face's curves to the drawn lines (face_infer)
  std::vector<double> truth_px;       // per style: the true face's curves to the drawn ink (truth_to_ink_px)
  std::vector<std::vector<double>> truth_px_by_curve;  // per style: the same per handle curve (-1: not a drawn line)
};

struct DrawingsEval {
  std::string dir;
  std::vector<std::string> styles;
  std::vector<DrawingsFace> faces;
  FaceMetric metric;
  double landmark_check_px = 0;  // largest distance between stored and rebuilt landmarks
};

struct DrawingsEvalOptions {
  std::string dir;                 // empty: face_set_independent_dir()
  std::vector<std::string> styles; // empty: every subfolder with PNGs
  std::string model_dir, ict_dir, pixel_path, full_path;
  int threads = 2;
  FaceFitParams fit;  // infer's fit to the drawing (its defaults: infer's)
};

// Reads the set, rebuilds the true meshes from the stored weights (refused when
// their landmarks are more than 0.05 px from the stored ones: other ICT data),
// runs face_infer on every drawing and scores it. False with `error` for a
// missing or malformed set, a style folder lacking a face's drawing, or a
// drawing infer refuses (wrong size, not a plausible sketch).
bool drawings_evaluate(const DrawingsEvalOptions& o, DrawingsEval& out, std::string& error);

// Mean over the faces (all: group -1; ordinary: 0; strong: 1) of the errors
// `which` picks: style index s >= 0 (infer's faces, or with `no_fit` the
// networks' faces before the fit), kMeanFace or kFloor.
constexpr int kMeanFace = -1, kFloor = -2;
MeshError drawings_mean(const DrawingsEval& e, int which, int group, int* count = nullptr, bool no_fit = false);
double drawings_mean_sketch_px(const DrawingsEval& e, int style);
double drawings_mean_truth_px(const DrawingsEval& e, int style);
std::vector<double> drawings_mean_truth_px_by_curve(const DrawingsEval& e, int style);  // per handle curve, -1: none

// How exactly a drawing follows the true face V (#T by 3): the mean, over the
// pixels of V's curve-handle lines (rasterized as sketches are), of the
// distance to the drawing's nearest ink, canvas px. A curve left undrawn
// counts at its distance from the nearest other line; lines drawn beyond the
// handles (a hairline, wrinkles) do not count. `per_curve` (if given): the
// same over each handle curve's own pixels, per handle curve (-1 for the
// wrinkle-kind ones, which are not handle lines).
bool truth_to_ink_px(const geom::CurveHandles& handles, const Eigen::MatrixXd& V, const geom::Image& sketch, double& px,
                     std::string& error, std::vector<double>* per_curve = nullptr);

}  // namespace s2f::engine
