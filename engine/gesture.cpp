#include "engine/gesture.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "geom/file_util.h"
#include "nn/weights.h"

namespace s2f::engine {

void GestureSet::image(int i, float* out) const {
  const uint64_t* w = bits.data() + size_t(i) * kGestureWords;
  for (int k = 0; k < kGestureWords; ++k)
    for (int b = 0; b < 64; ++b) out[k * 64 + b] = float((w[k] >> b) & 1);
}

void gesture_set_add(const Image& image, int label, GestureSet& set) {
  const size_t at = set.bits.size();
  set.bits.resize(at + kGestureWords, 0);
  for (int p = 0; p < kGestureImage * kGestureImage; ++p)
    if (image.pixels[size_t(p) * image.channels] < 128) set.bits[at + p / 64] |= uint64_t(1) << (p % 64);
  set.labels.push_back(label);
}

namespace {

// What one item of a set is: a gesture of a class in a style, or a non-gesture.
struct item {
  int label;                    // class, or -1
  const GestureStyle* style;    // null for a non-gesture
  NonGesture kind;
  bool wander = false;          // a wandering scribble (gesture_wander_scribble)
};

// Renders items with one RNG per item (seeded by set and index), in parallel;
// the result does not depend on the thread count.
bool render(const std::vector<item>& items, uint64_t seed, int threads, GestureSet& out, std::string& error) {
  std::vector<Image> images(items.size());
  std::vector<std::string> errors(items.size());
  auto work = [&](int t) {
    for (size_t i = size_t(t); i < items.size(); i += size_t(threads)) {
      Rng rng(seed * 0x9E3779B97F4A7C15ull + i * 0xD1B54A32D192ED03ull + 1);
      const Eigen::MatrixX2d s = items[i].style  ? gesture_stroke(Gesture(items[i].label), *items[i].style, rng)
                                 : items[i].wander ? gesture_wander_scribble(rng)
                                                   : non_gesture_stroke(items[i].kind, rng);
      if (!gesture_image(s, images[i], errors[i])) continue;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  out = GestureSet{};
  for (size_t i = 0; i < items.size(); ++i) {
    if (!errors[i].empty()) {
      error = "gesture_data_make: item " + std::to_string(i) + ": " + errors[i];
      return false;
    }
    gesture_set_add(images[i], items[i].label, out);
  }
  return true;
}

std::vector<item> gestures(const std::vector<GestureStyle>& styles, int per) {
  std::vector<item> v;
  for (const GestureStyle& s : styles)
    for (int c = 0; c < kGestureClasses; ++c)
      for (int i = 0; i < per; ++i) v.push_back({c, &s, NonGesture::scribble});
  return v;
}

std::vector<item> non_gestures(int n) {
  std::vector<item> v;
  for (int i = 0; i < n; ++i) v.push_back({-1, nullptr, NonGesture(i % kNonGestureKinds)});
  return v;
}

std::vector<item> wanders(int n) {
  std::vector<item> v;
  for (int i = 0; i < n; ++i) v.push_back({-1, nullptr, NonGesture::scribble, true});
  return v;
}

std::vector<item> concat(std::vector<item> a, const std::vector<item>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

bool gesture_data_make(const GestureDataOptions& o, GestureData& d, std::string& error) {
  const int threads = std::max(1, o.threads);
  GestureSet all;
  const std::vector<item> main = gestures(gesture_training_styles(), o.per_class_style);
  if (o.held_out < 0 || o.held_out >= int(main.size())) {
    error = "gesture_data_make: held-out count out of range";
    return false;
  }
  if (!render(main, o.seed * 16 + 0, threads, all, error)) return false;
  // Random split (Fisher-Yates over indices, seeded).
  std::vector<int> idx(static_cast<size_t>(all.count()));
  for (int i = 0; i < all.count(); ++i) idx[size_t(i)] = i;
  Rng rng(o.seed * 16 + 9);
  for (int i = all.count() - 1; i > 0; --i) std::swap(idx[size_t(i)], idx[size_t(rng.uniform_int(i + 1))]);
  d.train = GestureSet{}, d.held_out = GestureSet{};
  for (int k = 0; k < all.count(); ++k) {
    GestureSet& dst = k < o.held_out ? d.held_out : d.train;
    const int i = idx[size_t(k)];
    dst.bits.insert(dst.bits.end(), all.bits.begin() + size_t(i) * kGestureWords,
                    all.bits.begin() + size_t(i + 1) * kGestureWords);
    dst.labels.push_back(all.labels[size_t(i)]);
  }
  std::vector<GestureStyle> unseen = {gesture_unseen_style()};
  std::vector<item> cal = gestures(gesture_training_styles(), std::max(1, o.calibration_per_class / 5));
  cal = concat(concat(cal, non_gestures(o.calibration_non_gesture)), wanders(o.calibration_non_gesture / 2));
  return render(gestures(unseen, o.unseen_per_class), o.seed * 16 + 1, threads, d.unseen, error) &&
         render(cal, o.seed * 16 + 2, threads, d.calibration, error) &&
         render(concat(non_gestures(o.outliers), wanders(o.outliers)), o.seed * 16 + 3, threads, d.outliers, error) &&
         render(non_gestures(o.non_gesture_test), o.seed * 16 + 4, threads, d.non_gesture_test, error) &&
         render(wanders(o.wander_test), o.seed * 16 + 5, threads, d.wander_test, error);
}

Eigen::MatrixX2d gesture_wander_scribble(Rng& r) {
  // A heading that random-walks (smooth curls to jagged zigzags), kept inside
  // a patch by turning back at its edge.
  const int n = 40 + r.uniform_int(160);
  const double step = r.uniform(3, 12), turn = r.uniform(0.2, 2.5), reach = r.uniform(30, 110);
  const Eigen::Vector2d c(128 + r.uniform(-20, 20), 128 + r.uniform(-20, 20));
  Eigen::Vector2d q = c + reach * 0.5 * Eigen::Vector2d(r.uniform(-1, 1), r.uniform(-1, 1));
  double a = r.uniform(0, 6.283185307179586);
  Eigen::MatrixX2d p(n, 2);
  for (int i = 0; i < n; ++i) {
    p.row(i) = q.transpose();
    a += turn * r.normal();
    q += step * Eigen::Vector2d(std::cos(a), std::sin(a));
    if ((q - c).norm() > reach) a += 3.141592653589793 * r.uniform(0.6, 1.4);
  }
  return p;
}

bool gesture_classifier_load(const std::string& path, GestureClassifier& c, std::string& error) {
  nn::weights_file f;
  if (!nn::weights_open(path, f, error)) return false;
  nn::net n;
  if (!nn::net_build(f, nn::kernels_best(), {}, n, error)) return false;
  if (n.config.kind != "gesture_cnn") {
    error = "gesture_classifier_load: " + path + ": a " + n.config.kind + ", not a gesture_cnn";
    return false;
  }
  const nn::weights_kv* kv = nn::weights_find_kv(f, "gesture.threshold");
  if (!kv || kv->type != nn::kv_type::f64 || !(kv->f >= 0 && kv->f <= 1)) {
    error = "gesture_classifier_load: " + path + ": no valid gesture.threshold in the metadata";
    return false;
  }
  c.net = std::move(n);
  c.threshold = kv->f;
  c.path = path;
  // One thread: a 10 ms-scale network is not worth waking a second core per layer.
  c.pool.reset();
  return true;
}

bool gesture_classify_image(GestureClassifier& c, const Image& image, GestureResult& r, std::string& error) {
  if (image.width != kGestureImage || image.height != kGestureImage || image.channels < 1 ||
      image.pixels.size() != size_t(image.width) * image.height * image.channels) {
    error = "gesture_classify_image: need a 256 x 256 image, got " + std::to_string(image.width) + " x " +
            std::to_string(image.height);
    return false;
  }
  if (c.net.nodes.empty()) {
    error = "gesture_classify_image: classifier not loaded";
    return false;
  }
  std::vector<float> x(size_t(kGestureImage) * kGestureImage);
  for (size_t p = 0; p < x.size(); ++p) x[p] = image.pixels[p * image.channels] < 128 ? 1.0f : 0.0f;
  const auto t0 = std::chrono::steady_clock::now();
  nn::net_forward(c.net, x.data(), nullptr, c.pool.get());
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  int count = 0;
  const float* p = nn::net_output(c.net, "class", &count);
  if (!p || count != kGestureClasses) {
    error = "gesture_classify_image: network has no 10-way 'class' output";
    return false;
  }
  r.best = 0;
  for (int i = 0; i < kGestureClasses; ++i) {
    r.probs[i] = p[i];
    if (p[i] > p[r.best]) r.best = i;
  }
  r.confidence = p[r.best];
  r.cls = r.confidence >= c.threshold ? r.best : -1;
  return true;
}

bool gesture_classify_stroke(GestureClassifier& c, const Eigen::MatrixX2d& stroke, GestureResult& r,
                             std::string& error) {
  Image img;
  if (!gesture_image(stroke, img, error)) return false;
  return gesture_classify_image(c, img, r, error);
}

namespace {

// A minimal reader for nested arrays of numbers.
struct json_reader {
  const std::string& s;
  size_t i = 0;
  void ws() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  // value: number or array of values; flattened into pts when depth matches.
  bool array_of_points(std::vector<Eigen::Vector2d>& pts, std::string& err) {
    ws();
    if (i >= s.size() || s[i] != '[') return err = "expected '['", false;
    ++i;
    ws();
    if (i < s.size() && s[i] == ']') return ++i, true;
    for (;;) {
      ws();
      if (i >= s.size() || s[i] != '[') return err = "expected a point [x, y]", false;
      ++i;
      double xy[2];
      for (int k = 0; k < 2; ++k) {
        ws();
        const char* b = s.c_str() + i;
        char* e = nullptr;
        xy[k] = std::strtod(b, &e);
        if (e == b) return err = "expected a number", false;
        i += size_t(e - b);
        ws();
        if (k == 0) {
          if (i >= s.size() || s[i] != ',') return err = "expected ',' in a point", false;
          ++i;
        }
      }
      if (i >= s.size() || s[i] != ']') return err = "a point has exactly two numbers", false;
      ++i;
      if (!std::isfinite(xy[0]) || !std::isfinite(xy[1])) return err = "non-finite coordinate", false;
      pts.emplace_back(xy[0], xy[1]);
      ws();
      if (i < s.size() && s[i] == ',') {
        ++i;
        continue;
      }
      if (i < s.size() && s[i] == ']') return ++i, true;
      return err = "expected ',' or ']'", false;
    }
  }
};

}  // namespace

bool gesture_read_stroke_json(const std::string& path, Eigen::MatrixX2d& stroke, std::string& error) {
  std::string s;
  if (!read_whole_file(path, s, error)) return false;
  json_reader r{s};
  std::vector<Eigen::Vector2d> pts;
  std::string err;
  size_t at = s.find("\"points\"");
  bool ok = false;
  if (at != std::string::npos) {
    r.i = s.find(':', at);
    if (r.i != std::string::npos) ++r.i, ok = r.array_of_points(pts, err);
  } else if ((at = s.find("\"strokes\"")) != std::string::npos) {
    r.i = s.find(':', at);
    if (r.i != std::string::npos) {
      ++r.i;
      r.ws();
      if (r.i < s.size() && s[r.i] == '[') {
        ++r.i;
        ok = r.array_of_points(pts, err);
        r.ws();
        if (ok && (r.i >= s.size() || s[r.i] != ']')) ok = false, err = "a gesture is exactly one stroke";
      } else {
        err = "expected '[' after \"strokes\"";
      }
    }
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
