// What a front view can tell of a face: how near the best reader of a
// front-view drawing could come to the 3D face, were the drawing exact up to
// the pen's noise. A line drawing shows x and y only; depth must be guessed
// from them, and how well depends on how exactly they are drawn.
//
// The faces are the new-face split's (or a face set's, as `eval --drawings` reads). The reader is handed more than a
// drawing gives (the pose, which vertex lies where, optionally the true
// expression), sees one of three things with Gaussian noise of sigma canvas
// px on each number, and answers with the posterior mean of ICT's linear
// face under ICT's own prior (identity weights N(0, 1)):
//   curves   the curve handles' positions across their curves (the normal
//            part; a drawn line says where a curve is, not which vertex lies
//            where on it), normals taken from the true face;
//   handles  the curve handles' x and y;
//   all      x and y of every face vertex 0..9408 (more than any line drawing).
// For the faces in ICT's space (identity N(0, 1), no exaggeration: ICT's
// prior is then their true distribution) with the expression given, that
// answer is the least-squares best any reader of those numbers can give: no
// network reading a drawing that exact can be nearer on average (in RMS).
// Exaggerated faces lie outside the linear space, where this reader is no
// bound.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace s2f::engine {

enum class FrontSeen { curves, handles, all };
const char* front_seen_name(FrontSeen s);

struct FrontFloorOptions {
  std::string ict_dir;       // empty: ICT_FACEKIT_DIR, then ../shared/ict-facekit
  std::string handles_path;  // the curve handles
  int faces = 1000;          // faces [0, faces) of the new-face split's stream
  std::string faces_json;    // non-empty: the faces of this set (faces.json, engine/offline/face_sets.h) instead
  std::vector<double> noise_px = {0.25, 0.5, 1, 2, 4};  // sigma, canvas px (9 px per ICT cm)
  double blendshape_sd = 0.3;  // the prior on blendshape weights (mean 0) when the expression is not given
  std::vector<std::string> leave_out;  // handle curves not seen by curves and handles (names; e.g. the ears a style does not draw)
  int threads = 2;
};

struct FrontFloorRow {
  FrontSeen seen = FrontSeen::curves;
  bool expression_given = true;
  double noise_px = 0;
  double mm = 0;                    // all faces: mean ICT mm over vertices 0..9408
  double plane_mm = 0, depth_mm = 0;  // all faces: mean x, y distance and mean |z|, ICT mm
  double in_space_mm = 0;           // the faces in ICT's space: mean ICT mm
  double in_space_rms_mm = 0;       // and their RMS distance (what the posterior mean minimises)
};

struct FrontFloorReport {
  int faces = 0, in_space = 0;
  int observations[3] = {};  // numbers seen per face: curves, handles, all
  double mean_face_mm = 0, mean_face_in_space_mm = 0;  // ICT's neutral face
  double seconds = 0;
  std::vector<FrontFloorRow> rows;  // for each seen, expression given then not, each noise
  bool bad_options = false;  // false returned for an option out of range: a usage error
};

bool face_front_floor(const FrontFloorOptions& o, FrontFloorReport& r, std::string& error,
                      const std::function<void(const std::string&)>& progress = {});

}  // namespace s2f::engine
