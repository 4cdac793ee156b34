#include <algorithm>

#include "ui/desktop/renderer.h"

namespace s2f::desktop {

void camera_orbit(Camera& c, float dx, float dy) {
  c.yaw += dx * 0.4f;
  c.pitch = std::clamp(c.pitch + dy * 0.4f, -89.f, 89.f);
}

void camera_pan(Camera& c, float dx, float dy, float h) {
  // One pixel moves the target by what a pixel covers at its distance (30 degree field of view).
  const float per_px = c.distance * 0.536f / std::max(1.f, h);
  c.pan_x -= dx * per_px;
  c.pan_y += dy * per_px;
}

void camera_zoom(Camera& c, float wheel) { c.distance = std::clamp(c.distance * (wheel > 0 ? 0.9f : 1.111f), 15.f, 300.f); }

}  // namespace s2f::desktop
