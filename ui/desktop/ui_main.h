// `sketch2face ui`: the window, its main loop, recording and replaying events,
// screenshots and frame statistics (window.cpp). The CLI parses the flags.
#pragma once
#include <string>

#include "ui/desktop/app.h"

namespace s2f::desktop {

struct UiOptions {
  AppOptions app;
  std::string model_dir, weights_dir;
  std::string autosave_path;       // empty: none
  std::string open_path;           // a session file to open at start
  std::string reference_path;      // a picture to trace at start, already read:
  engine::ReferenceImage reference;
  std::string record_path, replay_path;
  std::string screenshot_path, layout_path, save_session_path, export_path;
  bool frame_stats = false;
  bool hold = false;               // after the replay the window stays open for the mouse and keyboard
  int width = 1600, height = 900;
  double replay_timeout_s = 600;
};

// Runs the window until it closes (or the replay ends). Returns the exit code
// (docs/reliability.md): 0, 1 (no display, or the engine did not load in a
// replay), 3 (a recording that does not parse).
int ui_run(const UiOptions& o);

// The default autosave file: $XDG_STATE_HOME/sketch2face/autosave.json, else
// ~/.local/state/sketch2face/autosave.json ("" when neither is known).
std::string default_autosave_path();

}  // namespace s2f::desktop
