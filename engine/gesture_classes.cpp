#include "engine/gesture_classes.h"

namespace s2f::engine {

const char* gesture_name(Gesture g) {
  static const char* names[kGestureClasses] = {"line",        "region",      "left_arrow",
                                               "right_arrow", "up_roll_1",   "up_roll_2",
                                               "up_roll_3",   "down_roll_1", "down_roll_2",
                                               "down_roll_3"};
  const int i = int(g);
  return i >= 0 && i < kGestureClasses ? names[i] : "unknown";
}

}  // namespace s2f::engine
