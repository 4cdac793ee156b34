#include "engine/offline/db_build.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "geom/sketch/curve_handles.h"
#include "geom/face/bilinear_factor.h"
#include "geom/face/expressions.h"
#include "base/file.h"
#include "base/timer.h"
#include "geom/face/ict_model.h"
#include "geom/mesh/read_obj.h"
#include "geom/sketch/render_sketch.h"
#include "geom/sketch/shape_code.h"
#include "geom/mesh/write_mesh.h"

namespace s2f::engine {

namespace {

bool make_dir(const std::string& dir, std::string& error) {
  std::string partial;
  std::istringstream parts(dir);
  for (std::string p; std::getline(parts, p, '/');) {
    partial += p + "/";
    if (p.empty() || p == ".") continue;
    mkdir(partial.c_str(), 0755);
  }
  struct stat st;
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    error = dir + ": cannot create model folder";
    return false;
  }
  return true;
}

bool write_db_json(const std::string& path, const BuildOptions& o, const BuildReport& r,
                   const std::string& ict_source, std::string& error) {
  nlohmann::ordered_json j;
  j["format"] = "sketch2face-model";
  j["version"] = 1;
  j["ict"] = ict_source;
  j["seed"] = o.spec.seed;
  j["identities"] = o.spec.n_identities;
  j["exaggeration"] = o.spec.exaggeration;
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (const auto& rec : geom::expression_recipes()) names.push_back(rec.name);
  j["expressions"] = names;
  j["meshes"] = r.n_meshes;
  j["interpolated"] = r.n_interpolated;
  j["r_id"] = r.r_id;
  j["r_ex"] = r.r_ex;
  j["mean_error_mm"] = r.mean_error_mm;
  j["p95_error_mm"] = r.p95_error_mm;
  j["max_error_mm"] = r.max_error_mm;
  j["core_check_error"] = r.core_check_error;
  j["factor_rank"] = r.factor_rank;
  j["factor_mean_error_mm"] = r.factor_mean_error_mm;
  j["factor_max_error_mm"] = r.factor_max_error_mm;
  return write_file_atomically(path, j.dump(2) + "\n", error);
}

}  // namespace

namespace {

constexpr int kCheckEntries = 64;

// Fixed, well-spread positions (row, column) in an n x c core.
std::pair<long, long> check_position(int k, long rows, long cols) {
  const uint64_t h = (uint64_t(k) + 1) * 0x9e3779b97f4a7c15ull;
  return {long((h >> 16) % uint64_t(rows)), long((h >> 40) % uint64_t(cols))};
}

}  // namespace

bool write_core_check(const std::string& path, const Eigen::MatrixXf& core, std::string& error) {
  std::ostringstream out;
  char buf[96];
  out << "# sketch2face: fingerprint of the bilinear core built with weights/face_modes.txt\n";
  out << "# rows cols frobenius_norm, then row col value\n";
  std::snprintf(buf, sizeof buf, "%ld %ld %.9g\n", long(core.rows()), long(core.cols()), double(core.norm()));
  out << buf;
  for (int k = 0; k < kCheckEntries; ++k) {
    const auto [r, c] = check_position(k, core.rows(), core.cols());
    std::snprintf(buf, sizeof buf, "%ld %ld %.9g\n", r, c, double(core(r, c)));
    out << buf;
  }
  return write_file_atomically(path, out.str(), error);
}

