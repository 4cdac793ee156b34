// Synthetic pen gestures for training and testing the gesture classifier:
// the ten classes in distinct drawing styles, and strokes that are not
// gestures. Deterministic for a seed.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "base/rng.h"
#include "engine/gesture_classes.h"

namespace s2f::engine {


// Strokes that are not gestures and must not trigger an edit.
enum class NonGesture : int {
  scribble = 0, dot = 1, huge_loop = 2,  // hatching, dots, loops mostly off the canvas
  wave = 3, zigzag = 4, spiral = 5, s_curve = 6, short_mark = 7,  // waves, letters, spirals, ticks
  open_arc = 8, jaw = 9, hook = 10,  // curves of a face sketch: C arcs, a jaw line, a nose
};
constexpr int kNonGestureKinds = 11;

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
// class `g` in `style`, from one of the class's curve families, placed anywhere
// on the canvas.
Eigen::MatrixX2d gesture_stroke(Gesture g, const GestureStyle& style, Rng& rng);
Eigen::MatrixX2d non_gesture_stroke(NonGesture kind, Rng& rng);

}  // namespace s2f::engine
