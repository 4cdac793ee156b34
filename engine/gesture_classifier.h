// The gesture classifier the engine runs (paper 3.3, 5.2; docs/gestures.md).
//
//   GestureClassifier c;  gesture_classifier_load("weights/gesture_cnn.s2fw", c, error);
//   GestureResult r;      gesture_classify_stroke(c, stroke, r, error);
//   r.cls: 0..9 (engine::Gesture) or -1 = not a gesture (confidence below the threshold)
#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>

#include "base/thread_pool.h"
#include "engine/gesture_classes.h"
#include "geom/mesh/image.h"
#include "nn/net.h"

namespace s2f::engine {

constexpr int kGestureImage = 256;
constexpr int kGestureWords = kGestureImage * kGestureImage / 64;

// The classifier the engine runs: the trained gesture CNN through the
// inference engine (nn::net_build / net_forward) and its confidence threshold.
struct GestureClassifier {
  nn::Net net;
  double threshold = 0;  // max probability below this: not a gesture
  std::string path;
  std::unique_ptr<ThreadPool> pool;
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
bool gesture_classify_image(GestureClassifier& c, const geom::Image& image, GestureResult& r, std::string& error);
// Classifies one stroke (#P by 2 canvas points) through gesture_image.
bool gesture_classify_stroke(GestureClassifier& c, const Eigen::MatrixX2d& stroke, GestureResult& r,
                             std::string& error);
// Reads one stroke from a JSON file: {"points": [[x, y], ...]} or
// {"strokes": [[[x, y], ...]]} with exactly one stroke (canvas pixels).
bool gesture_read_stroke_json(const std::string& path, Eigen::MatrixX2d& stroke, std::string& error);

}  // namespace s2f::engine
