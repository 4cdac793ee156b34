// The interactive sketching session (paper 3 and 5.1): a canvas of strokes in
// the three modes (initial sketching, follow-up sketching, gesture-based
// refinement), one undo history over everything, and the log of operations
// that session files record (engine/session_file.h, docs/session_format.md).
//
//   SessionEngine e;  session_engine_load(model_dir, weights_dir, e, error);
//   Session s;        session_start(e, s);
//   session_draw(s, stroke, error);           // initial: a new face per stroke
//   session_set_mode(s, SessionMode::follow_up, error);
//   session_erase(s, eraser_points, 4.0, error);  session_draw(s, redrawn, error);
//   session_undo(s, error);
//
// Every command returns false with `error` when it cannot apply and then
// leaves the session exactly as it was (state, history, log and caches that
// are observable; session_fingerprint covers them). No GL, no trainer.
//
// Coordinates: strokes are in canvas pixels of the 256 x 256 convention
// (rasterize_sketch.h), the front view. Follow-up sketching always works on
// that front canvas; refinement strokes are read in the current view
// (ortho_view(yaw)) through the same pixel <-> centimetre map.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/face_fit.h"
#include "engine/face_infer.h"
#include "engine/gesture_classifier.h"
#include "engine/gesture_ops.h"
#include "geom/deform/laplacian_deform.h"

