// The frame's logic: events to ImGui and tools, actions to commands, the
// live preview and what the renderer holds. Drawing is app_draw.cpp.
//
// Sections: helpers | actions | events | live preview and mesh sync | frame.
#include "ui/desktop/app.h"

#include <Eigen/Geometry>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "engine/text_file.h"

namespace s2f::desktop {

namespace {

using engine::SessionMode;

// ---- helpers

bool engine_ready(const App& app) { return !app.view.loading && app.view.load_error.empty(); }

Eigen::MatrixXd vertex_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a);  // area-weighted
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n;
  }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double l = N.row(i).norm();
    if (l > 0) N.row(i) /= l;
  }
  return N;
}

void set_mode(App& app, SessionMode m) {
  if (app.view.state.mode == m && app.mode == m) return app_say(app, std::string("already in ") + engine::session_mode_name(m) + " mode");
  UiCommand c;
  c.kind = UiCommand::set_mode, c.mode = m;
  app_post(app, c);
  app.mode = m;
  tools_cancel(app.tools);
  app.tools.tool = tool_default(m);
}

void open_dialog(App& app, Dialog d, const std::string& path) {
  tools_cancel(app.tools);
  app.dialog = d;
  app.dialog_opened = false;
  app.dialog_focus = true;
  app.dialog_path = path;
}

void kiosk_export(App& app) {
  if (app.opt.export_dir.empty()) return app_say(app, "exporting is off in this kiosk", true);
  UiCommand c;
  c.kind = UiCommand::export_mesh;
  char name[64];
  std::snprintf(name, sizeof name, "/face-%03d.glb", ++app.exports);
  c.path = app.opt.export_dir + name;
  app_post(app, c);
}

}  // namespace

std::vector<float> displacement_scalars(const Eigen::MatrixXd& V, const Eigen::MatrixXd& ref) {
  std::vector<float> s(size_t(V.rows()), 0.f);
  if (ref.rows() != V.rows()) return s;
  double top = 0.3;
  for (Eigen::Index i = 0; i < V.rows(); ++i) top = std::max(top, (V.row(i) - ref.row(i)).norm());
  for (Eigen::Index i = 0; i < V.rows(); ++i) s[size_t(i)] = float((V.row(i) - ref.row(i)).norm() / top);
  return s;
}

Eigen::MatrixX2d project_to_canvas(const Eigen::MatrixXd& V, const std::vector<int>& ids, double yaw) {
  const double a = yaw * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
  Eigen::MatrixX2d P(Eigen::Index(ids.size()), 2);
  for (size_t k = 0; k < ids.size(); ++k) {
    const Eigen::RowVector3d p = V.row(ids[k]);
    const double x = c * p.x() + s * p.z(), y = p.y();  // ortho_view(yaw): rows right and up
    P(Eigen::Index(k), 0) = 128.0 + 9.0 * x;
    P(Eigen::Index(k), 1) = 128.0 - 9.0 * (y - 2.0);
  }
  return P;
}

void app_post(App& app, const UiCommand& c) {
  if (app.worker) worker_post(*app.worker, c);
}

// ---- actions

void app_request_close(App& app) {
  if (app.opt.kiosk) return;  // a visitor cannot quit
  if (app.view.dirty && !app.opt.replay) return open_dialog(app, Dialog::confirm_close, "");
  app_discard_autosave(app);  // a clean close leaves nothing to recover
  app.should_close = true;
}

void app_recover(App& app, bool accept) {
  if (app.dialog != Dialog::recover) return;
  app.dialog = Dialog::none;
  if (!accept) return app_discard_autosave(app);
  UiCommand c;
  c.kind = UiCommand::recover;
  c.path = app.opt.recover_path;
  app_post(app, c);
  app_restore_reference(app);
}

namespace {

// New, From template and Open replace the work: unsaved work is asked about first.
bool ask_before_discarding(App& app, Action a) {
  if (!app.view.dirty || app.opt.kiosk) return false;
  app.confirm_action = a;
  open_dialog(app, Dialog::confirm_new, "");
  return true;
}

}  // namespace

