#include "engine/offline/gesture_independent.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "base/file.h"
#include "base/json_strict.h"
#include "engine/gesture_classes.h"
#include "base/source_dirs.h"

namespace s2f::engine {

std::string gesture_independent_default_path() {
  return s2f::source_dir() + "/tests/data/gestures_independent.json";
}

std::string gesture_validation_default_path() {
  return s2f::source_dir() + "/tests/data/gestures_validation.json";
}

std::string gesture_recorded_default_path() { return s2f::source_dir() + "/tests/data/gestures_app.json"; }

bool gesture_stroke_set_read(const std::string& path, GestureStrokeSet& out, std::string& error) {
  std::string text;
  if (!read_whole_file(path, text, error)) return false;
  nlohmann::json j;
  if (!json_parse_strict(text, j, error)) return error = path + ": " + error, false;
  if (!j.is_object() || !j.contains("strokes") || !j["strokes"].is_array()) {
    error = path + ": not a JSON object with a \"strokes\" array";
    return false;
  }
  GestureStrokeSet s;
  const auto& arr = j["strokes"];
  for (size_t i = 0; i < arr.size(); ++i) {
    const auto& e = arr[i];
    const std::string where = path + ": stroke " + std::to_string(i) + ": ";
    if (!e.is_object() || !e.contains("class") || !e["class"].is_string() || !e.contains("points") ||
        !e["points"].is_array()) {
      error = where + "needs \"class\" (a string) and \"points\" (an array)";
      return false;
    }
    const std::string name = e["class"].get<std::string>();
    int label = -2;
    if (name == "none") label = -1;
    for (int c = 0; c < kGestureClasses; ++c)
      if (name == gesture_name(Gesture(c))) label = c;
    if (label == -2) {
      error = where + "unknown class \"" + name + "\"";
      return false;
    }
    const auto& pts = e["points"];
    if (pts.empty()) {
      error = where + "no points";
      return false;
    }
    Eigen::MatrixX2d m(long(pts.size()), 2);
    for (size_t k = 0; k < pts.size(); ++k) {
      const auto& q = pts[k];
      if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number()) {
        error = where + "point " + std::to_string(k) + " is not [x, y]";
        return false;
      }
      m(long(k), 0) = q[0].get<double>(), m(long(k), 1) = q[1].get<double>();
      if (!std::isfinite(m(long(k), 0)) || !std::isfinite(m(long(k), 1))) {
        error = where + "non-finite point";
        return false;
      }
    }
    s.strokes.push_back(std::move(m));
    s.labels.push_back(label);
    s.styles.push_back(e.contains("style") && e["style"].is_string() ? e["style"].get<std::string>() : "");
  }
  out = std::move(s);
  return true;
}

}  // namespace s2f::engine
