#include "geom/sketch/gesture_image.h"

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
  const Eigen::RowVector2d lo = stroke.colwise().minCoeff(), hi = stroke.colwise().maxCoeff();
  const Eigen::RowVector2d shift = Eigen::RowVector2d(0.5 * kSketchSize, 0.5 * kSketchSize) - 0.5 * (lo + hi);
  const Eigen::MatrixX2d moved = stroke.rowwise() + shift;
  image = sketch_canvas();
  rasterize_stroke(moved, false, image);
  return true;
}

}  // namespace s2f::geom
