#include "geom/deform/handle_brush.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geom/mesh/per_vertex_normals.h"

namespace s2f::geom {

double polyline_distance(const Eigen::MatrixXd& P, double x, double y) {
  const Eigen::Vector2d q(x, y);
  double best = (P.row(0).transpose() - q).norm();
  for (Eigen::Index i = 0; i + 1 < P.rows(); ++i) {
    const Eigen::Vector2d a = P.row(i).transpose(), b = P.row(i + 1).transpose();
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - q).norm());
  }
  return best;
}

bool handle_brush(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::Matrix3d& view,
                  const Eigen::MatrixXd& stroke, double radius, bool erase,
                  std::vector<int>& selection, std::string& error) {
  if (stroke.rows() == 0 || stroke.cols() != 2) {
    error = "handle_brush: empty stroke";
    return false;
  }
  if (!stroke.allFinite()) {
    error = "handle_brush: a stroke point is NaN or infinite";
    return false;
  }
  if (!(radius > 0) || !std::isfinite(radius)) {
    error = "handle_brush: radius must be a positive distance";
    return false;
  }
  if (F.rows() == 0 || F.cols() != 3 || F.minCoeff() < 0 || F.maxCoeff() >= V.rows()) {
    error = "handle_brush: triangles refer to vertices outside the mesh";
    return false;
  }
  for (int v : selection)
    if (v < 0 || v >= V.rows()) {
      error = "handle_brush: selected vertex " + std::to_string(v) + " is outside the mesh";
      return false;
    }
  const Eigen::MatrixXd N = per_vertex_normals(V, F);
  const Eigen::RowVector2d lo = stroke.colwise().minCoeff().array() - radius;
  const Eigen::RowVector2d hi = stroke.colwise().maxCoeff().array() + radius;
  std::vector<char> mark(size_t(V.rows()), 0);
  for (int v : selection) mark[size_t(v)] = 1;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d s = view * V.row(v).transpose();
    if (s.x() < lo.x() || s.x() > hi.x() || s.y() < lo.y() || s.y() > hi.y()) continue;
    if (N.row(v).dot(view.row(2)) <= 0) continue;  // the far side is not under the pen
    if (polyline_distance(stroke, s.x(), s.y()) <= radius) mark[size_t(v)] = erase ? 0 : 1;
  }
  std::vector<int> out;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (mark[size_t(v)]) out.push_back(int(v));
  selection = std::move(out);
  return true;
}

}  // namespace s2f::geom