void app_action(App& app, Action a) {
  if ((a == Action::new_session || a == Action::from_template || a == Action::open) && ask_before_discarding(app, a))
    return;
  app_action_discarding(app, a);
}

void app_action_discarding(App& app, Action a) {
  UiCommand c;
  switch (a) {
    case Action::mode_initial: return set_mode(app, SessionMode::initial);
    case Action::mode_follow_up: return set_mode(app, SessionMode::follow_up);
    case Action::mode_refine: return set_mode(app, SessionMode::refine);
    case Action::tool_pen: tools_select(app.tools, Tool::pen, app.mode); return;
    case Action::tool_eraser: tools_select(app.tools, Tool::eraser, app.mode); return;
    case Action::tool_gesture: tools_select(app.tools, Tool::gesture, app.mode); return;
    case Action::tool_brush: tools_select(app.tools, Tool::brush, app.mode); return;
    case Action::tool_lasso: tools_select(app.tools, Tool::lasso, app.mode); return;
    case Action::radius_up: return tools_radius_step(app.tools, 1.25);
    case Action::radius_down: return tools_radius_step(app.tools, 0.8);
    case Action::strength_up: return tools_strength_step(app.tools, 1);
    case Action::strength_down: return tools_strength_step(app.tools, -1);
    case Action::bulge:
    case Action::depress:
      c.kind = UiCommand::bulge, c.strength = a == Action::bulge ? app.tools.strength : -app.tools.strength;
      return app_post(app, c);
    case Action::undo: c.kind = UiCommand::undo; return app_post(app, c);
    case Action::redo: c.kind = UiCommand::redo; return app_post(app, c);
    case Action::clear: c.kind = UiCommand::clear; return app_post(app, c);
    case Action::from_template:
      c.kind = UiCommand::from_template, app.mode = SessionMode::follow_up;
      tools_mode_changed(app.tools, app.mode);
      return app_post(app, c);
    case Action::panes_cycle:
      app.panes = app.panes == Panes::both ? Panes::canvas : app.panes == Panes::canvas ? Panes::view3d : Panes::both;
      tools_cancel(app.tools);
      return;
    case Action::reset_view: app.camera = Camera(); app.camera.yaw = float(app.view.state.yaw); return;
    case Action::wireframe: app.draw.wireframe = !app.draw.wireframe; return;
    case Action::colour_map: app.draw.colour_map = !app.draw.colour_map; app.draw_dirty = true; return;
    case Action::colour_source: app.cmap_from_template = !app.cmap_from_template; app.draw_dirty = true; return;
    case Action::handles_3d: app.draw.handles = !app.draw.handles; return;
    case Action::front_view:
    case Action::side_view:
      c.kind = UiCommand::set_view, c.yaw = a == Action::front_view ? 0 : 90;
      app.camera.yaw = float(c.yaw), app.camera.pitch = 0;
      return app_post(app, c);
    case Action::new_session:
      c.kind = UiCommand::new_session, app.mode = SessionMode::initial;
      tools_mode_changed(app.tools, app.mode);
      return app_post(app, c);
    case Action::open: return open_dialog(app, Dialog::open, app.view.session_path.empty() ? "session.json" : app.view.session_path);
    case Action::save:
      if (app.view.session_path.empty()) return open_dialog(app, Dialog::save, "session.json");
      c.kind = UiCommand::save, c.path = app.view.session_path, c.picture_state = app_reference_state(app);
      return app_post(app, c);
    case Action::save_as: return open_dialog(app, Dialog::save, app.view.session_path.empty() ? "session.json" : app.view.session_path);
    case Action::export_mesh:
      if (app.opt.kiosk) return kiosk_export(app);
      return open_dialog(app, Dialog::export_mesh, "face.obj");
    case Action::screenshot: return open_dialog(app, Dialog::screenshot, "screenshot.png");
    case Action::reference_open:
      return open_dialog(app, Dialog::reference, app.reference.path.empty() ? "photo.png" : app.reference.path);
    case Action::reference_shown:
      if (app.reference.width == 0) return app_say(app, "no picture to trace: Ctrl+I opens one");
      app.reference.shown = !app.reference.shown;
      return app_reference_changed(app);
    case Action::help: app.help = !app.help; return;
    case Action::messages: app.messages = !app.messages; return;
    case Action::frame_time: app.frame_readout = !app.frame_readout; return;
    case Action::quit: return app_request_close(app);
    case Action::none: return;
  }
}

