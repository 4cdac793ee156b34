#include "engine/offline/face_floor.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "base/rng.h"
#include "base/timer.h"
#include "engine/offline/face_data.h"
#include "engine/offline/face_eval.h"
#include "engine/offline/run_util.h"
#include "geom/face/bilinear_model.h"
#include "geom/face/exaggerate.h"
#include "geom/face/expressions.h"
#include "geom/face/face_database.h"
#include "geom/face/face_sample.h"
#include "geom/face/ict_model.h"
#include "geom/sketch/curve_handles.h"

namespace s2f::engine {

bool parse_floor_expressions(const std::string& s, FloorExpressions& out) {
  if (s == "recipes") return out = FloorExpressions::recipes, true;
  if (s == "blendshapes") return out = FloorExpressions::blendshapes, true;
  if (s == "both") return out = FloorExpressions::both, true;
  return false;
}

const char* floor_expressions_name(FloorExpressions e) {
  switch (e) {
    case FloorExpressions::recipes: return "recipes";
    case FloorExpressions::blendshapes: return "blendshapes";
    case FloorExpressions::both: return "both";
  }
  return "?";
}

namespace {

// The tensor of the model: 600 identity rows by the chosen expression axis,
// neutral first (the fit starts there). The recipes' meshes come from the
// database; each blendshape's are made as the database makes its meshes.
bool floor_tensor(const geom::IctModel& ict, const geom::ExaggerateData& ex, const geom::FaceDatabase& db,
                  FloorExpressions which, int threads, std::vector<float>& T, int& E, std::string& error) {
  const long n = db.n_coords;
  const int rows = db.n_rows;
  const int recipes = which == FloorExpressions::blendshapes ? 1 : db.n_expressions;  // 1: the neutral only
  const int shapes = which == FloorExpressions::recipes ? 0 : ict.n_expression;
  E = recipes + shapes;
  T.assign(size_t(rows) * size_t(E) * size_t(n), 0.f);
  for (int row = 0; row < rows; ++row)
    for (int e = 0; e < recipes; ++e)
      std::memcpy(T.data() + (size_t(row) * E + e) * n, db.mesh(row, e), size_t(n) * sizeof(float));
  parallel_for_each(db.spec.n_identities * shapes, threads, [&](int job) {
    const int id = job / shapes, j = job % shapes;
    geom::face_database_levels(ict, ex, db.spec, db.identity_weights.row(id).transpose(),
                               Eigen::VectorXd::Unit(ict.n_expression, j),
                               [&](int l) { return T.data() + (size_t(db.row(id, l)) * E + recipes + j) * n; });
  });
  for (float x : T)
    if (!std::isfinite(x)) return error = "face_floor: a blendshape mesh came out non-finite", false;
  return true;
}

// Per face (column of `truth`, n coordinates each): the mean ICT mm over
// ICT vertices 0..9408 of the best codes of the model (modes U, V of T).
std::vector<double> floor_errors(const geom::TensorView& T, const Eigen::MatrixXd& U, const Eigen::MatrixXd& V,
                                 const Eigen::VectorXf& w3, const std::vector<float>& truth, int faces, int rounds,
                                 int threads) {
  const long n = T.n;
  const int ru = int(U.cols()), rv = int(V.cols()), k = ru * rv;
  const Eigen::MatrixXf C = geom::bilinear_core(T, U, V, threads);
  const Eigen::MatrixXf WC = w3.asDiagonal() * C;
  Eigen::MatrixXf G(k, k), H(k, faces);
  gemm_colmajor(true, false, k, k, int(n), WC.data(), int(n), C.data(), int(n), G.data(), threads);
  gemm_colmajor(true, false, k, faces, int(n), WC.data(), int(n), truth.data(), int(n), H.data(), threads);
  const Eigen::VectorXf u0 = U.colwise().mean().transpose().cast<float>();
  const Eigen::VectorXf v0 = V.row(0).transpose().cast<float>();  // the neutral expression
  Eigen::MatrixXf Z(k, faces);
  parallel_for_each(faces, threads, [&](int f) {
    Eigen::VectorXf u = u0, v = v0;
    geom::bilinear_fit_gram(G, H.col(f), rounds, u, v);
    for (int b = 0; b < rv; ++b) Z.col(f).segment(ru * b, ru) = u * v[b];
  });
  std::vector<double> mm(size_t(faces), 0.0);
  const long n_ict = std::min<long>(n / 3, kIctFaceVertices);
  const int block = 128;
  Eigen::MatrixXf R(n, block);
  for (int f0 = 0; f0 < faces; f0 += block) {
    const int cnt = std::min(block, faces - f0);
    gemm_colmajor(false, false, int(n), cnt, k, C.data(), int(n), Z.data() + size_t(f0) * k, k, R.data(), threads);
    for (int j = 0; j < cnt; ++j) {
      const float* g = truth.data() + size_t(f0 + j) * size_t(n);
      double sum = 0;
      for (long i = 0; i < n_ict; ++i) {
        const double dx = R(3 * i, j) - g[3 * i], dy = R(3 * i + 1, j) - g[3 * i + 1],
                     dz = R(3 * i + 2, j) - g[3 * i + 2];
        sum += 10.0 * std::sqrt(dx * dx + dy * dy + dz * dz);
      }
      mm[size_t(f0 + j)] = sum / double(n_ict);
    }
  }
  return mm;
}

double mean_of(const std::vector<double>& x, size_t a, size_t b) {
  double s = 0;
  for (size_t i = a; i < b; ++i) s += x[i];
  return b > a ? s / double(b - a) : 0;
}

}  // namespace

bool face_floor(const FloorOptions& o, FloorReport& r, std::string& error,
                const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const Timer t0;
  r.bad_options = false;
  auto bad = [&](const std::string& why) {  // an option out of range: a usage error
    r.bad_options = true;
    error = "face_floor: " + why;
    return false;
  };
  if (o.r_id.empty() || o.r_ex.empty()) return bad("no mode counts");
  if (o.identities < 1 || o.identities > 150 || o.new_faces < 1 || o.db_meshes < 0 || o.rounds < 1)
    return bad("need 1..150 identities, a new face and a fitting round");
  std::string dir;
  geom::IctModel ict;
  if (!geom::ict_locate(o.ict_dir, dir, error) || !geom::ict_load(dir, ict, error)) return false;
  geom::CurveHandles handles;
  if (!geom::read_curve_handles(o.handles_path, geom::ict_template_faces(ict), handles, error)) return false;

  geom::FaceDatabaseSpec spec;
  spec.n_interpolated = 0;
  spec.n_identities = o.identities;  // the database's draws are in order: its first identities
  // The mode counts are checked before minutes go into the tensor.
  const int rows = o.identities * int(spec.exaggeration.size());
  const int recipes = int(geom::expression_recipes().size());
  const int axis = o.expressions == FloorExpressions::recipes       ? recipes
                   : o.expressions == FloorExpressions::blendshapes ? 1 + ict.n_expression
                                                                    : recipes + ict.n_expression;
  for (int a : o.r_id)
    if (a < 1 || a > rows) return bad("identity modes must be 1.." + std::to_string(rows));
  for (int b : o.r_ex)
    if (b < 1 || b > axis) return bad("expression modes must be 1.." + std::to_string(axis));
  say("database meshes");
  geom::FaceDatabase db;
  if (!geom::face_database_build(ict, spec, db, error, {}, o.threads)) return false;
  const long n = db.n_coords;
  geom::ExaggerateData ex;
  if (!geom::face_sample_exaggeration(ict, ex, error)) return false;
  std::vector<float> T;
  int E = 0;
  say(std::string("the tensor (") + floor_expressions_name(o.expressions) + ")");
  if (!floor_tensor(ict, ex, db, o.expressions, o.threads, T, E, error)) return false;
  r.identities = db.n_rows, r.expressions = E;

  // The faces scored: the new-face split's, then database meshes (a seeded
  // choice of row and recipe; with --expressions blendshapes most are
  // recipes the model was not built from).
  say("the new faces");
  std::vector<float> truth(size_t(o.new_faces + o.db_meshes) * size_t(n));
  if (!make_fresh_faces(new_face_spec(), o.new_faces, ict, ex, o.threads, truth.data(), n))
    return error = "face_floor: a new face came out non-finite", false;
  Rng rng(seed_mix(spec.seed, 0xf1002));
  for (int i = 0; i < o.db_meshes; ++i) {
    const int row = rng.uniform_int(db.n_rows), e = rng.uniform_int(db.n_expressions);
    std::memcpy(truth.data() + size_t(o.new_faces + i) * size_t(n), db.mesh(row, e), size_t(n) * sizeof(float));
  }
  db.vertices = {};
  r.seconds_tensor = t0.seconds();

  say("N-mode SVD");
  const Timer t1;
  const geom::TensorView tv{T.data(), n, r.identities, E};
  Eigen::MatrixXd mode_id, mode_ex;
  geom::hosvd_modes(tv, *std::max_element(o.r_id.begin(), o.r_id.end()),
                    *std::max_element(o.r_ex.begin(), o.r_ex.end()), mode_id, mode_ex, o.threads);
  r.seconds_svd = t1.seconds();

  const Eigen::VectorXf wv = handle_vertex_weights(handles, n / 3, o.handle_weight);
  Eigen::VectorXf w3(n);
  for (long i = 0; i < n; ++i) w3[i] = wv[i / 3];
  const int faces = o.new_faces + o.db_meshes;
  for (int a : o.r_id)
    for (int b : o.r_ex) {
      say("fitting " + std::to_string(faces) + " faces with " + std::to_string(a) + " x " + std::to_string(b) +
          " modes");
      const std::vector<double> mm =
          floor_errors(tv, mode_id.leftCols(a), mode_ex.leftCols(b), w3, truth, faces, o.rounds, o.threads);
      FloorRow row;
      row.r_id = a, row.r_ex = b;
      row.new_mm = mean_of(mm, 0, size_t(o.new_faces));
      row.new_p95_mm = percentile(std::vector<double>(mm.begin(), mm.begin() + o.new_faces), 0.95);
      row.db_mm = mean_of(mm, size_t(o.new_faces), mm.size());
      row.core_mb = double(n) * a * b * 4 / 1e6;
      r.rows.push_back(row);
    }
  r.seconds_total = t0.seconds();
  return true;
}

}  // namespace s2f::engine
