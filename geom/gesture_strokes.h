// Pen gestures of the refinement mode (docs/system.md section 5): ten classes,
// each one stroke, told apart by the stroke's image alone. A synthetic
// generator with distinct drawing styles makes the training and test data,
// and gesture_image turns any stroke (drawn or generated) into the network's
// 256 x 256 binary input.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "geom/image.h"
#include "geom/rng.h"

namespace s2f {

enum class Gesture : int {
  line = 0,        // roughly straight: XY move of handles, or silhouette edit
  region = 1,      // closed lasso: region of interest
  left_arrow = 2,  // "<": undo
  right_arrow = 3, // ">": redo
  up_roll_1 = 4, up_roll_2 = 5, up_roll_3 = 6,        // loops above the baseline: bulge 1..3
  down_roll_1 = 7, down_roll_2 = 8, down_roll_3 = 9,  // loops below: depress 1..3
};
constexpr int kGestureClasses = 10;
const char* gesture_name(Gesture g);

// Strokes that are not gestures and must not trigger an edit.
enum class NonGesture : int { scribble = 0, dot = 1, huge_loop = 2 };
constexpr int kNonGestureKinds = 3;

// How a person draws: each field is the range a stroke's value is drawn from.
struct GestureStyle {
  std::string name;
  double size_lo, size_hi;        // overall extent (canvas pixels)
  double aspect_lo, aspect_hi;    // height / width stretch
  double slant_lo, slant_hi;      // shear, x += slant * y
  double rotate_deg;              // +- rotation of the whole stroke
  double jitter;                  // per-point noise (pixels)
  double wobble;                  // low-frequency sloppiness (fraction of size)
  double spacing_lo, spacing_hi;  // pixels between samples (pen speed)
};

// Five training styles and one held back for the unseen-style test.
const std::vector<GestureStyle>& gesture_training_styles();
const GestureStyle& gesture_unseen_style();

// One stroke (#P by 2 canvas points, column then row, in drawing order) of
// class `g` in `style`, centred near the canvas middle.
Eigen::MatrixX2d gesture_stroke(Gesture g, const GestureStyle& style, Rng& rng);
Eigen::MatrixX2d non_gesture_stroke(NonGesture kind, Rng& rng);

// The classifier's input: the stroke moved so its bounding box is centred on
// the 256 x 256 canvas (size kept: a dot stays small, a huge loop huge), drawn
// with the shared sketch line width. False with `error` for an empty stroke or
// non-finite points.
bool gesture_image(const Eigen::MatrixX2d& stroke, Image& image, std::string& error);

}  // namespace s2f