bool app_load_reference(App& app, const std::string& path) {
  engine::ReferenceImage img;
  std::string error;
  if (!engine::reference_image_read(path, img, error)) {
    app_say(app, "could not open the picture to trace: " + error, true);
    return false;
  }
  app_show_reference(app, path, img);
  return true;
}

void app_show_reference(App& app, const std::string& path, const engine::ReferenceImage& img) {
  App::Reference& r = app.reference;
  r.texture = app.renderer ? app.renderer->set_reference(img.rgb.data(), img.width, img.height) : 0;
  r.path = path, r.width = img.width, r.height = img.height, r.shown = true;
  // Fitted inside the canvas, centred: the user then moves and scales it onto the guide.
  r.cx = r.cy = 128, r.scale = 256.0 / std::max(img.width, img.height);
  app_say(app, "tracing " + path + " (" + std::to_string(img.width) + " x " + std::to_string(img.height) +
                   "): Ctrl+drag moves it, Ctrl+wheel scales it, V hides it");
  app_reference_changed(app);
}

std::string app_picture_state_path(const App& app) { return app.worker ? picture_state_path(app.worker->config.autosave_path) : ""; }

void app_reference_changed(App& app) { app.reference.changed_at = app.now; }

std::string app_reference_state(const App& app) {
  const App::Reference& r = app.reference;
  if (r.width == 0) return "";
  const nlohmann::json j = {{"format", "sketch2face-picture"}, {"version", 1}, {"path", r.path}, {"cx", r.cx},
                            {"cy", r.cy}, {"scale", r.scale}, {"opacity", r.opacity}, {"shown", r.shown}};
  return j.dump(1) + "\n";
}

void app_write_reference_state(App& app) {
  app.reference.changed_at = -1;
  const std::string path = app_picture_state_path(app), state = app_reference_state(app);
  if (path.empty()) return;
  std::string error;
  if (state.empty()) std::remove(path.c_str());
  else if (!engine::write_text_file(path, state, error)) app_say(app, "the picture's place is not kept: " + error, true);
}

bool app_apply_reference_state(App& app, const std::string& text, const std::string& source) {
  std::string error;
  nlohmann::json j;
  const auto number = [&](const char* k, double lo, double hi) {
    const auto it = j.find(k);
    return it != j.end() && it->is_number() && it->get<double>() >= lo && it->get<double>() <= hi;
  };
  if (!engine::parse_json(text, j, error) || !j.is_object() || j.value("format", "") != "sketch2face-picture" ||
      !j.contains("path") || !j["path"].is_string() || !number("cx", -1e4, 1e4) || !number("cy", -1e4, 1e4) ||
      !number("scale", 0.02, 50) || !number("opacity", 0, 1) || !j.contains("shown") || !j["shown"].is_boolean()) {
    app_say(app, source + ": not a picture's state; the picture to trace was not restored", true);
    return false;
  }
  if (!app_load_reference(app, j["path"].get<std::string>())) return false;
  App::Reference& r = app.reference;
  r.cx = j["cx"], r.cy = j["cy"], r.scale = j["scale"], r.opacity = j["opacity"], r.shown = j["shown"];
  app_reference_changed(app);
  return true;
}