namespace s2f::engine {

enum class SessionMode { initial, follow_up, refine };
const char* session_mode_name(SessionMode m);
bool session_mode_parse(const std::string& name, SessionMode& m);

// Stroke labels: 0..kCurveCount-1 index geom::kCurveNames; kLabelWrinkle
// otherwise; kLabelNone before labelling.
constexpr int kLabelWrinkle = -1;
constexpr int kLabelNone = -2;
std::string session_label_name(int label);

struct Stroke {
  Eigen::MatrixX2d points;        // #P by 2 canvas pixels (column, row)
  std::vector<double> times;      // #P seconds from the session's start (may be empty)
  std::vector<double> pressure;   // #P in [0, 1], or empty (no pressure)
  int label = kLabelNone;
};

// Follow-up sketching: the current face's projected curve handles as labelled
// 2D segments, one point per handle vertex; erased vertices form the gaps.
struct FollowUpCurve {
  Eigen::MatrixX2d points;        // #n by 2: canvas point of each handle vertex
  std::vector<uint8_t> erased;    // #n: 1 where the vertex is in a gap
  // Canvas points the erased vertices had (a gap with no kept neighbour is
  // matched against them).
  Eigen::MatrixX2d erased_from;
};

// What one session is: everything undo/redo restores, bit for bit.
struct SessionState {
  SessionMode mode = SessionMode::initial;
  double yaw = 0;                         // view yaw in degrees (ortho_view)
  std::vector<Stroke> strokes;            // initial sketching's canvas
  bool has_face = false;                  // false: the template (empty canvas)
  Eigen::VectorXf u, v;                   // the face's codes (empty without a face)
  Eigen::MatrixXd V;                      // #V by 3 current mesh (cm)
  std::vector<FollowUpCurve> curves;      // kCurveCount when follow-up was entered, else empty
  std::vector<Stroke> wrinkles;           // follow-up wrinkle lines
  std::vector<int> refine_handles;        // marked handle vertices (ascending)
  std::vector<int> refine_region;         // region of interest (ascending; empty: around the edit's handles)
};

// One logged operation (what a session file stores, in order).
enum class SessionOpKind { stroke, erase, erase_stroke, mode, view, gesture, brush, lasso, bulge, undo, redo, clear };
const char* session_op_name(SessionOpKind k);
struct SessionOp {
  SessionOpKind kind = SessionOpKind::stroke;
  Stroke stroke;              // stroke, erase (the eraser path), gesture, brush, lasso
  double radius = 0;          // erase, brush (pixels)
  int index = -1;             // erase_stroke
  SessionMode mode = SessionMode::initial;  // mode
  double yaw = 0;             // view
  int gesture = -1;           // gesture: the class applied (0..9)
  bool erase_selection = false;  // brush: remove from the selection
  int strength = 0;           // bulge: -3..3, not 0 (negative: depress)
};

// Milliseconds per stage of the last command that made a face.
struct SessionTimings {
  double rasterise = 0, label_snap = 0, shape_fit = 0, networks = 0, bilinear = 0, fit = 0, deform = 0, normals = 0,
         classify = 0, total = 0;
};

// What the session computes with, loaded once and shared (by pointer) by
// sessions and the live worker. `mutex` serialises the networks between a
// session's commands and the live worker.
struct SessionEngine {
  FaceInfer infer;
  // The initial face's fit to the drawing, infer's own (face_fit.h: its 5
  // rounds and the networks take 6.3-6.5 ms median of the 8 ms a stroke may
  // take, `bench --only engine`). Its
  // deformation factor (whole mesh, handles fit.handle_vertices: every curve
  // vertex, ascending) is also the one every follow-up edit solves with.
  FaceFit fit;
  bool fit_drawing = true;   // false: the networks' face as it is (infer --no-fit)
  GestureClassifier gestures;
  bool has_gestures = false;
  std::mutex mutex;
};

// Loads the face model, the curve handles and the two face networks
// (weights_dir/pixel_cnn.s2fw, pixel_shape_cnn.s2fw), the gesture CNN
// (weights_dir/gesture_cnn.s2fw; refinement strokes are refused without it)
// and prefactors the follow-up deformation.
bool session_engine_load(const std::string& model_dir, const std::string& weights_dir, SessionEngine& e,
                         std::string& error);

// The history keeps at most this many snapshots of SessionState (each holds
// the 11,248 x 3 mesh: about 270 kB, so 54 MB at the cap); the oldest go.
constexpr size_t kSessionHistoryDepth = 200;

// A sketch holds at most this many strokes (face lines and wrinkles together):
// each stroke redraws the whole sketch for the network, so a longer one only
// slows every later stroke (1,000 replay in about 11 s); faces take tens.
constexpr size_t kSessionMaxStrokes = 1000;

struct Session {
  SessionEngine* engine = nullptr;
  SessionState state;
  std::vector<SessionState> undo_stack, redo_stack;  // back() is restored next
  size_t history_depth = kSessionHistoryDepth;
  size_t max_strokes = kSessionMaxStrokes;
  std::vector<SessionOp> log;     // every applied operation, undo/redo included
  // log_text[i]: log[i] as the session file writes it (session_op_text), so
  // the autosave serialises each operation once. Both only grow, and a new
  // Session starts both empty; autosave_write fills in what is missing.
  std::vector<std::string> log_text;
  Eigen::MatrixXd N;              // #V by 3 vertex normals of state.V
  SessionTimings timings;         // of the last command that made a face
  std::string autosave_path;      // non-empty: the session file rewritten after each operation
  double snap_gap_px = 8;         // a stroke end this near a gap's cut point fills the gap
  double fill_curve_px = 15;      // mean distance to an erased curve with no cut points that refills it
  // Refinement's deformation cache (handle set and region factor).
  RefineState refine;
};

// A fresh session on the template face, initial mode.
void session_start(SessionEngine& e, Session& s);

// Initial and follow-up modes: a drawn stroke (at least 2 finite points on
// the canvas). Refinement: the stroke is classified; below the gesture
// threshold it is ignored, and session_draw returns false with an error
// saying so (nothing changes).
bool session_draw(Session& s, const Stroke& stroke, std::string& error);
// Eraser of `radius` pixels along `path`: in initial mode cuts away the parts
// of strokes under it (a stroke may split in two); in follow-up mode removes
// the one nearest item under it: a wrinkle line, one feature curve's segment,
// or the connected part of the silhouette under the eraser. False when it
// touches nothing.
bool session_erase(Session& s, const Eigen::MatrixX2d& path, double radius, std::string& error);
// Removes stroke `index` (initial mode: of strokes; follow-up: of wrinkles).
bool session_erase_stroke(Session& s, int index, std::string& error);
// Removes every stroke (initial mode) or every wrinkle line (follow-up) as
// one operation, so one undo brings them all back. False when there is none
// or in refine mode.
bool session_clear(Session& s, std::string& error);
bool session_set_mode(Session& s, SessionMode mode, std::string& error);
bool session_set_view(Session& s, double yaw_degrees, std::string& error);
// Refinement with a known gesture class (what replay and a toolbar use).
bool session_gesture(Session& s, Gesture g, const Stroke& stroke, std::string& error);
// Refinement tools for a mouse: mark (or unmark) handle vertices under a
// brush of `radius` pixels; a lasso as the region of interest; bulge (>0) or
// depress (<0) the marked handles with strength 1..3.
bool session_brush(Session& s, const Stroke& stroke, double radius, bool erase, std::string& error);
bool session_lasso(Session& s, const Stroke& stroke, std::string& error);
bool session_bulge(Session& s, int strength, std::string& error);
bool session_undo(Session& s, std::string& error);
bool session_redo(Session& s, std::string& error);

// Follow-up mode's open gaps, where a redrawn stroke snaps: the erased run
// of a curve and the kept points it joins (a stroke end within snap_gap_px of
// them fills it; with none, the stroke must lie along the erased curve).
struct SessionGap {
  int curve = -1;                  // index into the curve handles (geom kCurveNames order)
  Eigen::Vector2d a{0, 0}, b{0, 0};  // canvas pixels: before and after the erased run
  bool has_a = false, has_b = false;
};
std::vector<SessionGap> session_gaps(const Session& s);

// Applies one logged operation (replay).
bool session_apply(Session& s, const SessionOp& op, std::string& error);

// A face for a stroke still being drawn (initial and follow-up modes),
// computed on a copy: the session is not changed. Takes the engine mutex.
struct SessionPreview {
  Eigen::MatrixXd V;
  SessionTimings timings;
};
bool session_preview(const Session& s, const Stroke& partial, SessionPreview& out, std::string& error);

// The canvas as drawn (initial: the strokes; follow-up and refine: the
// follow-up segments and wrinkles when follow-up was entered, else the strokes).
Image session_drawing(const Session& s);
// ink_distance between the drawing and the face's projected curve handles.
bool session_sketch_distance(const Session& s, double& px, std::string& error);

// hash64 of the float32 bytes of the vertices (the session file's checksum).
uint64_t session_mesh_hash(const Eigen::MatrixXd& V);
// hash64 of a state's bytes (undo/redo must restore it exactly).
uint64_t session_state_hash(const SessionState& st);
// hash64 over everything a command may change: state, both stacks, the log.
uint64_t session_fingerprint(const Session& s);

// The projected curve handles of V as the canvas points of their vertices
// (no smoothing): follow-up's segments.
Eigen::MatrixX2d session_project(const Eigen::MatrixXd& V, const std::vector<int>& vertices);

}  // namespace s2f::engine