bool compare_core_check(const std::string& path, const Eigen::MatrixXf& core, double& rel_error,
                        std::string& error) {
  std::ifstream in(path);
  std::string line;
  auto next = [&]() {
    while (std::getline(in, line))
      if (!line.empty() && line[0] != '#') return true;
    return false;
  };
  long rows = 0, cols = 0;
  double norm = 0;
  if (!in || !next() || std::sscanf(line.c_str(), "%ld %ld %lf", &rows, &cols, &norm) != 3) {
    error = path + ": missing or malformed core fingerprint";
    return false;
  }
  if (rows != core.rows() || cols != core.cols()) {
    error = path + ": fingerprint is for a " + std::to_string(rows) + " x " + std::to_string(cols) + " core";
    return false;
  }
  const double scale = std::max(1e-30, double(core.cwiseAbs().maxCoeff()));
  rel_error = std::abs(double(core.norm()) - norm) / std::max(1e-30, norm);
  for (int k = 0; k < kCheckEntries; ++k) {
    long r = 0, c = 0;
    double v = 0;
    if (!next() || std::sscanf(line.c_str(), "%ld %ld %lf", &r, &c, &v) != 3 || r < 0 || c < 0 ||
        r >= rows || c >= cols) {
      error = path + ": malformed entry " + std::to_string(k);
      return false;
    }
    rel_error = std::max(rel_error, std::abs(double(core(r, c)) - v) / scale);
  }
  return true;
}

void bilinear_model_error(const geom::BilinearModel& model, const geom::FaceDatabase& db, double& mean_mm,
                          double& p95_mm, double& max_mm) {
  const int r1 = model.r_id(), r2 = model.r_ex();
  constexpr int kBins = 200000;  // 0.0005 mm bins up to 100 mm
  constexpr double kBin = 0.0005;
  std::vector<long> hist(kBins + 1, 0);
  double sum = 0;
  long count = 0;
  max_mm = 0;
  for (int e = 0; e < db.n_expressions; ++e) {
    const Eigen::VectorXd v = model.mode_ex.row(e).transpose();
    Eigen::MatrixXf W = Eigen::MatrixXf::Zero(model.n(), r1);  // C x3 v
    for (int b = 0; b < r2; ++b) W += float(v(b)) * model.core.middleCols(long(r1) * b, r1);
    for (int row = 0; row < db.n_rows; ++row) {
      const Eigen::VectorXf rec = W * model.mode_id.row(row).transpose().cast<float>();
      const float* g = db.mesh(row, e);
      for (long i = 0; i < model.n() / 3; ++i) {
        const double dx = rec(3 * i) - g[3 * i], dy = rec(3 * i + 1) - g[3 * i + 1],
                     dz = rec(3 * i + 2) - g[3 * i + 2];
        const double mm = 10.0 * std::sqrt(dx * dx + dy * dy + dz * dz);
        sum += mm;
        ++count;
        max_mm = std::max(max_mm, mm);
        hist[size_t(std::min<long>(kBins, long(mm / kBin)))]++;
      }
    }
  }
  mean_mm = count ? sum / double(count) : 0;
  long acc = 0;
  p95_mm = 0;
  for (int b = 0; b <= kBins; ++b) {
    acc += hist[size_t(b)];
    if (acc >= 0.95 * double(count)) {
      p95_mm = (b + 0.5) * kBin;
      break;
    }
  }
}

namespace {

// What infer's fit reads from the model folder: ICT's linear face space and
// the jaw contour (`db build` and `db linear` both write them).
bool write_fit_files(const geom::IctModel& ict, const std::string& dir, std::string& error) {
  return geom::write_linear_face(dir + "/linear_model.bin", geom::linear_face_from_ict(ict), error) &&
         write_jaw_contour(dir + "/jaw.txt", geom::jaw_landmarks(ict.landmarks68), geom::kTemplateVertices, error);
}

}  // namespace

