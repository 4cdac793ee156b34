// The gesture classifier's input image: one pen stroke drawn on the 256 x 256
// canvas with the shared sketch line width, its ink cropped and centred
// (size kept: a dot stays small, a huge loop huge). Strokes and pictures of
// strokes (PNG) go through the same normalisation, gesture_image_normalize,
// so a stroke and its rasterised picture give the same image.
#pragma once
#include <Eigen/Core>
#include <string>

#include "geom/mesh/image.h"

namespace s2f::geom {

// `stroke`: #P by 2 canvas points (column, row) in drawing order. Draws it
// (moved by whole pixels onto the canvas) and normalises the picture with
// gesture_image_normalize. False with `error` for an empty stroke or
// non-finite points.
bool gesture_image(const Eigen::MatrixX2d& stroke, Image& image, std::string& error);

// Crops a 256 x 256 picture to its ink (pixels darker than 128) and moves it
// by whole pixels so the ink's bounding box is centred on the canvas; the
// size is kept. `out` is one channel, kInk on kPaper. False with `error` for
// a picture of another size or with no ink.
bool gesture_image_normalize(const Image& in, Image& out, std::string& error);

// Number of 8-connected ink components of at least `min_pixels` pixels (a pen
// stroke is one; a face sketch many).
int gesture_ink_components(const Image& image, int min_pixels);

}  // namespace s2f::geom
