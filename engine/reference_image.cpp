#include "engine/reference_image.h"

#include <algorithm>

#include "geom/mesh/image.h"

namespace s2f::engine {

namespace {

// Box average by `f` in each direction (the last partial boxes averaged over what they hold).
ReferenceImage shrink(const geom::Image& img, int f) {
  ReferenceImage out;
  out.width = (img.width + f - 1) / f, out.height = (img.height + f - 1) / f;
  out.rgb.assign(size_t(out.width) * out.height * 3, 0);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      unsigned sum[3] = {0, 0, 0}, n = 0;
      for (int v = y * f; v < std::min(img.height, (y + 1) * f); ++v)
        for (int u = x * f; u < std::min(img.width, (x + 1) * f); ++u, ++n) {
          const uint8_t* p = img.at(u, v);
          for (int c = 0; c < 3; ++c) sum[c] += p[c];
        }
      uint8_t* q = out.rgb.data() + (size_t(y) * out.width + x) * 3;
      for (int c = 0; c < 3; ++c) q[c] = uint8_t((sum[c] + n / 2) / n);
    }
  return out;
}

}  // namespace

bool reference_image_read(const std::string& path, ReferenceImage& out, std::string& error, int max_side) {
  if (max_side < 1) {
    error = path + ": a reference image needs a side of at least 1 pixel";
    return false;
  }
  geom::Image img;
  if (!geom::read_png(path, 3, img, error)) return false;
  if (img.width < 1 || img.height < 1) {
    error = path + ": an empty image";
    return false;
  }
  const int side = std::max(img.width, img.height);
  out = shrink(img, (side + max_side - 1) / max_side);
  return true;
}

}  // namespace s2f::engine
