#include "ui/desktop/shortcuts.h"

#include "ui/desktop/events.h"

namespace s2f::desktop {

namespace {

// GLFW key codes (glfw3.h); spelled out so this file needs no GLFW header.
enum : int {
  K_1 = 49, K_2 = 50, K_3 = 51, K_A = 65, K_B = 66, K_C = 67, K_D = 68, K_E = 69, K_F = 70, K_G = 71,
  K_H = 72, K_I = 73, K_L = 76, K_M = 77, K_N = 78, K_O = 79, K_P = 80, K_Q = 81, K_R = 82, K_S = 83, K_T = 84,
  K_U = 85, K_W = 87, K_Y = 89, K_Z = 90, K_LBRACKET = 91, K_RBRACKET = 93, K_MINUS = 45, K_EQUAL = 61,
  K_SLASH = 47, K_TAB = 258, K_DELETE = 261, K_F1 = 290, K_F2 = 291, K_F3 = 292, K_F12 = 301, K_X = 88, K_K = 75, K_V = 86,
};

}  // namespace

const std::vector<Shortcut>& shortcuts() {
  static const std::vector<Shortcut> table = {
      {Action::mode_initial, K_1, 0, "1", "initial sketching mode", true},
      {Action::mode_follow_up, K_2, 0, "2", "follow-up sketching mode", true},
      {Action::mode_refine, K_3, 0, "3", "refinement mode (gestures)", true},
      {Action::tool_pen, K_P, 0, "P", "pen", true},
      {Action::tool_eraser, K_E, 0, "E", "eraser", true},
      {Action::tool_gesture, K_G, 0, "G", "gesture pen (refinement)", true},
      {Action::tool_brush, K_B, 0, "B", "handle brush (right button / Shift: unmark)", true},
      {Action::tool_lasso, K_L, 0, "L", "lasso: region of interest", true},
      {Action::radius_up, K_RBRACKET, 0, "]", "eraser / brush radius up", true},
      {Action::radius_down, K_LBRACKET, 0, "[", "eraser / brush radius down", true},
      {Action::strength_up, K_EQUAL, 0, "=", "bulge strength up (1..3)", true},
      {Action::strength_down, K_MINUS, 0, "-", "bulge strength down", true},
      {Action::bulge, K_U, 0, "U", "bulge the marked handles", true},
      {Action::depress, K_D, 0, "D", "depress the marked handles", true},
      {Action::undo, K_Z, kModControl, "Ctrl+Z", "undo", true},
      {Action::redo, K_Y, kModControl, "Ctrl+Y", "redo", true},
      {Action::redo, K_Z, kModControl | kModShift, "Ctrl+Shift+Z", "redo", true},
      {Action::clear, K_DELETE, 0, "Delete", "clear the canvas", true},
      {Action::from_template, K_T, 0, "T", "start from the template face", true},
      {Action::panes_cycle, K_TAB, 0, "Tab", "canvas and 3D side by side / canvas / 3D full size", true},
      {Action::reset_view, K_R, 0, "R", "reset the 3D view", true},
      {Action::wireframe, K_W, 0, "W", "wireframe on / off", true},
      {Action::colour_map, K_M, 0, "M", "displacement colour map on / off", true},
      {Action::colour_source, K_K, 0, "K", "colour map: last operation / from the template", true},
      {Action::handles_3d, K_H, 0, "H", "curve handles on the surface on / off", true},
      {Action::front_view, K_F, 0, "F", "front view (silhouette editing)", true},
      {Action::side_view, K_S, 0, "S", "side view (silhouette editing)", true},
      {Action::new_session, K_N, kModControl, "Ctrl+N", "new session", false},
      {Action::open, K_O, kModControl, "Ctrl+O", "open a session file", false},
      {Action::save, K_S, kModControl, "Ctrl+S", "save the session", false},
      {Action::save_as, K_S, kModControl | kModShift, "Ctrl+Shift+S", "save the session as", false},
      {Action::export_mesh, K_E, kModControl, "Ctrl+E", "export the face (.obj, .ply, .glb, .gltf)", true},
      {Action::screenshot, K_F12, 0, "F12", "save a screenshot (.png)", false},
      {Action::reference_open, K_I, kModControl, "Ctrl+I", "a picture to trace under the strokes (Ctrl+drag moves it, Ctrl+wheel scales it)", false},
      {Action::reference_shown, K_V, 0, "V", "the picture to trace shown / hidden", false},
      {Action::help, K_F1, 0, "F1", "this help", true},
      {Action::help, K_SLASH, kModShift, "?", "this help", true},
      {Action::messages, K_F3, 0, "F3", "the messages so far (or click the status line)", true},
      {Action::frame_time, K_F2, 0, "F2", "frame-time readout", true},
      {Action::quit, K_Q, kModControl, "Ctrl+Q", "quit (asks first when work is unsaved)", false},
  };
  return table;
}

Action shortcut_action(int key, int mods, bool kiosk) {
  const int m = mods & (kModControl | kModShift);
  for (const Shortcut& s : shortcuts())
    if (s.key == key && s.mods == m) return kiosk && !s.kiosk ? Action::none : s.action;
  return Action::none;
}

const Shortcut* shortcut_of(Action a) {
  for (const Shortcut& s : shortcuts())
    if (s.action == a) return &s;
  return nullptr;
}

}  // namespace s2f::desktop
