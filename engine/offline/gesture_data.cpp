#include "engine/offline/gesture_data.h"

#include <cmath>
#include <thread>

#include "engine/offline/gesture_strokes.h"
#include "geom/sketch/gesture_image.h"
#include "geom/sketch/random_xy.h"

namespace s2f::engine {

using geom::normal_xy;
using geom::uniform_xy;

void GestureSet::image(int i, float* out) const {
  const uint64_t* w = bits.data() + size_t(i) * kGestureWords;
  for (int k = 0; k < kGestureWords; ++k)
    for (int b = 0; b < 64; ++b) out[k * 64 + b] = float((w[k] >> b) & 1);
}

void gesture_set_add(const geom::Image& image, int label, GestureSet& set) {
  const size_t at = set.bits.size();
  set.bits.resize(at + kGestureWords, 0);
  for (int p = 0; p < kGestureImage * kGestureImage; ++p)
    if (image.pixels[size_t(p) * image.channels] < 128) set.bits[at + p / 64] |= uint64_t(1) << (p % 64);
  set.labels.push_back(label);
}

namespace {

// What one item of a set is: a gesture of a class in a style, or a non-gesture.
struct Item {
  int label;                    // class, or -1
  const GestureStyle* style;    // null for a non-gesture
  NonGesture kind;
  bool wander = false;          // a wandering scribble (gesture_wander_scribble)
};

// Renders items with one RNG per item (seeded by set and index), in parallel;
// the result does not depend on the thread count.
bool render(const std::vector<Item>& items, uint64_t seed, int threads, GestureSet& out, std::string& error) {
  std::vector<geom::Image> images(items.size());
  std::vector<Eigen::MatrixX2d> strokes(items.size());
  std::vector<std::string> errors(items.size());
  auto work = [&](int t) {
    for (size_t i = size_t(t); i < items.size(); i += size_t(threads)) {
      Rng rng(seed * 0x9E3779B97F4A7C15ull + i * 0xD1B54A32D192ED03ull + 1);
      Eigen::MatrixX2d& s = strokes[i];
      s = items[i].style  ? gesture_stroke(Gesture(items[i].label), *items[i].style, rng)
                                 : items[i].wander ? gesture_wander_scribble(rng)
                                                   : non_gesture_stroke(items[i].kind, rng);
      if (!geom::gesture_image(s, images[i], errors[i])) continue;
    }
  };
  run_threads(threads, work);
  out = GestureSet{};
  for (size_t i = 0; i < items.size(); ++i) {
    if (!errors[i].empty()) {
      error = "gesture_data_make: item " + std::to_string(i) + ": " + errors[i];
      return false;
    }
    gesture_set_add(images[i], items[i].label, out);
    out.strokes.push_back(std::move(strokes[i]));
  }
  return true;
}

std::vector<Item> gestures(const std::vector<GestureStyle>& styles, int per) {
  std::vector<Item> v;
  for (const GestureStyle& s : styles)
    for (int c = 0; c < kGestureClasses; ++c)
      for (int i = 0; i < per; ++i) v.push_back({c, &s, NonGesture::scribble});
  return v;
}

std::vector<Item> non_gestures(int n) {
  std::vector<Item> v;
  for (int i = 0; i < n; ++i) v.push_back({-1, nullptr, NonGesture(i % kNonGestureKinds)});
  return v;
}

std::vector<Item> wanders(int n) {
  std::vector<Item> v;
  for (int i = 0; i < n; ++i) v.push_back({-1, nullptr, NonGesture::scribble, true});
  return v;
}

std::vector<Item> concat(std::vector<Item> a, const std::vector<Item>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

bool gesture_data_make(const GestureDataOptions& o, GestureData& d, std::string& error) {
  const int threads = std::max(1, o.threads);
  GestureSet all;
  const std::vector<Item> main = gestures(gesture_training_styles(), o.per_class_style);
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
    dst.strokes.push_back(all.strokes[size_t(i)]);
  }
  std::vector<GestureStyle> unseen = {gesture_unseen_style()};
  std::vector<Item> cal = gestures(gesture_training_styles(), std::max(1, o.calibration_per_class / 5));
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
  const Eigen::Vector2d c = Eigen::Vector2d(128, 128) + uniform_xy(r, -20, 20);
  Eigen::Vector2d q = c + reach * 0.5 * uniform_xy(r, -1, 1);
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

}  // namespace s2f::engine
