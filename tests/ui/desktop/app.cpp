// The app's frame with a mock renderer and no display (style.md, Polyscope's
// way): events through the one queue, commands to a real session worker,
// what the renderer is given, and a readable refusal when the engine is missing.
#include "ui/desktop/app.h"

#include <imgui.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "engine/model_folder.h"
#include "geom/mesh/image.h"
#include "base/file.h"
#include "base/source_dirs.h"

using namespace s2f::desktop;

namespace {

struct MockRenderer final : FaceRenderer {
  long meshes = 0, scalars = 0, lines = 0, draws = 0;
  Eigen::Index vertices = 0;
  void set_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXd&, const Eigen::MatrixXi&) override { ++meshes, vertices = V.rows(); }
  void set_scalars(const std::vector<float>&) override { ++scalars; }
  void set_lines(const std::vector<std::vector<int>>&) override { ++lines; }
  void set_points(const std::vector<int>&) override {}
  uintptr_t draw(int, int, const Camera&, const DrawOptions&) override { return ++draws, 0; }
  long canvas_views = 0;
  double canvas_yaw = -1;
  uintptr_t draw_canvas_view(int, int, double yaw) override { return ++canvas_views, canvas_yaw = yaw, 7; }
  long references = 0;
  int reference_w = 0;
  uintptr_t set_reference(const uint8_t*, int w, int) override { return ++references, reference_w = w, 9; }
};

struct Headless {
  Headless() {
    ImGui::CreateContext();
    unsigned char* px;
    int w, h;
    ImGui::GetIO().Fonts->GetTexDataAsRGBA32(&px, &w, &h);  // what a renderer backend does once
  }
  ~Headless() { ImGui::DestroyContext(); }
};

double frame_clock = 0;

void frames(App& app, EventQueue& q, int n) {
  for (int k = 0; k < n; ++k) {
    frame_clock += 1.0 / 60;
    app_frame(app, event_queue_take_frame(q), frame_clock, 1.0 / 60);
  }
}

// Frames until the worker is idle and its newest view has been taken.
// Frames until the worker is idle and its view is drawn. Bounded by time,
// not frames: the engine loads in seconds here but in minutes on a machine
// whose cores are busy with other builds.
void settle(App& app, EventQueue& q) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (std::chrono::steady_clock::now() < deadline) {
    frames(app, q, 1);
    if (q.empty() && worker_idle(*app.worker)) {
      std::lock_guard<std::mutex> lock(app.worker->mutex);
      if (app.worker->view.version == app.view.version) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  frames(app, q, 1);
}

Event ev(EventType t) {
  Event e;
  e.type = t;
  return e;
}

void key(EventQueue& q, int k, int mods = 0) {
  Event e = ev(EventType::key);
  e.key = k, e.mods = mods, e.action = 1;
  q.push(e);
  e.action = 0;
  q.push(e);
}

// A stroke of pointer events; with `pressure`, one value per point (a pen).
void stroke(EventQueue& q, const Layout& l, const std::vector<Eigen::RowVector2d>& pts, const std::vector<double>& pressure = {}) {
  auto at = [&](size_t k) {
    Event e = ev(EventType::move);
    const Eigen::RowVector2d w = layout_to_window(l, pts[k].x(), pts[k].y());
    e.x = w.x(), e.y = w.y();
    if (!pressure.empty()) e.pressure = pressure[k];
    q.push(e);
  };
  at(0);
  Event b = ev(EventType::button);
  b.action = 1;
  if (!pressure.empty()) b.pressure = pressure[0];
  q.push(b);
  for (size_t k = 1; k < pts.size(); ++k) at(k);
  b.action = 0;
  q.push(b);
}

// An app on a loaded engine, headless: where most cases start.
struct LoadedApp {
  Headless imgui;
  MockRenderer r;
  SessionWorker w;
  App app;
  EventQueue q;
  explicit LoadedApp(int width = 1600, int height = 900, bool live = true, const std::string& autosave = "") {
    app.worker = &w, app.renderer = &r;
    app.width = width, app.height = height;
    app.opt.live = live;
    app_init(app);
    worker_start(w, {s2f::engine::model_folder(""), s2f::source_dir() + "/weights", autosave});
    settle(app, q);
    REQUIRE(app.view.load_error.empty());
  }
};

// Key `k` opens the panel whose rectangle is controls[name] and whose flag is `open`; Escape closes it.
void check_opens_and_escape_closes(App& app, EventQueue& q, int k, const bool& open, const char* name) {
  INFO(name);
  key(q, k);
  frames(app, q, 3);
  CHECK(open);
  CHECK(app.controls.count(name) == 1);
  key(q, 256);  // Escape
  frames(app, q, 3);
  CHECK_FALSE(open);
  CHECK(app.controls.count(name) == 0);
}

// A fresh folder for a test's files under the build folder.
std::string fresh_dir(const std::string& name) {
  const std::string dir = s2f::binary_dir() + "/" + name;
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  return dir;
}

// A plain grey w x h picture to trace, written as DIR/photo.png; its path.
std::string write_photo(const std::string& dir, int w, int h, uint8_t grey) {
  std::string error;
  REQUIRE(s2f::geom::write_png(dir + "/photo.png", s2f::geom::Image(w, h, 3, grey), error));
  return dir + "/photo.png";
}

// Posts a command to the worker, waits until it is done, takes its view.
void run_command(SessionWorker& w, const UiCommand& c, SessionView& v) {
  worker_post(w, c);
  worker_wait_idle(w);
  worker_take_view(w, v);
}

UiCommand command(UiCommand::Kind k) {
  UiCommand c;
  c.kind = k;
  return c;
}

// One closed oval stroke round the canvas centre, as a draw command.
UiCommand oval_draw() {
  UiCommand draw;
  draw.kind = UiCommand::draw;
  draw.stroke.points.resize(40, 2);
  for (int k = 0; k < 40; ++k) draw.stroke.points.row(k) << 128 + 70 * std::cos(k * 0.161), 128 + 95 * std::sin(k * 0.161);
  return draw;
}

}  // namespace

