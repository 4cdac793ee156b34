#include "engine/face_model.h"

#include <algorithm>
#include <sstream>

#include "base/file.h"
#include "geom/mesh/read_obj.h"
#include "base/source_dirs.h"

namespace s2f::engine {

std::string default_modes_path() { return s2f::source_dir() + "/weights/face_modes.txt"; }
std::string default_handles_path() { return s2f::source_dir() + "/weights/curve_handles.txt"; }
std::string default_shape_modes_path() { return s2f::source_dir() + "/weights/shape_modes.txt"; }
std::string default_core_check_path() {
  return s2f::source_dir() + "/weights/face_core_check.txt";
}

Eigen::MatrixXd vertices_from_coords(const float* xyz, long n_vertices) {
  return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(xyz, n_vertices, 3)
      .cast<double>();
}

bool face_model_load(const std::string& dir, FaceModel& model, std::string& error) {
  FaceModel m;
  if (!geom::read_bilinear(dir + "/face_model.bin", m.bilinear, error)) {
    error += " (build the model with `sketch2face db build`)";
    return false;
  }
  if (!geom::read_obj_triangles(dir + "/template.obj", m.V_template, m.F, error)) return false;
  if (!geom::read_bilinear_factor(dir + "/face_factor.bin", m.factor, error)) {
    error += " (rebuild the model with `sketch2face db build`)";
    return false;
  }
  if (m.factor.n() != m.bilinear.n() || m.factor.coeffs.cols() != m.bilinear.core.cols() ||
      m.factor.r_id != m.bilinear.r_id()) {
    error = dir + ": face_factor.bin does not belong to face_model.bin (rebuild with `sketch2face db build`)";
    return false;
  }
  if (m.bilinear.n() != 3 * m.V_template.rows()) {
    error = dir + ": face_model.bin and template.obj disagree on the vertex count";
    return false;
  }
  if (!geom::read_linear_face(dir + "/linear_model.bin", m.linear, error)) {
    error += " (add it with `sketch2face db linear`, or rebuild the model with scripts/model.sh)";
    return false;
  }
  if (m.linear.n() != m.bilinear.n()) {
    error = dir + ": linear_model.bin and face_model.bin disagree on the vertex count";
    return false;
  }
  if (!read_jaw_contour(dir + "/jaw.txt", m.V_template.rows(), m.jaw, error)) {
    error += " (add it with `sketch2face db linear`, or rebuild the model with scripts/model.sh)";
    return false;
  }
  geom::bilinear_factor_half(m.factor, m.factor_half);
  m.linear_half = geom::linear_face_half(m.linear);
  model = std::move(m);
  return true;
}

bool write_jaw_contour(const std::string& path, const std::vector<int>& jaw, long n_vertices, std::string& error) {
  if (jaw.size() != size_t(kJawContourPoints)) return error = path + ": the jaw contour needs 17 vertices", false;
  std::ostringstream out;
  out << "# sketch2face model: the jaw contour's template vertex ids (Multi-PIE landmarks 0-16 of the ICT data)\n"
      << "jaw 1 " << n_vertices << " " << jaw.size() << "\n";
  for (size_t i = 0; i < jaw.size(); ++i) out << (i ? " " : "") << jaw[i];
  out << "\n";
  return write_file_atomically(path, out.str(), error);
}

bool read_jaw_contour(const std::string& path, long n_vertices, std::vector<int>& jaw, std::string& error) {
  std::string text;
  if (!read_whole_file(path, text, error)) return false;
  if (text.size() > 4096) return error = path + ": too large for a jaw contour file", false;
  std::istringstream in(text);
  std::string line, word;
  while (std::getline(in, line) && (line.empty() || line[0] == '#')) {
  }
  std::istringstream head(line);
  long version = 0, n = 0, count = 0;
  if (!(head >> word >> version >> n >> count) || word != "jaw" || version != 1 || !(head >> std::ws).eof())
    return error = path + ": not a jaw contour file (want \"jaw 1 <vertices> <count>\")", false;
  if (n != n_vertices) return error = path + ": made for " + std::to_string(n) + " vertices, the template has " +
                                        std::to_string(n_vertices), false;
  if (count != kJawContourPoints) return error = path + ": " + std::to_string(count) + " jaw points, want 17", false;
  std::vector<int> ids;
  for (long v = 0; ids.size() < size_t(count) && in >> v;) {
    if (v < 0 || v >= n_vertices) return error = path + ": vertex " + std::to_string(v) + " out of range", false;
    ids.push_back(int(v));
  }
  if (ids.size() != size_t(count)) return error = path + ": truncated (" + std::to_string(ids.size()) + " of 17 ids)", false;
  if (!(in >> std::ws).eof()) return error = path + ": text after the 17 ids", false;
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return error = path + ": a vertex repeated", false;
  jaw = std::move(ids);
  return true;
}

Eigen::MatrixXd face_model_vertices(const FaceModel& m, const Eigen::VectorXf& u, const Eigen::VectorXf& v,
                                    int threads) {
  const Eigen::VectorXf x =
      geom::bilinear_factor_half_eval(m.factor_half, geom::bilinear_factor_code(m.factor, u, v), threads);
  return vertices_from_coords(x.data(), m.V_template.rows());
}

}  // namespace s2f::engine
