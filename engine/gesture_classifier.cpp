#include "engine/gesture_classifier.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/file.h"
#include "base/json_strict.h"
#include "engine/gesture_reading.h"
#include "geom/sketch/gesture_image.h"
#include "nn/weights.h"
#include "base/timer.h"

namespace s2f::engine {

bool gesture_classifier_load(const std::string& path, GestureClassifier& c, std::string& error) {
  nn::WeightsFile f;
  if (!nn::weights_open(path, f, error)) return false;
  nn::Net n;
  if (!nn::net_build(f, nn::kernels_best(), {}, n, error)) return false;
  if (n.config.kind != "gesture_cnn") {
    error = "gesture_classifier_load: " + path + ": a " + n.config.kind + ", not a gesture_cnn";
    return false;
  }
  const nn::WeightsKv* kv = nn::weights_find_kv(f, "gesture.threshold");
  if (!kv || kv->type != nn::KvType::f64 || !(kv->f >= 0 && kv->f <= 1)) {
    error = "gesture_classifier_load: " + path + ": no valid gesture.threshold in the metadata";
    return false;
  }
  c.net = std::move(n);
  c.threshold = kv->f;
  const nn::WeightsKv* kk = nn::weights_find_kv(f, "gesture.kind_threshold");
  c.kind_threshold = kk && kk->type == nn::KvType::f64 && kk->f >= 0 && kk->f <= 1 ? kk->f : kv->f;
  const nn::WeightsKv* kc = nn::weights_find_kv(f, "gesture.clear_kind_threshold");
  c.clear_kind_threshold = kc && kc->type == nn::KvType::f64 && kc->f >= 0 && kc->f <= 1 ? kc->f : c.kind_threshold;
  c.path = path;
  // One thread: a 10 ms-scale network is not worth waking a second core per layer.
  c.pool.reset();
  return true;
}

namespace {

// The CNN on a normalised picture: fills probs, cnn_best and ms.
bool classify_normalized(GestureClassifier& c, const geom::Image& image, GestureResult& r, std::string& error) {
  if (c.net.nodes.empty()) {
    error = "gesture_classify_image: classifier not loaded";
    return false;
  }
  std::vector<float> x(size_t(kGestureImage) * kGestureImage);
  for (size_t p = 0; p < x.size(); ++p) x[p] = image.pixels[p * image.channels] < 128 ? 1.0f : 0.0f;
  const Timer t0;
  nn::net_forward(c.net, x.data(), nullptr, c.pool.get());
  r.ms = t0.ms();
  int count = 0;
  const float* p = nn::net_output(c.net, "class", &count);
  if (!p || count != kGestureClasses) {
    error = "gesture_classify_image: network has no 10-way 'class' output";
    return false;
  }
  r.cnn_best = 0;
  for (int i = 0; i < kGestureClasses; ++i) {
    r.probs[i] = p[i];
    if (p[i] > p[r.cnn_best]) r.cnn_best = i;
  }
  return true;
}

}  // namespace

bool gesture_classify_image(GestureClassifier& c, const geom::Image& image, GestureResult& r, std::string& error) {
  if (image.width != kGestureImage || image.height != kGestureImage || image.channels < 1 ||
      image.pixels.size() != size_t(image.width) * image.height * image.channels) {
    error = "gesture_classify_image: need a 256 x 256 image, got " + std::to_string(image.width) + " x " +
            std::to_string(image.height);
    return false;
  }
  geom::Image norm;
  if (!geom::gesture_image_normalize(image, norm, error)) {
    error = "gesture_classify_image: the picture has no ink";
    return false;
  }
  if (!classify_normalized(c, norm, r, error)) return false;
  gesture_reading_combine(GestureReading{}, c.kind_threshold, r);
  if (geom::gesture_ink_components(norm, 15) > 2) r.cls = -1;  // several strokes: a drawing, not a gesture
  return true;
}

bool gesture_classify_stroke(GestureClassifier& c, const Eigen::MatrixX2d& stroke, GestureResult& r,
                             std::string& error) {
  geom::Image img;
  if (!geom::gesture_image(stroke, img, error)) return false;
  if (!classify_normalized(c, img, r, error)) return false;
  gesture_reading_combine(gesture_read(stroke), c.kind_threshold, c.clear_kind_threshold, r);
  return true;
}

namespace {

// A JSON array of [x, y] points, each two finite numbers.
bool json_points(const nlohmann::json& a, std::vector<Eigen::Vector2d>& pts, std::string& err) {
  if (!a.is_array()) return err = "expected an array of points [x, y]", false;
  for (const auto& p : a) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      return err = "a point has exactly two numbers", false;
    const double x = p[0].get<double>(), y = p[1].get<double>();
    if (!std::isfinite(x) || !std::isfinite(y)) return err = "non-finite coordinate", false;
    pts.emplace_back(x, y);
  }
  return true;
}

}  // namespace

bool gesture_read_stroke_json(const std::string& path, Eigen::MatrixX2d& stroke, std::string& error) {
  std::string s;
  if (!read_whole_file(path, s, error)) return false;
  // Strict JSON: no trailing garbage, commas, comments, hex or repeated keys.
  nlohmann::json j;
  std::vector<Eigen::Vector2d> pts;
  std::string err;
  bool ok = false;
  if (!json_parse_strict(s, j, err)) {
  } else if (!j.is_object()) {
    err = "expected a JSON object {\"points\": [[x, y], ...]}";
  } else if (j.contains("points")) {
    ok = json_points(j.at("points"), pts, err);
  } else if (j.contains("strokes")) {
    const nlohmann::json& st = j.at("strokes");
    if (!st.is_array()) err = "expected '[' after \"strokes\"";
    else if (st.size() != 1) err = "a gesture is exactly one stroke";
    else ok = json_points(st[0], pts, err);
  } else {
    err = "no \"points\" or \"strokes\" key";
  }
  if (!ok) {
    error = path + ": " + (err.empty() ? "malformed JSON" : err);
    return false;
  }
  if (pts.empty()) {
    error = path + ": the stroke has no points";
    return false;
  }
  stroke.resize(long(pts.size()), 2);
  for (size_t k = 0; k < pts.size(); ++k) stroke.row(long(k)) = pts[k].transpose();
  return true;
}


}  // namespace s2f::engine