TEST_CASE("a missing model folder gives a message in the window, and the canvas takes no strokes") {
  Headless imgui;
  MockRenderer r;
  SessionWorker w;
  App app;
  app.worker = &w, app.renderer = &r;
  app_init(app);
  worker_start(w, {"/nonexistent/model", s2f::source_dir() + "/weights", ""});
  EventQueue q;
  settle(app, q);
  REQUIRE_FALSE(app.view.loading);
  CHECK_FALSE(app.view.load_error.empty());
  CHECK(app.controls.count("load_error") == 1);
  app.layout = layout_compute(app.width, app.height, app.panes, false);
  stroke(q, app.layout, {{100, 100}, {120, 110}, {140, 100}});
  settle(app, q);
  CHECK(app.view.state.strokes.empty());
  CHECK(r.meshes == 0);
  CHECK(app_layout_json(app).find("\"load_error\": \"") != std::string::npos);
}

TEST_CASE("a narrow window wraps the toolbar: every control stays inside it, the panes move down") {
  LoadedApp t(640, 600);
  App& app = t.app;
  EventQueue& q = t.q;
  frames(app, q, 2);
  for (const char* name : {"new", "help_button", "template", "panes", "tool_pen", "reset_view"}) {
    INFO(name);
    REQUIRE(app.controls.count(name) == 1);
    const Rect& c = app.controls[name];
    CHECK(c.x + c.w <= 640);
    CHECK(c.y + c.h <= app.layout.toolbar.h);
  }
  CHECK(app.layout.toolbar.h > 64);
  CHECK(app.layout.canvas_area.y == app.layout.toolbar.h);
}

TEST_CASE("the help shows every shortcut without scrolling in a 1280 x 720 window and stays inside an 800 x 600 one") {
  LoadedApp t(1280, 720);
  App& app = t.app;
  EventQueue& q = t.q;
  key(q, 290);  // F1
  frames(app, q, 4);
  REQUIRE(app.help);
  CHECK(app.help_overflow == 0);
  const Rect big = app.controls["help"];
  CHECK(big.x >= app.layout.canvas_area.x);
  CHECK(big.x + big.w <= 1280);
  CHECK(big.w > app.layout.canvas_area.w);  // over both panes
  app.width = 800, app.height = 600;
  frames(app, q, 4);
  const Rect& small = app.controls["help"];
  CHECK(small.x + small.w <= 800);
  CHECK(small.y + small.h <= app.layout.status.y);
}

