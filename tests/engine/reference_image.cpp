#include "engine/reference_image.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "geom/mesh/image.h"

using s2f::engine::reference_image_read;
using s2f::engine::ReferenceImage;

namespace {

std::string temp_path(const std::string& name) {
  const char* d = std::getenv("TMPDIR");
  return std::string(d && *d ? d : "/tmp") + "/s2f_reference_" + name;
}

}  // namespace

TEST_CASE("a reference image is read as RGB and averaged down to its longest side") {
  s2f::geom::Image img(10, 4, 3, 0);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 10; ++x) {
      uint8_t* p = img.at(x, y);
      p[0] = uint8_t(x * 20), p[1] = uint8_t(y * 60), p[2] = 200;
    }
  const std::string path = temp_path("small.png");
  std::string error;
  REQUIRE(s2f::geom::write_png(path, img, error));
  ReferenceImage ref;
  REQUIRE(reference_image_read(path, ref, error));
  CHECK(ref.width == 10);
  CHECK(ref.height == 4);
  REQUIRE(ref.rgb.size() == 120);
  CHECK(int(ref.rgb[(1 * 10 + 3) * 3 + 0]) == 60);
  CHECK(int(ref.rgb[(1 * 10 + 3) * 3 + 1]) == 60);
  // At most 4 pixels wide: boxes of 3 (the last one holds a single column).
  REQUIRE(reference_image_read(path, ref, error, 4));
  CHECK(ref.width == 4);
  CHECK(ref.height == 2);
  CHECK(int(ref.rgb[0]) == 20);   // columns 0-2: 0, 20, 40
  CHECK(int(ref.rgb[1]) == 60);   // rows 0-2: 0, 60, 120
  CHECK(int(ref.rgb[3 * 3]) == 180);  // the last box: column 9 alone
  CHECK(int(ref.rgb[(1 * 4 + 0) * 3 + 1]) == 180);  // row 3 alone
  std::remove(path.c_str());
}

TEST_CASE("a damaged or missing reference image is refused with the file's name, the old one kept") {
  const std::string path = temp_path("bad.png");
  {
    std::ofstream f(path, std::ios::binary);
    f << "\x89PNG\r\n\x1a\n" << std::string(20, 'x');
  }
  ReferenceImage ref;
  ref.width = 7;
  std::string error;
  CHECK_FALSE(reference_image_read(path, ref, error));
  CHECK(error.find(path) == 0);
  CHECK(ref.width == 7);
  CHECK_FALSE(reference_image_read(temp_path("missing.png"), ref, error));
  CHECK(error.find("missing.png") != std::string::npos);
  std::remove(path.c_str());
}
