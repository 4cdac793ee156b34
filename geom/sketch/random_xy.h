// Random 2D offsets for the sketch and gesture generators, drawn in one
// fixed order. C++ leaves the order of a call's arguments open, and gcc and
// clang differ (`Vector2d(rng.normal(), rng.normal())` gives x and y swapped
// between them), so the generated data depended on the compiler. y is drawn
// first: the order gcc used when the shipped data was made.
#pragma once
#include <Eigen/Core>

#include "base/rng.h"

namespace s2f::geom {

inline Eigen::Vector2d uniform_xy(Rng& rng, double lo, double hi) {
  const double y = rng.uniform(lo, hi);
  const double x = rng.uniform(lo, hi);
  return {x, y};
}

inline Eigen::Vector2d normal_xy(Rng& rng) {
  const double y = rng.normal();
  const double x = rng.normal();
  return {x, y};
}

}  // namespace s2f::geom
