// Training and test data of the face networks (paper 4.4): the 25,000 models
// of the database (15,000 meshes of the pack, 10,000 interpolated codes) with
// a seeded 90/10 split by model (the grid split), faces drawn afresh from the
// ICT model for training, and the new-face split: faces of a stream no
// training face comes from (new identities, new blendshape mixtures). Also
// regression targets, the vertex-loss terms and rendered sketches with their
// shape codes.
//
// Model m: 0..14,999 are pack meshes (row = m / 25, expression = m % 25; the
// ground-truth mesh is the pack mesh, the targets its mode rows); then the
// interpolated faces (ground truth C x2 u x3 v, no class labels); then the
// fresh training faces and the new-face test faces (ground truth the ICT
// mesh, targets the codes that fit it best under the vertex loss).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/face_model.h"
#include "geom/face/face_sample.h"
#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/render_sketch.h"
#include "geom/sketch/shape_code.h"

namespace s2f::engine {

// Bumped whenever what a seed produces changes (recorded in weights files).
// 1: the database's models only; 2: with fresh training faces.
constexpr int kFaceDataVersion = 2;

// Streams of geom::face_sample: the training faces' depends on the data seed,
// the new-face split's is fixed (and used by nothing else), so every network
// is scored on the same new faces.
uint64_t fresh_train_stream(uint64_t data_seed);
constexpr uint64_t kNewFaceStream = 5003;
// The new-face split's faces: expressions only as new mixtures (no named recipe).
geom::FaceSampleSpec new_face_spec();
// Faces [0, count) of stream `spec` as template coordinates (n_coords floats
// each, xyz interleaved) into `out`; false when one came out non-finite.
bool make_fresh_faces(const geom::FaceSampleSpec& spec, int count, const geom::IctModel& ict,
                      const geom::ExaggerateData& ex, int threads, float* out, long n_coords);

// The face region of the template and the eval scale: face height is the
// vertical (y) extent of the template's silhouette handle, the paper's
// meshes are scaled so it is 200 mm; the region is the template vertices that
// project inside the silhouette (front view) and lie in front of its mean depth.
struct FaceMetric {
  double mm_per_unit = 10;          // ICT centimetres to eval millimetres (200 / face height in cm)
  double face_height_cm = 0;
  std::vector<uint8_t> face_region;  // per vertex, 1 inside
  long region_count = 0;
};
FaceMetric face_metric(const Eigen::MatrixXd& V_template, const geom::CurveHandles& handles);

// The vertex loss's weights: `handle_weight` on every curve-handle vertex, 1
// on the other of the n_vertices (the training targets' and the floor's fit).
Eigen::VectorXf handle_vertex_weights(const geom::CurveHandles& handles, long n_vertices, double handle_weight);

struct FaceDataOptions {
  std::string model_dir;
  std::string handles_path;  // empty: default_handles_path()
  uint64_t seed = 1;         // split and augmentation
  double test_fraction = 0.1;
  int threads = 2;
  double handle_weight = 5;  // vertex-loss weight of curve-handle vertices (others 1)
  bool cache_interpolated = true;  // evaluate all interpolated meshes at load (else per use)
  int fresh_train = 0;             // fresh training faces (fresh_train_stream), all trained on
  int new_faces = 0;               // the new-face split (kNewFaceStream), never trained on
  bool train_interpolated = true;  // the interpolated faces in the training set
  std::string ict_dir;             // for fresh faces (empty: ICT_FACEKIT_DIR, then ../shared)
  std::function<void(const std::string&, bool)> progress;
};

struct FaceData {
  FaceModel model;
  geom::CurveHandles handles;
  geom::ShapeModel shape;
  geom::SketchRenderData render;
  FaceMetric metric;
  geom::FaceDatabase pack;           // the pack meshes (read whole)
  std::vector<float> interpolated;  // the interpolated faces' coordinates, n_coords each
  Eigen::MatrixXf U, W;        // per model: identity (50) and expression (16) targets
  std::vector<float> fresh;         // the fresh faces' coordinates, n_coords each
  std::vector<int> train, test;  // model indices; test: the grid split
  std::vector<int> test_new;     // the new-face split
  int n_pack = 0, n_grid = 0, n_models = 0;  // n_grid: pack + interpolated; fresh faces follow
  uint64_t seed = 1;
  Eigen::VectorXf vertex_weight;  // per vertex (handle_weight on handles, else 1)

