// The frame's drawing, from the SessionView only.
// Sections: helpers | toolbar | canvas | 3D pane | status line | dialogs | help.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <utility>
#include <vector>

#include "ui/desktop/app.h"

namespace s2f::desktop {

namespace {

using engine::SessionMode;

// ---- helpers

ImU32 mode_colour(SessionMode m) {
  switch (m) {
    case SessionMode::initial: return IM_COL32(46, 160, 67, 255);
    case SessionMode::follow_up: return IM_COL32(40, 100, 220, 255);
    case SessionMode::refine: return IM_COL32(230, 130, 20, 255);
  }
  return IM_COL32(128, 128, 128, 255);
}

const char* mode_title(SessionMode m) {
  switch (m) {
    case SessionMode::initial: return "Initial sketching";
    case SessionMode::follow_up: return "Follow-up sketching";
    case SessionMode::refine: return "Refinement (gestures)";
  }
  return "?";
}

// Stroke colours by label: one per curve handle (geom's kCurveNames order), wrinkles dark grey.
ImU32 label_colour(int label) {
  static const ImU32 palette[13] = {
      IM_COL32(20, 20, 20, 255),    IM_COL32(150, 75, 0, 255),   IM_COL32(150, 75, 0, 255),
      IM_COL32(0, 110, 200, 255),   IM_COL32(0, 150, 190, 255),  IM_COL32(0, 110, 200, 255),
      IM_COL32(0, 150, 190, 255),   IM_COL32(200, 20, 60, 255),  IM_COL32(220, 90, 120, 255),
      IM_COL32(110, 60, 170, 255),  IM_COL32(110, 60, 170, 255), IM_COL32(0, 140, 60, 255),
      IM_COL32(200, 20, 60, 255)};
  if (label >= 0 && label < 13) return palette[label];
  if (label == engine::kLabelWrinkle) return IM_COL32(90, 90, 90, 255);
  return IM_COL32(0, 0, 0, 255);
}

ImVec2 to_window(const Layout& l, double cx, double cy) {
  const Eigen::RowVector2d p = layout_to_window(l, cx, cy);
  return ImVec2(float(p.x()), float(p.y()));
}

void polyline(ImDrawList* dl, const Layout& l, const Eigen::MatrixX2d& P, ImU32 col, float thick, bool closed = false) {
  if (P.rows() == 0) return;
  std::vector<ImVec2> pts(size_t(P.rows()));
  for (Eigen::Index i = 0; i < P.rows(); ++i) pts[size_t(i)] = to_window(l, P(i, 0), P(i, 1));
  if (pts.size() == 1) return dl->AddCircleFilled(pts[0], thick * 0.6f, col);
  dl->AddPolyline(pts.data(), int(pts.size()), col, closed ? ImDrawFlags_Closed : 0, thick);
}

// A stroke's ink: with pen pressure, each segment's width follows the mean
// pressure of its ends (ink_width_factor), with round joins; else one polyline.
void ink(ImDrawList* dl, const Layout& l, const engine::Stroke& s, ImU32 col, float thick) {
  const Eigen::Index n = s.points.rows();
  if (n < 2 || Eigen::Index(s.pressure.size()) != n) return polyline(dl, l, s.points, col, thick);
  ImVec2 a = to_window(l, s.points(0, 0), s.points(0, 1));
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const ImVec2 b = to_window(l, s.points(i + 1, 0), s.points(i + 1, 1));
    const float w = thick * float(ink_width_factor(0.5 * (s.pressure[size_t(i)] + s.pressure[size_t(i + 1)])));
    dl->AddLine(a, b, col, w);
    dl->AddCircleFilled(b, 0.5f * w, col);
    if (i == 0) dl->AddCircleFilled(a, 0.5f * w, col);
    a = b;
  }
}

// Toolbar items flow: after a SameLine, an item that no longer fits the
// window's width starts the next row instead of running off the edge.
void wrap_for(float width) {
  const float x = ImGui::GetCursorPosX();
  if (x > ImGui::GetStyle().WindowPadding.x + 1 && x + width > ImGui::GetWindowContentRegionMax().x) ImGui::NewLine();
}

// A "|" between groups, left out where the row wraps.
void separator() {
  ImGui::SameLine();
  const float x = ImGui::GetCursorPosX();
  if (x + ImGui::CalcTextSize("|").x > ImGui::GetWindowContentRegionMax().x) return ImGui::NewLine();
  ImGui::TextDisabled("|");
  ImGui::SameLine();
}

// A button whose rectangle the layout file reports as controls[name].
bool button(App& app, const char* label, const std::string& name, bool active = false, bool enabled = true,
            ImU32 active_col = IM_COL32(70, 90, 140, 255)) {
  wrap_for(ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x);
  if (!enabled) ImGui::BeginDisabled();
  if (active) ImGui::PushStyleColor(ImGuiCol_Button, active_col);
  const bool hit = ImGui::Button(label);
  if (active) ImGui::PopStyleColor();
  if (!enabled) ImGui::EndDisabled();
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  app.controls[name] = Rect{a.x, a.y, b.x - a.x, b.y - a.y};
  return hit && enabled;
}

// A checkbox that flows like the buttons.
bool checkbox(const char* label, bool* value) {
  wrap_for(ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label).x);
  return ImGui::Checkbox(label, value);
}

