// Data augmentation of rendered sketches (paper 4.4, after Sketch-a-Net, Yu et
// al. 2016): noise on the view parameters (small rotation, scale and shift of
// the mesh before projection), random removal of lines, and local deformation
// of each stroke. Every draw comes from one Rng, so a seed gives one sketch.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "geom/sketch/curve_handles.h"
#include "base/rng.h"

namespace s2f::geom {

// One line of a sketch in canvas coordinates (rasterize_sketch.h).
struct SketchCurve {
  CurveKind kind = CurveKind::wrinkle;
  int handle = -1;  // index into CurveHandles::curves; -1 for a wrinkle line found on the mesh
  bool closed = false;
  Eigen::MatrixX2d points;  // #P by 2 canvas points (column, row)
  double width = 0;         // pen width in canvas pixels (0: kSketchLineWidth)
};
using SketchLines = std::vector<SketchCurve>;

struct AugmentParams {
  double yaw_degrees = 6, pitch_degrees = 5, roll_degrees = 4;  // uniform in +-
  double scale = 0.05;                                          // uniform factor in 1 +- scale
  double shift_pixels = 6;      // uniform in +- (canvas pixels), per axis
  double drop_feature = 0.1;    // probability a feature line is left out
  double drop_wrinkle = 0.3;    // ... a wrinkle line
  double cut_silhouette = 0.4;  // probability a piece of the silhouette is left out
  double cut_fraction = 0.15;   // at most this share of it
  double deform_pixels = 1.5;   // s.d. of stroke control-point offsets
  double deform_spacing = 25;   // canvas pixels between control points along a stroke
};

struct ViewNoise {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1;
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();  // canvas pixels
};

ViewNoise random_view_noise(const AugmentParams& params, Rng& rng);

// V (#V by 3, centimetres) moved as the noisy view sees it: rotated and
// scaled about the canvas centre's model point (0, 2, 0), then shifted.
Eigen::MatrixXd apply_view_noise(const ViewNoise& noise, const Eigen::MatrixXd& V);

// Random line removal and local stroke deformation, in place.
void augment_lines(const AugmentParams& params, Rng& rng, SketchLines& lines);

}  // namespace s2f::geom
