#include "geom/mesh/image.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "test_util.h"
#include "base/source_dirs.h"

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

TEST_CASE("png alpha is composited over white paper", "[image]") {
  // Black lines on a transparent background: RGBA (0, 0, 0, 0) where nothing
  // is drawn. Without alpha it read as all black.
  const std::string dir = test_temp_dir("image_alpha");
  std::string error;
  const unsigned char rgba[] = {0, 0, 0, 0,   0, 0, 0, 255,  0, 0, 0, 128,
                                255, 0, 0, 255, 10, 20, 30, 0, 200, 200, 200, 255};
  // A 3 x 2 RGBA PNG written with stb (geom writes grey and RGB only).
  REQUIRE(test_write_rgba_png(dir + "/a.png", 3, 2, rgba));
  Image g, c;
  REQUIRE(read_png(dir + "/a.png", 1, g, error));
  REQUIRE(read_png(dir + "/a.png", 3, c, error));
  CHECK(*g.at(0, 0) == 255);  // transparent: paper
  CHECK(*g.at(1, 0) == 0);    // opaque black: ink
  CHECK(std::abs(int(*g.at(2, 0)) - 127) <= 1);
  CHECK(*g.at(1, 1) == 255);
  CHECK(*g.at(2, 1) == 200);
  CHECK(c.at(0, 1)[0] == 255);
  CHECK(c.at(0, 1)[1] == 0);
  CHECK(c.at(1, 1)[2] == 255);
}

TEST_CASE("png with a header and no image data says why", "[image]") {
  const std::string dir = test_temp_dir("image_ihdr");
  const unsigned char ihdr_only[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                                     0, 0, 1, 0, 0, 0, 1, 0, 8, 0, 0, 0, 0, 0x5c, 0x6d, 0x72, 0x66};
  std::ofstream(dir + "/h.png", std::ios::binary).write(reinterpret_cast<const char*>(ihdr_only), sizeof ihdr_only);
  Image r;
  std::string error;
  CHECK_FALSE(read_png(dir + "/h.png", 1, r, error));
  INFO(error);
  CHECK(error.find("()") == std::string::npos);
  CHECK(error.find("not a readable PNG (") != std::string::npos);
}

namespace {

// read_png's message for a fixture of tests/cli/data/ (empty: it was read).
std::string fixture_refusal(const std::string& name) {
  Image r;
  std::string error;
  if (read_png(s2f::source_dir() + "/tests/cli/data/" + name, 1, r, error)) return "";
  INFO(error);
  CHECK(!error.empty());
  return error;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("a PNG whose header claims a gigapixel is refused before decoding", "[image]") {
  // 98 bytes claiming 64 x 16,121,920 pixels (found by fuzz_png: stb_image
  // allocated and cleared 4 GB before noticing the data was missing).
  CHECK(has(fixture_refusal("huge_dims.png"), "64 x 16121920 pixels"));
}

TEST_CASE("a PNG chunk that claims more bytes than the file has is refused before decoding", "[image]") {
  // 141 bytes whose IDAT header claims 1.6 GB (found by fuzz_png: stb_image
  // allocated that much before noticing the data was missing).
  CHECK(has(fixture_refusal("huge_chunk.png"), "a chunk of 1677721684 bytes runs past the end of the file"));
}

TEST_CASE("a PNG with an empty image data chunk is refused before decoding", "[image]") {
  // Found by fuzz_png: stb_image copies an empty first IDAT into a null
  // buffer, which UBSan reports.
  CHECK(has(fixture_refusal("empty_idat.png"), "an empty IDAT chunk"));
}

TEST_CASE("a PNG whose last chunk header is cut short is refused before decoding", "[image]") {
  // A good picture, then 8 bytes of a chunk header claiming 1 GB (found by
  // fuzz_png: stb_image allocated 2 GB for it before reading on).
  CHECK(has(fixture_refusal("cut_chunk.png"), "the file ends before its IEND chunk"));
}

TEST_CASE("a PNG without its IEND chunk is refused, a whole one read", "[image]") {
  CHECK(has(fixture_refusal("no_iend.png"), "the file ends before its IEND chunk"));
  CHECK(fixture_refusal("small.png").empty());
}

TEST_CASE("a PNG whose chunk CRC does not match is refused: stb_image would decode the damage", "[image]") {
  CHECK(has(fixture_refusal("bad_crc.png"), "the IDAT chunk's CRC does not match: the file is damaged"));
  // The CRC of PNG's own example: IEND's is ae 42 60 82.
  const unsigned char iend[] = {'I', 'E', 'N', 'D'};
  CHECK(png_crc(iend, 4) == 0xae426082u);
}