void begin_fixed(const char* name, const Rect& r, ImGuiWindowFlags extra = 0) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
  ImGui::Begin(name, nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoFocusOnAppearing | extra);
}

bool ready(const App& app) { return !app.view.loading && app.view.load_error.empty(); }
// The renderer holds the view's face (app_sync_mesh ran), not a live preview's.
bool engine_ready_view(const App& app) { return ready(app) && app.uploaded_version == app.view.version && !app.preview_shown; }

// ---- toolbar

void draw_toolbar(App& app) {
  begin_fixed("toolbar", app.layout.toolbar);
  const SessionMode m = app.mode;
  const bool ok = ready(app);
  if (!app.opt.kiosk) {
    if (button(app, "New", "new", false, ok)) app_action(app, Action::new_session);
    ImGui::SameLine();
    if (button(app, "Open", "open", false, ok)) app_action(app, Action::open);
    ImGui::SameLine();
    if (button(app, "Save", "save", false, ok)) app_action(app, Action::save);
    ImGui::SameLine();
    if (button(app, "Save as", "save_as", false, ok)) app_action(app, Action::save_as);
    ImGui::SameLine();
    if (button(app, "Export", "export", false, ok)) app_action(app, Action::export_mesh);
    ImGui::SameLine();
    if (button(app, "Screenshot", "screenshot")) app_action(app, Action::screenshot);
    ImGui::SameLine();
    if (button(app, "Trace picture", "reference_open")) app_action(app, Action::reference_open);
    separator();
  } else if (!app.opt.export_dir.empty()) {
    if (button(app, "Save my face", "export", false, ok)) app_action(app, Action::export_mesh);
    ImGui::SameLine();
  }
  const struct { SessionMode mode; const char* label; const char* name; Action a; } modes[] = {
      {SessionMode::initial, "1 Initial", "mode_initial", Action::mode_initial},
      {SessionMode::follow_up, "2 Follow-up", "mode_follow_up", Action::mode_follow_up},
      {SessionMode::refine, "3 Refine", "mode_refine", Action::mode_refine}};
  for (const auto& x : modes) {
    if (button(app, x.label, x.name, m == x.mode, ok, mode_colour(x.mode))) app_action(app, x.a);
    ImGui::SameLine();
  }
  separator();
  if (button(app, "Undo", "undo", false, ok && app.view.can_undo)) app_action(app, Action::undo);
  ImGui::SameLine();
  if (button(app, "Redo", "redo", false, ok && app.view.can_redo)) app_action(app, Action::redo);
  ImGui::SameLine();
  if (button(app, "Clear", "clear", false, ok && m != SessionMode::refine)) app_action(app, Action::clear);
  ImGui::SameLine();
  if (button(app, "From template", "template", false, ok)) app_action(app, Action::from_template);
  ImGui::SameLine();
  if (button(app, "Help (F1)", "help_button", app.help)) app_action(app, Action::help);

  // Row 2: tools of the mode, their settings, the 3D view.
  const struct { Tool t; const char* label; const char* name; } tools[] = {
      {Tool::pen, "Pen (P)", "tool_pen"},          {Tool::eraser, "Eraser (E)", "tool_eraser"},
      {Tool::gesture, "Gesture pen (G)", "tool_gesture"}, {Tool::brush, "Handle brush (B)", "tool_brush"},
      {Tool::lasso, "Lasso (L)", "tool_lasso"}};
  for (const auto& x : tools) {
    if (!tool_allowed(x.t, m)) continue;
    if (button(app, x.label, x.name, app.tools.tool == x.t, ok)) tools_select(app.tools, x.t, m);
    ImGui::SameLine();
  }
  const bool radius_tool = app.tools.tool == Tool::eraser || app.tools.tool == Tool::brush;
  if (radius_tool) {
    if (button(app, "-##r", "radius_down")) app_action(app, Action::radius_down);
    ImGui::SameLine();
    char radius[32];
    std::snprintf(radius, sizeof radius, "radius %.1f px",
                  app.tools.tool == Tool::brush ? app.tools.brush_radius : app.tools.eraser_radius);
    wrap_for(ImGui::CalcTextSize(radius).x);
    ImGui::TextUnformatted(radius);
    ImGui::SameLine();
    if (button(app, "+##r", "radius_up")) app_action(app, Action::radius_up);
    ImGui::SameLine();
  }
  if (m == SessionMode::refine) {
    separator();
    if (button(app, "-##s", "strength_down")) app_action(app, Action::strength_down);
    ImGui::SameLine();
    wrap_for(ImGui::CalcTextSize("strength 3").x);
    ImGui::Text("strength %d", app.tools.strength);
    ImGui::SameLine();
    if (button(app, "+##s", "strength_up")) app_action(app, Action::strength_up);
    ImGui::SameLine();
    const bool marked = !app.view.state.refine_handles.empty();
    if (button(app, "Bulge (U)", "bulge", false, ok && marked)) app_action(app, Action::bulge);
    ImGui::SameLine();
    if (button(app, "Depress (D)", "depress", false, ok && marked)) app_action(app, Action::depress);
    ImGui::SameLine();
  }
  separator();
  if (button(app, "Front (F)", "front", app.view.state.yaw == 0, ok)) app_action(app, Action::front_view);
  ImGui::SameLine();
  if (button(app, "Side (S)", "side", app.view.state.yaw == 90, ok)) app_action(app, Action::side_view);
  ImGui::SameLine();
  if (button(app, "Reset view (R)", "reset_view")) app_action(app, Action::reset_view);
  ImGui::SameLine();
  checkbox("Wireframe", &app.draw.wireframe);
  ImGui::SameLine();
  if (checkbox("Colour map", &app.draw.colour_map)) app.draw_dirty = true;
  ImGui::SameLine();
  checkbox("Handles", &app.draw.handles);
  ImGui::SameLine();
  if (m == SessionMode::initial) {
    checkbox("Guide", &app.guide);
    ImGui::SameLine();
  }
  if (button(app, app.panes == Panes::both ? "Layout: both (Tab)" : app.panes == Panes::canvas ? "Layout: canvas (Tab)" : "Layout: 3D (Tab)",
             "panes"))
    app_action(app, Action::panes_cycle);
  if (app.reference.width > 0) {
    separator();
    if (checkbox("Picture (V)", &app.reference.shown)) app_reference_changed(app);
    ImGui::SameLine();
    const float w = 90 * ImGui::GetIO().FontGlobalScale;
    wrap_for(w);
    ImGui::SetNextItemWidth(w);
    ImGui::SliderFloat("##opacity", &app.reference.opacity, 0.1f, 1.f, "%.1f");
    if (ImGui::IsItemDeactivatedAfterEdit()) app_reference_changed(app);
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    app.controls["reference_opacity"] = Rect{a.x, a.y, b.x - a.x, b.y - a.y};
  }
  // The rows' height, for the next frame's layout (a narrow window wraps them).
  app.toolbar_h = ImGui::GetCursorPosY() - ImGui::GetStyle().ItemSpacing.y + ImGui::GetStyle().WindowPadding.y;
  ImGui::End();
}

