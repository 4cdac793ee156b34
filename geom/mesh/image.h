// A small 8-bit image (grey or RGB) and PNG files (stb_image / stb_image_write).
// Sketches are grey images, 0 = ink, 255 = paper (what a PNG viewer shows as
// black lines on white); see rasterize_sketch.h.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace s2f::geom {

struct Image {
  int width = 0, height = 0, channels = 0;  // channels: 1 (grey) or 3 (RGB)
  std::vector<uint8_t> pixels;              // height rows of width * channels bytes

  Image() = default;
  Image(int w, int h, int c, uint8_t fill)
      : width(w), height(h), channels(c), pixels(size_t(w) * h * c, fill) {}
  bool empty() const { return pixels.empty(); }
  uint8_t* at(int x, int y) { return pixels.data() + (size_t(y) * width + x) * channels; }
  const uint8_t* at(int x, int y) const {
    return pixels.data() + (size_t(y) * width + x) * channels;
  }
};

// Writes `image` as PNG (through a temporary file, renamed). False with `error`
// (naming the file) when the image is malformed or the file cannot be written.
bool write_png(const std::string& path, const Image& image, std::string& error);

// Reads a PNG (or any format stb_image knows) into `image`, converted to
// `channels` (1 grey, 3 RGB). False with `error` naming the file otherwise.
// Images of more pixels are refused from their header, before decoding.
constexpr long kMaxImagePixels = 64L * 1000 * 1000;
bool read_png(const std::string& path, int channels, Image& image, std::string& error);
// PNG's CRC-32 of a chunk's type and data (n bytes from `type`): read_png
// refuses a chunk whose stored CRC differs (stb_image never checks).
uint32_t png_crc(const unsigned char* type, size_t n);

// Copies `src` (grey or RGB) into `dst` (RGB) with its top-left corner at (x0, y0);
// parts outside `dst` are clipped. For galleries.
void image_paste(const Image& src, int x0, int y0, Image& dst);

}  // namespace s2f::geom
