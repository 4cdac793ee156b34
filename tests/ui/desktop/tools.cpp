// The layout and the canvas tools (ui/desktop/tools.h): no display, no engine.
#include "ui/desktop/tools.h"

#include <catch2/catch.hpp>

#include "ui/desktop/events.h"
#include "ui/desktop/shortcuts.h"

using namespace s2f::desktop;
using s2f::engine::SessionMode;

TEST_CASE("the canvas maps window points to canvas points exactly at half pixels") {
  const Layout l = layout_compute(1600, 900, Panes::both, false);
  CHECK(l.scale == 3.0);
  CHECK(l.canvas.w == 768);
  CHECK(l.view3d.x == 800);
  for (double c : {0.0, 0.5, 17.5, 128.0, 255.5}) {
    const Eigen::RowVector2d w = layout_to_window(l, c, 256 - c);
    const Eigen::RowVector2d back = layout_to_canvas(l, w.x(), w.y());
    CHECK(back.x() == c);
    CHECK(back.y() == 256 - c);
  }
  const Layout k = layout_compute(1600, 900, Panes::both, true);
  CHECK(k.toolbar.h > l.toolbar.h);  // kiosk: larger controls
  CHECK(layout_compute(1600, 900, Panes::canvas, false).view3d.w == 0);
  CHECK(layout_compute(1600, 900, Panes::view3d, false).canvas.w == 0);
  // Wrapped toolbar rows push the panes down; never more than half the window.
  const Layout w = layout_compute(800, 600, Panes::both, false, 105.5f);
  CHECK(w.toolbar.h == 106);
  CHECK(w.canvas_area.y == 106);
  CHECK(layout_compute(800, 600, Panes::both, false, 10).toolbar.h == 64);
  CHECK(layout_compute(800, 600, Panes::both, false, 5000).toolbar.h == 300);
  // A content scale of 2 (a 4K screen at 200%): the bars twice as tall.
  const Layout hi = layout_compute(3200, 1800, Panes::both, false, 0, 2);
  CHECK(hi.toolbar.h == 128);
  CHECK(hi.status.h == 52);
  CHECK(hi.canvas.y >= hi.canvas_area.y + 44);  // room for the caption above the canvas
}

TEST_CASE("tools follow the mode: a stroke becomes one command on release") {
  ToolState ts;
  CHECK(ts.tool == Tool::pen);
  CHECK_FALSE(tools_select(ts, Tool::lasso, SessionMode::initial));  // not in initial mode: stays the pen
  CHECK(ts.tool == Tool::pen);
  tools_mode_changed(ts, SessionMode::refine);
  CHECK(ts.tool == Tool::gesture);
  CHECK(tools_select(ts, Tool::lasso, SessionMode::refine));
  tools_press(ts, {10, 10}, 0, false);
  tools_move(ts, {20, 10}, 0.01);
  UiCommand c;
  CHECK_FALSE(tools_release(ts, SessionMode::refine, c));  // a lasso needs 3 points
  tools_press(ts, {10, 10}, 0, false);
  tools_move(ts, {20, 10}, 0.01);
  tools_move(ts, {20, 10}, 0.02);  // repeats are dropped
  tools_move(ts, {15, 20}, 0.03);
  REQUIRE(tools_release(ts, SessionMode::refine, c));
  CHECK(c.kind == UiCommand::lasso);
  CHECK(c.stroke.points.rows() == 3);
  CHECK_FALSE(ts.drawing);

  tools_mode_changed(ts, SessionMode::initial);
  CHECK(ts.tool == Tool::pen);
  tools_select(ts, Tool::eraser, SessionMode::initial);
  tools_radius_step(ts, 1.25);
  CHECK(ts.eraser_radius == 7.5);
  tools_press(ts, {300, -5}, 0, false);  // clamped onto the canvas
  REQUIRE(tools_release(ts, SessionMode::initial, c));
  CHECK(c.kind == UiCommand::erase);
  CHECK(c.radius == 7.5);
  CHECK(c.stroke.points(0, 0) == 256);
  CHECK(c.stroke.points(0, 1) == 0);
  for (int k = 0; k < 30; ++k) tools_radius_step(ts, 1.25);
  CHECK(ts.eraser_radius == kMaxRadius);
  for (int k = 0; k < 5; ++k) tools_strength_step(ts, 1);
  CHECK(ts.strength == 3);
}