// ---- canvas

void draw_canvas(App& app) {
  const Layout& l = app.layout;
  if (l.canvas.w <= 0) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const Rect& a = l.canvas_area;
  const Rect& c = l.canvas;
  // Opaque fills without blending, and no pixel filled twice: the paper and
  // the four margins around it.
  auto opaque = app.renderer ? app.renderer->opaque_callback() : nullptr;
  if (opaque) dl->AddCallback(opaque, nullptr);
  const ImU32 margin = IM_COL32(58, 60, 66, 255);
  dl->AddRectFilled(ImVec2(a.x, a.y), ImVec2(a.x + a.w, c.y), margin);
  dl->AddRectFilled(ImVec2(a.x, c.y + c.h), ImVec2(a.x + a.w, a.y + a.h), margin);
  dl->AddRectFilled(ImVec2(a.x, c.y), ImVec2(c.x, c.y + c.h), margin);
  dl->AddRectFilled(ImVec2(c.x + c.w, c.y), ImVec2(a.x + a.w, c.y + c.h), margin);
  const engine::SessionState& st = app.view.state;
  // Refinement edits the face as the current view shows it (front, or the
  // side for silhouette editing): that view of the face, pale on the paper,
  // under the strokes and handles. It replaces the paper fill.
  const uintptr_t face = st.mode == SessionMode::refine && st.V.rows() > 0 && app.renderer && engine_ready_view(app)
                             ? app.renderer->draw_canvas_view(int(c.w), int(c.h), st.yaw)
                             : 0;
  if (face) dl->AddImage(ImTextureID(face), ImVec2(c.x, c.y), ImVec2(c.x + c.w, c.y + c.h), ImVec2(0, 1), ImVec2(1, 0));
  else dl->AddRectFilled(ImVec2(c.x, c.y), ImVec2(c.x + c.w, c.y + c.h), IM_COL32(252, 252, 248, 255));
  app.canvas_face_shown = face != 0;
  if (opaque) dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
  dl->PushClipRect(ImVec2(c.x, c.y), ImVec2(c.x + c.w, c.y + c.h), true);
  const App::Reference& ref = app.reference;
  if (ref.width > 0 && ref.shown && ref.texture && !(st.mode == SessionMode::refine && st.yaw != 0)) {
    const double hw = 0.5 * ref.width * ref.scale, hh = 0.5 * ref.height * ref.scale;
    dl->AddImage(ImTextureID(ref.texture), to_window(l, ref.cx - hw, ref.cy - hh), to_window(l, ref.cx + hw, ref.cy + hh),
                 ImVec2(0, 0), ImVec2(1, 1), IM_COL32(255, 255, 255, int(255 * std::clamp(ref.opacity, 0.f, 1.f))));
  }
  const float thick = float(ink_line_width(l));
  app.controls.erase("guide");
  if (app.guide && st.mode == SessionMode::initial && app.worker && ready(app)) {
    const engine::FaceInfer& fi = app.worker->engine.infer;
    Eigen::RowVector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const auto& h : fi.handles.curves) {
      const Eigen::MatrixX2d P = project_to_canvas(fi.model.V_template, h.vertices, 0);
      polyline(dl, l, P, IM_COL32(110, 140, 200, 90), 1.f, h.closed);
      if (P.rows()) lo = lo.cwiseMin(P.colwise().minCoeff()), hi = hi.cwiseMax(P.colwise().maxCoeff());
    }
    const ImVec2 a = to_window(l, lo.x(), lo.y()), b = to_window(l, hi.x(), hi.y());
    if (hi.x() >= lo.x()) app.controls["guide"] = Rect{a.x, a.y, b.x - a.x, b.y - a.y};  // where it lies (tests, layout file)
  }
  const bool segments = !st.curves.empty() && st.mode != SessionMode::initial;
  // The sketch was drawn in the front view: in refinement's other views it
  // would lie across the face the canvas shows, so only the face and its
  // handles are drawn there.
  const bool sketch = st.mode != SessionMode::refine || st.yaw == 0;
  if (sketch && !segments) {
    for (const engine::Stroke& s : st.strokes) ink(dl, l, s, label_colour(s.label), thick);
  } else if (sketch) {
    for (size_t i = 0; i < st.curves.size(); ++i) {
      const engine::FollowUpCurve& fc = st.curves[i];
      polyline(dl, l, fc.erased_from, IM_COL32(200, 200, 200, 255), thick * 0.6f);
      // Kept runs in the label's colour; gaps left open.
      Eigen::Index start = -1;
      for (Eigen::Index k = 0; k <= fc.points.rows(); ++k) {
        const bool kept = k < fc.points.rows() && !fc.erased[size_t(k)];
        if (kept && start < 0) start = k;
        if (!kept && start >= 0) {
          polyline(dl, l, fc.points.middleRows(start, k - start), label_colour(int(i)), thick);
          start = -1;
        }
      }
    }
    for (const engine::Stroke& s : st.wrinkles) ink(dl, l, s, label_colour(engine::kLabelWrinkle), thick);
    // A gap's ends as circles of the snap radius: a stroke from one to the other redraws the curve.
    const float r = float(app.view.snap_gap_px * l.scale);
    for (const engine::SessionGap& g : app.view.gaps)
      for (int k = 0; k < 2; ++k) {
        if (!(k == 0 ? g.has_a : g.has_b)) continue;
        const Eigen::Vector2d& p = k == 0 ? g.a : g.b;
        dl->AddCircle(to_window(l, p.x(), p.y()), r, label_colour(g.curve), 24, 1.5f);
      }
  }
  if (st.mode == SessionMode::refine && st.V.rows() > 0 && app.worker) {
    // Refinement reads strokes in the current view: its curve handles as the face now has them.
    for (const auto& h : app.worker->engine.infer.handles.curves)
      polyline(dl, l, project_to_canvas(st.V, h.vertices, st.yaw), IM_COL32(120, 150, 230, 160), 1.5f, h.closed);
    const Eigen::MatrixX2d R = project_to_canvas(st.V, st.refine_region, st.yaw);
    for (Eigen::Index k = 0; k < R.rows(); k += 3) dl->AddCircleFilled(to_window(l, R(k, 0), R(k, 1)), 1.2f, IM_COL32(90, 180, 230, 120));
    const Eigen::MatrixX2d H = project_to_canvas(st.V, st.refine_handles, st.yaw);
    for (Eigen::Index k = 0; k < H.rows(); ++k) dl->AddCircleFilled(to_window(l, H(k, 0), H(k, 1)), 3.f, IM_COL32(230, 30, 20, 255));
  }
  // The stroke being drawn and the tool under the pointer.
  const ToolState& ts = app.tools;
  const ImU32 tool_col = ts.tool == Tool::eraser  ? IM_COL32(200, 60, 60, 140)
                         : ts.tool == Tool::brush ? IM_COL32(230, 30, 20, 120)
                         : ts.tool == Tool::lasso ? IM_COL32(40, 140, 220, 255)
                         : ts.tool == Tool::gesture ? IM_COL32(150, 40, 190, 255)
                                                    : IM_COL32(0, 0, 0, 255);
  if (ts.drawing) {
    const bool wide = ts.tool == Tool::eraser || ts.tool == Tool::brush;
    const double r = ts.tool == Tool::brush ? ts.brush_radius : ts.eraser_radius;
    if (ts.tool == Tool::pen || ts.tool == Tool::gesture) ink(dl, l, ts.partial, tool_col, thick);
    else polyline(dl, l, ts.partial.points, tool_col, wide ? float(2 * r * l.scale) : thick, ts.tool == Tool::lasso);
  }
  if ((ts.tool == Tool::eraser || ts.tool == Tool::brush) && c.contains(app.mouse_x, app.mouse_y)) {
    const double r = ts.tool == Tool::brush ? ts.brush_radius : ts.eraser_radius;
    dl->AddCircle(ImVec2(float(app.mouse_x), float(app.mouse_y)), float(r * l.scale), IM_COL32(200, 40, 40, 255), 48, 1.5f);
  }
  dl->PopClipRect();
  // The mode, large, above the canvas; the gesture just recognised, briefly.
  dl->AddText(nullptr, ImGui::GetFontSize() * 1.3f, ImVec2(c.x, std::max(a.y + 2, c.y - ImGui::GetFontSize() * 1.3f - 5)),
              mode_colour(st.mode), mode_title(st.mode));
  if (app.now < app.gesture_until && !app.view.gesture.empty()) {
    const std::string g = gesture_title(app.view.gesture);
    const float fs = ImGui::GetFontSize() * 2.f;
    const ImVec2 sz = ImGui::GetFont()->CalcTextSizeA(fs, 1e9f, 0, g.c_str());
    const ImVec2 p(c.x + (c.w - sz.x) / 2, c.y + 12);
    dl->AddRectFilled(ImVec2(p.x - 10, p.y - 6), ImVec2(p.x + sz.x + 10, p.y + sz.y + 6), IM_COL32(230, 130, 20, 235), 6);
    dl->AddText(nullptr, fs, p, IM_COL32(255, 255, 255, 255), g.c_str());
    app.controls["gesture_banner"] = Rect{p.x - 10, p.y - 6, sz.x + 20, sz.y + 12};
  } else {
    app.controls.erase("gesture_banner");
  }
  if (app.opt.kiosk && st.strokes.empty() && st.mode == SessionMode::initial) {
    const char* hint = "Draw a face over the faint guide, mouse or pen:\nthe outline first, then brows, eyes, nose and mouth.\n"
                       "2: redraw a part   3: gestures to bulge and shape";
    const float fs = ImGui::GetFontSize() * 1.1f;
    const ImVec2 sz = ImGui::GetFont()->CalcTextSizeA(fs, 1e9f, 0, hint);
    const ImVec2 p(c.x + (c.w - sz.x) / 2, c.y + c.h - sz.y - 10);  // below the guide's chin
    dl->AddText(nullptr, fs, p, IM_COL32(120, 120, 130, 255), hint);
    app.controls["hint"] = Rect{p.x, p.y, sz.x, sz.y};
  } else {
    app.controls.erase("hint");
  }
}