bool db_build(const BuildOptions& o, BuildReport& r, std::string& error,
                      const geom::Progress& progress) {
  const Timer t0;
  auto say = [&](const char* stage, double f) {
    if (progress) progress(stage, f);
  };
  std::string ict_dir;
  if (!geom::ict_locate(o.ict_dir, ict_dir, error)) return false;
  geom::IctModel ict;
  say("loading ICT model", 0);
  if (!geom::ict_load(ict_dir, ict, error)) return false;
  if (!make_dir(o.model_dir, error)) return false;
  // Every committed input is read (or checked) before minutes of work go in.
  geom::BilinearModel model;
  if (!o.recompute_modes) {
    if (!geom::read_modes(o.modes_path, model.mode_id, model.mode_ex, error)) {
      error += " (run `sketch2face db build --recompute-modes` to create it)";
      return false;
    }
    Eigen::MatrixXd shape_id, shape_ex;
    if (!geom::read_modes(o.shape_modes_path, shape_id, shape_ex, error)) return false;
  }
  {
    geom::CurveHandles handles;
    if (!geom::read_curve_handles(o.handles_path, geom::ict_template_faces(ict), handles, error)) return false;
  }

  geom::FaceDatabase db;
  if (!geom::face_database_build(ict, o.spec, db, error, progress, o.threads)) return false;
  r.seconds_meshes = t0.seconds();
  r.n_meshes = db.n_meshes();
  r.n_interpolated = long(geom::face_database_interpolations(db).size());
  r.n_rows = db.n_rows;
  r.n_expressions = db.n_expressions;

  geom::TensorView T{db.vertices.data(), db.n_coords, db.n_rows, db.n_expressions};
  const Timer t1;
  if (o.recompute_modes) {
    say("N-mode SVD", 0);
    geom::hosvd_modes(T, o.r_id, o.r_ex, model.mode_id, model.mode_ex, o.threads);
    std::ostringstream note;
    note << "Identity (" << db.n_rows << " x " << o.r_id << ") and expression (" << db.n_expressions
         << " x " << o.r_ex << ") singular vectors of the face database tensor,\n"
         << "computed by `sketch2face db build --recompute-modes` from the ICT Face Model\n"
         << "(see weights/LICENSE-ICT-FaceKit). seed " << o.spec.seed << ", identities "
         << o.spec.n_identities << ", exaggeration levels " << o.spec.exaggeration.size() << ".";
    if (!geom::write_modes(o.modes_path, model.mode_id, model.mode_ex, note.str(), error)) return false;
    r.modes_recomputed = true;
  }
  if (model.mode_id.rows() != db.n_rows || model.mode_ex.rows() != db.n_expressions) {
    error = o.modes_path + ": modes are " + std::to_string(model.mode_id.rows()) + " x " +
            std::to_string(model.mode_ex.rows()) + " but the database has " +
            std::to_string(db.n_rows) + " identities x " + std::to_string(db.n_expressions) +
            " expressions (settings changed? rerun with --recompute-modes)";
    return false;
  }
  r.seconds_svd = t1.seconds();
  const Timer t2;
  say("core tensor", 0);
  model.core = geom::bilinear_core(T, model.mode_id, model.mode_ex, o.threads);
  r.seconds_core = t2.seconds();
  if (o.recompute_modes) {
    if (!write_core_check(o.check_path, model.core, error)) return false;
    r.core_check_error = 0;
  } else if (!compare_core_check(o.check_path, model.core, r.core_check_error, error)) {
    return false;
  }
  r.r_id = model.r_id();
  r.r_ex = model.r_ex();

  say("model error", 0);
  bilinear_model_error(model, db, r.mean_error_mm, r.p95_error_mm, r.max_error_mm);

  say("factored core", 0);
  geom::BilinearFactor factor;
  geom::bilinear_factor(model.core, model.r_id(), o.factor_rank, factor, o.threads);
  bilinear_factor_error(model, factor, kFactorErrorSamples, r.factor_mean_error_mm, r.factor_max_error_mm);
  r.factor_rank = factor.rank();
  r.factor_mean_error_mm *= 10, r.factor_max_error_mm *= 10;  // cm to mm

  say("writing model folder", 0);
  const Eigen::MatrixXi F = geom::ict_template_faces(ict);
  const Eigen::MatrixXd V0 = geom::ict_synthesize(ict, Eigen::VectorXd::Zero(ict.n_identity),
                                            Eigen::VectorXd::Zero(ict.n_expression));
  if (!geom::write_bilinear(o.model_dir + "/face_model.bin", model, error) ||
      !geom::write_bilinear_factor(o.model_dir + "/face_factor.bin", factor, error) ||
      !geom::write_mesh_pack(o.model_dir + "/meshes.pack", db, error) ||
      !geom::write_obj(o.model_dir + "/template.obj", V0, F, error) ||
      !write_fit_files(ict, o.model_dir, error))
    return false;
  say("shape-code model", 0);
  const Timer t3;
  if (!db_build_shape_model(o, db, F, error)) return false;
  r.seconds_shape = t3.seconds();
  Eigen::MatrixXf U, W;
  interpolated_codes(model, geom::face_database_interpolations(db), U, W);
  if (!write_interpolated(o.model_dir + "/interpolated.bin", U, W, error)) return false;
  r.seconds_total = t0.seconds();
  return write_db_json(o.model_dir + "/db.json", o, r, ict.source, error);
}