  bool is_pack(int m) const { return m < n_pack; }
  bool is_fresh(int m) const { return m >= n_grid; }
  int row(int m) const { return m / pack.n_expressions; }
  int expression(int m) const { return m % pack.n_expressions; }
  // Ground-truth coordinates of model m (xyz interleaved, n_coords).
  void coords(int m, float* out) const;
};

bool face_data_load(const FaceDataOptions& options, FaceData& data, std::string& error);

// Vertex loss in the Kronecker space z = u (x) v (r_id * r_ex, index a + r_id b
// like the core's columns): per model L(z) = (z'Mz - 2 z'b + c) / sum(w), the
// mean weighted squared vertex distance in cm^2, with M = C'WC, b = C'Wg.
struct VertexLoss {
  Eigen::MatrixXf M;           // k by k
  Eigen::MatrixXf B;           // k by n_models (b per model)
  Eigen::VectorXf c;           // g'Wg per model
  std::vector<uint8_t> ready;  // per model: b and c built
  double weight_sum = 0;
};
// Builds M, and b, c for `models` only (a batch with any other model gets a NaN loss).
bool vertex_loss_build(const FaceData& d, const std::vector<int>& models, int threads, VertexLoss& out,
                       std::string& error);
// The networks' output space (y): codes whitened by the vertex loss
// linearised at the mean code, y = R (code - mean) per branch with R'R the
// loss's Gauss-Newton matrix there, so |dy|^2 is about the change in mean
// squared vertex distance (mm^2) and every direction trains at one rate (the
// raw codes differ by 100x in how much they move the mesh). Folded into the
// output layer when the weights are written: the files output the codes.
struct CodeMap {
  Eigen::VectorXf u_mean, v_mean;
  Eigen::MatrixXf R_u, R_v, R_u_inv, R_v_inv;  // upper triangular
};
CodeMap code_map_build(const VertexLoss& vl, const Eigen::VectorXf& u_mean, const Eigen::VectorXf& v_mean);
void code_map_outputs(const CodeMap& c, const Eigen::VectorXf& u, const Eigen::VectorXf& v, float* yu, float* yv);
void code_map_codes(const CodeMap& c, const float* yu, const float* yv, Eigen::VectorXf& u, Eigen::VectorXf& v);

// Mean vertex loss (mm^2: ICT cm x 10) of a batch of network outputs in the
// y space of `cm` (yu: batch x r_id, yv: batch x r_ex) against `models`, and
// its gradient with respect to them (dyu, dyv; same shapes). NaN when a
// model's terms were not built.
double vertex_loss_batch(const VertexLoss& vl, const CodeMap& cm, const float* yu, const float* yv,
                         const std::vector<int>& models, float* dyu, float* dyv);

// Rendered training or test sketches: `variants` augmented sketches per
// listed model, packed 1 bit per pixel (1 = ink), and their shape codes.
struct SketchSet {
  std::vector<int> models;       // model index per slot
  int variants = 1;
  std::vector<uint64_t> bits;    // per entry (slot * variants + variant): 1024 words
  std::vector<float> codes;      // per entry: code_size (the shape code, or the curves' samples)
  int code_size = geom::kShapeCodeSize;
  long fit_failures = 0;         // sketches whose shape code fit failed (code = mean)
  bool snapped = false;          // shape inputs from sketch_set_snap, not the exact labels
  int count() const { return int(models.size()) * variants; }
  // Entry e as the network input (256 x 256 floats, 1 = line).
  void image(int e, float* out) const;
  const float* code(int e) const { return codes.data() + size_t(e) * size_t(code_size); }
  int model(int e) const { return models[size_t(e / variants)]; }
};
constexpr int kSketchWords = geom::kSketchSize * geom::kSketchSize / 64;

struct SketchSetOptions {
  int variants = 1;
  bool wrinkles = true;
  bool augment = true;
  bool conventions = false;  // with augment: drawing conventions (geom/sketch/drawing_conventions.h)
  double jaw_outline = 0;    // with conventions: ConventionParams::jaw_outline (needs d.render.jaw)
  double extra_lines = 0;    // with conventions: ConventionParams::extra_lines
  double rule_ears = 0;      // with conventions: ConventionParams::rule_ears (ears by the common rule)
  uint64_t seed = 1;  // entry seeds derive from (seed, model, variant)
  int threads = 2;
  // The shape input: the labelled curves' samples (NaN where a curve is
  // missing; FaceRegressor::shape_samples) instead of the 66-number code.
  bool shape_samples = false;
};
bool sketch_set_make(const FaceData& d, const std::vector<int>& models, const SketchSetOptions& o,
                     SketchSet& out, std::string& error,
                     const std::function<void(double)>& progress = {});

void sketch_bits_from_image(const geom::Image& sketch, uint64_t* bits);

// Replaces every entry's shape input by the one infer's first round makes of
// its picture (face_infer_first_labels: PixelCNN `pixel_path`, its curves
// snapped onto the ink), encoded as the set holds it (code or samples): what
// a network is given at run time instead of the renderer's exact labels. A
// failed code fit gives the mean code, as in sketch_set_make.
bool sketch_set_snap(const FaceData& d, const std::string& model_dir, const std::string& pixel_path, int threads,
                     SketchSet& set, std::string& error);

}  // namespace s2f::engine
