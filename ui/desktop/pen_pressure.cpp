#include "ui/desktop/pen_pressure.h"

#include <algorithm>
#include <cmath>

namespace s2f::desktop {

bool pressure_axis_find(const std::vector<Valuator>& valuators, PressureAxis& out) {
  out = PressureAxis();
  for (const Valuator& v : valuators) {
    if (v.label != kPressureLabel || v.number < 0) continue;
    if (!std::isfinite(v.min) || !std::isfinite(v.max) || !(v.max > v.min)) continue;  // no range to normalise by
    out.number = v.number, out.min = v.min, out.max = v.max;
    return true;
  }
  return false;
}

bool pressure_normalise(const PressureAxis& axis, double raw, double& out) {
  if (axis.number < 0 || !(axis.max > axis.min) || !std::isfinite(raw)) return false;
  out = std::clamp((raw - axis.min) / (axis.max - axis.min), 0.0, 1.0);
  return true;
}

bool valuator_value(const unsigned char* mask, int mask_len, const double* values, int number, double& out) {
  if (!mask || number < 0 || number >= mask_len * 8 || !(mask[number >> 3] & (1 << (number & 7)))) return false;
  int index = 0;  // values are packed: the set bits below `number` come first
  for (int k = 0; k < number; ++k) index += (mask[k >> 3] >> (k & 7)) & 1;
  out = values[index];
  return true;
}

void pen_pressure_set_devices(PenPressure& p, const std::map<int, std::vector<Valuator>>& devices) {
  std::map<int, PressureAxis> axes;
  for (const auto& [id, valuators] : devices) {
    PressureAxis a;
    if (pressure_axis_find(valuators, a)) axes[id] = a;
  }
  for (auto it = p.last.begin(); it != p.last.end();) {
    const auto now = axes.find(it->first), before = p.axes.find(it->first);
    const bool same = now != axes.end() && before != p.axes.end() && now->second.number == before->second.number &&
                      now->second.min == before->second.min && now->second.max == before->second.max;
    it = same ? std::next(it) : p.last.erase(it);
  }
  p.axes = std::move(axes);
}

void pen_pressure_event(PenPressure& p, int device, const unsigned char* mask, int mask_len, const double* values) {
  p.source = device;
  const auto a = p.axes.find(device);
  double raw = 0, v = 0;
  // An event without the pressure valuator leaves it unchanged (drivers send changed axes only).
  if (a != p.axes.end() && valuator_value(mask, mask_len, values, a->second.number, raw) &&
      pressure_normalise(a->second, raw, v))
    p.last[device] = v;
}

double pen_pressure_current(const PenPressure& p) {
  if (!p.axes.count(p.source)) return -1;
  const auto it = p.last.find(p.source);
  return it == p.last.end() ? -1 : it->second;
}

std::string pen_pressure_summary(const PenPressure& p) {
  if (p.axes.empty()) return "no pressure device";
  return std::to_string(p.axes.size()) + (p.axes.size() == 1 ? " device reports" : " devices report") + " pressure";
}

}  // namespace s2f::desktop
