#include "geom/mesh/image.h"

#include <cstdint>
#include <cstring>

#include <algorithm>
#include <array>
#include <cstdio>

// The only translation unit with stb's implementations.
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STB_IMAGE_WRITE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#include <stb_image.h>
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include "base/file.h"

namespace s2f::geom {

namespace {

void append_bytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
}

}  // namespace

bool write_png(const std::string& path, const Image& image, std::string& error) {
  if (image.width <= 0 || image.height <= 0 || (image.channels != 1 && image.channels != 3) ||
      image.pixels.size() != size_t(image.width) * image.height * image.channels) {
    error = path + ": malformed image (" + std::to_string(image.width) + "x" +
            std::to_string(image.height) + "x" + std::to_string(image.channels) + ")";
    return false;
  }
  std::string bytes;
  if (!stbi_write_png_to_func(append_bytes, &bytes, image.width, image.height, image.channels,
                              image.pixels.data(), image.width * image.channels)) {
    error = path + ": PNG encoding failed";
    return false;
  }
  return write_file_atomically(path, bytes, error);
}

namespace {

// A PNG's chunks must lie within the file: a few bytes can claim a chunk of
// gigabytes, which stb_image would allocate before finding the data missing.
// That holds for a last chunk whose header is cut short too, so a PNG must
// reach its IEND chunk (stb_image refuses one that does not, only later).
// Image data chunks must not be empty, and every chunk's CRC must hold
// (stb_image does not check them: a damaged file would read as other pixels).
// Empty when they fit (or the bytes are not a PNG), else the reason.
std::string png_chunk_problem(const std::string& bytes) {
  static const char kSignature[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kSignature, 8) != 0) return "";
  size_t at = 8;
  while (at + 12 <= bytes.size()) {
    const auto* b = reinterpret_cast<const unsigned char*>(bytes.data() + at);
    const uint64_t length = (uint64_t(b[0]) << 24) | (uint64_t(b[1]) << 16) | (uint64_t(b[2]) << 8) | b[3];
    if (at + 12 + length > bytes.size())
      return "a chunk of " + std::to_string(length) + " bytes runs past the end of the file";
    // stb_image copies an empty first IDAT into a null buffer (undefined, if
    // harmless); no encoder needs one.
    if (length == 0 && std::memcmp(b + 4, "IDAT", 4) == 0) return "an empty IDAT chunk";
    const unsigned char* c = b + 8 + length;
    const uint32_t stored = (uint32_t(c[0]) << 24) | (uint32_t(c[1]) << 16) | (uint32_t(c[2]) << 8) | c[3];
    if (png_crc(b + 4, 4 + size_t(length)) != stored)
      return "the " + std::string(reinterpret_cast<const char*>(b + 4), 4) +
             " chunk's CRC does not match: the file is damaged";
    if (std::memcmp(b + 4, "IEND", 4) == 0) return "";
    at += 12 + size_t(length);
  }
  return "the file ends before its IEND chunk";
}

}  // namespace

// ISO 3309's CRC-32 (polynomial 0xedb88320, reflected), as PNG specifies it.
uint32_t png_crc(const unsigned char* p, size_t n) {
  static const auto table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xff] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

bool read_png(const std::string& path, int channels, Image& image, std::string& error) {
  if (channels != 1 && channels != 3) {
    error = path + ": can only read into 1 or 3 channels";
    return false;
  }
  std::string bytes;
  if (!read_whole_file(path, bytes, error)) return false;
  int w = 0, h = 0, c = 0;
  if (bytes.size() > size_t(1) << 30) {
    error = path + ": file too large for an image";
    return false;
  }
  if (const std::string why = png_chunk_problem(bytes); !why.empty()) {
    error = path + ": not a readable PNG (" + why + ")";
    return false;
  }
  // The header's size first: a few bytes can claim a gigapixel image, which
  // stb_image would allocate and clear before finding the data missing.
  if (stbi_info_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()), int(bytes.size()), &w, &h, &c) &&
      double(w) * double(h) > double(kMaxImagePixels)) {
    error = path + ": image of " + std::to_string(w) + " x " + std::to_string(h) + " pixels, more than the " +
            std::to_string(kMaxImagePixels / 1000000) + " million a sketch may have";
    return false;
  }
  // Always read RGBA, then composite over white paper: a drawing on a
  // transparent background reads as its lines, not as all black.
  unsigned char* data = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                                              int(bytes.size()), &w, &h, &c, 4);
  if (!data) {
    const char* why = stbi_failure_reason();
    error = path + ": not a readable PNG (" + (why && *why ? why : "truncated or corrupt image data") + ")";
    return false;
  }
  image.width = w;
  image.height = h;
  image.channels = channels;
  image.pixels.resize(size_t(w) * h * channels);
  for (size_t i = 0, n = size_t(w) * h; i < n; ++i) {
    const unsigned char* p = data + 4 * i;
    const unsigned a = p[3];
    unsigned rgb[3];
    for (int k = 0; k < 3; ++k) rgb[k] = (p[k] * a + 255u * (255u - a) + 127u) / 255u;
    if (channels == 1)  // stb_image's own grey formula (exact for grey input)
      image.pixels[i] = uint8_t((rgb[0] * 77u + rgb[1] * 150u + rgb[2] * 29u) >> 8);
    else
      for (int k = 0; k < 3; ++k) image.pixels[3 * i + size_t(k)] = uint8_t(rgb[k]);
  }
  stbi_image_free(data);
  return true;
}

void image_paste(const Image& src, int x0, int y0, Image& dst) {
  for (int y = 0; y < src.height; ++y) {
    const int ty = y0 + y;
    if (ty < 0 || ty >= dst.height) continue;
    for (int x = 0; x < src.width; ++x) {
      const int tx = x0 + x;
      if (tx < 0 || tx >= dst.width) continue;
      const uint8_t* s = src.at(x, y);
      uint8_t* d = dst.at(tx, ty);
      for (int c = 0; c < dst.channels; ++c)
        d[c] = s[src.channels == 1 ? 0 : std::min(c, src.channels - 1)];
    }
  }
}

}  // namespace s2f::geom
