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
  double threshold = 0;  // max probability below this: not a gesture (the CNN alone)
  double kind_threshold = 0;  // the same for a kind's probability (gesture_reading_combine);
                              // metadata gesture.kind_threshold, else `threshold`
  double clear_kind_threshold = 0;  // the kind threshold when the reading is clear
                                    // (gesture_reading_clear); gesture.clear_kind_threshold,
                                    // else kind_threshold
  std::string path;
  std::unique_ptr<ThreadPool> pool;
};

struct GestureResult {
  int cls = -1;                       // 0..9 or -1 ("none": below the threshold)
  int best = -1;                      // the class, even when below the threshold
  int cnn_best = -1;                  // the CNN's arg max alone
  float probs[kGestureClasses] = {};  // softmax output
  double confidence = 0;              // the probability of best's kind (line, region, arrow, roll)
  bool clear = false;                 // the stroke's reading clearly shows that kind
  double ms = 0;                      // network time (forward pass only)
};

// Loads weights (gesture_cnn kind, threshold from metadata gesture.threshold).
bool gesture_classifier_load(const std::string& path, GestureClassifier& c, std::string& error);
// Classifies a grey image (0 = ink, 255 = paper; 256 x 256) of one stroke:
// normalised by geom::gesture_image_normalize (cropped to the ink, centred),
// the CNN, then its kinds as in gesture_reading_combine without the points.
// A picture of several strokes (more than 2 ink components of 15 px or
// more, e.g. a face sketch) is not a gesture (cls -1).
bool gesture_classify_image(GestureClassifier& c, const geom::Image& image, GestureResult& r, std::string& error);
// Classifies one stroke (#P by 2 canvas points): its picture (gesture_image)
// through the CNN, combined with its geometric reading (gesture_read).
bool gesture_classify_stroke(GestureClassifier& c, const Eigen::MatrixX2d& stroke, GestureResult& r,
                             std::string& error);
// Reads one stroke from a JSON file: {"points": [[x, y], ...]} or
// {"strokes": [[[x, y], ...]]} with exactly one stroke (canvas pixels).
bool gesture_read_stroke_json(const std::string& path, Eigen::MatrixX2d& stroke, std::string& error);

}  // namespace s2f::engine