void app_restore_reference(App& app) {
  const std::string path = app_picture_state_path(app);
  std::string text, error;
  if (path.empty() || !engine::read_text_file(path, text, error)) return;  // none was shown
  app_apply_reference_state(app, text, path);
  app_write_reference_state(app);  // what is shown now, none if it did not come back
}

void app_discard_autosave(App& app) {
  UiCommand c;
  c.kind = UiCommand::discard_autosave;
  app_post(app, c);
  app.reference.changed_at = -1;  // nothing left to write beside an autosave that is gone
  if (const std::string state = app_picture_state_path(app); !state.empty()) std::remove(state.c_str());
}

void app_zoom_reference(App& app, double steps, double px, double py) {
  App::Reference& r = app.reference;
  if (r.width == 0) return;
  const double f = std::pow(1.1, steps);
  const double s = std::clamp(r.scale * f, 0.02, 50.0);
  const double k = s / r.scale;  // the point under the pointer stays put
  r.cx = px + (r.cx - px) * k, r.cy = py + (r.cy - py) * k, r.scale = s;
  app_reference_changed(app);
}

void app_say(App& app, const std::string& text, bool error) {
  app.local_message = text;
  app.local_is_error = error;
  app.local_until = app.now + 4;
  app_log_message(app, text, error);
}

void app_log_message(App& app, const std::string& text, bool error) {
  if (text.empty()) return;
  auto& log = app.message_log;
  if (log.size() >= kMessageLogSize) log.erase(log.begin(), log.begin() + (log.size() - kMessageLogSize + 1));
  log.push_back({app.now, user_message(text), error});
}

// ---- events

