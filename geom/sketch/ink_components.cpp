#include "geom/sketch/ink_components.h"

#include <cstdint>

namespace s2f::geom {

std::vector<int> ink_component_sizes(const Image& im) {
  const int w = im.width, h = im.height;
  auto ink = [&](int p) { return im.pixels[size_t(p) * size_t(im.channels)] < 128; };
  std::vector<uint8_t> seen(size_t(w) * size_t(h), 0);
  std::vector<int> stack, sizes;
  for (int s = 0; s < w * h; ++s) {
    if (seen[size_t(s)] || !ink(s)) continue;
    seen[size_t(s)] = 1;
    stack.assign(1, s);
    int size = 0;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      ++size;
      const int px = p % w, py = p / w;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = px + dx, qy = py + dy;
          if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const int q = qy * w + qx;
          if (!seen[size_t(q)] && ink(q)) seen[size_t(q)] = 1, stack.push_back(q);
        }
    }
    sizes.push_back(size);
  }
  return sizes;
}

}  // namespace s2f::geom
