// The geometric reading of a pen stroke (docs/gestures.md, "The stroke's
// geometry"): what the pen points say that the picture may not, combined
// with the gesture CNN's output by gesture_reading_combine.
//
//   GestureReading g = gesture_read(stroke);   // loops by turning, side, closure, apex
//   gesture_reading_combine(g, classifier thresholds, result);
#pragma once
#include <Eigen/Core>

#include "engine/gesture_classes.h"

namespace s2f::engine {

struct GestureResult;

struct GestureReading {
  bool valid = false;       // false: too few distinct points to read
  double length = 0;        // arc length (canvas px)
  double extent = 0;        // larger side of the bounding box (px)
  double straightness = 0;  // chord / arc length: 1 for a straight line
  double closure = 0;       // distance start to end / extent: ~0 for a closed lasso
  double turning = 0;       // net signed turning of the tangent (radians, counter-clockwise
                            // positive with y up), of the smoothed stroke
  int loops = 0;            // round(|turning| / 2 pi): k for a roll of k loops
  int side = 0;             // loops above (+1) or below (-1) the direction of travel;
                            // 0 without loops or when turning and ink disagree
  int apex_side = 0;        // chevron: the point farthest from the chord lies left (-1, "<")
                            // or right (+1, ">") of the chord's middle; 0 when flat
  double apex_depth = 0;    // that point's distance from the chord / chord length
  double apex_gap = 1;      // how far that point lies inside the stroke's extreme x on
                            // its side / extent: ~0 when the apex is the tip of a chevron
};

// Reads a stroke (#P by 2 canvas points, rows growing downwards). Cheap:
// one resampling and two passes over the points.
GestureReading gesture_read(const Eigen::MatrixX2d& stroke);

// The smallest extent of a gesture (px): a mark smaller than this is not one.
constexpr double kGestureMinExtent = 30;

// Combines the reading with the CNN's probabilities in `r` (r.probs): the
// CNN names the kind of gesture (line, region, arrow or roll; a kind's
// probability is the sum of its classes') and whether it is one at all
// (kind probability >= kind_threshold); the reading names which one: the
// number of loops and their side for a roll, the apex side for an arrow, an
// open stroke (closure > 0.8) with 1-3 loops on one side is a roll, and one
// loop whose ends meet (closure <= 0.25) a region; when the reading so
// decides between region and roll, their probabilities pool. With
// a valid reading a stroke without its kind's geometry is refused: under
// kGestureMinExtent, a line that loops or has straightness under 0.9, a
// region that is not one loop, an arrow that loops, has apex depth under
// 0.15 or points neither left nor right (a "V"), a roll without 1-3 loops, and a roll or region whose net turning
// lies more than 0.35 turns from its loop count. `g` invalid (a picture): the CNN's class
// inside its kind. Fills r.cls, r.best and r.confidence (the kind's probability).
void gesture_reading_combine(const GestureReading& g, double kind_threshold, GestureResult& r);
// The same, where a clear reading of the CNN's kind (gesture_reading_clear)
// is held to `clear_kind_threshold` instead: the stroke's geometry vouches
// for what the picture's confidence may not (both thresholds are chosen on
// the calibration set). Sets r.clear.
void gesture_reading_combine(const GestureReading& g, double kind_threshold, double clear_kind_threshold,
                             GestureResult& r);

// Whether the reading shows the geometry of `kind` beyond doubt: a line
// nearly straight (straightness >= 0.97); a lasso of one full turn
// (+-0.2) that closes (closure <= 0.25); a chevron without loops whose apex
// lies deep (apex depth >= 0.3), to one side and at the stroke's tip (apex
// gap <= 0.1); a roll of 1-3 loops, each a full turn (+-0.2), with a side
// (the ink does not contradict the turning) and its ends apart (closure > 0.8). Never for
// marks under kGestureMinExtent.
bool gesture_reading_clear(const GestureReading& g, int kind);

// The kind of a class: 0 line, 1 region, 2 arrow, 3 roll.
int gesture_kind(int cls);

}  // namespace s2f::engine
