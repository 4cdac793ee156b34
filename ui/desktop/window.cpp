// The window: GLFW and GL 3.3 core, Dear ImGui's OpenGL 3 renderer backend,
// and the main loop. GLFW's callbacks only push events into the one queue;
// replays push recorded events into the same queue (events.h).
//
// Sections: callbacks | replay driver | screenshot and stats | main loop.
//
// Pen pressure: GLFW 3.3 has none, so a PenSource (pen_pressure.h; X11:
// XInput 2 raw events on a second connection) is drained before each pointer
// event is pushed, and the event carries the pressure of the device that
// moved last (none for a mouse).
//
// Start-up keeps every frame short too: the engine loads on the worker thread
// while the window draws its loading state, the renderer's shader variants
// are built before the first frame, and --frame-stats reports the start-up
// frames (until the engine is loaded and its first face drawn) apart.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "engine/pictures.h"
#include "ui/desktop/pen_pressure.h"
#include "ui/desktop/ui_main.h"

namespace s2f::desktop {

namespace {

using Clock = std::chrono::steady_clock;

// ---- callbacks

struct Input {
  EventQueue queue;
  bool replaying = false;   // live input is ignored while a recording drives the window
  long frame = 0;
  double now = 0;
  std::string glfw_error;
  PenSource* pen = nullptr;  // none: no pressure on this platform
};

Input* input_of(GLFWwindow* w) { return static_cast<Input*>(glfwGetWindowUserPointer(w)); }

void push(GLFWwindow* w, Event e, bool always = false) {
  Input* in = input_of(w);
  if (in->replaying && !always) return;
  e.frame = in->frame, e.t = in->now;
  in->queue.push(e);
}

// The pen's pressure for a pointer event GLFW just reported: the pen's own
// events for it arrived before it (the server sends raw events first).
double pen_pressure(GLFWwindow* w) {
  PenSource* pen = input_of(w)->pen;
  if (!pen) return -1;
  pen->poll();
  return pen->pressure();
}

void on_cursor(GLFWwindow* w, double x, double y) {
  Event e;
  e.type = EventType::move, e.x = x, e.y = y, e.pressure = pen_pressure(w);
  push(w, e);
}
void on_button(GLFWwindow* w, int button, int action, int mods) {
  Event e;
  e.type = EventType::button, e.button = button, e.action = action == GLFW_PRESS, e.mods = mods;
  e.pressure = pen_pressure(w);
  push(w, e);
}
void on_scroll(GLFWwindow* w, double dx, double dy) {
  Event e;
  e.type = EventType::scroll, e.x = dx, e.y = dy;
  push(w, e);
}
void on_key(GLFWwindow* w, int key, int, int action, int mods) {
  Event e;
  e.type = EventType::key, e.key = key, e.mods = mods;
  e.action = action == GLFW_PRESS ? 1 : action == GLFW_REPEAT ? 2 : 0;
  push(w, e);
}
void on_char(GLFWwindow* w, unsigned cp) {
  Event e;
  e.type = EventType::character, e.codepoint = cp;
  push(w, e);
}
void on_size(GLFWwindow* w, int width, int height) {
  if (width <= 0 || height <= 0) return;  // minimised
  Event e;
  e.type = EventType::resize, e.width = width, e.height = height;
  push(w, e, true);
}
void on_close(GLFWwindow* w) {
  glfwSetWindowShouldClose(w, GLFW_FALSE);  // the app decides (unsaved work, kiosk)
  Event e;
  e.type = EventType::close;
  push(w, e, true);
}

// ---- replay driver

struct Replay {
  Recording rec;
  size_t next = 0;
  double clock = 0;
  bool done() const { return next >= rec.events.size(); }
};

bool live_idle(engine::LiveUpdater& l) {
  std::lock_guard<std::mutex> lock(l.mutex);
  return !l.pending && l.computed + l.failed + l.dropped >= l.posted;
}

// Pushes the next recorded frame's events once the engine has caught up, so
// every recorded event meets the session state it met when recorded.
void replay_step(Replay& r, Input& in, App& app) {
  if (r.done() || !in.queue.empty() || !worker_idle(*app.worker)) return;
  {
    std::lock_guard<std::mutex> lock(app.worker->mutex);
    // The frame has not drawn the newest view yet (nor seen the engine loaded):
    // recorded input waits for the engine rather than meeting a loading window.
    if (app.worker->view.version != app.view.version || app.worker->view.loading != app.view.loading) return;
  }
  const long frame = r.rec.events[r.next].frame;
  while (!r.done() && r.rec.events[r.next].frame == frame) {
    const Event& e = r.rec.events[r.next++];
    r.clock = std::max(r.clock, e.t);
    if (e.type == EventType::wait) r.clock += e.seconds;
    in.queue.push(e);
  }
}

// ---- screenshot and stats

bool save_screenshot(int w, int h, const std::string& path, std::string& error) {
  engine::Image img(w, h, 3, 0);
  std::vector<uint8_t> rows(size_t(w) * h * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  for (int y = 0; y < h; ++y)  // GL's rows run bottom up
    std::copy_n(rows.data() + size_t(h - 1 - y) * w * 3, size_t(w) * 3, img.at(0, y));
  return engine::write_image(path, img, error);
}

// Frame times (ms), every frame from the first. Start-up: the frames until the
// engine has loaded and its first face is drawn (the first mesh upload and
// draw included); engine busy: later frames drawn while the worker ran a command.
struct FrameStats {
  std::vector<float> all, startup, busy, ui;  // ui: building the frame (app_frame), without ImGui's GL drawing and the swap
  double first_frame_ms = 0;  // from the window's creation to the first frame shown (GL set-up, shader variants)
  double ready_ms = 0;        // from the window's creation to the end of the start-up frames
  long worst_frame = -1;
};

double percentile(std::vector<float> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

bool write_text(const std::string& path, const std::string& text, std::string& error) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  if (!f.flush()) return error = path + ": cannot write", false;
  return true;
}

bool file_exists(const std::string& p) {
  struct stat st;
  return !p.empty() && stat(p.c_str(), &st) == 0;
}

}  // namespace

std::string default_autosave_path() {
  if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x) return std::string(x) + "/sketch2face/autosave.json";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.local/state/sketch2face/autosave.json";
  return "";
}

// ---- main loop

int ui_run(const UiOptions& o) {
  Replay replay;
  std::string error;
  if (!o.replay_path.empty() && !recording_read(o.replay_path, replay.rec, error)) {
    std::fprintf(stderr, "sketch2face ui: %s\n", error.c_str());
    return 3;
  }
  bool replaying = !o.replay_path.empty();
  Input in;
  in.replaying = replaying;
  glfwSetErrorCallback([](int, const char* d) { std::fprintf(stderr, "sketch2face ui: GLFW: %s\n", d); });
  if (!glfwInit()) {
    std::fprintf(stderr, "sketch2face ui: cannot open a window (no display? set DISPLAY, or run under xvfb-run); "
                         "the headless commands (sketch2face session, infer, demo) need none\n");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  // Hidden until the GL set-up below is done, so the window never shows a
  // frame that takes long: it appears with its first frame.
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  int width = replaying ? replay.rec.width : o.width, height = replaying ? replay.rec.height : o.height;
  GLFWmonitor* monitor = nullptr;
  if (o.app.kiosk && (monitor = glfwGetPrimaryMonitor())) {
    const GLFWvidmode* mode = glfwGetVideoMode(monitor);
    width = mode->width, height = mode->height;
  }
  const auto t_window = Clock::now();
  GLFWwindow* win = glfwCreateWindow(width, height, "sketch2face", monitor, nullptr);
  if (!win) {
    std::fprintf(stderr, "sketch2face ui: cannot create an OpenGL 3.3 core window\n");
    glfwTerminate();
    return 1;
  }
  glfwSetWindowUserPointer(win, &in);
  std::string why;
  std::unique_ptr<PenSource> pen = pen_source_open(why);
  in.pen = pen.get();
  std::printf("sketch2face ui: pen pressure: %s\n", pen ? pen->summary().c_str() : ("none, " + why).c_str());
  std::fflush(stdout);
  std::string pen_summary = pen ? pen->summary() : "";
  glfwMakeContextCurrent(win);
  glfwSwapInterval(replaying || o.frame_stats ? 0 : 1);
  glfwSetCursorPosCallback(win, on_cursor);
  glfwSetMouseButtonCallback(win, on_button);
  glfwSetScrollCallback(win, on_scroll);
  glfwSetKeyCallback(win, on_key);
  glfwSetCharCallback(win, on_char);
  glfwSetWindowSizeCallback(win, on_size);
  glfwSetWindowCloseCallback(win, on_close);

  ImGui::CreateContext();
  App app;
  app.opt = o.app;
  if (!(app.opt.ui_scale > 0)) {
    float sx = 1, sy = 1;
    glfwGetWindowContentScale(win, &sx, &sy);
    app.opt.ui_scale = std::clamp(std::max(sx, sy), 1.f, 4.f);
  }
  app.opt.replay = replaying;
  glfwGetWindowSize(win, &app.width, &app.height);
  app_init(app);
  // The engine loads on the worker thread from now on, beside the GL set-up.
  SessionWorker worker;
  app.worker = &worker;
  worker_start(worker, {o.model_dir, o.weights_dir, o.autosave_path, o.app.live ? &app.live : nullptr});
  // An autosave file at start is a session that was not closed (a clean close
  // removes it): offered for recovery. Replays have none unless --autosave is given.
  if (file_exists(o.autosave_path)) app.opt.recover_path = o.autosave_path, app.dialog = Dialog::recover;
  else if (!o.autosave_path.empty()) std::remove(picture_state_path(o.autosave_path).c_str());  // no work to go with
  // GL set-up while the window is hidden: Dear ImGui's program and font
  // texture, the renderer's passes drawn once (renderer_gl.cpp, warm_up).
  ImGui_ImplOpenGL3_Init("#version 330 core");
  ImGui_ImplOpenGL3_CreateDeviceObjects();
  std::unique_ptr<FaceRenderer> renderer = make_gl_renderer(error);
  if (!renderer) std::fprintf(stderr, "sketch2face ui: no 3D view: %s\n", error.c_str());
  app.renderer = renderer.get();
  if (!o.reference_path.empty()) app_show_reference(app, o.reference_path, o.reference);
  if (!o.open_path.empty()) {
    UiCommand c;
    c.kind = UiCommand::open, c.path = o.open_path;
    worker_post(worker, c);
  }

  Recording record;
  record.width = app.width, record.height = app.height;
  FrameStats stats;
  bool started = false;  // the start-up frames are over
  const auto t0 = Clock::now();
  auto last = t0, last_drawn = t0;
  int settle = 0;
  int rc = 0;
  for (;;) {
    const auto start = Clock::now();
    const double wall = std::chrono::duration<double>(start - t0).count();
    in.now = replaying ? replay.clock : wall;
    if (pen) {
      // Drained every frame, so devices plugged in or out are seen while idle too.
      pen->poll();
      if (pen->summary() != pen_summary) {
        pen_summary = pen->summary();
        std::printf("sketch2face ui: pen pressure: %s\n", pen_summary.c_str());
        std::fflush(stdout);
      }
    }
    glfwPollEvents();
    if (replaying) {
      replay_step(replay, in, app);
      in.now = replay.clock;
      if (wall > o.replay_timeout_s) {
        std::fprintf(stderr, "sketch2face ui: the replay did not finish in %.0f s\n", o.replay_timeout_s);
        rc = 1;
        break;
      }
    }
    // Live use: a frame with nothing new (no input, no new face, no live
    // preview, no stroke in progress) is not drawn, which leaves the CPU to
    // the engine; messages that time out are redrawn within a quarter second.
    if (!replaying && in.queue.empty() && !app.tools.drawing && app.dialog == Dialog::none &&
        std::chrono::duration<double>(start - last_drawn).count() < 0.25) {
      bool news = false;
      {
        std::lock_guard<std::mutex> lock(worker.mutex);
        news = worker.view.version != app.view.version || worker.view.loading != app.view.loading;
      }
      if (!news && app.view.live_ready) {
        std::lock_guard<std::mutex> lock(app.live.mutex);
        news = app.live.fresh;
      }
      if (!news) {
        glfwWaitEventsTimeout(1.0 / 60);
        continue;
      }
    }
    last_drawn = start;
    const std::vector<Event> events = event_queue_take_frame(in.queue);
    if (!o.record_path.empty())
      for (const Event& e : events) record.events.push_back(e);
    const bool engine_busy = !worker_idle(worker) || !live_idle(app.live);  // a command, or a live face
    ImGui_ImplOpenGL3_NewFrame();  // builds the font texture on the first frame
    const auto ui_start = Clock::now();
    app_frame(app, events, in.now, std::chrono::duration<double>(start - last).count());
    const double ui = std::chrono::duration<double, std::milli>(Clock::now() - ui_start).count();
    last = start;
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(win, &fw, &fh);
    glViewport(0, 0, fw, fh);
    glClearColor(0.1f, 0.1f, 0.12f, 1.f);
    glClear(GL_COLOR_BUFFER_BIT);
    const auto render_start = Clock::now();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    const double render = std::chrono::duration<double, std::milli>(Clock::now() - render_start).count();
    bool saved_shot = false;
    if (!app.screenshot_path.empty() && app.screenshot_wait-- <= 0) {  // after the dialog has gone
      saved_shot = true;
      if (save_screenshot(fw, fh, app.screenshot_path, error)) app_say(app, "saved " + app.screenshot_path);
      else app_say(app, error, true);
      app.screenshot_path.clear();
    }
    // A replay ends once the engine is idle and the newest view has been drawn twice.
    bool finished = false;
    if (replaying && replay.done() && in.queue.empty() && worker_idle(worker) && live_idle(app.live)) {
      std::lock_guard<std::mutex> lock(worker.mutex);
      const bool drawn = worker.view.version == app.view.version &&
                         (app.uploaded_version == app.view.version || !app.view.load_error.empty());
      settle = drawn ? settle + 1 : 0;
      finished = settle >= 2;
    }
    saved_shot = saved_shot || (finished && !o.screenshot_path.empty());
    if (finished && o.hold) {
      // The recording has run; the mouse and keyboard take over (a close is a normal close).
      if (!o.screenshot_path.empty() && !save_screenshot(fw, fh, o.screenshot_path, error))
        std::fprintf(stderr, "sketch2face ui: %s\n", error.c_str()), rc = 1;
      std::printf("sketch2face ui: the replay ended, the window stays open (--hold)\n");
      std::fflush(stdout);
      finished = false, replaying = in.replaying = app.opt.replay = false;
      replay.rec.events.clear(), replay.next = 0;
    }
    // A replay whose recording closes the window (Ctrl+Q) takes its screenshot at the close.
    const bool closing = replaying && app.should_close && !finished;
    if ((finished || closing) && !o.screenshot_path.empty() && !save_screenshot(fw, fh, o.screenshot_path, error)) {
      std::fprintf(stderr, "sketch2face ui: %s\n", error.c_str());
      rc = 1;
    }
    // The first frame is drawn while the window is hidden (Dear ImGui's and
    // the 3D pane's first draws); the window appears with it (the first swap
    // of a shown window is slow too, so that swap goes with it).
    if (in.frame == 0) glfwShowWindow(win);
    static const bool split = std::getenv("S2F_FRAME_SPLIT") != nullptr;  // development: GL work and swap apart
    if (split) {
      const auto g0 = Clock::now();
      glFinish();
      const auto g1 = Clock::now();
      glfwSwapBuffers(win);
      const auto g2 = Clock::now();
      if (in.frame % 60 == 0 || std::chrono::duration<double, std::milli>(g2 - start).count() > 40)
        std::fprintf(stderr, "frame %ld: total %.2f ms, before ui %.2f ms, ui %.2f ms, imgui draw calls %.2f ms, gl %.2f ms, swap %.2f ms, mesh uploads %ld%s\n",
                     in.frame, std::chrono::duration<double, std::milli>(g2 - start).count(),
                     std::chrono::duration<double, std::milli>(ui_start - start).count(), ui, render,
                     std::chrono::duration<double, std::milli>(g1 - g0).count(),
                     std::chrono::duration<double, std::milli>(g2 - g1).count(), app.mesh_uploads,
                     engine_busy ? ", engine busy" : "");
    } else {
      glfwSwapBuffers(win);
    }
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (in.frame == 0) {
      stats.first_frame_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_window).count();
    } else if (!saved_shot) {  // a frame that wrote a PNG is not one the user waits on
      if (stats.all.empty() || ms > *std::max_element(stats.all.begin(), stats.all.end())) stats.worst_frame = in.frame;
      stats.all.push_back(float(ms));
      stats.ui.push_back(float(ui));
      if (!started) {
        stats.startup.push_back(float(ms));
        // Over once the engine has loaded and its first face has been uploaded and drawn (or it failed to load).
        started = !app.view.loading && (app.uploaded_version == app.view.version || !app.view.load_error.empty() || !app.renderer);
        if (started) stats.ready_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_window).count();
        // A recording run says when input starts to count: before this the
        // canvas took no strokes, and a replay would meet the loaded engine.
        if (started && !replaying && !o.record_path.empty()) {
          std::printf("sketch2face ui: ready (the engine loaded in %.0f ms)\n", stats.ready_ms);
          std::fflush(stdout);
        }
      } else if (engine_busy) {
        stats.busy.push_back(float(ms));
      }
    }
    app.frame_ms.push_back(float(ms));
    if (app.frame_ms.size() > 600) app.frame_ms.erase(app.frame_ms.begin(), app.frame_ms.begin() + 300);
    ++in.frame;
    if (finished || app.should_close) break;
    // 60 frames a second at most; a replay runs as fast as the engine allows.
    const bool waiting = replaying && (!worker_idle(worker) || replay.done());
    if (!replaying || waiting) std::this_thread::sleep_until(start + std::chrono::microseconds(16667));
  }

