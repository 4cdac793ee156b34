#include "geom/deform/bulge.h"

#include <cmath>

#include "geom/deform/handle_targets.h"
#include "geom/mesh/per_vertex_normals.h"

namespace s2f::geom {

bool bulge_targets(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                   const std::vector<int>& handles, int level, double step,
                   Eigen::MatrixXd& targets, std::string& error) {
  if (!handles_valid(handles, int(V.rows()), error)) return false;
  if (level == 0 || level < -3 || level > 3) {
    error = "bulge_targets: level must be -3..-1 (depress) or 1..3 (bulge), got " +
            std::to_string(level);
    return false;
  }
  if (!(step > 0) || !std::isfinite(step)) {
    error = "bulge_targets: step must be a positive distance";
    return false;
  }
  if (F.rows() == 0 || F.cols() != 3 || F.minCoeff() < 0 || F.maxCoeff() >= V.rows()) {
    error = "bulge_targets: triangles refer to vertices outside the mesh";
    return false;
  }
  // Normals only around the handles would do, but the whole mesh costs ~1 ms.
  const Eigen::MatrixXd N = per_vertex_normals(V, F);
  Eigen::MatrixXd T(Eigen::Index(handles.size()), 3);
  for (size_t k = 0; k < handles.size(); ++k) {
    const Eigen::RowVector3d n = N.row(handles[k]);
    if (!(n.norm() > 0.5)) {
      error = "bulge_targets: handle vertex " + std::to_string(handles[k]) + " has no normal";
      return false;
    }
    T.row(Eigen::Index(k)) = V.row(handles[k]) + double(level) * step * n;
  }
  targets = std::move(T);
  return true;
}

}  // namespace s2f::geom
