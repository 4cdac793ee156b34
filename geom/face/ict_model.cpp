#include "geom/face/ict_model.h"

#include <sys/stat.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/file.h"
#include "base/json_strict.h"
#include "geom/mesh/read_obj.h"
#include "base/source_dirs.h"

namespace s2f::geom {

namespace {

const char kWhereToGet[] =
    "get ICT-FaceKit (MIT license) from the public GitHub repository ICT-VGL/ICT-FaceKit and "
    "point ICT_FACEKIT_DIR (or --ict) at its FaceXModel/ folder, or place the packed "
    "ict-facekit folder at ../shared/ict-facekit beside the checkout";

constexpr int kIctVertices = 26719;

bool exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

bool is_ict_dir(const std::string& d) {
  return exists(d + "/ict_shapes.bin") || exists(d + "/identity000.obj");
}

// vertex_indices.json, read as strict JSON (nlohmann-json): an object with
// "idx_to_landmark_verts" (68 vertex ids) and "expressions" (names).
bool load_indices(const std::string& dir, IctModel& m, std::vector<std::string>& expr_names,
                  std::string& error) {
  const std::string path = dir + "/vertex_indices.json";
  std::string text;
  if (!read_whole_file(path, text, error)) return false;
  nlohmann::json j;
  if (!json_parse_strict(text, j, error)) return error = path + ": " + error, false;
  if (!j.is_object()) {
    error = path + ": not a valid JSON object";
    return false;
  }
  m.landmarks68.clear();
  const auto lm = j.find("idx_to_landmark_verts");
  if (lm != j.end() && lm->is_array()) {
    for (const auto& v : *lm) {
      if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > 2147483647) {
        m.landmarks68.clear();
        break;
      }
      m.landmarks68.push_back(int(v.get<int64_t>()));
    }
  }
  if (m.landmarks68.size() != 68) {
    error = path + ": idx_to_landmark_verts must hold 68 vertex ids";
    return false;
  }
  expr_names.clear();
  const auto ex = j.find("expressions");
  if (ex != j.end() && ex->is_array()) {
    for (const auto& v : *ex) {
      if (!v.is_string()) {
        expr_names.clear();
        break;
      }
      expr_names.push_back(v.get<std::string>());
    }
  }
  if (expr_names.empty()) {
    error = path + ": no \"expressions\" list";
    return false;
  }
  return true;
}

class Reader {
 public:
  Reader(const std::string& bytes) : b_(bytes) {}
  bool u32(uint32_t& v) { return take(&v, 4); }
  bool floats(float* out, size_t n) { return take(out, 4 * n); }
  bool str(std::string& s, uint32_t n) {
    if (n > b_.size() - pos_) return false;
    s.assign(b_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  size_t pos() const { return pos_; }

 private:
  bool take(void* out, size_t n) {
    if (n > b_.size() - pos_) return false;
    std::memcpy(out, b_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  const std::string& b_;
  size_t pos_ = 0;
};

bool load_packed(const std::string& dir, IctModel& m, const std::vector<std::string>& expr_names,
                 std::string& error) {
  const std::string path = dir + "/ict_shapes.bin";
  std::string bytes;
  if (!read_whole_file(path, bytes, error)) return false;
  Reader r(bytes);
  std::string magic;
  uint32_t nv = 0, nid = 0, nex = 0, reserved = 0;
  if (!r.str(magic, 8) || magic != "ICTPACK1") {
    error = path + ": not an ICT pack (magic must be ICTPACK1)";
    return false;
  }
  if (!r.u32(nv) || !r.u32(nid) || !r.u32(nex) || !r.u32(reserved)) {
    error = path + ": truncated header";
    return false;
  }
  if (nv != kIctVertices || nid != 100 || nex != expr_names.size()) {
    error = path + ": header says " + std::to_string(nv) + " vertices, " + std::to_string(nid) +
            " identities, " + std::to_string(nex) + " expressions; expected " +
            std::to_string(kIctVertices) + ", 100, " + std::to_string(expr_names.size());
    return false;
  }
  m.mode_names.clear();
  for (uint32_t i = 0; i < nid + nex; ++i) {
    uint32_t len = 0;
    std::string name;
    if (!r.u32(len) || len > 256 || !r.str(name, len)) {
      error = path + ": truncated or bad name table at entry " + std::to_string(i);
      return false;
    }
    char want[32];
    std::snprintf(want, sizeof want, "identity%03u", i);
    const std::string& expected = i < nid ? std::string(want) : expr_names[i - nid];
    if (name != expected) {
      error = path + ": shape " + std::to_string(i) + " is labelled '" + name + "', expected '" +
              expected + "'";
      return false;
    }
    m.mode_names.push_back(name);
  }
  const size_t need = r.pos() + size_t(4) * 3 * nv * (1 + nid + nex);
  if (bytes.size() != need) {
    error = path + ": size is " + std::to_string(bytes.size()) + " bytes, expected " +
            std::to_string(need) + (bytes.size() < need ? " (truncated)" : " (trailing data)");
    return false;
  }
  std::vector<float> buf(size_t(3) * nv);
  r.floats(buf.data(), buf.size());
  m.neutral.resize(nv, 3);
  for (uint32_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) m.neutral(i, k) = buf[3 * i + k];
  m.modes.resize(3 * long(nv), nid + nex);
  for (uint32_t j = 0; j < nid + nex; ++j) r.floats(m.modes.col(j).data(), size_t(3) * nv);
  m.n_identity = int(nid);
  m.n_expression = int(nex);
  if (!m.neutral.allFinite() || !m.modes.allFinite()) {
    error = path + ": holds non-finite values";
    return false;
  }
  return true;
}

bool load_obj_folder(const std::string& dir, IctModel& m,
                     const std::vector<std::string>& expr_names, std::string& error) {
  Eigen::MatrixXd V0;
  std::vector<std::vector<int>> poly;
  if (!read_obj(dir + "/generic_neutral_mesh.obj", V0, poly, error)) return false;
  if (V0.rows() != kIctVertices) {
    error = dir + "/generic_neutral_mesh.obj: " + std::to_string(V0.rows()) +
            " vertices, expected " + std::to_string(kIctVertices);
    return false;
  }
  m.neutral = V0.cast<float>();
  m.mode_names.clear();
  for (int i = 0; i < 100; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "identity%03d", i);
    m.mode_names.push_back(name);
  }
  for (const auto& e : expr_names) m.mode_names.push_back(e);
  m.n_identity = 100;
  m.n_expression = int(expr_names.size());
  m.modes.resize(3 * long(kIctVertices), long(m.mode_names.size()));
  for (size_t j = 0; j < m.mode_names.size(); ++j) {
    const std::string path = dir + "/" + m.mode_names[j] + ".obj";
    Eigen::MatrixXd V;
    std::vector<std::vector<int>> p;
    if (!read_obj(path, V, p, error)) return false;
    if (V.rows() != kIctVertices) {
      error = path + ": " + std::to_string(V.rows()) + " vertices, expected " +
              std::to_string(kIctVertices);
      return false;
    }
    for (int i = 0; i < kIctVertices; ++i)
      for (int k = 0; k < 3; ++k) m.modes(3 * i + k, long(j)) = float(V(i, k) - V0(i, k));
  }
  return true;
}

}  // namespace

int IctModel::expression_index(const std::string& name) const {
  for (int j = 0; j < n_expression; ++j)
    if (mode_names[size_t(n_identity + j)] == name) return n_identity + j;
  return -1;
}

bool ict_locate(const std::string& cli_dir, std::string& dir, std::string& error) {
  std::vector<std::string> tried;
  auto accept = [&](const std::string& d) {
    if (d.empty()) return false;
    for (const std::string& c : {d, d + "/FaceXModel"})
      if (is_ict_dir(c)) {
        dir = c;
        return true;
      }
    tried.push_back(d);
    return false;
  };
  if (!cli_dir.empty()) {
    if (accept(cli_dir)) return true;
    error = "no ICT Face Model in " + cli_dir + " (--ict); " + kWhereToGet;
    return false;
  }
  if (const char* env = std::getenv("ICT_FACEKIT_DIR")) {
    if (accept(env)) return true;
    error = std::string("no ICT Face Model in ") + env + " (ICT_FACEKIT_DIR); " + kWhereToGet;
    return false;
  }
  if (accept(s2f::source_dir() + "/../shared/ict-facekit")) return true;
  if (accept("../shared/ict-facekit")) return true;
  std::string list;
  for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
  error = "ICT Face Model not found (looked in " + list + "); " + kWhereToGet;
  return false;
}

bool ict_load(const std::string& dir, IctModel& model, std::string& error) {
  IctModel m;
  m.source = dir;
  std::vector<std::string> expr_names;
  if (!load_indices(dir, m, expr_names, error)) return false;
  const bool packed = exists(dir + "/ict_shapes.bin");
  if (packed ? !load_packed(dir, m, expr_names, error)
             : !load_obj_folder(dir, m, expr_names, error))
    return false;
  Eigen::MatrixXd V;
  const std::string topo = dir + "/generic_neutral_mesh.obj";
  if (!read_obj(topo, V, m.polygons, error)) return false;
  if (V.rows() != m.neutral.rows() || int(m.polygons.size()) < kTemplatePolygons) {
    error = topo + ": topology does not match the model (" + std::to_string(V.rows()) +
            " vertices, " + std::to_string(m.polygons.size()) + " faces)";
    return false;
  }
  for (int f = 0; f < kTemplatePolygons; ++f)
    for (int i : m.polygons[size_t(f)])
      if (i >= kTemplateVertices) {
        error = topo + ": template face " + std::to_string(f) + " uses vertex " +
                std::to_string(i) + " outside the template";
        return false;
      }
  for (int i : m.landmarks68)
    if (i < 0 || i >= kTemplateVertices) {
      error = dir + "/vertex_indices.json: landmark vertex " + std::to_string(i) +
              " outside the template";
      return false;
    }
  model = std::move(m);
  return true;
}

Eigen::MatrixXi ict_template_faces(const IctModel& model) {
  long n = 0;
  for (int f = 0; f < kTemplatePolygons; ++f) n += long(model.polygons[size_t(f)].size()) - 2;
  Eigen::MatrixXi F(n, 3);
  long t = 0;
  for (int f = 0; f < kTemplatePolygons; ++f) {
    const auto& p = model.polygons[size_t(f)];
    for (size_t k = 1; k + 1 < p.size(); ++k) F.row(t++) << p[0], p[k], p[k + 1];
  }
  return F;
}

Eigen::MatrixXd ict_synthesize(const IctModel& model, const Eigen::VectorXd& id,
                               const Eigen::VectorXd& expr) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(model.modes.cols());
  w.head(id.size()) = id;
  w.segment(model.n_identity, expr.size()) = expr;
  const long rows = 3L * kTemplateVertices;
  const Eigen::VectorXf d = model.modes.topRows(rows) * w.cast<float>();
  Eigen::MatrixXd V(kTemplateVertices, 3);
  for (int i = 0; i < kTemplateVertices; ++i)
    for (int k = 0; k < 3; ++k) V(i, k) = double(model.neutral(i, k)) + double(d(3 * i + k));
  return V;
}

bool ict_template(const std::string& cli_dir, IctModel& model, Eigen::MatrixXd& V0, Eigen::MatrixXi& F,
                  std::string& error) {
  std::string dir;
  if (!ict_locate(cli_dir, dir, error) || !ict_load(dir, model, error)) return false;
  F = ict_template_faces(model);
  V0 = model.neutral.topRows(kTemplateVertices).cast<double>();
  return true;
}

}  // namespace s2f::geom
