// Snapping a curve onto a sketch's lines: how unlabelled freehand ink gets the
// labels of the curve handles a face predicts near it.
#pragma once
#include <Eigen/Core>

#include "geom/mesh/image.h"
#include "geom/sketch/ink_mask.h"

namespace s2f::geom {

// Moves every point of P (#P by 2 canvas points, column then row) onto the
// sketch's line nearest to it within `radius` pixels: from the nearest ink
// pixel (darker than 128), two mean-shift steps over the ink within 2 pixels,
// to about the middle of the stroke. Points with no ink that near (and non-finite ones) stay.
// Returns how many points moved or already lay on ink.
int snap_to_ink(const InkMask& ink, double radius, Eigen::MatrixX2d& P);
// The same on the sketch's ink_mask, made for this call: a caller snapping
// onto one drawing many times makes the mask once.
int snap_to_ink(const Image& sketch, double radius, Eigen::MatrixX2d& P);

}  // namespace s2f::geom