// ---- 3D pane

void draw_view3d(App& app) {
  const Rect& r = app.layout.view3d;
  if (r.w <= 0) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const bool image = app.renderer && !app.view.loading && app.view.load_error.empty();
  if (!image)  // the renderer's image covers the pane otherwise (software GL: every filled pixel counts)
    dl->AddRectFilled(ImVec2(r.x, r.y), ImVec2(r.x + r.w, r.y + r.h), IM_COL32(41, 43, 51, 255));
  const ImVec2 text(r.x + 14, r.y + 12);
  if (app.view.loading) {
    dl->AddText(text, IM_COL32(220, 220, 220, 255), "Loading the face model and the networks ...");
    return;
  }
  if (!app.view.load_error.empty()) return;  // the error window says why
  if (app.renderer) {
    const uintptr_t tex = app.renderer->draw(int(r.w), int(r.h), app.camera, app.draw);
    auto opaque = tex ? app.renderer->opaque_callback() : nullptr;
    if (opaque) dl->AddCallback(opaque, nullptr);
    if (tex) dl->AddImage(ImTextureID(tex), ImVec2(r.x, r.y), ImVec2(r.x + r.w, r.y + r.h), ImVec2(0, 1), ImVec2(1, 0));
    if (opaque) dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
    else dl->AddRectFilled(ImVec2(r.x, r.y), ImVec2(r.x + r.w, r.y + r.h), IM_COL32(41, 43, 51, 255));
  }
  dl->AddText(ImVec2(r.x + 10, r.y + r.h - 22), IM_COL32(170, 170, 180, 255),
              "drag: orbit   right drag: pan   wheel: zoom   R: reset   W: wireframe   M: colour map");
  if (app.draw.colour_map) {
    const float x = r.x + r.w - 290, y = r.y + 12;
    const ImU32 c0 = IM_COL32(204, 204, 212, 255), c1 = IM_COL32(255, 184, 51, 255), c2 = IM_COL32(217, 26, 26, 255);
    dl->AddRectFilledMultiColor(ImVec2(x, y), ImVec2(x + 90, y + 14), c0, c1, c1, c0);
    dl->AddRectFilledMultiColor(ImVec2(x + 90, y), ImVec2(x + 180, y + 14), c1, c2, c2, c1);
    dl->AddText(ImVec2(x, y + 16), IM_COL32(220, 220, 220, 255), app.cmap_from_template ? "moved from the template (K)" : "moved by the last operation (K)");
  }
}

