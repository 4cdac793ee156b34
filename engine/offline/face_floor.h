// The bilinear model's floor: how near the best codes (u, v) of a model with
// r_id x r_ex modes come to faces it was not built from. The model is the
// N-mode SVD of a tensor over the database's 600 identity rows (150
// identities x 4 exaggeration levels) and an expression axis: the
// database's 25 recipes (the shipped model), the neutral face and the 53 ICT
// blendshapes one at a time at full weight, or both. Scored on the new-face
// split's faces (new identities, new blendshape mixtures, continuous
// exaggeration) and on database meshes; this is what chooses the mode counts.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace s2f::engine {

enum class FloorExpressions { recipes, blendshapes, both };
// "recipes" | "blendshapes" | "both"; false for anything else.
bool parse_floor_expressions(const std::string& s, FloorExpressions& out);
const char* floor_expressions_name(FloorExpressions e);

struct FloorOptions {
  std::string ict_dir;       // empty: ICT_FACEKIT_DIR, then ../shared/ict-facekit
  std::string handles_path;  // curve handles (the fit weights their vertices)
  FloorExpressions expressions = FloorExpressions::recipes;
  std::vector<int> r_id = {50}, r_ex = {16};  // every pair is scored
  int identities = 150;      // the database's first ones (x 4 levels: the tensor's rows); fewer for quick trials
  int new_faces = 1000;      // faces [0, new_faces) of the new-face split's stream
  int db_meshes = 500;       // database meshes (seeded choice of row and recipe)
  int rounds = 8;            // alternating rounds of the fit (as the training targets)
  double handle_weight = 5;  // the vertex loss's weight on curve-handle vertices
  int threads = 2;
};

struct FloorRow {
  int r_id = 0, r_ex = 0;
  double new_mm = 0, new_p95_mm = 0;  // new faces: mean and 95th percentile of the per-face mean, ICT mm
  double db_mm = 0;                   // database meshes: mean, ICT mm
  double core_mb = 0;                 // the core in float32
};

struct FloorReport {
  int identities = 0, expressions = 0;  // the tensor's axes
  double seconds_tensor = 0, seconds_svd = 0, seconds_total = 0;
  std::vector<FloorRow> rows;
  bool bad_options = false;  // false returned for an option out of range (a mode count, the sizes): a usage error
};

// ICT mm: the mean distance over ICT vertices 0..9408 (face, ears, front of
// the neck) in real millimetres, as `eval` reports it. Every r_id must be at
// most the tensor's rows (4 x identities) and every r_ex at most the expression axis's length.
bool face_floor(const FloorOptions& o, FloorReport& r, std::string& error,
                const std::function<void(const std::string&)>& progress = {});

}  // namespace s2f::engine
