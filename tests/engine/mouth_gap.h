// How far a face's mouth is open on the canvas: shared by the fit's and the
// session's tests of a mouth drawn as one line.
#pragma once
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <string>

#include "geom/sketch/curve_handles.h"
#include "geom/sketch/render_sketch.h"

namespace s2f::face_test {

// The widest gap (canvas px) between V's inner lips: over the lower lip's
// interior points, the distance to the nearest upper-lip point.
inline double mouth_gap_px(const geom::CurveHandles& handles, const Eigen::MatrixXd& V) {
  geom::SketchLines lines;
  std::string error;
  REQUIRE(geom::sketch_handle_lines(handles, V, lines, error));
  const int hu = handles.find("mouth_upper"), hl = handles.find("mouth_lower");
  const geom::SketchCurve *upper = nullptr, *lower = nullptr;
  for (const geom::SketchCurve& c : lines) {
    if (c.handle == hu) upper = &c;
    if (c.handle == hl) lower = &c;
  }
  REQUIRE(upper);
  REQUIRE(lower);
  double widest = 0;
  for (Eigen::Index k = 1; k + 1 < lower->points.rows(); ++k) {
    double nearest = HUGE_VAL;
    for (Eigen::Index j = 0; j < upper->points.rows(); ++j)
      nearest = std::min(nearest, (lower->points.row(k) - upper->points.row(j)).norm());
    widest = std::max(widest, nearest);
  }
  return widest;
}

}  // namespace s2f::face_test
