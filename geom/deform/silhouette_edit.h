// Silhouette-driven editing (Nealen et al. 2007, FiberMesh/"sketch-based
// silhouette editing"): find the mesh's silhouette in the current view, take
// the piece of it that runs between the ends of a drawn line, and make it the
// handle, with targets on the line. Used when a line gesture is drawn with no
// handle marked (paper 3.3) and for the side-view profile.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace s2f::geom {

// Silhouette edges of V (#V by 3), F (#F by 3) seen in `view` (ortho_view.h):
// #E by 2 vertex pairs whose two triangles face opposite ways, plus boundary
// edges of a triangle facing the viewer; edges with an end hidden behind
// nearer triangles are left out (only the visible silhouette).
void silhouette_edges(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                      const Eigen::Matrix3d& view, Eigen::MatrixXi& E);

// Handles (#H vertex ids along the silhouette, in order) and their targets
// (#H by 3): the silhouette path between the silhouette vertices nearest to
// the stroke's two ends (shortest path on the silhouette edges in screen
// space), mapped onto `stroke` (#S by 2, cm, at least 2 points) by relative
// arc length; depth is kept. Refuses a NaN or too short stroke, ends farther
// than `max_distance` cm from the silhouette, and ends on unconnected
// silhouette pieces.
bool silhouette_edit_targets(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const Eigen::Matrix3d& view, const Eigen::MatrixXd& stroke,
                             double max_distance, std::vector<int>& handles,
                             Eigen::MatrixXd& targets, std::string& error);

}  // namespace s2f::geom