bool db_build_linear(const std::string& ict_dir, const std::string& model_dir, std::string& error) {
  std::string dir;
  geom::IctModel ict;
  return geom::ict_locate(ict_dir, dir, error) && geom::ict_load(dir, ict, error) && make_dir(model_dir, error) &&
         write_fit_files(ict, model_dir, error);
}

bool db_build_shape_model(const BuildOptions& o, const geom::FaceDatabase& db, const Eigen::MatrixXi& F,
                       std::string& error, geom::ShapeModel* out) {
  geom::CurveHandles handles;
  if (!geom::read_curve_handles(o.handles_path, F, handles, error)) return false;
  geom::ShapeModel shape;
  if (o.recompute_modes) {
    if (!geom::shape_model_build(db, handles, shape, error, geom::kShapeCodeIdentity, geom::kShapeCodeExpression, o.threads))
      return false;
    const std::string note =
        "2D shape-code model (geom/sketch/shape_code.h): identity (600 x 50) and expression\n"
        "(25 x 16) mode matrices of the projected curve-handle samples of the face\n"
        "database, computed from the ICT Face Model (see weights/LICENSE-ICT-FaceKit)\n"
        "by `sketch2face db build --recompute-modes`.";
    if (!geom::write_modes(o.shape_modes_path, shape.bilinear.mode_id, shape.bilinear.mode_ex, note, error))
      return false;
  } else {
    Eigen::MatrixXd mode_id, mode_ex;
    if (!geom::read_modes(o.shape_modes_path, mode_id, mode_ex, error) ||
        !geom::shape_model_from_modes(db, handles, mode_id, mode_ex, shape, error, o.threads))
      return false;
  }
  if (!geom::write_shape_model(o.model_dir + "/shape_model.bin", shape, error)) return false;
  if (out) *out = std::move(shape);
  return true;
}

void interpolated_codes(const geom::BilinearModel& model, const std::vector<geom::InterpolatedFace>& faces,
                        Eigen::MatrixXf& U, Eigen::MatrixXf& W) {
  U.resize(long(faces.size()), model.r_id());
  W.resize(long(faces.size()), model.r_ex());
  for (size_t k = 0; k < faces.size(); ++k) {
    const geom::InterpolatedFace& f = faces[k];
    U.row(long(k)) = ((1 - f.t_id) * model.mode_id.row(f.row_a) + f.t_id * model.mode_id.row(f.row_b)).cast<float>();
    W.row(long(k)) = ((1 - f.t_ex) * model.mode_ex.row(f.expr_a) + f.t_ex * model.mode_ex.row(f.expr_b)).cast<float>();
  }
}

namespace {

constexpr char kInterpMagic[8] = {'S', '2', 'F', 'I', 'N', 'T', 'P', '1'};

}  // namespace

