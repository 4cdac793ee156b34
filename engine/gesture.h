// Pen gestures (paper 3.3, 6.2; docs/gestures.md): the data sets the
// classifier is trained and tested on, and the classifier the engine calls.
//
//   gesture_classifier c;  gesture_classifier_load("weights/gesture_cnn.s2fw", c, error);
//   gesture_result r;      gesture_classify_stroke(c, stroke, r, error);
//   r.cls: 0..9 (s2f::Gesture) or -1 = not a gesture (confidence below the threshold)
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geom/gesture_strokes.h"
#include "geom/image.h"
#include "nn/net.h"
#include "nn/thread_pool.h"

namespace s2f::engine {

constexpr int kGestureImage = 256;
constexpr int kGestureWords = kGestureImage * kGestureImage / 64;

// Binary gesture images, bit-packed (1 bit = ink), with labels.
struct GestureSet {
  std::vector<uint64_t> bits;  // count x kGestureWords
  std::vector<int> labels;     // 0..9 (s2f::Gesture); -1 for a non-gesture stroke
  int count() const { return int(labels.size()); }
  // Image i as the network's input: 256 x 256 floats, 1 = line, 0 = background.
  void image(int i, float* out) const;
};

// Every set the gesture issue needs, made deterministically from `seed`.
//  train + held_out: 10 classes x 5 training styles x per_class_style
//    (200: 10,000 images), randomly split off held_out (1,000) from the rest;
//  unseen: the style never used in training, `unseen_per_class` per class;
//  calibration: fresh training-style gestures and non-gestures for choosing
//    the confidence threshold (never trained on);
//  outliers: non-gesture strokes (geom's scribbles, dots, huge loops, and as
//    many wandering scribbles) trained towards a uniform output;
//  non_gesture_test: geom's scribbles, dots and huge loops, and wander_test:
//    wandering scribbles, for the false-trigger rates.
struct GestureDataOptions {
  uint64_t seed = 1;
  int per_class_style = 200, held_out = 1000, unseen_per_class = 100;
  int calibration_per_class = 50, calibration_non_gesture = 300;
  int outliers = 600, non_gesture_test = 600, wander_test = 300;
  int threads = 2;
};
struct GestureData {
  GestureSet train, held_out, unseen, calibration, outliers, non_gesture_test, wander_test;
};
// Data version: bump when the sets change (checkpoints of other data are refused).
constexpr int kGestureDataVersion = 2;
// A wandering one-stroke scribble (random-walk heading, 40..200 samples):
// the non-gestures geom's generator does not draw.
Eigen::MatrixX2d gesture_wander_scribble(Rng& rng);
bool gesture_data_make(const GestureDataOptions& opt, GestureData& out, std::string& error);

// Appends one image (0 = ink grey image, 256 x 256) to a set.
void gesture_set_add(const Image& image, int label, GestureSet& set);

// The classifier the engine runs: the trained gesture CNN through the
// inference engine (nn::net_build / net_forward) and its confidence threshold.
struct GestureClassifier {
  nn::net net;
  double threshold = 0;  // max probability below this: not a gesture
  std::string path;
  std::unique_ptr<nn::thread_pool> pool;
};

struct GestureResult {
  int cls = -1;                       // 0..9 or -1 ("none": below the threshold)
  int best = -1;                      // arg max, even when below the threshold
  float probs[kGestureClasses] = {};  // softmax output
  double confidence = 0;              // probs[best]
  double ms = 0;                      // network time (forward pass only)
};

// Loads weights (gesture_cnn kind, threshold from metadata gesture.threshold).
bool gesture_classifier_load(const std::string& path, GestureClassifier& c, std::string& error);
// Classifies a grey image (0 = ink, 255 = paper; 256 x 256).
bool gesture_classify_image(GestureClassifier& c, const Image& image, GestureResult& r, std::string& error);
// Classifies one stroke (#P by 2 canvas points) through gesture_image.
bool gesture_classify_stroke(GestureClassifier& c, const Eigen::MatrixX2d& stroke, GestureResult& r,
                             std::string& error);
// Reads one stroke from a JSON file: {"points": [[x, y], ...]} or
// {"strokes": [[[x, y], ...]]} with exactly one stroke (canvas pixels).
bool gesture_read_stroke_json(const std::string& path, Eigen::MatrixX2d& stroke, std::string& error);

}  // namespace s2f::engine
