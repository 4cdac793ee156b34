// The sketch canvas (docs/system.md section 3, fixed) and the one line
// rasteriser shared by sketches rendered from meshes and strokes users draw,
// so that both look alike to the network: same canvas, same line width.
//
// Canvas: kSketchSize x kSketchSize grey pixels, 0 = ink, 255 = paper.
// Orthographic front view: model point (x, y) in ICT centimetres lies at
// canvas point (column, row) = (128 + 9x, 128 - 9(y - 2)); pixel (c, r) is
// the unit square centred on the integer point (c, r).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "geom/mesh/image.h"

namespace s2f::geom {

constexpr int kSketchSize = 256;
constexpr double kSketchPixelsPerCm = 9.0;
constexpr double kSketchCentreX = 128.0, kSketchCentreY = 128.0, kSketchModelY0 = 2.0;
// Stroke width in canvas pixels: a pixel is inked when its centre is within
// half of it from the polyline (lines come out 2 to 3 pixels wide).
constexpr double kSketchLineWidth = 2.5;
constexpr uint8_t kInk = 0, kPaper = 255;

// Canvas point of a model point (x, y) in centimetres (z is dropped).
inline Eigen::Vector2d canvas_from_model(double x, double y) {
  return {kSketchCentreX + kSketchPixelsPerCm * x,
          kSketchCentreY - kSketchPixelsPerCm * (y - kSketchModelY0)};
}
// Model (x, y) in centimetres of a canvas point.
inline Eigen::Vector2d model_from_canvas(double column, double row) {
  return {(column - kSketchCentreX) / kSketchPixelsPerCm,
          kSketchModelY0 - (row - kSketchCentreY) / kSketchPixelsPerCm};
}

// A blank canvas (kSketchSize square, paper).
Image sketch_canvas();

// Draws the polyline P (#P by 2 canvas points, column then row; the last point
// joined to the first when `closed`) into `image` with a hard-edged line of
// `width` pixels in `color` (one value per channel of `image`; grey images use
// color[0]). Points outside the image are clipped; non-finite points break the
// line there instead of drawing anything.
void rasterize_polyline(const Eigen::MatrixX2d& P, bool closed, double width, Image& image,
                        const uint8_t* color);
// Grey sketch stroke with the shared width and ink.
void rasterize_stroke(const Eigen::MatrixX2d& P, bool closed, Image& sketch);

}  // namespace s2f::geom
