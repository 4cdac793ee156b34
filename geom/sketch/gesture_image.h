// The gesture classifier's input image: one pen stroke drawn on the 256 x 256
// canvas with its bounding box centred (size kept: a dot stays small, a huge
// loop huge), with the shared sketch line width.
#pragma once
#include <Eigen/Core>
#include <string>

#include "geom/mesh/image.h"

namespace s2f::geom {

// `stroke`: #P by 2 canvas points (column, row) in drawing order. False with
// `error` for an empty stroke or non-finite points.
bool gesture_image(const Eigen::MatrixX2d& stroke, Image& image, std::string& error);

}  // namespace s2f::geom
