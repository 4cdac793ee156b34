// Fitting the network's face to the drawing (ours, beyond DeepSketch2Face):
// the curve handles that face_infer_staged snapped onto the ink say where on
// the drawing each handle vertex belongs; the parts of curves that really lie
// on ink, minus bad snaps, become x, y targets (depth kept) of the same
// prefactored Laplacian deformation follow-up sketching uses (one factor over
// all curve-handle vertices, whole mesh). Handle points without a trusted
// target take their displacement from trusted neighbours along the curve,
// fading to none, so no curve kinks where the ink stops.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/face_infer.h"
#include "geom/deform/laplacian_deform.h"

namespace s2f::engine {

// What of the drawing's placement the fit follows. A drawing turned, moved or
// scaled on the canvas says little about the face's shape (the network reads
// faces in the canvas's frame regardless); `keep_rigid` / `keep_similarity`
// take the best 2D rigid / similarity map of the face's curves onto the
// trusted points out of the displacements, so only the shape is fitted.
enum class FitPose { follow, keep_rigid, keep_similarity };

// Which snapped points are trusted (pixels and curve points), and how far
// the face follows them.
struct FaceFitParams {
  FitPose pose = FitPose::follow;
  double max_move_px = 6;    // a snap moving a point farther than this is refused (snap radius 5 + line width)
  int trend_window = 4;      // points either side along the curve that give the local median displacement
  double outlier_px = 1.5;   // ... and a point farther than this from it is a bad snap (jumped to another line)
  double collide_px = 1.0;   // two handle points landing this near although ...
  double apart_px = 3.0;     // ... the face had them this far apart: both snapped onto one line, both refused
  int min_run = 3;           // trusted runs shorter than this along a curve are refused (crossings, specks)
  // Targets: the trusted displacements averaged over this many trusted
  // points either side (snapping puts a point on the stroke's middle only to
  // about half a pixel, and the deformation carries that jitter inside), then
  // shortened by dead_px (what is left of a face already on its lines).
  int smooth_window = 3;
  double dead_px = 0.5;
  int fade_points = 10;      // untrusted points take neighbours' displacement, fading to 0 over this many points
  // The deformation's region: vertices within this distance (cm) of a handle
  // vertex, the rest held where the network put them; 0: the whole mesh, as
  // follow-up sketching. The whole mesh extrapolates the handles' turns to
  // the neck and the back of the head, yet measured nearer the true faces
  // than a 3 or 6 cm region, so it is the default.
  double region_cm = 0;
};

struct FaceFit {
  std::vector<int> handle_vertices;  // the deformation's handles: FaceInfer::handle_vertices
  geom::LaplacianDeformData deform;  // factor of the template over params.region_cm (0: as SessionEngine::follow_deform)
  FaceFitParams params;
};

// Factorises the deformation for fi's curve-handle vertices on its template
// over the region of fit.params (set params first; once per model).
bool face_fit_precompute(const FaceInfer& fi, FaceFit& fit, std::string& error);

struct FaceFitReport {
  int points = 0;       // snapped handle points looked at
  int on_ink = 0;       // of them, on a drawn line and within max_move_px
  int trusted = 0;      // of those, kept after the trend, collision and run tests: the targets
  int vertices_moved = 0;       // handle vertices given a non-zero displacement (trusted or filled)
  double mean_move_px = 0;      // mean displacement of the trusted points
  double max_move_px = 0;
  double ms = 0;                // the fit's time, deformation included
};

// U (#V by 3): V (#V by 3, the face of `snapped`'s last round, template
// order) deformed so the trusted snapped points (canvas pixels, one per
// handle vertex, as face_infer_staged returns them) land where they were
// snapped, x, y only. Refuses (false, U untouched) a sketch that is not
// kSketchSize grey, V of the wrong size or not finite, and a snapped curve
// whose handle or point count does not match `handles`. Non-finite snapped
// points are untrusted; no trusted point at all gives U = V.
bool face_fit(const FaceFit& fit, const geom::CurveHandles& handles, const geom::Image& sketch,
              const geom::SketchLines& snapped, const Eigen::MatrixXd& V, Eigen::MatrixXd& U, FaceFitReport& report,
              std::string& error);

}  // namespace s2f::engine
