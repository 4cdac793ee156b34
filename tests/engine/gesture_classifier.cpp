// engine/gesture: the gesture data sets, the stroke JSON reader, the
// classifier through the inference engine, and the shipped weights.
#include "engine/gesture_classifier.h"
#include "engine/gesture_reading.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numeric>

#include "engine/offline/gesture_strokes.h"
#include "engine/offline/gesture_train.h"
#include "nn/net_config.h"
#include "nn/train/train_net.h"
#include "test_util.h"
#include "base/source_dirs.h"

using namespace s2f;
using namespace s2f::geom;
using namespace s2f::engine;

namespace {

GestureDataOptions tiny_options() {
  GestureDataOptions o;
  o.per_class_style = 2, o.held_out = 20, o.unseen_per_class = 1;
  o.calibration_per_class = 5, o.calibration_non_gesture = 6, o.outliers = 3, o.non_gesture_test = 6;
  o.wander_test = 4;
  return o;
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string p = test_temp_dir("gesture") + "/" + name;
  std::ofstream(p) << text;
  return p;
}

// A gesture_cnn with random weights and a given threshold.
std::string random_classifier(double threshold, const std::string& name) {
  nn::WeightsBuilder b;
  nn::net_config_random_weights(nn::net_config_gesture_cnn(), 5, nn::DType::f32, b);
  nn::weights_builder_set_f64(b, "gesture.threshold", threshold);
  const std::string p = test_temp_dir("gesture") + "/" + name;
  std::string error;
  REQUIRE(nn::weights_write(b, p, error));
  return p;
}

}  // namespace

TEST_CASE("gesture data: sizes, labels, split and determinism", "[gesture]") {
  GestureData a, b;
  std::string error;
  GestureDataOptions o = tiny_options();
  REQUIRE(gesture_data_make(o, a, error));
  CHECK(a.train.count() + a.held_out.count() == 5 * 10 * 2);
  CHECK(a.held_out.count() == 20);
  CHECK(a.unseen.count() == 10);
  CHECK(a.outliers.count() == 6);  // geom's kinds + as many wandering scribbles
  CHECK(a.wander_test.count() == 4);
  CHECK(a.non_gesture_test.count() == 6);
  for (int l : a.outliers.labels) CHECK(l == -1);
  std::vector<int> per(10, 0);
  for (int l : a.train.labels) per[size_t(l)]++;
  for (int l : a.held_out.labels) per[size_t(l)]++;
  for (int n : per) CHECK(n == 10);
  o.threads = 1;  // other thread count, same sets
  REQUIRE(gesture_data_make(o, b, error));
  CHECK(a.train.bits == b.train.bits);
  CHECK(a.train.labels == b.train.labels);
  CHECK(a.unseen.bits == b.unseen.bits);
  CHECK(a.wander_test.bits == b.wander_test.bits);
  // Images are binary line drawings: some ink, mostly paper.
  std::vector<float> x(size_t(kGestureImage) * kGestureImage);
  a.train.image(0, x.data());
  const double ink = std::accumulate(x.begin(), x.end(), 0.0);
  CHECK(ink > 50);
  CHECK(ink < 0.2 * x.size());
}

TEST_CASE("stroke JSON: points, one stroke, and clear refusals", "[gesture]") {
  Eigen::MatrixX2d s;
  std::string error;
  REQUIRE(gesture_read_stroke_json(write_text("a.json", "{\"points\": [[1, 2], [3.5, -4e1]]}"), s, error));
  REQUIRE(s.rows() == 2);
  CHECK(s(1, 1) == -40);
  REQUIRE(gesture_read_stroke_json(write_text("b.json", "{\"strokes\": [ [[0,0],[1,1],[2,2]] ]}"), s, error));
  CHECK(s.rows() == 3);
  CHECK_FALSE(gesture_read_stroke_json(write_text("c.json", "{\"strokes\": [[[0,0]], [[1,1]]]}"), s, error));
  CHECK(error.find("one stroke") != std::string::npos);
  CHECK_FALSE(gesture_read_stroke_json(write_text("d.json", "{\"points\": [[1, 2], [3]]}"), s, error));
  CHECK_FALSE(gesture_read_stroke_json(write_text("e.json", "{\"points\": []}"), s, error));
  CHECK_FALSE(gesture_read_stroke_json(write_text("f.json", "{\"other\": 1}"), s, error));
  CHECK_FALSE(gesture_read_stroke_json("/nonexistent/x.json", s, error));
  CHECK(error.find("cannot open") != std::string::npos);
}

