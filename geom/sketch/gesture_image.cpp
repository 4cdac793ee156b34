#include "geom/sketch/gesture_image.h"

#include <cmath>
#include <vector>

#include "geom/sketch/ink_components.h"
#include "geom/sketch/rasterize_sketch.h"

namespace s2f::geom {

bool gesture_image(const Eigen::MatrixX2d& stroke, Image& image, std::string& error) {
  if (stroke.rows() == 0) {
    error = "gesture: empty stroke";
    return false;
  }
  if (!stroke.allFinite()) {
    error = "gesture: stroke has non-finite points";
    return false;
  }
  // Whole-pixel move of the bounding box's centre onto the canvas centre (so
  // no ink is lost off the canvas), then the picture's normalisation: the
  // result is the one a PNG of the stroke drawn where it was gives.
  const Eigen::RowVector2d lo = stroke.colwise().minCoeff(), hi = stroke.colwise().maxCoeff();
  const Eigen::RowVector2d mid = 0.5 * (lo + hi);
  const Eigen::RowVector2d shift(std::round(0.5 * kSketchSize - mid.x()), std::round(0.5 * kSketchSize - mid.y()));
  const Eigen::MatrixX2d moved = stroke.rowwise() + shift;
  Image drawn = sketch_canvas();
  rasterize_stroke(moved, false, drawn);
  if (!gesture_image_normalize(drawn, image, error)) {
    // Nothing on the canvas (cannot happen for finite points after the move): keep the blank picture.
    image = drawn;
  }
  return true;
}

bool gesture_image_normalize(const Image& in, Image& out, std::string& error) {
  if (in.width != kSketchSize || in.height != kSketchSize || in.channels < 1 ||
      in.pixels.size() != size_t(in.width) * in.height * in.channels) {
    error = "gesture_image_normalize: need a 256 x 256 picture, got " + std::to_string(in.width) + " x " +
            std::to_string(in.height);
    return false;
  }
  const int n = kSketchSize;
  int x0 = n, x1 = -1, y0 = n, y1 = -1;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (in.pixels[(size_t(y) * n + x) * in.channels] < 128)
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (x1 < 0) {
    error = "gesture_image_normalize: the picture has no ink";
    return false;
  }
  // Box centre (x0 + x1) / 2 to the canvas centre 127.5 (pixel centres are
  // integers); odd sizes go half a pixel left / up.
  const int dx = int(std::floor(0.5 * (n - 1 - x0 - x1))), dy = int(std::floor(0.5 * (n - 1 - y0 - y1)));
  Image o(n, n, 1, kPaper);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (in.pixels[(size_t(y) * n + x) * in.channels] < 128) o.pixels[size_t(y + dy) * n + (x + dx)] = kInk;
  out = std::move(o);
  return true;
}

int gesture_ink_components(const Image& im, int min_pixels) {
  int count = 0;
  for (int size : ink_component_sizes(im)) count += size >= min_pixels;
  return count;
}

}  // namespace s2f::geom
