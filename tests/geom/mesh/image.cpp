#include "geom/mesh/image.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

TEST_CASE("png round trip keeps grey and rgb pixels", "[image]") {
  const std::string dir = test_temp_dir("image");
  std::string error;
  Image g(7, 5, 1, 255);
  *g.at(3, 2) = 0;
  *g.at(6, 4) = 17;
  REQUIRE(write_png(dir + "/g.png", g, error));
  Image r;
  REQUIRE(read_png(dir + "/g.png", 1, r, error));
  CHECK(r.width == 7);
  CHECK(r.height == 5);
  CHECK(r.pixels == g.pixels);
  Image c(4, 3, 3, 0);
  c.at(1, 1)[2] = 200;
  REQUIRE(write_png(dir + "/c.png", c, error));
  REQUIRE(read_png(dir + "/c.png", 3, r, error));
  CHECK(r.pixels == c.pixels);
}

TEST_CASE("png reader and writer refuse bad input", "[image]") {
  const std::string dir = test_temp_dir("image_bad");
  std::string error;
  Image r;
  std::ofstream(dir + "/junk.png") << "not a png at all";
  CHECK_FALSE(read_png(dir + "/junk.png", 1, r, error));
  CHECK(error.find("junk.png") != std::string::npos);
  CHECK_FALSE(read_png(dir + "/missing.png", 1, r, error));
  Image bad;
  bad.width = 3;
  bad.height = 3;
  bad.channels = 1;  // no pixels
  CHECK_FALSE(write_png(dir + "/bad.png", bad, error));
  CHECK(error.find("malformed") != std::string::npos);
}
