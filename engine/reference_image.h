// A picture to trace on the canvas (a photo or a scanned drawing), as the
// desktop app shows it under the strokes. It is not part of the session: the
// engine never reads it, so it cannot change the face.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace s2f::engine {

struct ReferenceImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // height rows of width * 3 bytes, top row first
};

// Reads PNG, JPEG or any format stb_image knows (PNG chunks checked as for
// sketches), averaged down by a whole factor until its longer side is at most
// `max_side` pixels (a texture every GL 3.3 driver takes). False with "PATH: why".
constexpr int kReferenceMaxSide = 2048;
bool reference_image_read(const std::string& path, ReferenceImage& out, std::string& error,
                          int max_side = kReferenceMaxSide);

}  // namespace s2f::engine
