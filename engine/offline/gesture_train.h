// Training and evaluation of the gesture CNN (paper 6.2) with the project's
// own trainer (nn/train): nn::net_config_gesture_cnn(), SGD momentum 0.9,
// weight decay 0.0005, batch 50, on the sets of gesture_data_make.
// Non-gesture strokes ("outliers") are trained towards the uniform output so
// a scribble gets a low top probability; the confidence threshold is chosen
// on a calibration set (not the test sets) and stored in the weights file.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/offline/gesture_data.h"

namespace s2f::engine {

struct GestureTrainOptions {
  std::string out = "weights/gesture_cnn.s2fw";
  std::string checkpoint;  // default: out + ".ckpt"; resumed when present
  uint64_t seed = 1;       // weights and shuffle
  uint64_t data_seed = 1;  // the data sets
  int epochs = 6;
  int batch = 50;
  float lr = 0.01f;        // base rate; x0.1 at 60% and again at 85% of the epochs
  int threads = 2;
  int checkpoint_every = 40;  // steps
  int max_steps = -1;      // stop (checkpointed) after this many steps in this run (-1: none)
  std::string command;     // recorded in the weights file (train.command)
  std::function<void(const std::string& line, bool final)> progress;  // progress line
};

// A set of strokes drawn outside the generator (gesture_stroke_set_read):
// rows true, columns predicted, index kGestureClasses = "none" (refused or
// not a gesture).
struct GestureOutsideEval {
  int confusion[kGestureClasses + 1][kGestureClasses + 1] = {};
  int gestures = 0, none = 0;  // its gestures, its non-gestures
  double accuracy = 0;         // gestures accepted with the right class
  double false_trigger = 0;    // its non-gestures classified as a gesture
};

struct GestureEval {
  double held_out_accuracy = 0, unseen_accuracy = 0;
  int held_out = 0, unseen = 0;
  int confusion[kGestureClasses][kGestureClasses] = {};  // [true][predicted], held-out set
  int confusion_unseen[kGestureClasses][kGestureClasses] = {};
  double threshold = 0, kind_threshold = 0, clear_kind_threshold = 0;
  double false_trigger = 0;    // geom's non-gesture test strokes classified as a gesture
  int non_gesture = 0;
  double false_trigger_wander = 0;  // the same for wandering scribbles
  int wander = 0;
  double held_out_rejected = 0, unseen_rejected = 0;  // gestures refused by the threshold
  // The outside sets: independent (tests/data/gestures_independent.json,
  // measures only) and validation (tests/data/gestures_validation.json,
  // where choices are checked), and recorded (tests/data/gestures_app.json:
  // the independent drawer's strokes drawn in the app's window, measures only).
  GestureOutsideEval independent, validation, recorded;
  double ms_mean = 0, ms_median = 0, ms_max = 0;  // one gesture_classify_stroke (picture, CNN, reading)
};

struct GestureTrainReport {
  bool finished = false;  // false: stopped by max_steps, checkpoint written
  int64_t steps = 0;
  double seconds = 0;     // this run's training time
  double last_loss = 0;
};

bool gesture_train(const GestureTrainOptions& opt, GestureTrainReport& report, std::string& error);

// Picks the threshold on the calibration set: the top probability that
// best separates gestures (accepted) from non-gestures (refused).
// The errors count against g_total gestures and o_total non-gestures when
// these are larger (a part of the calibration set; 0: the vectors' sizes).
double gesture_choose_threshold(const std::vector<double>& gesture_conf, const std::vector<double>& other_conf,
                                size_t g_total = 0, size_t o_total = 0);

// Evaluates a weights file on the sets made from its recorded data seed and
// on the strokes of `independent`, `validation` and `recorded`
// (gesture_stroke_set_read files; empty: none), through the product path
// (gesture_classify_stroke).
// Accuracy on the generated sets counts the class (r.best) and reports
// refusals apart.
bool gesture_evaluate(const std::string& weights, int threads, GestureEval& out, std::string& error,
                      const std::string& independent = "", const std::string& validation = "",
                      const std::string& recorded = "");

}  // namespace s2f::engine