// ---- status line

void draw_status(App& app) {
  begin_fixed("status", app.layout.status);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const Rect& s = app.layout.status;
  // The mode chip: a block of the mode's colour the window tests look for.
  const float chip_w = std::max((app.opt.kiosk ? 300.f : 190.f) * app.opt.ui_scale,
                                ImGui::CalcTextSize(mode_title(app.view.state.mode)).x + 16);
  const Rect chip{s.x + 4, s.y + 3, chip_w, s.h - 6};
  dl->AddRectFilled(ImVec2(chip.x, chip.y), ImVec2(chip.x + chip.w, chip.y + chip.h), mode_colour(app.view.state.mode), 3);
  dl->AddText(ImVec2(chip.x + 8, chip.y + (chip.h - ImGui::GetFontSize()) / 2), IM_COL32(255, 255, 255, 255),
              mode_title(app.view.state.mode));
  app.controls["mode_chip"] = chip;
  ImGui::SetCursorScreenPos(ImVec2(chip.x + chip.w + 10, s.y + (s.h - ImGui::GetFontSize()) / 2));
  const ToolState& ts = app.tools;
  std::string line = std::string("tool: ") + tool_name(ts.tool);
  if (ts.tool == Tool::eraser || ts.tool == Tool::brush) {
    char b[32];
    std::snprintf(b, sizeof b, " %.1f px", ts.tool == Tool::brush ? ts.brush_radius : ts.eraser_radius);
    line += b;
  }
  if (app.view.state.mode == SessionMode::refine) line += "  strength " + std::to_string(ts.strength);
  line += "   " + std::to_string(app.view.ops) + (app.view.ops == 1 ? " operation" : " operations") +
          (app.view.dirty ? " (unsaved)" : "");
  if (!app.view.session_path.empty() && !app.opt.kiosk) line += "   " + app.view.session_path;
  ImGui::TextUnformatted(line.c_str());
  ImGui::SameLine();
  if (app.view.loading) {
    ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "  loading the face engine ...");
    ImGui::SameLine();
  } else if (app.worker && !worker_idle(*app.worker)) {
    ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "  working ...");
    ImGui::SameLine();
  }
  const bool local = app.now < app.local_until && !app.local_message.empty();
  const std::string& msg = local ? app.local_message : app.view.message;
  const bool err = local ? app.local_is_error : app.view.message_is_error;
  if (!msg.empty() && (local || app.now < app.message_until)) {
    // Cut to the line's room with "...", the whole of it under the mouse.
    const std::string full = "  " + user_message(msg);
    std::string shown = full;
    const float room = s.x + s.w - ImGui::GetCursorScreenPos().x - 8;
    if (ImGui::CalcTextSize(full.c_str()).x > room) {
      while (shown.size() > 3 && ImGui::CalcTextSize((shown + "...").c_str()).x > room) shown.pop_back();
      shown += "...";
    }
    ImGui::TextColored(err ? ImVec4(1, 0.45f, 0.4f, 1) : ImVec4(0.75f, 0.9f, 0.75f, 1), "%s", shown.c_str());
    if (shown != full && ImGui::IsItemHovered()) ImGui::SetTooltip("%s\n(click or F3: all messages)", full.c_str() + 2);
    if (ImGui::IsItemClicked()) app_action(app, Action::messages);
    ImGui::SameLine();
  }
  if (app.frame_readout && !app.frame_ms.empty()) {
    std::vector<float> f(app.frame_ms.end() - std::min<size_t>(app.frame_ms.size(), 120), app.frame_ms.end());
    std::sort(f.begin(), f.end());
    char b[96];
    std::snprintf(b, sizeof b, "frame %.1f ms (median %.1f, max %.1f of %zu)", app.frame_ms.back(), f[f.size() / 2],
                  f.back(), f.size());
    const float w = ImGui::CalcTextSize(b).x;
    ImGui::SetCursorScreenPos(ImVec2(s.x + s.w - w - 12, s.y + (s.h - ImGui::GetFontSize()) / 2));
    ImGui::TextUnformatted(b);
  }
  ImGui::End();
}

