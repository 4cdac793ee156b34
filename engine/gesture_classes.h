// The ten pen gestures of the refinement mode (paper 3.3, 5.2;
// docs/gestures.md): each one stroke, told apart by the gesture classifier.
#pragma once

namespace s2f::engine {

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

}  // namespace s2f::engine
