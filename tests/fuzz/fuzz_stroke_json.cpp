// libFuzzer target: the stroke JSON of `gesture STROKES.json`
// (engine::gesture_read_stroke_json) and the gesture image drawn from it.
#include <cmath>
#include <string>

#include "engine/gesture_classifier.h"
#include "fuzz_util.h"
#include "geom/sketch/gesture_image.h"

using namespace s2f;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = fuzz::scratch_path(".json");
  fuzz::write_scratch(path, data, size);
  Eigen::MatrixX2d stroke;
  std::string error;
  const bool ok = engine::gesture_read_stroke_json(path, stroke, error);
  fuzz::check_refusal(ok, error);
  if (ok) {
    if (stroke.rows() == 0 || !stroke.allFinite()) std::abort();
    if (stroke.rows() <= 4096) {  // the rasteriser on whatever points came in
      geom::Image img;
      const bool drawn = geom::gesture_image(stroke, img, error);
      fuzz::check_refusal(drawn, error);
    }
  }
  return 0;
}
