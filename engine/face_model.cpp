#include "engine/face_model.h"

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
  geom::bilinear_factor_half(m.factor, m.factor_half);
  m.linear_half = geom::linear_face_half(m.linear);
  model = std::move(m);
  return true;
}

Eigen::MatrixXd face_model_vertices(const FaceModel& m, const Eigen::VectorXf& u, const Eigen::VectorXf& v,
                                    int threads) {
  const Eigen::VectorXf x =
      geom::bilinear_factor_half_eval(m.factor_half, geom::bilinear_factor_code(m.factor, u, v), threads);
  return vertices_from_coords(x.data(), m.V_template.rows());
}

}  // namespace s2f::engine
