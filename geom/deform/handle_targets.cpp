#include "geom/deform/handle_targets.h"

namespace s2f::geom {

bool handles_valid(const std::vector<int>& handles, int n_vertices, std::string& error) {
  if (handles.empty()) {
    error = "no handle vertices";
    return false;
  }
  for (int h : handles)
    if (h < 0 || h >= n_vertices) {
      error = "handle vertex " + std::to_string(h) + " is outside the mesh (" +
              std::to_string(n_vertices) + " vertices)";
      return false;
    }
  return true;
}

bool follow_up_targets(const Eigen::MatrixXd& V, const std::vector<int>& handles,
                       const Eigen::MatrixXd& xy, const Eigen::Matrix3d& view,
                       Eigen::MatrixXd& targets, std::string& error) {
  if (!handles_valid(handles, int(V.rows()), error)) return false;
  if (xy.rows() != Eigen::Index(handles.size()) || xy.cols() != 2) {
    error = "follow_up_targets: got " + std::to_string(xy.rows()) + " sketch points for " +
            std::to_string(handles.size()) + " handles";
    return false;
  }
  if (!xy.allFinite()) {
    error = "follow_up_targets: a sketch point is NaN or infinite";
    return false;
  }
  Eigen::MatrixXd T(xy.rows(), 3);
  for (Eigen::Index k = 0; k < xy.rows(); ++k) {
    const Eigen::Vector3d p = V.row(handles[size_t(k)]).transpose();
    const Eigen::Vector3d s(xy(k, 0), xy(k, 1), view.row(2).dot(p));
    T.row(k) = (view.transpose() * s).transpose();
  }
  targets = std::move(T);
  return true;
}

bool translate_targets(const Eigen::MatrixXd& V, const std::vector<int>& handles,
                       const Eigen::Vector2d& dxy, const Eigen::Matrix3d& view,
                       Eigen::MatrixXd& targets, std::string& error) {
  if (!handles_valid(handles, int(V.rows()), error)) return false;
  if (!dxy.allFinite()) {
    error = "translate_targets: the translation is NaN or infinite";
    return false;
  }
  const Eigen::RowVector3d d = (view.transpose() * Eigen::Vector3d(dxy.x(), dxy.y(), 0)).transpose();
  Eigen::MatrixXd T(Eigen::Index(handles.size()), 3);
  for (size_t k = 0; k < handles.size(); ++k) T.row(Eigen::Index(k)) = V.row(handles[k]) + d;
  targets = std::move(T);
  return true;
}

}  // namespace s2f::geom