namespace {

// The pointer is over an open panel (help, messages): its clicks are the panel's.
bool over_panel(App& app, bool open, const char* name) {
  const auto it = app.controls.find(name);
  return open && it != app.controls.end() && it->second.contains(app.mouse_x, app.mouse_y);
}

void pointer_press(App& app, int button, int mods, double pressure) {
  const bool over_ui = app.layout.toolbar.contains(app.mouse_x, app.mouse_y) ||
                       app.layout.status.contains(app.mouse_x, app.mouse_y) ||
                       over_panel(app, app.help, "help") || over_panel(app, app.messages, "messages");
  if (app.dialog != Dialog::none || over_ui || !engine_ready(app)) return;
  if (app.panes != Panes::view3d && app.layout.canvas.contains(app.mouse_x, app.mouse_y)) {
    if (button == 0 && (mods & kModControl) && app.reference.width > 0 && app.reference.shown) {
      app.drag = App::Drag::reference;  // Ctrl+drag moves the picture, not the pen
      return;
    }
    if (button != 0 && !(button == 1 && app.tools.tool == Tool::brush)) return;
    app.drag = App::Drag::canvas;
    tools_press(app.tools, layout_to_canvas(app.layout, app.mouse_x, app.mouse_y), app.now,
                button == 1 || (mods & kModShift), pressure);
    app.live_points = 0;
  } else if (app.panes != Panes::canvas && app.layout.view3d.contains(app.mouse_x, app.mouse_y)) {
    app.drag = button == 0 ? App::Drag::orbit : App::Drag::pan;
  }
}

void pointer_release(App& app) {
  if (app.drag == App::Drag::canvas) {
    UiCommand c;
    if (tools_release(app.tools, app.mode, c)) app_post(app, c);
  }
  app.drag = App::Drag::none;
}

void pointer_move(App& app, double x, double y, double pressure) {
  const double dx = x - app.mouse_x, dy = y - app.mouse_y;
  app.mouse_x = x, app.mouse_y = y;
  if (app.drag == App::Drag::canvas) tools_move(app.tools, layout_to_canvas(app.layout, x, y), app.now, pressure);
  else if (app.drag == App::Drag::orbit) camera_orbit(app.camera, float(dx), float(dy));
  else if (app.drag == App::Drag::pan) camera_pan(app.camera, float(dx), float(dy), app.layout.view3d.h);
  else if (app.drag == App::Drag::reference && app.layout.scale > 0) {
    app.reference.cx += dx / app.layout.scale, app.reference.cy += dy / app.layout.scale;
    app_reference_changed(app);
  }
}

void apply_event(App& app, const Event& e) {
  ImGuiIO& io = ImGui::GetIO();
  if (e.type != EventType::wait && e.type != EventType::resize) app.last_input = app.now;
  switch (e.type) {
    case EventType::move:
      io.MousePos = ImVec2(float(e.x), float(e.y));
      pointer_move(app, e.x, e.y, e.pressure);
      break;
    case EventType::button:
      if (e.button < 5) io.MouseDown[e.button] = e.action != 0;
      io.KeyShift = e.mods & kModShift, io.KeyCtrl = e.mods & kModControl, io.KeyAlt = e.mods & kModAlt;
      if (e.action) pointer_press(app, e.button, e.mods, e.pressure);
      else pointer_release(app);
      break;
    case EventType::scroll:
      io.MouseWheel += float(e.y), io.MouseWheelH += float(e.x);
      if (app.dialog == Dialog::none && app.panes != Panes::canvas && app.layout.view3d.contains(app.mouse_x, app.mouse_y))
        camera_zoom(app.camera, float(e.y));
      else if (app.dialog == Dialog::none && io.KeyCtrl && app.reference.width > 0 && app.reference.shown &&
               app.panes != Panes::view3d && app.layout.canvas.contains(app.mouse_x, app.mouse_y)) {
        const Eigen::RowVector2d p = layout_to_canvas(app.layout, app.mouse_x, app.mouse_y);
        app_zoom_reference(app, e.y, p.x(), p.y());
      }
      break;
    case EventType::key: {
      if (e.key >= 0 && e.key < 512) io.KeysDown[e.key] = e.action != 0;
      if (e.action != 0) {
        io.KeyShift = e.mods & kModShift, io.KeyCtrl = e.mods & kModControl, io.KeyAlt = e.mods & kModAlt;
      } else {
        // After a release only the modifier keys still down count (GLFW's mods
        // then still hold the key let go, and Ctrl would swallow typed text).
        io.KeyShift = io.KeysDown[340] || io.KeysDown[344];
        io.KeyCtrl = io.KeysDown[341] || io.KeysDown[345];
        io.KeyAlt = io.KeysDown[342] || io.KeysDown[346];
      }
      if (e.action == 0) break;
      if (app.dialog == Dialog::recover) {
        // Escape does not answer it: the decline removes the autosave.
        if (e.key == 257 || e.key == 335 /* Enter */) app_recover(app, true);
        else if (e.key == 78 /* N */) app_recover(app, false);
        break;
      }
      if (app.dialog != Dialog::none) {
        if (e.key == 256 /* Escape */) app.dialog = Dialog::none;
        break;
      }
      if ((app.help || app.messages) && e.key == 256 /* Escape */) {
        app.help = app.messages = false;
        break;
      }
      // No dialog open means no text field: ImGui's WantTextInput may still be
      // set for a frame after a dialog closed, and would eat the next shortcut.
      const Action a = shortcut_action(e.key, e.mods, app.opt.kiosk);
      // Repeats only for the steppers; a held key does not stack commands.
      if (e.action == 2 && a != Action::radius_up && a != Action::radius_down) break;
      app_action(app, a);
      break;
    }
    case EventType::character:
      io.AddInputCharacter(e.codepoint);
      break;
    case EventType::resize:
      app.width = e.width, app.height = e.height;
      break;
    case EventType::close: app_request_close(app); break;
    case EventType::wait: break;
  }
}

// ---- live preview and mesh sync

void live_update(App& app) {
  const bool drawing = app.tools.drawing && app.tools.tool == Tool::pen && app.mode != SessionMode::refine;
  if (app.opt.live && app.view.live_ready && drawing && engine_ready(app) && app.tools.partial.points.rows() >= 2 &&
      app.tools.partial.points.rows() != app.live_points && app.now - app.last_live_post >= 0.05) {
    engine::Session light;
    light.engine = &app.worker->engine;
    light.state = app.view.state;
    live_post(app.live, light, app.tools.partial);
    app.live_points = app.tools.partial.points.rows();
    app.last_live_post = app.now;
  }
  engine::SessionPreview p;
  uint64_t id = 0;
  if (app.view.live_ready && live_take(app.live, p, id) && app.tools.drawing && app.renderer) {
    // A face for the stroke so far; the committed one replaces it.
    const Eigen::MatrixXi& F = app.worker->engine.infer.model.F;
    app.renderer->set_mesh(p.V, vertex_normals(p.V, F), F);
    if (app.draw.colour_map) app.renderer->set_scalars(displacement_scalars(p.V, app.view.state.V));
    app.preview_shown = true;
    ++app.mesh_uploads;
  }
}

}  // namespace

