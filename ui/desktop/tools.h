// The window's layout and the canvas tools: pure logic, no GL, no ImGui, so
// the tests drive it directly.
//
// Layout: a toolbar across the top, a status line at the bottom, the canvas
// (a square of the 256 x 256 canvas convention at a scale snapped to quarter
// pixels, so replayed window points map back to canvas points exactly) and
// the 3D view side by side, or one of them full size (Tab cycles).
// Tools: a pointer press on the canvas starts a stroke, moves extend it, the
// release turns it into one UiCommand for the session worker. A stroke whose
// every point came with pen pressure carries it (engine::Stroke::pressure);
// one point without (a mouse) leaves the whole stroke without.
#pragma once
#include <Eigen/Core>
#include <string>

#include "engine/session.h"
#include "ui/desktop/session_worker.h"

namespace s2f::desktop {

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
  bool contains(double px, double py) const { return px >= x && py >= y && px < x + w && py < y + h; }
};

enum class Panes { both, canvas, view3d };
const char* panes_name(Panes p);

struct Layout {
  int width = 0, height = 0;
  Rect toolbar, status, canvas_area, canvas, view3d;  // canvas: the drawable square
  double scale = 1;  // window pixels per canvas pixel
};
// toolbar_h: the height the toolbar's rows took last frame (they wrap in a
// narrow window); 0 or less keeps the default two rows.
// ui_scale: the controls' scale (the status line grows with it).
Layout layout_compute(int width, int height, Panes panes, bool kiosk, float toolbar_h = 0, float ui_scale = 1);
// Window point <-> canvas point.
Eigen::RowVector2d layout_to_canvas(const Layout& l, double wx, double wy);
Eigen::RowVector2d layout_to_window(const Layout& l, double cx, double cy);

enum class Tool { pen, eraser, gesture, brush, lasso };
const char* tool_name(Tool t);
bool tool_allowed(Tool t, engine::SessionMode m);
Tool tool_default(engine::SessionMode m);

struct ToolState {
  Tool tool = Tool::pen;
  double eraser_radius = 6, brush_radius = 6;  // canvas pixels
  int strength = 1;                            // bulge / depress 1..3
  bool drawing = false;
  bool unmark = false;    // brush with the right button or shift: remove from the selection
  engine::Stroke partial; // the stroke being drawn, canvas pixels
  bool pressure = false;  // every point of `partial` so far had a pressure
  bool left_canvas = false;  // the pointer left the canvas: the stroke ended at its border
};
constexpr double kMinRadius = 1, kMaxRadius = 40;

// Picks `t` if the mode allows it, else the mode's default; false when it changed nothing.
bool tools_select(ToolState& ts, Tool t, engine::SessionMode m);
// After a mode change: keeps the tool when allowed, else the mode's default.
void tools_mode_changed(ToolState& ts, engine::SessionMode m);
void tools_radius_step(ToolState& ts, double factor);
void tools_strength_step(ToolState& ts, int delta);

// Pointer on the canvas (canvas pixels), time in seconds, pen pressure in
// [0, 1] or -1 for none (Event::pressure). A stroke that leaves the canvas
// ends where it crosses the border (moves after that are ignored until the
// release), so no ink is drawn along the border; a lasso is clamped instead.
void tools_press(ToolState& ts, const Eigen::RowVector2d& p, double t, bool unmark, double pressure = -1);
void tools_move(ToolState& ts, const Eigen::RowVector2d& p, double t, double pressure = -1);
// Ends the stroke: true with the command to send (pen and gesture strokes
// need 2 points, eraser and brush 1, lasso 3).
bool tools_release(ToolState& ts, engine::SessionMode m, UiCommand& out);
// Drops a stroke in progress (mode change, dialog, idle reset).
void tools_cancel(ToolState& ts);

// The canvas's line width in window pixels (1.2 canvas pixels, at least 2).
double ink_line_width(const Layout& l);
// The canvas draws ink of pressure p (in [0, 1]) at (0.5 + p) times the line
// width: 0.5x for the lightest touch, 1.5x pressed hard, 1x at p = 0.5 and for
// strokes without pressure (p < 0).
double ink_width_factor(double pressure);

}  // namespace s2f::desktop