  if (replaying && !app.view.load_error.empty()) {
    std::fprintf(stderr, "sketch2face ui: the face engine did not load: %s\n", app.view.load_error.c_str());
    rc = 1;
  }
  if (!o.layout_path.empty() && !write_text(o.layout_path, app_layout_json(app), error))
    std::fprintf(stderr, "sketch2face ui: %s\n", error.c_str()), rc = 1;
  // Files a replay asks for at its end, written by the worker like the app's own.
  auto run_final = [&](UiCommand::Kind kind, const std::string& path) {
    UiCommand c;
    c.kind = kind, c.path = path;
    worker_post(worker, c);
    worker_wait_idle(worker);
    SessionView v;
    worker_take_view(worker, v);
    if (v.message_is_error) std::fprintf(stderr, "sketch2face ui: %s\n", v.message.c_str()), rc = 1;
  };
  if (!o.save_session_path.empty() && app.view.load_error.empty()) run_final(UiCommand::save, o.save_session_path);
  if (!o.export_path.empty() && app.view.load_error.empty()) run_final(UiCommand::export_mesh, o.export_path);
  if (!o.record_path.empty() && !recording_write(o.record_path, record, error))
    std::fprintf(stderr, "sketch2face ui: %s\n", error.c_str()), rc = 1;
  if (o.frame_stats) {
    // One line of key=value pairs (ms), for people and scripts alike.
    const auto& f = stats;
    std::printf("frame-stats: frames=%zu median_ms=%.2f p99_ms=%.2f max_ms=%.2f worst_frame=%ld first_frame_ms=%.2f "
                "startup_frames=%zu startup_max_ms=%.2f ready_ms=%.0f busy_frames=%zu busy_median_ms=%.2f "
                "busy_p99_ms=%.2f busy_max_ms=%.2f ui_median_ms=%.2f ui_p99_ms=%.2f\n",
                f.all.size(), percentile(f.all, 0.5), percentile(f.all, 0.99), percentile(f.all, 1.0), f.worst_frame,
                f.first_frame_ms, f.startup.size(), percentile(f.startup, 1.0), f.ready_ms, f.busy.size(),
                percentile(f.busy, 0.5), percentile(f.busy, 0.99), percentile(f.busy, 1.0), percentile(f.ui, 0.5),
                percentile(f.ui, 0.99));
  }
  worker_stop(worker);
  engine::live_stop(app.live);
  renderer.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext();
  in.pen = nullptr;
  pen.reset();
  glfwDestroyWindow(win);
  glfwTerminate();
  return rc;
}

}  // namespace s2f::desktop
