// Fitting the network's face to the drawing (ours, beyond DeepSketch2Face).
// The curve handles snapped onto the ink say where on the drawing each handle
// vertex belongs; the parts of curves that really lie on ink, minus bad
// snaps, are the targets (face_fit_targets). face_fit_model refits the face
// to them in ICT's linear face space, point to line, under ICT's prior
// centred on the network's face, so depth follows what the drawn x, y say of
// it (face_fit_drawing: infer's whole fit). face_fit moves x, y alone (depth
// kept) by the prefactored Laplacian deformation follow-up sketching uses
// (one factor over all curve-handle vertices, whole mesh); handle points
// without a trusted target take their displacement from trusted neighbours
// along the curve, fading to none, so no curve kinks where the ink stops.
#pragma once
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <memory>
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
  // A mouth drawn as one line closes the face's open mouth onto it
  // (close_one_line_mouth in face_fit.cpp): where at least one_line_share of
  // the inked columns across both inner lips (one_line_margin_px beyond
  // them) hold a single line, both lips take it as their target. The app
  // turns it on (what is drawn is what the user gets: draw both lips for an
  // open mouth); infer leaves it off unless asked, since other hands draw
  // open mouths as one line too (ICT mm, all 60 faces: first outside set
  // cartoon 4.683 -> 4.709, the held-out minimal style 4.057 -> 4.141; own
  // new-face split, first 300, unchanged clean, 4.610 -> 4.608 augmented).
  bool one_line_mouth = false;
  double one_line_margin_px = 6;
  double one_line_share = 0.85;
  int fade_points = 10;      // untrusted points take neighbours' displacement, fading to 0 over this many points
  // The deformation's region: vertices within this distance (cm) of a handle
  // vertex, the rest held where the network put them; 0: the whole mesh, as
  // follow-up sketching. The whole mesh extrapolates the handles' turns to
  // the neck and the back of the head, yet measured nearer the true faces
  // than a 3 or 6 cm region, so it is the default.
  double region_cm = 0;
  // First the face refitted in ICT's linear face space (face_fit_model):
  // model_rounds rounds of its projected curves snapped onto the ink, the
  // trust tests above, and a point-to-line fit under ICT's prior (identity
  // weights N(0, identity_sd^2), blendshape weights N(0, expression_sd^2)),
  // so depth follows what the drawn x, y say of it. The network's face gives
  // the first round's curves. 0: no model fit. Five: each round costs about
  // 0.7 ms, and the fifth still gains on the own new-face split (first 300,
  // one snap pass: 3.33 -> 3.31 ICT mm clean, 5.30 -> 5.23 augmented; a sixth
  // 3.29 / 5.18).
  int model_rounds = 5;
  double model_sigma_px = 4;  // a trusted point's noise across its line
  double model_outline_weight = 1;  // the outline's points' weight against the other curves'
  double identity_sd = 1.3, expression_sd = 0.15;
  // The model fit's targets are neither averaged along the curve nor
  // shortened (smooth_window and dead_px above are the deformation's): each
  // round's solve pulls to where the ink is, and a dead zone or an average
  // there left every fixed point short of the ink (the first 300 clean
  // sketches of the own new-face split, 3 px, blendshape spread 0.3: 3.64
  // ICT mm with the deformation's 3 and 0.5, 3.34 with 0 and 0).
  int model_smooth_window = 0;
  double model_dead_px = 0;
  // ... and trusted more strictly than the deformation's: a point off its
  // neighbours' median displacement by 2.5 px is refused, and so is a run of
  // fewer than 10 trusted points (a crossing line, a stroke's stray end),
  // since a bad snap moves the whole face here, not one stretch of curve
  // (first 300 of the own new-face split: 3.37 -> 3.32 ICT mm clean, 6.09 ->
  // 5.73 augmented).
  double model_outlier_px = 2.5;
  int model_min_run = 10;
  int model_min_points = 20;  // fewer trusted points: the round's face is kept
  // network_kappa > 0: the prior is centred on the network's face (its
  // projection into the linear space) with spreads scaled by network_kappa;
  // 0: centred on ICT's mean face.
  double network_kappa = 1.5;
  // With a centre: the part of the network's face that ICT's linear space
  // cannot hold (a caricature's exaggeration, the database's faces) is kept
  // and the fit moves the rest; false: the fitted face lies in the space.
  bool keep_residual = true;
  // The drawing's placement on the canvas (shift, scale, roll and small
  // turns, spread as the augmentation's view noise, geom::AugmentParams)
  // fitted beside the face as weights of their own and left out of it: a
  // drawing a little off the canvas convention then moves the face less
  // (first 300 of the augmented new-face split: 6.09 against 6.91 ICT mm;
  // on drawings in the canvas's frame it costs 2-4%).
  bool placement = true;
  // Before the rounds, the drawing's placement alone is read, the face held
  // (prealign_rounds of every prealign_stride-th handle point snapped within
  // prealign_radius_px and the six placement weights fitted to them, point
  // to line, Cauchy weights at prealign_cauchy_px, the outline's points at
  // prealign_outline_weight), so that the rounds' 5 px snapping starts from
  // curves moved onto a drawing that is off the canvas convention. 0: off.
  // Chosen on the own sketches (first 300 new faces, ICT mm, clean /
  // augmented / conventions / jaw outline always: 3.13 / 4.98 / 5.27 / 5.93
  // without, 3.13 / 4.62 / 5.05 / 5.66 with; the outline at full weight
  // 3.13 / 4.55 / 5.01 / 5.73, but the freehand smile's egg-shaped head then
  // read as a drawing 4 px higher and smaller, its face 2.94 px from its
  // lines against 2.21; docs/training.md).
  double prealign_radius_px = 10;
  int prealign_rounds = 6;
  int prealign_stride = 2;
  double prealign_cauchy_px = 4;
  double prealign_outline_weight = 0.3;
  // The ears' points in the read, at this weight against the other curves'.
  // Left out (0), the read was nearer on the own sketches (first 300 new
  // faces, ICT mm, clean / augmented / conventions / jaw outline: 3.131 /
  // 4.610 / 5.031 / 5.626 at 1, 3.127 / 4.594 / 5.024 / 5.548 at 0; the
  // first independent set's four styles 4.957 / 4.950), but the freehand
  // smile's fitted face lay 2.92 px from its lines against 2.27, the trade
  // that keeps the outline at 0.3 (docs/independent_faces.md).
  double prealign_ear_weight = 1;
  // Then the deformation towards the trusted points (face_fit): after the
  // model fit it moved the faces by under 0.01 mm on average, so it is off.
  bool deform = false;
  // A drawn outline may be the jaw (Multi-PIE landmarks 0-16, inside the
  // head's silhouette, most at the chin) rather than the silhouette: a
  // convention the network is trained on. When the model fit's outline lies
  // more than jaw_margin_px from the ink on average, the fit is run again
  // with the jaw contour as the outline handle, and that face kept if its
  // outline lies nearer the ink by more than the margin. The margin was
  // chosen on the project's own sketches (200 new faces, ICT mm: clean 2.99
  // both; augmented 4.86 -> 4.87; with drawing conventions 5.61 -> 5.37;
  // with the jaw outline always 6.38 -> 5.67). Each outline is that of the
  // reading's last round, placed as the drawing was read (the handle rows
  // with the placement weights): only the kept reading's whole face is made.
  bool jaw_reading = true;
  double jaw_margin_px = 1.0;
  int jaw_rounds = 3;  // the jaw reading's model-fit rounds (own sketches: as near as with 5, at 3/5 the time)
};

