// A small z-buffer renderer for pictures without a display (galleries, demo):
// orthographic view, headlight Lambert shading, grey surface on white.
#pragma once
#include <Eigen/Core>

#include "geom/mesh/image.h"

namespace s2f::geom {

struct ShadedView {
  double yaw_degrees = 0;    // rotation about +Y (positive turns the face to its left)
  double center_x = 0, center_y = 2;  // model point at the image centre (cm)
  double pixels_per_cm = 9;  // the sketch canvas scale at 256 pixels
  Eigen::Vector3d color{0.82, 0.78, 0.74};
};

// Renders triangles F (#F by 3) over V (#V by 3) into a width x height RGB
// image; `vertex_colors` (#V by 3, 0..1), when given, replaces view.color and
// is interpolated over each triangle (error maps).
Image render_shaded(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int width, int height,
                    const ShadedView& view = {}, const Eigen::MatrixXd* vertex_colors = nullptr);

}  // namespace s2f::geom