TEST_CASE("a stroke that leaves the canvas ends at the border, it draws nothing along it") {
  ToolState ts;
  tools_press(ts, {60, 200}, 0, false);
  tools_move(ts, {200, 180}, 0.01);
  tools_move(ts, {312, 172}, 0.02);  // off the right edge: the stroke ends where it crosses
  tools_move(ts, {330, 40}, 0.03);   // up outside the canvas: ignored, no ink up the border
  tools_move(ts, {240, 30}, 0.04);   // back on the canvas: still ignored until the release
  UiCommand c;
  REQUIRE(tools_release(ts, SessionMode::initial, c));
  REQUIRE(c.stroke.points.rows() == 3);
  CHECK(c.stroke.points(2, 0) == 256);
  CHECK(c.stroke.points(2, 1) == Approx(176));  // on the segment (200, 180) -> (312, 172)
  CHECK(c.stroke.times.size() == 3);
  // The next stroke starts afresh.
  tools_press(ts, {10, 10}, 1, false);
  tools_move(ts, {20, 20}, 1.01);
  REQUIRE(tools_release(ts, SessionMode::initial, c));
  CHECK(c.stroke.points.rows() == 2);
  // A lasso keeps being clamped: a region may run along the border.
  tools_mode_changed(ts, SessionMode::refine);
  REQUIRE(tools_select(ts, Tool::lasso, SessionMode::refine));
  tools_press(ts, {200, 100}, 2, false);
  tools_move(ts, {300, 100}, 2.01);
  tools_move(ts, {300, 200}, 2.02);
  tools_move(ts, {200, 200}, 2.03);
  REQUIRE(tools_release(ts, SessionMode::refine, c));
  CHECK(c.stroke.points.rows() == 4);
  CHECK(c.stroke.points(1, 0) == 256);
}

TEST_CASE("a pen stroke carries its points' pressure, a point without any leaves the stroke without") {
  ToolState ts;
  tools_press(ts, {10, 10}, 0, false, 0.2);
  tools_move(ts, {20, 10}, 0.01, 0.4);
  tools_move(ts, {20, 10}, 0.02, 0.9);  // a repeated point is dropped with its pressure
  tools_move(ts, {30, 12}, 0.03, 0.6);
  UiCommand c;
  REQUIRE(tools_release(ts, SessionMode::initial, c));
  CHECK(c.kind == UiCommand::draw);
  CHECK(c.stroke.pressure == std::vector<double>{0.2, 0.4, 0.6});
  // The mouse (no pressure) gives none, and so does a stroke where the pen's pressure stopped.
  tools_press(ts, {10, 10}, 0, false);
  tools_move(ts, {20, 10}, 0.01);
  REQUIRE(tools_release(ts, SessionMode::initial, c));
  CHECK(c.stroke.pressure.empty());
  tools_press(ts, {10, 10}, 0, false, 0.3);
  tools_move(ts, {20, 10}, 0.01, 0.5);
  tools_move(ts, {30, 10}, 0.02);
  tools_move(ts, {40, 10}, 0.03, 0.5);
  REQUIRE(tools_release(ts, SessionMode::initial, c));
  CHECK(c.stroke.points.rows() == 4);
  CHECK(c.stroke.pressure.empty());
  // The ink's width: 0.5x the line width at no pressure to 1.5x at full, 1x without pressure.
  CHECK(ink_width_factor(0) == 0.5);
  CHECK(ink_width_factor(0.5) == 1);
  CHECK(ink_width_factor(1) == 1.5);
  CHECK(ink_width_factor(-1) == 1);
  CHECK(ink_width_factor(0.2) < ink_width_factor(0.8));
}

TEST_CASE("shortcuts come from one table and kiosk mode leaves out files and quitting") {
  CHECK(shortcut_action(90, kModControl, false) == Action::undo);
  CHECK(shortcut_action(90, kModControl | kModShift, false) == Action::redo);
  CHECK(shortcut_action(51, 0, false) == Action::mode_refine);
  CHECK(shortcut_action(79, kModControl, false) == Action::open);
  CHECK(shortcut_action(79, kModControl, true) == Action::none);
  CHECK(shortcut_action(81, kModControl, true) == Action::none);
  CHECK(shortcut_action(290, 0, true) == Action::help);
  CHECK(shortcut_action(90, 0, false) == Action::none);  // Z without Ctrl is nothing
  for (const Shortcut& s : shortcuts()) CHECK(shortcut_action(s.key, s.mods, false) != Action::none);
}
