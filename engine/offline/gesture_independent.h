// The independent gesture test set (docs/gestures.md): strokes drawn by a
// process that shares no code with the training generator
// (scripts/draw_gestures_independent.py, stdlib Python), stored as
// tests/data/gestures_independent.json and never trained on.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace s2f::engine {

struct GestureStrokeSet {
  std::vector<Eigen::MatrixX2d> strokes;  // canvas points (column, row)
  std::vector<int> labels;                // 0..9 (engine::Gesture), -1 for "none"
  std::vector<std::string> styles;        // the drawing style of each stroke
};

// The default files: <checkout>/tests/data/gestures_independent.json and
// gestures_validation.json (scripts/draw_gestures_validation.py, a second
// outside drawer on which choices are checked; the independent set only measures).
std::string gesture_independent_default_path();
std::string gesture_validation_default_path();
// tests/data/gestures_app.json: strokes of the independent set drawn with the
// gesture pen in the desktop app, as the window took them
// (scripts/record_app_sessions.py --only app_gestures).
std::string gesture_recorded_default_path();

// Reads {"strokes": [{"class": NAME, "style": S, "points": [[x, y], ...]}, ...]};
// NAME is a gesture_name or "none". False with `error` naming the file and
// the stroke for a malformed file, an unknown class or an empty stroke.
bool gesture_stroke_set_read(const std::string& path, GestureStrokeSet& out, std::string& error);

}  // namespace s2f::engine