constexpr int kPlacementWeights = 6;  // shift x, y (cm), scale, roll, yaw, pitch (radians)

struct FaceFit {
  geom::CurveHandles handles;        // the reading's handles: FaceInfer::handles (the jaw reading: its outline the jaw)
  std::vector<int> handle_vertices;  // the deformation's handles: FaceInfer::handle_vertices
  std::vector<int> handle_row_of;    // per template vertex, its row in handle_vertices, -1 for none
  geom::LaplacianDeformData deform;  // factor of the template over params.region_cm (0: the whole mesh, as follow-up sketching's)
  FaceFitParams params;
  // fi.model.linear's rows of the handle vertices (handle_vertices order):
  // all the rounds of face_fit_model read, in one contiguous block; with
  // params.placement, kPlacementWeights more columns after the model's k:
  // the drawing's placement, linearised about the mean face.
  geom::LinearFaceModel handle_linear;
  Eigen::VectorXd placement_sd;  // their prior spreads
  // The network's face in the linear model (with network_kappa > 0): the
  // factor of its projection's normal equations (B'B plus the prior's
  // precision, k by k), and B' times the factored core's basis and the
  // linear mean, so a face of codes u, v projects in the codes' space and not
  // over every vertex.
  Eigen::LLT<Eigen::MatrixXd> project_factor;
  Eigen::MatrixXd project_basis;  // k by the factor's rank
  Eigen::VectorXd project_mean;   // k
  // The second reading of the outline (params.jaw_reading and a model with a
  // jaw contour): handles, handle_vertices and handle_linear of its own; its
  // model fit runs under this fit's params and centre.
  std::shared_ptr<const FaceFit> jaw;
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
  int model_rounds = 0;         // face_fit_model rounds run
  // face_fit_drawing's outline: mean distance to the ink along the model
  // fit's outline (px), the jaw reading's (-1: not run) and which was kept;
  // each placed as the reading read the drawing.
  double outline_px = -1, jaw_outline_px = -1;
  bool jaw_outline = false;
  // The placement read before the rounds (prealign_radius_px; empty when
  // off): shift x, y (cm), scale, roll, yaw, pitch (radians).
  Eigen::VectorXd prealign;
};