bool write_interpolated(const std::string& path, const Eigen::MatrixXf& U, const Eigen::MatrixXf& W,
                        std::string& error) {
  if (U.rows() != W.rows()) {
    error = path + ": identity and expression codes differ in count";
    return false;
  }
  const uint32_t dims[3] = {uint32_t(U.rows()), uint32_t(U.cols()), uint32_t(W.cols())};
  std::string bytes(kInterpMagic, 8);
  bytes.append(reinterpret_cast<const char*>(dims), sizeof dims);
  const size_t head = bytes.size();
  bytes.append(reinterpret_cast<const char*>(U.data()), sizeof(float) * size_t(U.size()));
  bytes.append(reinterpret_cast<const char*>(W.data()), sizeof(float) * size_t(W.size()));
  return write_framed_file(path, std::move(bytes), head, error);
}

bool read_interpolated(const std::string& path, Eigen::MatrixXf& U, Eigen::MatrixXf& W,
                       std::string& error) {
  std::string bytes;
  if (!read_whole_file(path, bytes, error)) return false;
  uint32_t dims[3];
  if (bytes.size() < 8 + sizeof dims || bytes.compare(0, 8, std::string(kInterpMagic, 8)) != 0) {
    error = path + ": not a sketch2face interpolation file";
    return false;
  }
  std::memcpy(dims, bytes.data() + 8, sizeof dims);
  const size_t head = 8 + sizeof dims;
  if (dims[1] == 0 || dims[2] == 0 || dims[1] > 4096 || dims[2] > 4096 || dims[0] > (1u << 24) ||
      bytes.size() != head + sizeof(float) * size_t(dims[0]) * (dims[1] + dims[2]) + sizeof(uint64_t)) {
    error = path + ": size does not match its header (truncated?)";
    return false;
  }
  if (!check_framed_file(path, bytes, head, bytes.size(), error)) return false;
  U.resize(dims[0], dims[1]);
  W.resize(dims[0], dims[2]);
  std::memcpy(U.data(), bytes.data() + head, sizeof(float) * size_t(U.size()));
  std::memcpy(W.data(), bytes.data() + head + sizeof(float) * size_t(U.size()), sizeof(float) * size_t(W.size()));
  return true;
}

bool db_check_pack(const std::string& dir, std::string& error) {
  return geom::check_mesh_pack(dir + "/meshes.pack", error);
}

bool db_read_mesh(const std::string& dir, int identity, int expression, int level,
                    Eigen::MatrixXd& V, std::string& error) {
  const std::string path = dir + "/meshes.pack";
  geom::FaceDatabase meta;
  if (!geom::read_mesh_pack_header(path, meta, error)) return false;
  const int levels = int(meta.spec.exaggeration.size());
  if (identity < 0 || identity >= meta.spec.n_identities) {
    error = "identity " + std::to_string(identity) + " out of range 0.." + std::to_string(meta.spec.n_identities - 1);
    return false;
  }
  if (level < 1 || level > levels) {
    error = "level " + std::to_string(level) + " out of range 1.." + std::to_string(levels);
    return false;
  }
  if (expression < 0 || expression >= meta.n_expressions) {
    error = "expression " + std::to_string(expression) + " out of range 0.." + std::to_string(meta.n_expressions - 1);
    return false;
  }
  return geom::read_mesh_pack_entry(path, meta.row(identity, level - 1), expression, V, error);
}

bool db_rebuild_shape_model(const std::string& model_dir, const BuildOptions& o, ShapeModelReport& report,
                            std::string& error) {
  geom::IctModel ict;
  Eigen::MatrixXd V0;
  Eigen::MatrixXi F;
  if (!geom::ict_template(o.ict_dir, ict, V0, F, error)) return false;
  const Timer t;
  geom::FaceDatabase db;
  if (!geom::read_mesh_pack(model_dir + "/meshes.pack", db, error)) return false;
  BuildOptions opt = o;
  opt.recompute_modes = true;
  geom::ShapeModel model;
  if (!db_build_shape_model(opt, db, F, error, &model)) return false;
  report.seconds = t.seconds();
  report.coordinates = model.bilinear.n();
  report.r_id = model.bilinear.r_id();
  report.r_ex = model.bilinear.r_ex();
  return true;
}

}  // namespace s2f::engine
