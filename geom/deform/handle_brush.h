// Handle selection by brushing and erasing (paper 3.3, selection step): the
// pen paints over the visible surface and adds (or removes) the vertices
// under it. A selection is an ascending list of vertex ids.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace s2f::geom {

// Adds (erase = false) or removes (erase = true) the vertices of V (#V by 3),
// F (#F by 3) facing the viewer in `view` (ortho_view.h) whose screen point
// is within `radius` cm of the polyline `stroke` (#S by 2, cm; one point is a
// dab). `selection` is changed only on success; refuses an empty or NaN
// stroke and a non-positive radius.
bool handle_brush(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::Matrix3d& view,
                  const Eigen::MatrixXd& stroke, double radius, bool erase,
                  std::vector<int>& selection, std::string& error);

// Distance from (x, y) to the polyline P (#P by 2, at least one point).
double polyline_distance(const Eigen::MatrixXd& P, double x, double y);

}  // namespace s2f::geom