void app_sync_mesh(App& app) {
  if (!app.renderer || !engine_ready(app) || app.view.state.V.rows() == 0) return;
  const bool fresh = app.uploaded_version != app.view.version;
  if (!fresh && !app.draw_dirty) return;
  const engine::SessionEngine& e = app.worker->engine;
  const SessionView& v = app.view;
  if (fresh) {
    app.renderer->set_mesh(v.state.V, v.N, e.infer.model.F);
    std::vector<std::vector<int>> lines;
    for (const auto& c : e.infer.handles.curves) {
      lines.push_back(c.vertices);
      if (c.closed && !c.vertices.empty()) lines.back().push_back(c.vertices.front());
    }
    app.renderer->set_lines(lines);
    app.renderer->set_points(v.state.refine_handles);
    ++app.mesh_uploads;
  }
  app.renderer->set_scalars(displacement_scalars(v.state.V, app.cmap_from_template ? e.infer.model.V_template : v.V_before));
  app.uploaded_version = v.version;
  app.preview_shown = false;
  app.draw_dirty = false;
}

// ---- frame

void app_init(App& app) {
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini: the layout is computed, and replays start alike
  // GLFW key codes for ImGui's own keys (text fields, popups).
  const int map[][2] = {{ImGuiKey_Tab, 258}, {ImGuiKey_LeftArrow, 263}, {ImGuiKey_RightArrow, 262},
                        {ImGuiKey_UpArrow, 265}, {ImGuiKey_DownArrow, 264}, {ImGuiKey_PageUp, 266},
                        {ImGuiKey_PageDown, 267}, {ImGuiKey_Home, 268}, {ImGuiKey_End, 269},
                        {ImGuiKey_Insert, 260}, {ImGuiKey_Delete, 261}, {ImGuiKey_Backspace, 259},
                        {ImGuiKey_Space, 32}, {ImGuiKey_Enter, 257}, {ImGuiKey_Escape, 256},
                        {ImGuiKey_KeyPadEnter, 335}, {ImGuiKey_A, 65}, {ImGuiKey_C, 67},
                        {ImGuiKey_V, 86}, {ImGuiKey_X, 88}, {ImGuiKey_Y, 89}, {ImGuiKey_Z, 90}};
  for (const auto& m : map) io.KeyMap[m[0]] = m[1];
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0, style.FrameRounding = 3;
  // A HiDPI screen (content scale 2) or --ui-scale, times the kiosk's larger controls.
  if (!(app.opt.ui_scale > 0)) app.opt.ui_scale = 1;
  const float scale = app.opt.ui_scale * (app.opt.kiosk ? 1.6f : 1.f);
  if (scale != 1) {
    style.ScaleAllSizes(scale);
    io.FontGlobalScale = scale;
  }
  app.imgui_ready = true;
}

