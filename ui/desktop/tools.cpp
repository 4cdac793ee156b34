#include "ui/desktop/tools.h"

#include <algorithm>
#include <cmath>

namespace s2f::desktop {

namespace {

using engine::SessionMode;
constexpr double kCanvasPx = 256;

}  // namespace

const char* panes_name(Panes p) {
  switch (p) {
    case Panes::both: return "both";
    case Panes::canvas: return "canvas";
    case Panes::view3d: return "view3d";
  }
  return "?";
}

Layout layout_compute(int width, int height, Panes panes, bool kiosk, float toolbar_h, float ui_scale) {
  Layout l;
  l.width = width, l.height = height;
  const float u = std::clamp(ui_scale, 0.5f, 4.f);
  const float status = std::round((kiosk ? 40.f : 26.f) * u);
  const float bar = std::min(std::max(std::round((kiosk ? 110.f : 64.f) * u), std::ceil(toolbar_h)),
                             std::max(64.f, height / 2.f));
  l.toolbar = {0, 0, float(width), bar};
  l.status = {0, float(height) - status, float(width), status};
  const float top = bar, h = std::max(1.f, float(height) - bar - status);
  const float half = std::floor(width / 2.f);
  if (panes == Panes::both) {
    l.canvas_area = {0, top, half, h};
    l.view3d = {half, top, float(width) - half, h};
  } else if (panes == Panes::canvas) {
    l.canvas_area = {0, top, float(width), h};
    l.view3d = {0, 0, 0, 0};
  } else {
    l.canvas_area = {0, 0, 0, 0};
    l.view3d = {0, top, float(width), h};
  }
  if (l.canvas_area.w > 0) {
    // Quarter-pixel scales: a canvas point with few binary digits survives
    // the trip to window pixels and back exactly.
    // Larger controls get a band for the mode's caption above the canvas (at
    // scale 1 the margin holds it, and the canvas stays where recordings put it).
    const float cap = u > 1 ? std::round(22.f * u) : 0.f, h_free = l.canvas_area.h - cap;
    const double side = std::max(16.0, std::min<double>(l.canvas_area.w, h_free) - 16);
    l.scale = std::max(0.25, std::floor(side / kCanvasPx * 4) / 4);
    const float s = float(l.scale * kCanvasPx);
    l.canvas = {std::floor(l.canvas_area.x + (l.canvas_area.w - s) / 2),
                std::floor(l.canvas_area.y + cap + (h_free - s) / 2), s, s};
  }
  return l;
}

Eigen::RowVector2d layout_to_canvas(const Layout& l, double wx, double wy) {
  return {(wx - l.canvas.x) / l.scale, (wy - l.canvas.y) / l.scale};
}

Eigen::RowVector2d layout_to_window(const Layout& l, double cx, double cy) {
  return {l.canvas.x + cx * l.scale, l.canvas.y + cy * l.scale};
}

const char* tool_name(Tool t) {
  switch (t) {
    case Tool::pen: return "pen";
    case Tool::eraser: return "eraser";
    case Tool::gesture: return "gesture pen";
    case Tool::brush: return "handle brush";
    case Tool::lasso: return "lasso";
  }
  return "?";
}

bool tool_allowed(Tool t, SessionMode m) {
  if (m == SessionMode::refine) return t == Tool::gesture || t == Tool::brush || t == Tool::lasso;
  return t == Tool::pen || t == Tool::eraser;
}

Tool tool_default(SessionMode m) { return m == SessionMode::refine ? Tool::gesture : Tool::pen; }

bool tools_select(ToolState& ts, Tool t, SessionMode m) {
  const Tool next = tool_allowed(t, m) ? t : tool_default(m);
  if (next == ts.tool) return false;
  tools_cancel(ts);
  ts.tool = next;
  return true;
}

void tools_mode_changed(ToolState& ts, SessionMode m) {
  if (!tool_allowed(ts.tool, m)) {
    tools_cancel(ts);
    ts.tool = tool_default(m);
  }
}

void tools_radius_step(ToolState& ts, double factor) {
  double& r = ts.tool == Tool::brush ? ts.brush_radius : ts.eraser_radius;
  r = std::clamp(std::round(r * factor * 2) / 2, kMinRadius, kMaxRadius);
}

void tools_strength_step(ToolState& ts, int delta) { ts.strength = std::clamp(ts.strength + delta, 1, 3); }

static Eigen::RowVector2d clamp_canvas(const Eigen::RowVector2d& p) {
  return {std::clamp(p.x(), 0.0, kCanvasPx), std::clamp(p.y(), 0.0, kCanvasPx)};
}

static bool on_canvas(const Eigen::RowVector2d& p) {
  return p.x() >= 0 && p.y() >= 0 && p.x() <= kCanvasPx && p.y() <= kCanvasPx;
}

// Where the segment from `a` (on the canvas) towards `b` (off it) crosses the border.
static Eigen::RowVector2d border_crossing(const Eigen::RowVector2d& a, const Eigen::RowVector2d& b) {
  double t = 1;
  for (int k = 0; k < 2; ++k) {
    const double d = b(k) - a(k);
    if (b(k) < 0 && d < 0) t = std::min(t, (0 - a(k)) / d);
    if (b(k) > kCanvasPx && d > 0) t = std::min(t, (kCanvasPx - a(k)) / d);
  }
  return clamp_canvas(a + std::max(0.0, t) * (b - a));
}

void tools_press(ToolState& ts, const Eigen::RowVector2d& p, double t, bool unmark, double pressure) {
  ts.drawing = true;
  ts.left_canvas = false;
  ts.unmark = unmark;
  ts.partial = engine::Stroke();
  ts.partial.points.resize(1, 2);
  ts.partial.points.row(0) = clamp_canvas(p);
  ts.partial.times = {t};
  ts.pressure = pressure >= 0;
  if (ts.pressure) ts.partial.pressure = {std::min(pressure, 1.0)};
}

void tools_move(ToolState& ts, const Eigen::RowVector2d& p, double t, double pressure) {
  if (!ts.drawing || ts.left_canvas) return;
  const Eigen::Index n = ts.partial.points.rows();
  Eigen::RowVector2d q = clamp_canvas(p);
  if (!on_canvas(p) && ts.tool != Tool::lasso && n > 0) {
    q = border_crossing(ts.partial.points.row(n - 1), p);
    ts.left_canvas = true;
  }
  if (n > 0 && ts.partial.points.row(n - 1) == q) return;  // no zero-length steps
  ts.partial.points.conservativeResize(n + 1, 2);
  ts.partial.points.row(n) = q;
  ts.partial.times.push_back(t);
  // The session takes one pressure per point or none: a point without drops them all.
  if (ts.pressure && pressure >= 0) ts.partial.pressure.push_back(std::min(pressure, 1.0));
  else ts.pressure = false, ts.partial.pressure.clear();
}

bool tools_release(ToolState& ts, SessionMode m, UiCommand& out) {
  if (!ts.drawing) return false;
  ts.drawing = false;
  const Eigen::Index n = ts.partial.points.rows();
  UiCommand c;
  c.stroke = std::move(ts.partial);
  ts.partial = engine::Stroke();
  switch (ts.tool) {
    case Tool::pen:
    case Tool::gesture:
      if (n < 2) return false;
      c.kind = UiCommand::draw;
      break;
    case Tool::eraser:
      c.kind = UiCommand::erase, c.radius = ts.eraser_radius;
      break;
    case Tool::brush:
      c.kind = UiCommand::brush, c.radius = ts.brush_radius, c.erase_selection = ts.unmark;
      break;
    case Tool::lasso:
      if (n < 3) return false;
      c.kind = UiCommand::lasso;
      break;
  }
  if (!tool_allowed(ts.tool, m)) return false;
  out = std::move(c);
  return true;
}

void tools_cancel(ToolState& ts) {
  ts.drawing = false;
  ts.left_canvas = false;
  ts.pressure = false;
  ts.partial = engine::Stroke();
}

double ink_line_width(const Layout& l) { return std::max(2.0, 1.2 * l.scale); }

double ink_width_factor(double pressure) { return pressure < 0 ? 1.0 : 0.5 + std::min(pressure, 1.0); }

}  // namespace s2f::desktop
