// The face networks at run time (sketch -> u, v -> mesh) and their
// evaluation on the held-out models (paper 7.3): mean vertex error in
// millimetres with the face scaled to 200 mm (FaceMetric), over all template
// vertices and over the face region, per network and for MMfitting.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/face_data.h"
#include "nn/net.h"

namespace s2f::engine {

struct FaceRegressor {
  nn::net net;
  std::string path, variant;  // face.variant of the file
  bool wrinkles = true;       // trained on sketches with wrinkle lines
  int64_t data_seed = 1;
  std::unique_ptr<nn::thread_pool> pool;  // null: one thread
  bool image() const { return net.config.input_size > 0; }
  bool shape() const { return net.config.shape_dim > 0; }
};
// Loads a face network written by face_train; refuses other networks and
// files without the face metadata.
bool face_regressor_load(const std::string& path, int threads, FaceRegressor& r, std::string& error);
// u (r_id) and v (r_ex) of one sketch: `image` 256 x 256 floats (1 = line)
// when the network reads one, `code` kShapeCodeSize floats when it reads the
// shape code (each may be null when the network does not use it).
bool face_regress(FaceRegressor& r, const float* image, const float* code, Eigen::VectorXf& u, Eigen::VectorXf& v,
                  std::string& error);

// The test sketches of a data split: one per test model, augmented (as the
// training sketches are) unless `clean`, from a seed the training never uses.
uint64_t face_test_seed(uint64_t data_seed);

struct FaceEvalResult {
  std::string name;
  int models = 0;
  double mean_mm = 0;       // over all template vertices of all test models
  double face_mm = 0;       // over the face region's vertices
  double median_model_mm = 0, p95_model_mm = 0;  // per-model mean errors (all vertices)
  double ms_mean = 0;       // one network forward pass (0 for MMfitting)
  Eigen::VectorXd vertex_mm;  // per vertex, mean over the models
};

// Scores predicted codes (U: models x r_id, W: models x r_ex) against the
// ground truth of `models`.
void face_score_codes(const FaceData& d, const std::vector<int>& models, const Eigen::MatrixXf& U,
                      const Eigen::MatrixXf& W, int threads, FaceEvalResult& out);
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
Image face_error_map(const FaceData& d, const Eigen::VectorXd& vertex_mm, double max_mm, int size = 320);

}  // namespace s2f::engine