void app_frame(App& app, const std::vector<Event>& events, double now, double dt) {
  app.now = now;
  if (app.worker && worker_take_view(*app.worker, app.view)) {
    // An opened session brings back the picture it was saved with (a session saved without one keeps the current).
    if (app.view.opened_serial != app.seen_opened) {
      app.seen_opened = app.view.opened_serial;
      if (!app.view.opened_picture_state.empty())
        app_apply_reference_state(app, app.view.opened_picture_state, picture_state_path(app.view.session_path));
    }
    // Undo, open or a new session may change the mode under the tools.
    if (app.view.state.mode != app.mode && !app.view.loading) {
      bool queued = false;
      {
        std::lock_guard<std::mutex> lock(app.worker->mutex);
        queued = !app.worker->queue.empty() || app.worker->running;
      }
      if (!queued) app.mode = app.view.state.mode, tools_mode_changed(app.tools, app.mode);
    }
  }
  app.layout = layout_compute(app.width, app.height, app.panes, app.opt.kiosk, app.toolbar_h, app.opt.ui_scale);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(app.width), float(app.height));
  io.DeltaTime = float(std::max(dt, 1e-4));
  for (const Event& e : events) apply_event(app, e);
  // Kiosk: a visitor who walked away leaves a blank canvas for the next.
  if (app.opt.kiosk && engine_ready(app) && app.now - app.last_input > app.opt.idle_reset_s &&
      (app.view.ops > 0 || app.view.state.mode != SessionMode::initial)) {
    UiCommand c;
    c.kind = UiCommand::new_session;
    app_post(app, c);
    tools_cancel(app.tools);
    app.mode = SessionMode::initial;
    app.tools.tool = Tool::pen;
    app.camera = Camera();
    app.last_input = app.now;
    app.kiosk_reset_done = true;
    ++app.kiosk_resets;
    app_say(app, "reset to a blank canvas after " + std::to_string(int(app.opt.idle_reset_s)) + " s without input");
  }
  const App::Reference& ref = app.reference;
  if (ref.changed_at >= 0 && app.drag != App::Drag::reference && app.now - ref.changed_at >= kPictureStateDelay)
    app_write_reference_state(app);
  live_update(app);
  if (!app.tools.drawing || !app.preview_shown) app_sync_mesh(app);
  ImGui::NewFrame();
  app_draw_ui(app);
  ImGui::Render();
}

std::string app_layout_json(const App& app) {
  using nlohmann::json;
  auto rect = [](const Rect& r) { return json::array({r.x, r.y, r.w, r.h}); };
  json controls = json::object();
  for (const auto& [name, r] : app.controls) controls[name] = rect(r);
  json o = {{"window", {app.width, app.height}},
            {"panes", panes_name(app.panes)},
            {"kiosk", app.opt.kiosk},
            {"toolbar", rect(app.layout.toolbar)},
            {"status", rect(app.layout.status)},
            {"canvas", rect(app.layout.canvas)},
            {"canvas_scale", app.layout.scale},
            {"line_width", ink_line_width(app.layout)},
            {"view3d", rect(app.layout.view3d)},
            {"controls", controls},
            {"mode", engine::session_mode_name(app.view.state.mode)},
            {"tool", tool_name(app.tools.tool)},
            {"strokes", app.view.state.strokes.size()},
            {"wrinkles", app.view.state.wrinkles.size()},
            {"ops", app.view.ops},
            {"has_face", app.view.state.has_face},
            {"marked_handles", app.view.state.refine_handles.size()},
            {"mesh_hash", [&] {
               char b[20];
               std::snprintf(b, sizeof b, "%016llx", (unsigned long long)app.view.mesh_hash);
               return std::string(b);
             }()},
            {"gesture", app.view.gesture},
            {"message", app.view.message},
            {"load_error", app.view.load_error},
            {"kiosk_resets", app.kiosk_resets},
            {"mesh_uploads", app.mesh_uploads},
            {"canvas_face", app.canvas_face_shown},
            {"yaw", app.view.state.yaw}};
  return o.dump(1) + "\n";
}

}  // namespace s2f::desktop