// The placement read in canvas terms: the drawing's shift (px, rows growing
// downwards), its scale, and roll, yaw, pitch in degrees. False when
// `prealign` holds no read (the option off).
struct PlacementRead {
  double shift_px[2] = {0, 0}, scale = 1, roll_deg = 0, yaw_deg = 0, pitch_deg = 0;
};
bool face_fit_placement_read(const Eigen::VectorXd& prealign, PlacementRead& out);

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

// The trusted targets face_fit deforms towards: per handle vertex
// (fit.handle_vertices order) its x, y in centimetres (trusted, or filled
// from trusted neighbours, or where V has it) and whether it was trusted.
struct FaceFitTargets {
  Eigen::MatrixXd xy;
  std::vector<uint8_t> trusted;
};
bool face_fit_targets(const FaceFit& fit, const geom::CurveHandles& handles, const geom::Image& sketch,
                      const geom::SketchLines& snapped, const Eigen::MatrixXd& V, FaceFitTargets& out,
                      FaceFitReport& report, std::string& error);

// V (#V by 3, template order) refitted to the drawing in fi.model.linear
// (params.model_rounds rounds, each snapping from the face of the one
// before): U, the whole mesh. Stops early (U the last round's face) when
// fewer than model_min_points points are trusted; model_rounds 0 gives U = V.
// `centre`: the prior's mean (linear weights; empty: ICT's mean face, 0).
bool face_fit_model(const FaceInfer& fi, const FaceFit& fit, const geom::Image& sketch, const Eigen::MatrixXd& V,
                    const Eigen::VectorXd& centre, Eigen::MatrixXd& U, FaceFitReport& report, std::string& error);

// The bilinear face of u, v in fi.model.linear: least squares over every
// vertex under the fit's prior (needs network_kappa > 0 at precompute).
Eigen::VectorXd face_fit_network_weights(const FaceInfer& fi, const FaceFit& fit, const Eigen::VectorXf& u,
                                         const Eigen::VectorXf& v);

// infer's whole fit to the drawing: face_fit_model from r.V (centred on
// r's codes with network_kappa > 0), the jaw reading beside it where the
// outline lies off the ink (params.jaw_reading), then (with
// params.deform) face_fit towards the points snapped from that face. U: the
// fitted face; r is unchanged.
bool face_fit_drawing(const FaceInfer& fi, const FaceFit& fit, const geom::Image& sketch, const FaceInferResult& r,
                      Eigen::MatrixXd& U, FaceFitReport& report, std::string& error);

}  // namespace s2f::engine
