// Every action of the window, its key and its line in the help panel: one
// table, so the keys, the buttons and the help never disagree.
#pragma once
#include <vector>

namespace s2f::desktop {

enum class Action {
  mode_initial, mode_follow_up, mode_refine,
  tool_pen, tool_eraser, tool_gesture, tool_brush, tool_lasso,
  radius_up, radius_down, strength_up, strength_down, bulge, depress,
  undo, redo, clear, from_template,
  panes_cycle, reset_view, wireframe, colour_map, handles_3d, colour_source, front_view, side_view,
  new_session, open, save, save_as, export_mesh, screenshot, reference_open, reference_shown,
  help, messages, frame_time, quit,
  none,
};

struct Shortcut {
  Action action;
  int key;          // GLFW key code
  int mods;         // kModControl / kModShift bits that must be held (exactly)
  const char* keys; // as the help panel writes it
  const char* what;
  bool kiosk;       // available in kiosk mode
};

const std::vector<Shortcut>& shortcuts();
// The action of a key press with modifiers `mods` (Action::none when none).
// `kiosk`: actions a visitor may not use are none.
Action shortcut_action(int key, int mods, bool kiosk);
const Shortcut* shortcut_of(Action a);

}  // namespace s2f::desktop
