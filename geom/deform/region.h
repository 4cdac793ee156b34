// Regions of interest for local deformation (paper 3.3, 5.2): the region
// gesture's lasso, or a geodesic neighbourhood of the handles when no lasso
// was drawn. A region is an ascending list of vertex ids.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace s2f::geom {

// Vertices of V (#V by 3), F (#F by 3) facing the viewer in `view` (see
// ortho_view.h) whose screen point lies inside the closed polygon `lasso`
// (#P by 2, model centimetres; even-odd rule). Refuses fewer than 3 points,
// NaN, a lasso of (near) zero area, and a lasso enclosing no vertex.
bool region_lasso(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::Matrix3d& view,
                  const Eigen::MatrixXd& lasso, std::vector<int>& region, std::string& error);

// Vertices within geodesic distance `radius` (cm, Dijkstra along mesh edges)
// of any seed vertex. Refuses an empty or out-of-range seed list and a
// non-positive radius.
bool region_around(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<int>& seeds,
                   double radius, std::vector<int>& region, std::string& error);

// Even-odd point-in-polygon test (polygon #P by 2, closed implicitly).
bool point_in_polygon(const Eigen::MatrixXd& polygon, double x, double y);

}  // namespace s2f::geom
