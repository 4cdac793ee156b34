// How far apart two sketches' lines are: the exact Euclidean distance
// transform of a sketch's ink (Felzenszwalb and Huttenlocher 2012) and the
// symmetric mean (chamfer) distance between the ink of two sketches, in
// canvas pixels. Ink is a pixel darker than 128 (rasterize_sketch.h).
#pragma once
#include <Eigen/Core>

#include "geom/mesh/image.h"

namespace s2f::geom {

// Distance in pixels from every pixel of the grey `sketch` (rows x columns)
// to the nearest ink pixel centre; +inf everywhere when there is no ink.
Eigen::MatrixXf distance_to_ink(const Image& sketch);

// Half the sum of the mean distance from a's ink to b's and from b's ink to
// a's (0: the same lines). +inf when either has no ink or the sizes differ.
double ink_distance(const Image& a, const Image& b);

}  // namespace s2f::geom
