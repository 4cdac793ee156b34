// The data sets the gesture classifier is trained and tested on
// (docs/gestures.md), made deterministically from a seed.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "base/rng.h"
#include "engine/gesture_classifier.h"

namespace s2f::engine {

// Binary gesture images, bit-packed (1 bit = ink), with labels.
struct GestureSet {
  std::vector<uint64_t> bits;  // count x kGestureWords
  std::vector<int> labels;     // 0..9 (engine::Gesture); -1 for a non-gesture stroke
  std::vector<Eigen::MatrixX2d> strokes;  // the pen points of each image (for the full classifier)
  int count() const { return int(labels.size()); }
  // Image i as the network's input: 256 x 256 floats, 1 = line, 0 = background.
  void image(int i, float* out) const;
};

// Every set gesture training and evaluation need, made deterministically from `seed`.
//  train + held_out: 10 classes x 5 training styles x per_class_style
//    (300: 15,000 images), randomly split off held_out (1,000) from the rest;
//  unseen: the style never used in training, `unseen_per_class` per class;
//  calibration: fresh training-style gestures and non-gestures for choosing
//    the confidence threshold (never trained on);
//  outliers: non-gesture strokes (geom's scribbles, dots, huge loops, and as
//    many wandering scribbles) trained towards a uniform output;
//  non_gesture_test: geom's scribbles, dots and huge loops, and wander_test:
//    wandering scribbles, for the false-trigger rates.
struct GestureDataOptions {
  uint64_t seed = 1;
  int per_class_style = 300, held_out = 1000, unseen_per_class = 100;
  int calibration_per_class = 50, calibration_non_gesture = 300;
  int outliers = 900, non_gesture_test = 600, wander_test = 300;
  int threads = 2;
};
struct GestureData {
  GestureSet train, held_out, unseen, calibration, outliers, non_gesture_test, wander_test;
};
// Data version: bump when the sets change (checkpoints of other data are refused).
constexpr int kGestureDataVersion = 5;
// A wandering one-stroke scribble (random-walk heading, 40..200 samples):
// the non-gestures geom's generator does not draw.
Eigen::MatrixX2d gesture_wander_scribble(Rng& rng);
bool gesture_data_make(const GestureDataOptions& opt, GestureData& out, std::string& error);

// Appends one image (0 = ink grey image, 256 x 256) to a set.
void gesture_set_add(const geom::Image& image, int label, GestureSet& set);

}  // namespace s2f::engine