// ---- dialogs

void path_dialog(App& app, const char* title, const char* prompt) {
  ImGui::TextUnformatted(prompt);
  if (app.dialog_focus) ImGui::SetKeyboardFocusHere();
  app.dialog_focus = false;
  ImGui::SetNextItemWidth(520);
  const bool enter = ImGui::InputText("##path", &app.dialog_path,
                                      ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
  const bool ok = button(app, "OK", "dialog_ok") || enter;
  ImGui::SameLine();
  const bool cancel = button(app, "Cancel", "dialog_cancel");
  if (cancel) app.dialog = Dialog::none;
  if (!ok || app.dialog_path.empty()) return;
  UiCommand c;
  c.path = app.dialog_path;
  switch (app.dialog) {
    case Dialog::open: c.kind = UiCommand::open; app_post(app, c); break;
    case Dialog::save: c.kind = UiCommand::save, c.picture_state = app_reference_state(app); app_post(app, c); break;
    case Dialog::export_mesh: c.kind = UiCommand::export_mesh; app_post(app, c); break;
    case Dialog::screenshot: app.screenshot_path = c.path, app.screenshot_wait = 2; break;
    case Dialog::reference: app_load_reference(app, c.path); break;
    default: break;
  }
  app.dialog = Dialog::none;
}

void draw_dialogs(App& app) {
  if (app.dialog == Dialog::none) {
    // Closed outside the popup (Escape): close ImGui's popup too, or a modal would keep blocking input.
    if (!app.popup_open.empty() && ImGui::BeginPopupModal(app.popup_open.c_str())) {
      ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }
    app.popup_open.clear();
    return;
  }
  const char* title = "Dialog";
  switch (app.dialog) {
    case Dialog::open: title = "Open session"; break;
    case Dialog::save: title = "Save session"; break;
    case Dialog::export_mesh: title = "Export face"; break;
    case Dialog::screenshot: title = "Save screenshot"; break;
    case Dialog::reference: title = "Picture to trace"; break;
    case Dialog::confirm_close: title = "Unsaved work"; break;
    case Dialog::confirm_new: title = "Unsaved work##new"; break;
    case Dialog::recover: title = "Recover"; break;
    case Dialog::none: break;
  }
  if (!app.dialog_opened) {
    ImGui::OpenPopup(title);
    app.dialog_opened = true;
    app.popup_open = title;
  }
  ImGui::SetNextWindowPos(ImVec2(app.width * 0.5f, app.height * 0.4f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove)) {
    app.dialog = Dialog::none;
    app.popup_open.clear();
    return;
  }
  const Dialog d = app.dialog;
  switch (d) {
    case Dialog::open: path_dialog(app, title, "Session file to open (.json):"); break;
    case Dialog::save: path_dialog(app, title, "Save the session as (.json):"); break;
    case Dialog::export_mesh: path_dialog(app, title, "Export the face as (.obj, .ply, .glb or .gltf):"); break;
    case Dialog::screenshot: path_dialog(app, title, "Save a screenshot as (.png):"); break;
    case Dialog::reference:
      path_dialog(app, title, "A photo or drawing to trace under the strokes (.png, .jpg; the face is not read from it):");
      break;
    case Dialog::confirm_close:
      ImGui::TextUnformatted("The session has unsaved work. Close anyway?");
      if (button(app, "Save first", "dialog_save")) {
        app.dialog = Dialog::save;
        app.dialog_path = app.view.session_path.empty() ? "session.json" : app.view.session_path;
      }
      ImGui::SameLine();
      if (button(app, "Close without saving", "dialog_discard")) {
        app_discard_autosave(app);
        app.should_close = true, app.dialog = Dialog::none;
      }
      ImGui::SameLine();
      if (button(app, "Cancel", "dialog_cancel")) app.dialog = Dialog::none;
      break;
    case Dialog::confirm_new: {
      const Action a = app.confirm_action;
      ImGui::TextUnformatted(a == Action::open            ? "The session has unsaved work. Open another one anyway?"
                             : a == Action::from_template ? "The session has unsaved work. Start from the template anyway?"
                                                          : "The session has unsaved work. Start a new one anyway?");
      if (button(app, "Save first", "dialog_save")) {
        app.dialog = Dialog::save;
        app.dialog_path = app.view.session_path.empty() ? "session.json" : app.view.session_path;
      }
      ImGui::SameLine();
      if (button(app, a == Action::open ? "Discard and open..." : "Discard and start", "dialog_discard")) {
        app.dialog = Dialog::none;
        app_action_discarding(app, a == Action::none ? Action::new_session : a);  // open: its path dialog follows
      }
      ImGui::SameLine();
      if (button(app, "Cancel", "dialog_cancel")) app.dialog = Dialog::none;
      break;
    }
    case Dialog::recover:
      ImGui::TextUnformatted("The last session was not closed. Recover it from the autosave?");
      ImGui::TextDisabled("%s", app.opt.recover_path.c_str());
      if (app.view.loading) ImGui::TextDisabled("(the face engine is still loading; the session opens once it is ready)");
      if (button(app, "Recover (Enter)", "dialog_recover")) app_recover(app, true);
      ImGui::SameLine();
      if (button(app, "Start blank (N)", "dialog_discard")) app_recover(app, false);
      break;
    case Dialog::none: break;
  }
  if (app.dialog != d) {
    ImGui::CloseCurrentPopup();
    app.popup_open.clear();
    if (app.dialog != Dialog::none) app.dialog_opened = false, app.dialog_focus = true;
  }
  ImGui::EndPopup();
}

// ---- help and the engine's load error

// A panel over both panes (help, messages), `max_w` wide at most, as tall as
// its content up to the panes' height; controls[name] is its rectangle.
// Returns its width. Call end_panel after.
float begin_panel(App& app, const char* title, bool* open, const char* name, float max_w) {
  const Layout& l = app.layout;
  const Rect& first = l.canvas_area.w > 0 ? l.canvas_area : l.view3d;
  const float x1 = l.view3d.w > 0 ? l.view3d.x + l.view3d.w : first.x + first.w;
  const float w = std::min(x1 - first.x - 40, max_w);
  ImGui::SetNextWindowPos(ImVec2(first.x + 20, first.y + 20), ImGuiCond_Always);
  // As tall as the content was last frame, rounded up (ImGui's own fit rounds
  // down, and a fraction of a pixel short brings a scrollbar), up to the panes.
  const float max_h = std::max(first.h - 40, 100.f), h = app.panel_h.count(name) ? app.panel_h[name] : max_h;
  ImGui::SetNextWindowSize(ImVec2(w, std::min(max_h, h)), ImGuiCond_Always);
  ImGui::Begin(title, open, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings |
                                ImGuiWindowFlags_NoCollapse);
  const ImVec2 p = ImGui::GetWindowPos(), s = ImGui::GetWindowSize();
  app.controls[name] = Rect{p.x, p.y, s.x, s.y};
  return w;
}

void end_panel(App& app, const char* name) {
  const ImGuiStyle& st = ImGui::GetStyle();
  app.panel_h[name] = std::ceil(ImGui::GetCursorPosY() - st.ItemSpacing.y + st.WindowPadding.y) + 1;
  ImGui::End();
}

// The help covers both panes; with room for two pairs of columns the
// shortcuts run in two halves side by side, so a 900 px tall window holds it
// all without scrolling.
void draw_help(App& app) {
  if (!app.help) {
    app.controls.erase("help");
    app.help_overflow = 0;
    return;
  }
  const float fs = ImGui::GetIO().FontGlobalScale;
  const float w = begin_panel(app, "Keyboard shortcuts (F1, ? or Escape to close)", &app.help, "help", 1180.f * fs);
  // Rows a little tighter than ImGui's default, so the kiosk's larger text fits too.
  ImGui::PushStyleVar(ImGuiStyleVar_CellPadding, ImVec2(ImGui::GetStyle().CellPadding.x, 1.f));
  std::vector<const Shortcut*> keys;
  for (const Shortcut& k : shortcuts())
    if (!app.opt.kiosk || k.kiosk) keys.push_back(&k);
  static const char* const gestures[][2] = {
      {"line", "moves the marked handles from its start to its end; with none marked, pulls the silhouette to it"},
      {"closed loop", "the region of interest: outside it nothing moves"},
      {"<", "undo"},
      {">", "redo"},
      {"1-3 loops above", "bulges the marked handles (more loops, stronger)"},
      {"1-3 loops below", "depresses the marked handles (more loops, stronger)"},
  };
  float keys_w = 0;
  for (const Shortcut* k : keys) keys_w = std::max(keys_w, ImGui::CalcTextSize(k->keys).x);
  for (const auto& g : gestures) keys_w = std::max(keys_w, ImGui::CalcTextSize(g[0]).x);
  const int pairs = w >= 700.f * fs ? 2 : 1;
  // A table of `pairs` (keys, what) column pairs: the keys as wide as the widest, the descriptions wrapped.
  const auto begin_table = [&](const char* id) {
    if (!ImGui::BeginTable(id, 2 * pairs, ImGuiTableFlags_RowBg)) return false;
    for (int c = 0; c < pairs; ++c) {
      ImGui::TableSetupColumn("keys", ImGuiTableColumnFlags_WidthFixed, keys_w + 8);
      ImGui::TableSetupColumn("what", ImGuiTableColumnFlags_WidthStretch);
    }
    return true;
  };
  const auto cell = [](const char* a, const char* b) {
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(a);
    ImGui::TableNextColumn();
    ImGui::TextWrapped("%s", b);
  };
  // n entries, entry(i) giving (keys, what): the first half down the left pair, the rest down the right.
  const auto table = [&](const char* id, size_t n, const auto& entry) {
    if (!begin_table(id)) return;
    const size_t rows = (n + pairs - 1) / pairs;
    for (size_t r = 0; r < rows; ++r) {
      ImGui::TableNextRow();
      for (int c = 0; c < pairs; ++c) {
        const size_t i = r + c * rows;
        const auto [a, b] = i < n ? entry(i) : std::pair<const char*, const char*>("", "");
        cell(a, b);
      }
    }
    ImGui::EndTable();
  };
  table("keys", keys.size(), [&](size_t i) { return std::make_pair(keys[i]->keys, keys[i]->what); });
  ImGui::Separator();
  ImGui::TextWrapped("Canvas: draw with the left button. Initial mode: each stroke makes a new face (a mouth drawn as "
                     "one line is closed; draw both lips for an open one). Follow-up mode: "
                     "erase a curve and redraw it from one circle to the other; the face deforms to the drawing. "
                     "Refine mode: the gestures below (G), the handle brush and the lasso.");
  ImGui::Separator();
  ImGui::TextUnformatted("Refinement gestures (one stroke each, in the current view)");
  table("gestures", std::size(gestures), [&](size_t i) { return std::make_pair(gestures[i][0], gestures[i][1]); });
  ImGui::PopStyleVar();
  app.help_overflow = ImGui::GetScrollMaxY();
  end_panel(app, "help");
}

// The message log, newest first, over the panes like the help.
void draw_messages(App& app) {
  if (!app.messages) {
    app.controls.erase("messages");
    return;
  }
  begin_panel(app, "Messages (F3 or Escape to close)", &app.messages, "messages", 900.f * ImGui::GetIO().FontGlobalScale);
  if (app.message_log.empty()) ImGui::TextUnformatted("No messages yet.");
  for (auto m = app.message_log.rbegin(); m != app.message_log.rend(); ++m) {
    const int ago = int(std::max(0.0, app.now - m->at));
    char when[32];
    if (ago < 60) std::snprintf(when, sizeof when, "%3d s ago", ago);
    else std::snprintf(when, sizeof when, "%3d min ago", ago / 60);
    ImGui::TextDisabled("%s", when);
    ImGui::SameLine(ImGui::CalcTextSize("000 min ago").x + 16);
    if (m->error) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.45f, 0.4f, 1));
    ImGui::TextWrapped("%s", m->text.c_str());
    if (m->error) ImGui::PopStyleColor();
  }
  end_panel(app, "messages");
}

