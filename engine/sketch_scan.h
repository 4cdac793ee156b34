// Pictures that are not in the canvas convention (any size, dark lines on
// light paper or light lines on dark) mapped onto the 256 x 256 canvas, so
// `infer --scan` can read scans and screenshots:
//   1. grey (channel mean), then Otsu's threshold of the grey histogram;
//   2. polarity: the class with fewer pixels is the ink (lines cover less than
//      half a drawing), so light-on-dark pictures are inverted;
//   3. the ink's bounding box is scaled uniformly (aspect kept) onto the box
//      the template face's projected curve handles take on the canvas
//      (silhouette and ears: the face's extent), centred on that box's centre;
//   4. a canvas pixel is ink when any ink pixel of the picture falls in its
//      footprint (downscaling keeps thin lines; upscaling thickens them).
#pragma once
#include <string>
#include <vector>

#include "engine/face_infer.h"

namespace s2f::engine {

struct SketchScan {
  int threshold = 128;      // grey level: ink is darker (or, inverted, lighter)
  bool inverted = false;    // light lines on a dark ground
  int box[4] = {0, 0, 0, 0};  // ink bounding box in the picture: x0, y0, x1, y1 (inclusive)
  double scale = 1;         // canvas pixels per picture pixel
  double target[4] = {0, 0, 0, 0};  // the face box on the canvas: x0, y0, x1, y1
  long ink_pixels = 0;      // of the picture
};

// The canvas box of the template face's projected curve handles.
void sketch_face_box(const FaceInfer& fi, double box[4]);

// Maps `picture` (1 or 3 channels, any size) onto a canvas. Refuses pictures
// with fewer than 20 ink pixels.
bool sketch_scan_to_canvas(const Image& picture, const double target[4], Image& canvas, SketchScan& scan,
                           std::string& error);

// The curves face_infer_staged's snapped handles found on the sketch: those
// with at least half of their points on ink.
std::vector<std::string> sketch_labels_found(const Image& sketch, const geom::SketchLines& snapped);

}  // namespace s2f::engine
