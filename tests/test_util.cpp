#include "test_util.h"

#include "geom/sketch/rasterize_sketch.h"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <memory>

namespace s2f {

std::string test_ict_dir() {
  std::string dir, error;
  if (!geom::ict_locate("", dir, error)) FAIL(error);
  return dir;
}

const geom::IctModel& test_ict_model() {
  static std::unique_ptr<geom::IctModel> model;
  if (!model) {
    auto m = std::make_unique<geom::IctModel>();
    std::string error;
    if (!geom::ict_load(test_ict_dir(), *m, error)) FAIL(error);
    model = std::move(m);
  }
  return *model;
}

long test_ink_pixels(const geom::Image& image) {
  long n = 0;
  for (uint8_t p : image.pixels) n += p == geom::kInk;
  return n;
}

std::string test_temp_dir(const std::string& tag) {
  std::string pattern = "/tmp/s2f_" + tag + "_XXXXXX";
  char* d = mkdtemp(pattern.data());
  if (!d) FAIL("cannot create a temporary folder");
  return d;
}

}  // namespace s2f

#include <stb/stb_image_write.h>

namespace s2f {
bool test_write_rgba_png(const std::string& path, int width, int height, const unsigned char* rgba) {
  return stbi_write_png(path.c_str(), width, height, 4, rgba, width * 4) != 0;
}
}  // namespace s2f
