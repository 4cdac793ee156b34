// engine/sketch_scan: a drawing at another size, inverted and off centre, maps
// onto the canvas as the same drawing does at the canvas size.
#include "engine/sketch_scan.h"

#include <catch2/catch.hpp>

#include "engine/pictures.h"
#include "base/source_dirs.h"

using namespace s2f;
using namespace s2f::engine;

TEST_CASE("sketch_scan: size, polarity and placement do not change the mapped canvas", "[sketch_scan]") {
  Image smile;
  std::string error;
  REQUIRE(read_image(s2f::source_dir() + "/docs/freehand/smile.png", 1, smile, error));
  const double box[4] = {60, 40, 196, 230};
  Image a, b;
  SketchScan fa, fb;
  REQUIRE(sketch_scan_to_canvas(smile, box, a, fa, error));
  CHECK_FALSE(fa.inverted);
  // Twice the size, light lines on black, placed at (70, 33) of a 600 x 560 picture.
  Image big(600, 560, 1, 0);
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 512; ++x)
      big.pixels[size_t(y + 33) * 600 + x + 70] = uint8_t(255 - smile.pixels[size_t(y / 2) * 256 + x / 2]);
  REQUIRE(sketch_scan_to_canvas(big, box, b, fb, error));
  CHECK(fb.inverted);
  CHECK(fb.scale == Approx(fa.scale / 2).epsilon(0.02));
  long both = 0, either = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const bool ia = a.pixels[i] < 128, ib = b.pixels[i] < 128;
    both += ia && ib, either += ia || ib;
  }
  INFO("IoU " << double(both) / double(either));
  CHECK(double(both) / double(either) > 0.8);
  // The ink's box fills the target box in one direction, centred in the other.
  long x0 = 256, x1 = -1, y0 = 256, y1 = -1;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      if (a.pixels[size_t(y) * 256 + x] < 128) x0 = std::min<long>(x0, x), x1 = std::max<long>(x1, x), y0 = std::min<long>(y0, y), y1 = std::max<long>(y1, y);
  CHECK(std::abs(0.5 * (x0 + x1) - 128) <= 1.5);
  CHECK(std::abs(0.5 * (y0 + y1) - 135) <= 1.5);
  CHECK((std::abs(double(x1 - x0) - 136) <= 2 || std::abs(double(y1 - y0) - 190) <= 2));
  // Blank pictures are refused.
  Image blank(300, 200, 1, 255);
  CHECK_FALSE(sketch_scan_to_canvas(blank, box, b, fb, error));
}
