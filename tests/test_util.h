// Shared helpers for the tests: the ICT data, temporary folders.
#pragma once
#include <string>

#include "geom/face/ict_model.h"
#include "geom/mesh/image.h"

namespace s2f {

// The ICT folder (via ict_locate), failing the test with the reason when missing.
std::string test_ict_dir();
// The ICT model, loaded once per test process.
const geom::IctModel& test_ict_model();
// Pixels of a grey sketch that are ink (geom/sketch/rasterize_sketch.h's kInk).
long test_ink_pixels(const geom::Image& image);
// A fresh, empty temporary folder whose name starts with `tag`.
std::string test_temp_dir(const std::string& tag);

}  // namespace s2f

namespace s2f {
// Writes an RGBA PNG (stb), which geom's own writer does not make.
bool test_write_rgba_png(const std::string& path, int width, int height, const unsigned char* rgba);
}  // namespace s2f
