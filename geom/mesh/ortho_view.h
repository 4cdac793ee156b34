// The orthographic views the editing operations work in: screen x, screen y
// and depth towards the viewer are the rows of a rotation applied to model
// points (centimetres). Front view = identity; side views turn about +Y with
// the same sign as ShadedView::yaw_degrees (positive turns the face to its left).
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace s2f::geom {

// 3 by 3 rotation: row 0 = screen right, row 1 = screen up, row 2 = towards the viewer.
inline Eigen::Matrix3d ortho_view(double yaw_degrees) {
  const double a = yaw_degrees * M_PI / 180.0;
  Eigen::Matrix3d R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return R;
}

}  // namespace s2f::geom
