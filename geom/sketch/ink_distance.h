// How far apart two sketches' lines are: the exact Euclidean distance
// transform of a sketch's ink (Felzenszwalb and Huttenlocher 2012) and the
// symmetric mean (chamfer) distance between the ink of two sketches, in
// canvas pixels. Ink is a pixel darker than 128 (rasterize_sketch.h).
#pragma once
#include <Eigen/Core>

#include "geom/mesh/image.h"
#include "geom/sketch/ink_mask.h"

namespace s2f::geom {

// Distance in pixels from every pixel of the grey `sketch` (rows x columns)
// to the nearest ink pixel centre; +inf everywhere when there is no ink.
Eigen::MatrixXf distance_to_ink(const Image& sketch);

// Half the sum of the mean distance from a's ink to b's and from b's ink to
// a's (0: the same lines). +inf when either has no ink or the sizes differ.
double ink_distance(const Image& a, const Image& b);

// The mean distance from the polyline P (#P by 2 canvas points; `closed`:
// last joined to first) to the sketch's nearest ink, sampled every pixel or
// less, each sample's distance capped at `cap` (a stretch with no ink near
// counts as cap, not as the distance to some far line). Each sample looks
// only within `cap` of itself, so it costs no distance transform. -1 for
// fewer than two points or non-finite ones.
double polyline_ink_distance(const Image& sketch, const Eigen::MatrixX2d& P, bool closed, double cap);
// The same on the sketch's ink_mask (made once for many lines).
double polyline_ink_distance(const InkMask& ink, const Eigen::MatrixX2d& P, bool closed, double cap);

}  // namespace s2f::geom