TEST_CASE("every message shown is kept in the log that F3 opens, newest last, at most 200") {
  LoadedApp t;
  App& app = t.app;
  EventQueue& q = t.q;
  SessionWorker& w = t.w;
  const size_t before = app.message_log.size();  // the worker's "ready" and the like
  key(q, 49);  // 1: already in initial mode, the app's own message
  frames(app, q, 2);
  REQUIRE(app.message_log.size() == before + 1);
  CHECK(app.message_log.back().text == "already in initial mode");
  CHECK_FALSE(app.message_log.back().error);
  key(q, 90, kModControl);  // Ctrl+Z with nothing to undo: the worker's message
  settle(app, q);
  REQUIRE(app.message_log.size() == before + 2);
  CHECK_FALSE(app.message_log.back().text.empty());
  // Three commands the worker runs between two frames: each message is logged.
  for (int k = 0; k < 3; ++k) {
    s2f::desktop::UiCommand c;
    c.kind = s2f::desktop::UiCommand::undo;
    app_post(app, c);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (!worker_idle(w) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  settle(app, q);
  CHECK(app.message_log.size() == before + 5);
  check_opens_and_escape_closes(app, q, 292, app.messages, "messages");  // F3
  for (int k = 0; k < 250; ++k) app_log_message(app, "m" + std::to_string(k), k % 2);
  CHECK(app.message_log.size() == s2f::desktop::kMessageLogSize);
  CHECK(app.message_log.back().text == "m249");
  CHECK(app.message_log.front().text == "m50");
}

TEST_CASE("a picture to trace lies under the strokes: Ctrl+drag moves it, Ctrl+wheel scales it, V hides it, a bad file keeps it") {
  LoadedApp t(1600, 900, false);
  App& app = t.app;
  EventQueue& q = t.q;
  MockRenderer& r = t.r;
  const std::string dir = fresh_dir("ui_reference");
  write_photo(dir, 200, 100, 180);
  std::string error;
  REQUIRE(app_load_reference(app, dir + "/photo.png"));
  CHECK(r.references == 1);
  CHECK(r.reference_w == 200);
  CHECK(app.reference.texture == 9);
  CHECK(app.reference.scale == Approx(256.0 / 200));  // fitted to the canvas
  CHECK(app.message_log.back().text.find("tracing") == 0);
  frames(app, q, 2);
  CHECK(app.controls.count("reference_opacity") == 1);

  // Ctrl+drag: the picture moves by the pointer's canvas distance, and no stroke is drawn.
  const Layout& l = app.layout;
  const Eigen::RowVector2d a = layout_to_window(l, 100, 100), b = layout_to_window(l, 130, 90);
  Event m = ev(EventType::move);
  m.x = a.x(), m.y = a.y();
  q.push(m);
  Event press = ev(EventType::button);
  press.action = 1, press.mods = kModControl;
  q.push(press);
  m.x = b.x(), m.y = b.y();
  q.push(m);
  press.action = 0;
  q.push(press);
  settle(app, q);
  CHECK(app.reference.cx == Approx(158).margin(1e-6));
  CHECK(app.reference.cy == Approx(118).margin(1e-6));
  CHECK(app.view.state.strokes.empty());

  // Ctrl+wheel scales it about the pointer (canvas 130, 90), which stays put.
  Event ctrl = ev(EventType::key);
  ctrl.key = 341, ctrl.action = 1, ctrl.mods = kModControl;
  q.push(ctrl);
  Event wheel = ev(EventType::scroll);
  wheel.y = 1;
  q.push(wheel);
  ctrl.action = 0, ctrl.mods = 0;
  q.push(ctrl);
  frames(app, q, 2);
  CHECK(app.reference.scale == Approx(1.1 * 256.0 / 200));
  CHECK(app.reference.cx == Approx(130 + 28 * 1.1));
  CHECK(app.reference.cy == Approx(90 + 28 * 1.1));
  // Without Ctrl the wheel over the canvas leaves it alone.
  q.push(wheel);
  frames(app, q, 2);
  CHECK(app.reference.scale == Approx(1.1 * 256.0 / 200));

  key(q, 86);  // V
  frames(app, q, 2);
  CHECK_FALSE(app.reference.shown);
  key(q, 86);
  frames(app, q, 2);
  CHECK(app.reference.shown);

  {
    std::FILE* f = std::fopen((dir + "/bad.png").c_str(), "wb");
    std::fputs("\x89PNG\r\n\x1a\n not really", f);
    std::fclose(f);
  }
  CHECK_FALSE(app_load_reference(app, dir + "/bad.png"));
  CHECK(app.message_log.back().error);
  CHECK(app.message_log.back().text.find("bad.png") != std::string::npos);
  CHECK(app.reference.width == 200);  // the picture before stays
  CHECK(r.references == 1);
}

TEST_CASE("the picture to trace and its place are kept beside the autosave, back with a recovery, gone when it is declined") {
  const std::string dir = fresh_dir("ui_picture_state");
  const std::string autosave = dir + "/autosave.json", state = autosave + ".picture.json";
  write_photo(dir, 120, 60, 90);
  std::string error;
  // The next start's recovery offer, answered.
  const auto answer_recovery = [&](LoadedApp& t, bool accept) {
    t.app.opt.recover_path = autosave, t.app.dialog = Dialog::recover;
    app_recover(t.app, accept);
    settle(t.app, t.q);
  };
  double cx = 0;
  {
    LoadedApp t(1600, 900, false, autosave);
    App& app = t.app;
    CHECK(app_picture_state_path(app) == state);
    REQUIRE(app_load_reference(app, dir + "/photo.png"));
    app_zoom_reference(app, 1, 100, 100);
    app_zoom_reference(app, 1, 100, 100);
    CHECK_FALSE(s2f::file_exists(state));  // written once the picture keeps still
    frames(app, t.q, int(60 * s2f::desktop::kPictureStateDelay) + 2);
    REQUIRE(s2f::file_exists(state));
    cx = app.reference.cx;
    run_command(t.w, oval_draw(), app.view);  // work for the autosave to hold
    REQUIRE(s2f::file_exists(autosave));
  }  // the run ends without a clean close: both files stay
  {
    LoadedApp t(1600, 900, false, autosave);
    App& app = t.app;
    answer_recovery(t, true);
    CHECK(app.view.ops == 1);
    CHECK(app.reference.width == 120);
    CHECK(app.reference.cx == Approx(cx));
    CHECK(app.reference.scale == Approx(1.21 * 256.0 / 120));
  }
  {
    LoadedApp t(1600, 900, false, autosave);
    App& app = t.app;
    answer_recovery(t, false);
    CHECK(app.reference.width == 0);
    CHECK_FALSE(s2f::file_exists(state));
    CHECK_FALSE(s2f::file_exists(autosave));
  }
  // A damaged state file, or one whose picture has gone: the session is recovered, the picture not, and the status line says why.
  for (const std::string& text : {std::string("{\"format\": \"sketch2face-picture\", \"cx\": 1e999}"),
                                  std::string("{\"format\": \"sketch2face-picture\", \"version\": 1, \"path\": \"") +
                                      dir + "/gone.png\", \"cx\": 1, \"cy\": 2, \"scale\": 1, \"opacity\": 0.5, \"shown\": true}"}) {
    INFO(text);
    LoadedApp t(1600, 900, false, autosave);
    App& app = t.app;
    run_command(t.w, oval_draw(), app.view);
    REQUIRE(s2f::write_file_atomically(state, text, error));
    answer_recovery(t, true);
    CHECK(app.view.ops == 1);
    CHECK(app.reference.width == 0);
    bool said = false;
    for (const auto& m : app.message_log) said = said || (m.error && m.text.find("picture") != std::string::npos);
    CHECK(said);
  }
}

TEST_CASE("a saved session keeps its picture to trace beside it, and opening it brings the picture back where it lay") {
  const std::string dir = fresh_dir("ui_picture_saved");
  const std::string session = dir + "/traced.json", state = session + ".picture.json";
  write_photo(dir, 80, 100, 60);
  std::string error;
  double cy = 0;
  {
    LoadedApp t(1600, 900, false);
    App& app = t.app;
    run_command(t.w, oval_draw(), app.view);
    REQUIRE(app_load_reference(app, dir + "/photo.png"));
    app_zoom_reference(app, -1, 60, 60);
    cy = app.reference.cy;
    UiCommand c = command(UiCommand::save);  // as the Save dialog posts it
    c.path = session, c.picture_state = app_reference_state(app);
    app_post(app, c);
    settle(app, t.q);
    REQUIRE(app.view.session_path == session);
    REQUIRE(s2f::file_exists(state));
    // Saved again with no picture: the one beside it goes.
    c.picture_state.clear();
    app_post(app, c);
    settle(app, t.q);
    CHECK_FALSE(s2f::file_exists(state));
    c.picture_state = app_reference_state(app);
    app_post(app, c);
    settle(app, t.q);
    REQUIRE(s2f::file_exists(state));
  }
  {
    LoadedApp t(1600, 900, false);
    App& app = t.app;
    CHECK(app.reference.width == 0);
    UiCommand c = command(UiCommand::open);
    c.path = session;
    app_post(app, c);
    settle(app, t.q);
    CHECK(app.view.ops == 1);
    CHECK(app.reference.width == 80);
    CHECK(app.reference.cy == Approx(cy));
    CHECK(app.reference.scale == Approx(256.0 / 100 / 1.1));
  }
}

TEST_CASE("initial mode shows the template's curves as a guide on the canvas, the Guide box and other modes hide it") {
  LoadedApp t(1600, 900, false);
  App& app = t.app;
  EventQueue& q = t.q;
  frames(app, q, 1);
  REQUIRE(app.controls.count("guide") == 1);
  const Rect g = app.controls["guide"], c = app.layout.canvas;
  // Inside the canvas, a head-sized part of it (the canvas is 256 px, 9 px to the cm).
  CHECK(g.x > c.x);
  CHECK(g.x + g.w < c.x + c.w);
  CHECK(g.y > c.y);
  CHECK(g.y + g.h < c.y + c.h);
  CHECK(g.w > 0.4f * c.w);
  CHECK(g.w < 0.9f * c.w);
  app.guide = false;
  frames(app, q, 1);
  CHECK(app.controls.count("guide") == 0);
  app.guide = true;
  key(q, 50);  // 2: follow-up mode shows the face's own curves instead
  settle(app, q);
  CHECK(app.view.state.mode == s2f::engine::SessionMode::follow_up);
  CHECK(app.controls.count("guide") == 0);
}

TEST_CASE("events drive the session through the worker: the renderer gets each new face once") {
  LoadedApp t(1600, 900, false);
  App& app = t.app;
  EventQueue& q = t.q;
  MockRenderer& r = t.r;
  CHECK(r.meshes == 1);  // the template
  CHECK(r.vertices == 11248);
  const long draws = r.draws;
  frames(app, q, 3);
  CHECK(r.meshes == 1);  // nothing new: nothing uploaded
  CHECK(r.draws == draws + 3);

  // A face outline on the canvas, drawn with a pen: one stroke, one new face;
  // the session's stroke holds the pen's pressure at each point.
  std::vector<Eigen::RowVector2d> ring;
  std::vector<double> pressure;
  for (int k = 0; k <= 60; ++k) {
    ring.push_back({128 + 70 * std::cos(k * 0.1047), 128 + 95 * std::sin(k * 0.1047)});
    pressure.push_back(k / 64.0);
  }
  stroke(q, app.layout, ring, pressure);
  settle(app, q);
  REQUIRE(app.view.state.strokes.size() == 1);
  CHECK(app.view.state.strokes[0].points.rows() == 61);
  CHECK(app.view.state.strokes[0].pressure == pressure);
  CHECK(r.meshes == 2);
  CHECK(app.view.dirty);

  // Keys: follow-up mode, then undo back to initial mode; help; panes.
  key(q, 50);  // 2
  settle(app, q);
  CHECK(app.view.state.mode == s2f::engine::SessionMode::follow_up);
  CHECK(app.tools.tool == Tool::pen);
  key(q, 90, kModControl);
  settle(app, q);
  CHECK(app.view.state.mode == s2f::engine::SessionMode::initial);
  CHECK(app.view.can_redo);
  check_opens_and_escape_closes(app, q, 290, app.help, "help");  // F1
  key(q, 290);
  frames(app, q, 3);
  REQUIRE(app.help);
  key(q, 258);  // Tab: canvas full size
  frames(app, q, 3);
  CHECK(app.panes == Panes::canvas);
  CHECK(app.layout.view3d.w == 0);

  // A dialog closed by Escape blocks nothing: the Redo button takes a click after it.
  key(q, 69, kModControl);  // Ctrl+E: the export dialog
  frames(app, q, 3);
  CHECK(app.dialog == Dialog::export_mesh);
  key(q, 256);  // Escape
  frames(app, q, 3);
  CHECK(app.dialog == Dialog::none);
  REQUIRE(app.controls.count("redo") == 1);
  const Rect redo = app.controls["redo"];
  Event m = ev(EventType::move);
  m.x = redo.x + redo.w / 2, m.y = redo.y + redo.h / 2;
  q.push(m);
  Event b = ev(EventType::button);
  b.action = 1;
  q.push(b);
  b.action = 0;
  q.push(b);
  settle(app, q);
  CHECK(app.view.state.mode == s2f::engine::SessionMode::follow_up);

  // Clear, start from the template, the side view.
  key(q, 49);   // 1: initial mode, where the stroke is
  settle(app, q);
  key(q, 261);  // Delete: clear
  settle(app, q);
  CHECK(app.view.state.strokes.empty());
  CHECK(app.view.message.find("cleared 1 stroke (") != std::string::npos);
  key(q, 84);   // T: from the template; the work is unsaved, so it asks first
  settle(app, q);
  CHECK(app.dialog == Dialog::confirm_new);
  CHECK(app.view.state.mode == s2f::engine::SessionMode::initial);
  frames(app, q, 2);
  REQUIRE(app.controls.count("dialog_discard") == 1);
  const Rect discard = app.controls["dialog_discard"];
  m.x = discard.x + discard.w / 2, m.y = discard.y + discard.h / 2;
  q.push(m);
  b.action = 1;
  q.push(b);
  b.action = 0;
  q.push(b);
  settle(app, q);
  CHECK(app.dialog == Dialog::none);
  CHECK(app.view.state.mode == s2f::engine::SessionMode::follow_up);
  CHECK_FALSE(app.view.state.has_face);
  key(q, 83);   // S: side view
  settle(app, q);
  CHECK(app.view.state.yaw == 90);
  CHECK(app.camera.yaw == 90);
  // Refinement in the side view: the canvas shows the face in that view under the handles.
  CHECK(r.canvas_views == 0);
  key(q, 51);   // 3: refine
  settle(app, q);
  REQUIRE(app.view.state.mode == s2f::engine::SessionMode::refine);
  CHECK(r.canvas_views > 0);
  CHECK(r.canvas_yaw == 90);
  CHECK(app.canvas_face_shown);

  // Closing with unsaved work asks first; kiosk mode never closes.
  app_request_close(app);
  CHECK_FALSE(app.should_close);
  CHECK(app.dialog == Dialog::confirm_close);
  app.opt.kiosk = true;
  app.dialog = Dialog::none;
  app_request_close(app);
  CHECK_FALSE(app.should_close);
  CHECK(app.dialog == Dialog::none);
  frames(app, q, 2);
}

TEST_CASE("the worker autosaves after each operation, a bad session file leaves the work open and unsaved, a clean close removes the autosave") {
  const std::string dir = fresh_dir("test_ui_autosave");
  const std::string autosave = dir + "/autosave.json";
  SessionWorker w;
  worker_start(w, {s2f::engine::model_folder(""), s2f::source_dir() + "/weights", autosave});
  worker_wait_idle(w);
  SessionView v;
  worker_take_view(w, v);
  REQUIRE(v.load_error.empty());
  worker_post(w, oval_draw());
  worker_wait_idle(w);
  worker_take_view(w, v);
  REQUIRE(v.state.strokes.size() == 1);
  std::FILE* f = std::fopen(autosave.c_str(), "rb");
  CHECK(f != nullptr);  // what the next start offers to recover
  if (f) std::fclose(f);
  UiCommand open;
  open.kind = UiCommand::open, open.path = s2f::source_dir() + "/tests/data/session_malformed.json";
  worker_post(w, open);
  worker_wait_idle(w);
  worker_take_view(w, v);
  CHECK(v.message_is_error);
  CHECK(v.message.find("the current work stays open") != std::string::npos);
  CHECK(v.state.strokes.size() == 1);
  CHECK(v.dirty);  // a failed open saved nothing: closing must still ask
  // Clear is one operation: one undo brings every stroke back.
  run_command(w, oval_draw(), v);
  run_command(w, command(UiCommand::clear), v);
  CHECK(v.state.strokes.empty());
  run_command(w, command(UiCommand::undo), v);
  CHECK(v.state.strokes.size() == 2);
  // New discards the work, and its autosave with it: a crash now offers nothing back.
  run_command(w, command(UiCommand::new_session), v);
  CHECK(v.state.strokes.empty());
  CHECK_FALSE(v.dirty);
  f = std::fopen(autosave.c_str(), "rb");
  CHECK(f == nullptr);
  if (f) std::fclose(f);
  run_command(w, oval_draw(), v);
  run_command(w, command(UiCommand::discard_autosave), v);
  f = std::fopen(autosave.c_str(), "rb");
  CHECK(f == nullptr);
  if (f) std::fclose(f);
}

TEST_CASE("the recovery offer: Enter recovers the autosave as unsaved work with no file name, N starts blank and removes it") {
  const std::string dir = fresh_dir("test_ui_recover");
  const std::string autosave = dir + "/autosave.json";
  {  // A session that draws one stroke and is never closed.
    SessionWorker w;
    worker_start(w, {s2f::engine::model_folder(""), s2f::source_dir() + "/weights", autosave});
    worker_post(w, oval_draw());
    worker_wait_idle(w);
  }
  for (const bool accept : {true, false}) {
    Headless imgui;
    MockRenderer r;
    SessionWorker w;
    App app;
    app.worker = &w, app.renderer = &r;
    app.opt.live = false;
    app.opt.recover_path = autosave;
    app.dialog = Dialog::recover;
    app_init(app);
    worker_start(w, {s2f::engine::model_folder(""), s2f::source_dir() + "/weights", autosave});
    EventQueue q;
    key(q, 256);  // Escape does not answer it
    frames(app, q, 3);
    CHECK(app.dialog == Dialog::recover);
    key(q, accept ? 257 : 78);  // Enter or N
    settle(app, q);
    CHECK(app.dialog == Dialog::none);
    std::FILE* f = std::fopen(autosave.c_str(), "rb");
    if (accept) {
      CHECK(app.view.state.strokes.size() == 1);
      CHECK(app.view.ops == 1);
      CHECK(app.view.dirty);                 // closing asks first
      CHECK(app.view.session_path.empty());  // Save asks for a name, never writes over the autosave
      CHECK(app.view.message.find("recovered 1 operation ") != std::string::npos);
      CHECK(f != nullptr);                   // kept until a clean close
    } else {
      CHECK(app.view.state.strokes.empty());
      CHECK(app.view.ops == 0);
      CHECK(f == nullptr);
    }
    if (f) std::fclose(f);
  }
}

TEST_CASE("follow-up: the gaps' ends are published, a redraw between them is named, one that misses says why") {
  SessionWorker w;
  worker_start(w, {s2f::engine::model_folder(""), s2f::source_dir() + "/weights", ""});
  worker_wait_idle(w);
  SessionView v;
  const auto post = [&](const UiCommand& c) { run_command(w, c, v); };
  post(command(UiCommand::from_template));
  REQUIRE(v.load_error.empty());
  REQUIRE(v.state.mode == s2f::engine::SessionMode::follow_up);
  CHECK(v.gaps.empty());
  // Erase a dab of the silhouette (curve 0) halfway along it.
  const Eigen::MatrixX2d& sil = v.state.curves[0].points;
  UiCommand erase;
  erase.kind = UiCommand::erase, erase.radius = 6;
  erase.stroke.points = sil.row(sil.rows() / 2);
  post(erase);
  REQUIRE(v.gaps.size() == 1);
  CHECK(v.message == "erased part of the silhouette: draw from one circle to the other to redraw it");
  const s2f::engine::SessionGap g = v.gaps[0];
  CHECK(g.curve == 0);
  REQUIRE((g.has_a && g.has_b));
  CHECK(v.snap_gap_px > 0);
  // A stroke nowhere near the gap's ends becomes a wrinkle line, and the status says why.
  UiCommand draw;
  draw.kind = UiCommand::draw;
  draw.stroke.points.resize(2, 2);
  draw.stroke.points << 120, 150, 136, 150;
  post(draw);
  CHECK_FALSE(v.message_is_error);
  CHECK(v.message.find("drew a wrinkle line: its ends were not within") != std::string::npos);
  CHECK(v.state.wrinkles.size() == 1);
  CHECK(v.gaps.size() == 1);
  post(command(UiCommand::undo));
  // From one end to the other: the silhouette is redrawn and the gap closes.
  draw.stroke.points.resize(5, 2);
  for (int k = 0; k < 5; ++k) draw.stroke.points.row(k) = (g.a + (g.b - g.a) * (k / 4.0)).transpose();
  post(draw);
  CHECK(v.message == "redrew the silhouette");
  CHECK(v.gaps.empty());
  CHECK(v.state.wrinkles.empty());
}