TEST_CASE("classifier runs the gesture CNN through net_build and applies its threshold", "[gesture]") {
  std::string error;
  GestureClassifier c;
  REQUIRE(gesture_classifier_load(random_classifier(0.0, "t0.s2fw"), c, error));
  Rng rng(3);
  const Eigen::MatrixX2d stroke = gesture_stroke(Gesture::region, gesture_training_styles()[0], rng);
  GestureResult r;
  REQUIRE(gesture_classify_stroke(c, stroke, r, error));
  double sum = 0;
  for (float p : r.probs) sum += p;
  CHECK(sum == Approx(1).epsilon(1e-5));
  CHECK(r.cls == r.best);  // threshold 0 accepts everything
  // The confidence is the probability of best's kind (line, region, arrow,
  // roll), or for a lasso or roll that the reading told apart, both pooled.
  double kind_p[4] = {};
  for (int i = 0; i < kGestureClasses; ++i) kind_p[gesture_kind(i)] += r.probs[i];
  const int k = gesture_kind(r.best);
  const bool loop = k == 1 || k == 3;
  CHECK((r.confidence == Approx(kind_p[k]).epsilon(1e-6) ||
         (loop && r.confidence == Approx(kind_p[1] + kind_p[3]).epsilon(1e-6))));
  CHECK(r.probs[r.cnn_best] == *std::max_element(r.probs, r.probs + kGestureClasses));
  GestureClassifier strict;
  REQUIRE(gesture_classifier_load(random_classifier(1.0, "t1.s2fw"), strict, error));
  REQUIRE(gesture_classify_stroke(strict, stroke, r, error));
  CHECK(r.cls == -1);  // below the threshold: not a gesture
  // Refusals: wrong image size, empty stroke, weights without a threshold, another network.
  Image small(64, 64, 1, 255);
  CHECK_FALSE(gesture_classify_image(c, small, r, error));
  CHECK_FALSE(gesture_classify_stroke(c, Eigen::MatrixX2d(0, 2), r, error));
  nn::WeightsBuilder b;
  nn::net_config_random_weights(nn::net_config_gesture_cnn(), 5, nn::DType::f32, b);
  const std::string nothr = test_temp_dir("gesture") + "/nothr.s2fw";
  REQUIRE(nn::weights_write(b, nothr, error));
  CHECK_FALSE(gesture_classifier_load(nothr, c, error));
  CHECK(error.find("threshold") != std::string::npos);
  nn::WeightsBuilder b2;
  nn::net_config_random_weights(nn::net_config_shape_nn(false), 5, nn::DType::f32, b2);
  nn::weights_builder_set_f64(b2, "gesture.threshold", 0.5);
  const std::string other = test_temp_dir("gesture") + "/other.s2fw";
  REQUIRE(nn::weights_write(b2, other, error));
  CHECK_FALSE(gesture_classifier_load(other, c, error));
  CHECK_FALSE(gesture_classifier_load("/nonexistent.s2fw", c, error));
}

TEST_CASE("threshold choice separates gesture and non-gesture confidences", "[gesture]") {
  const double t = gesture_choose_threshold({0.9, 0.95, 0.99, 0.7}, {0.2, 0.3, 0.5});
  CHECK(t > 0.5);
  CHECK(t <= 0.7);
  // Overlap: the cut with the fewest balanced errors.
  const double u = gesture_choose_threshold({0.9, 0.8, 0.4}, {0.1, 0.6});
  CHECK(u > 0.6);
  CHECK(u <= 0.8);
  // A part of a set: its errors count against the whole set. One non-gesture
  // of 100 at 0.55 among 10 gestures of 100 at 0.5-0.95: refusing 4 gestures
  // (4%) to stop it (1%) does not pay, so the cut stays at the bottom.
  const std::vector<double> part = {0.5, 0.55, 0.6, 0.62, 0.7, 0.8, 0.85, 0.9, 0.92, 0.95};
  CHECK(gesture_choose_threshold(part, {0.56}, 100, 100) == 0.0);
  // Counted against the part alone (1 of 1 non-gestures), it pays.
  CHECK(gesture_choose_threshold(part, {0.56}) > 0.56);
}

TEST_CASE("shipped gesture weights classify fresh generated gestures", "[gesture]") {
  const std::string path = s2f::source_dir() + "/weights/gesture_cnn.s2fw";
  GestureClassifier c;
  std::string error;
  if (!std::ifstream(path)) {
    WARN("weights/gesture_cnn.s2fw not present: run `sketch2face gesture train`");
    return;
  }
  REQUIRE(gesture_classifier_load(path, c, error));
  // 10 per class from the training styles, a data seed never used for the shipped sets.
  int ok = 0, n = 0;
  Rng rng(777);
  for (int k = 0; k < 10; ++k)
    for (int g = 0; g < kGestureClasses; ++g) {
      const GestureStyle& st = gesture_training_styles()[size_t(k % 5)];
      GestureResult r;
      REQUIRE(gesture_classify_stroke(c, gesture_stroke(Gesture(g), st, rng), r, error));
      ok += r.best == g, ++n;
    }
  CHECK(double(ok) / n >= 0.9);
}
