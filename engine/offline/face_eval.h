// The face networks' evaluation on the held-out models (paper 6.3): mean vertex error in
// millimetres with the face scaled to 200 mm (FaceMetric), over all template
// vertices and over the face region, per network and for MMfitting.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/offline/face_data.h"
#include "engine/face_regressor.h"

namespace s2f::engine {

constexpr long kIctFaceVertices = 9409;  // ICT's face area: vertices 0..9408

// The test sketches of a data split: one per test model, augmented (as the
// training sketches are) unless `clean`, from a seed the training never uses.
uint64_t face_test_seed(uint64_t data_seed);

struct FaceEvalResult {
  std::string name;
  std::string shape_input;  // a network's: "code", "samples" or "" (no shape input, or not a network)
  std::string shape_labels;  // what that input was made from: "exact" labels, "snapped" (infer's), or ""
  int models = 0;
  double mean_mm = 0;       // over all template vertices of all test models
  double face_mm = 0;       // over the face region's vertices
  double ict_face_mm = 0;   // real ICT mm (cm x 10) over ICT vertices 0..9408 (face, ears, front of the neck)
  double median_model_mm = 0, p95_model_mm = 0;  // per-model mean errors (all vertices)
  double ms_mean = 0;       // one network forward pass (0 for MMfitting)
  Eigen::VectorXd vertex_mm;  // per vertex, mean over the models
};

// Scores a prediction per model (`predict(i, p)` writes the n coordinates
// predicted for models[i] into p) against the ground truth of `models`.
void face_score(const FaceData& d, const std::vector<int>& models,
                const std::function<void(int, Eigen::VectorXf&)>& predict, int threads, FaceEvalResult& out);
// Scores predicted codes (U: models x r_id, W: models x r_ex) against the
// ground truth of `models`.
void face_score_codes(const FaceData& d, const std::vector<int>& models, const Eigen::MatrixXf& U,
                      const Eigen::MatrixXf& W, int threads, FaceEvalResult& out);
// The ICT neutral face (the template) for every model: what a tool that
// ignores the drawing would score.
void face_score_mean_face(const FaceData& d, const std::vector<int>& models, int threads, FaceEvalResult& out);
// A network on the test sketches `set` (made by sketch_set_make for its models).
bool face_evaluate(const FaceData& d, FaceRegressor& r, const SketchSet& set, int threads, FaceEvalResult& out,
                   std::string& error);
// MMfitting (no network): u, v fitted by least squares to the x, y of the
// test meshes' curve-handle vertices (their front-view projection, exact
// correspondence), from the mean code.
void face_evaluate_mmfit(const FaceData& d, const std::vector<int>& models, int threads, FaceEvalResult& out);

// The fixed subset CI checks committed weights on: the first kFaceCheckModels
// test models, augmented test sketches (with or without wrinkles as the
// network was trained). The figure is recorded in the file (face.check_mm).
constexpr int kFaceCheckModels = 100;
bool face_check(const FaceData& d, FaceRegressor& r, int threads, FaceEvalResult& out, std::string& error);

// Per-vertex error map: the template shaded by `vertex_mm` (blue 0 to red
// `max_mm`), front and side views side by side, with a colour bar.
geom::Image face_error_map(const FaceData& d, const Eigen::VectorXd& vertex_mm, double max_mm, int size = 320);

}  // namespace s2f::engine
