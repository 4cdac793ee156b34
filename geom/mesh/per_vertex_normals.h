#pragma once
#include <Eigen/Core>

namespace s2f::geom {

// Area-weighted unit vertex normals (#V by 3) of triangles F (#F by 3) over V (#V by 3).
// Vertices in no triangle get a zero normal.
Eigen::MatrixXd per_vertex_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace s2f::geom