void draw_load_error(App& app) {
  if (app.view.load_error.empty()) return;
  const Rect& r = app.layout.view3d.w > 0 ? app.layout.view3d : app.layout.canvas_area;
  ImGui::SetNextWindowPos(ImVec2(r.x + 20, r.y + 20), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(r.w - 40, 0), ImGuiCond_Always);
  ImGui::Begin("The face engine did not load", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                           ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoCollapse);
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.55f, 0.5f, 1));
  ImGui::TextWrapped("%s", app.view.load_error.c_str());
  ImGui::PopStyleColor();
  ImGui::TextWrapped("Build the model folder with scripts/model.sh and point SKETCH2FACE_MODEL (or --model DIR) at it; "
                     "the networks are read from the checkout's weights/ folder.");
  const ImVec2 p = ImGui::GetWindowPos(), s = ImGui::GetWindowSize();
  app.controls["load_error"] = Rect{p.x, p.y, s.x, s.y};
  ImGui::End();
}

}  // namespace

void app_draw_ui(App& app) {
  if (app.view.message_serial != app.seen_message) {
    for (const SessionView::Message& m : app.view.recent_messages)
      if (m.serial > app.seen_message) app_log_message(app, m.text, m.error);
    app.seen_message = app.view.message_serial, app.message_until = app.now + 5;
  }
  if (app.view.gesture_serial != app.seen_gesture) app.seen_gesture = app.view.gesture_serial, app.gesture_until = app.now + 2.5;
  draw_canvas(app);
  draw_view3d(app);
  draw_toolbar(app);
  draw_status(app);
  draw_help(app);
  draw_messages(app);
  draw_load_error(app);
  draw_dialogs(app);
}

}  // namespace s2f::desktop
