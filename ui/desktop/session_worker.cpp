#include "ui/desktop/session_worker.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "engine/pictures.h"
#include "engine/session_file.h"
#include "engine/text_file.h"

namespace s2f::desktop {

namespace {

using engine::Session;
using engine::SessionMode;

const char* const kKindNames[] = {"draw", "erase", "brush", "lasso", "bulge", "mode", "view", "undo", "redo",
                                  "clear", "template", "new", "open", "save", "export", "discard autosave",
                                  "recover"};

// The gesture the last session_draw in refinement applied, from its log entry.
std::string applied_gesture(const Session& s, size_t ops_before) {
  if (s.log.size() <= ops_before) return "";
  const engine::SessionOp& op = s.log.back();
  if (op.kind == engine::SessionOpKind::gesture) return engine::gesture_name(engine::Gesture(op.gesture));
  if (op.kind == engine::SessionOpKind::undo) return "left arrow: undo";
  if (op.kind == engine::SessionOpKind::redo) return "right arrow: redo";
  return "";
}

// Beside a saved session: the picture's state, or none (a stale one removed).
// A failed write is said after the save's own message; the session is saved.
void keep_picture_state(const std::string& session, const std::string& state, std::string& message, bool& is_error) {
  const std::string path = picture_state_path(session);
  if (state.empty()) {
    std::remove(path.c_str());
    return;
  }
  std::string error;
  if (!engine::write_text_file(path, state, error))
    message += "; the picture to trace is not kept beside it: " + error, is_error = true;
}

void publish(SessionWorker& w, const Eigen::MatrixXd* V_before, const std::string& message, bool is_error,
             const std::string& gesture, double ms) {
  const Session& s = w.session;
  std::lock_guard<std::mutex> lock(w.mutex);
  SessionView& v = w.view;
  ++v.version;
  v.state = s.state;
  v.N = s.N;
  if (V_before) v.V_before = *V_before;
  if (v.V_before.rows() != s.state.V.rows()) v.V_before = s.state.V;
  v.can_undo = !s.undo_stack.empty();
  v.can_redo = !s.redo_stack.empty();
  v.ops = s.log.size();
  v.dirty = s.log.size() != w.saved_ops;
  v.mesh_hash = engine::session_mesh_hash(s.state.V);
  v.gaps = engine::session_gaps(s);
  v.snap_gap_px = s.snap_gap_px;
  v.session_path = w.session_path;
  v.last_ms = ms;
  if (!message.empty()) {
    v.message = message, v.message_is_error = is_error, ++v.message_serial;
    if (v.recent_messages.size() >= SessionView::kRecentMessages) v.recent_messages.erase(v.recent_messages.begin());
    v.recent_messages.push_back({v.message_serial, message, is_error});
  }
  if (!gesture.empty()) v.gesture = gesture, ++v.gesture_serial;
}

void run(SessionWorker* w) {
  lower_thread_priority();
  std::string error;
  const bool loaded = engine::session_engine_load(w->config.model_dir, w->config.weights_dir, w->engine, error);
  if (loaded) {
    engine::session_start(w->engine, w->session);
    w->session.autosave_path = w->config.autosave_path;
    publish(*w, nullptr, "ready: draw a face on the canvas", false, "", 0);
  }
  if (loaded && w->config.live) engine::live_start(*w->config.live);  // inherits this thread's priority
  {
    std::lock_guard<std::mutex> lock(w->mutex);
    w->view.loading = false;
    w->view.live_ready = loaded && w->config.live;
    if (!loaded) w->view.load_error = error, ++w->view.version;
  }
  w->done.notify_all();
  std::unique_lock<std::mutex> lock(w->mutex);
  for (;;) {
    w->wake.wait(lock, [&] { return w->stopping || !w->queue.empty(); });
    if (w->stopping) return;
    UiCommand c = std::move(w->queue.front());
    w->queue.pop_front();
    w->running = true;
    lock.unlock();
    std::string message, gesture;
    bool is_error = false;
    const auto t0 = std::chrono::steady_clock::now();
    if (!loaded) {
      message = "the engine did not load: " + error, is_error = true;
      publish(*w, nullptr, message, is_error, "", 0);
    } else {
      const Eigen::MatrixXd before = w->session.state.V;
      run_ui_command(w->session, c, w->config.autosave_path, message, is_error, gesture);
      // A failed open leaves the work as it was, saved or not.
      if (c.kind == UiCommand::new_session || c.kind == UiCommand::from_template ||
          ((c.kind == UiCommand::open || c.kind == UiCommand::save) && !is_error))
        w->saved_ops = w->session.log.size();
      if ((c.kind == UiCommand::open || c.kind == UiCommand::save) && !is_error) w->session_path = c.path;
      if (c.kind == UiCommand::save && !is_error) keep_picture_state(c.path, c.picture_state, message, is_error);
      if (c.kind == UiCommand::open && !is_error) {
        std::string text, unused;
        if (!engine::read_text_file(picture_state_path(c.path), text, unused)) text.clear();  // none beside it
        std::lock_guard<std::mutex> guard(w->mutex);
        w->view.opened_picture_state = text, ++w->view.opened_serial;
      }
      if (c.kind == UiCommand::new_session || c.kind == UiCommand::from_template) w->session_path.clear();
      // Recovered work was never saved: no file name (Save asks for one, and
      // never writes over the autosave), and closing asks first.
      if (c.kind == UiCommand::recover && !is_error) w->saved_ops = 0, w->session_path.clear();
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const bool moved = before.rows() != w->session.state.V.rows() || before != w->session.state.V;
      publish(*w, moved ? &before : nullptr, message, is_error, gesture, ms);
    }
    lock.lock();
    w->running = false;
    w->done.notify_all();
  }
}

}  // namespace

const char* ui_command_name(UiCommand::Kind k) { return kKindNames[int(k)]; }

std::string gesture_title(const std::string& g) {
  if (g == "line") return "line: move the marked handles";
  if (g == "region") return "lasso: region of interest";
  for (const char* kind : {"up_roll_", "down_roll_"}) {
    const size_t n = std::strlen(kind);
    if (g.size() == n + 1 && g.compare(0, n, kind) == 0 && g[n] >= '1' && g[n] <= '3') {
      const bool up = kind[0] == 'u';
      return std::string(up ? "bulge x" : "depress x") + g[n] + (up ? " (up roll, " : " (down roll, ") + g[n] +
             (g[n] == '1' ? " loop)" : " loops)");
    }
  }
  return g;  // "left arrow: undo", "right arrow: redo" are already words
}

std::string picture_state_path(const std::string& session_path) {
  return session_path.empty() ? "" : session_path + ".picture.json";
}

std::string user_message(const std::string& m) {
  size_t k = 0;
  while (k < m.size() && ((m[k] >= 'a' && m[k] <= 'z') || (m[k] >= '0' && m[k] <= '9') || m[k] == '_')) ++k;
  const bool function_name = k > 0 && m.find('_') < k && m.compare(k, 2, ": ") == 0;
  return function_name ? m.substr(k + 2) : m;
}

void lower_thread_priority() {
#if defined(__linux__)
  // Linux keeps a nice value per thread; raising it needs no privilege.
  const id_t tid = id_t(syscall(SYS_gettid));
  setpriority(PRIO_PROCESS, tid, std::min(19, getpriority(PRIO_PROCESS, tid) + 8));
#endif
}

namespace {

// A curve's name as the user reads it: "eye_left_upper" -> "eye left upper".
std::string curve_title(int curve) {
  std::string n = engine::session_label_name(curve);
  for (char& ch : n)
    if (ch == '_') ch = ' ';
  return n;
}

using Erased = std::vector<std::vector<uint8_t>>;  // per curve, 1 where a vertex is in a gap

Erased erased_of(const engine::SessionState& st) {
  Erased e;
  for (const engine::FollowUpCurve& c : st.curves) e.push_back(c.erased);
  return e;
}

// The first curve whose gaps changed (-1: none).
int changed_curve(const Erased& before, const Erased& after) {
  for (size_t c = 0; c < before.size() && c < after.size(); ++c)
    if (before[c] != after[c]) return int(c);
  return -1;
}

// Follow-up strokes either fill a gap or become wrinkle lines; say which, and
// when a redraw missed the gaps say why, so it is not taken for a lost stroke.
bool follow_up_draw(Session& s, const engine::Stroke& stroke, std::string& message, std::string& error) {
  const Erased before = erased_of(s.state);
  const bool had_gaps = !engine::session_gaps(s).empty();
  if (!engine::session_draw(s, stroke, error)) return false;
  const int c = changed_curve(before, erased_of(s.state));
  if (c >= 0) {
    message = "redrew the " + curve_title(c);
  } else if (!had_gaps) {
    message = "drew a wrinkle line";
  } else {
    char b[200];
    std::snprintf(b, sizeof b,
                  "drew a wrinkle line: its ends were not within %.0f px of a gap's ends (the circles); "
                  "Ctrl+Z, then draw from one circle to the other to redraw the curve",
                  s.snap_gap_px);
    message = b;
  }
  return true;
}

// What a follow-up erase took, and how to draw it back.
std::string follow_up_erased(const Erased& before, size_t wrinkles_before, const engine::SessionState& after) {
  if (after.wrinkles.size() < wrinkles_before) return "erased a wrinkle line";
  const int c = changed_curve(before, erased_of(after));
  if (c < 0) return "erased";
  const std::vector<uint8_t>& now = after.curves[size_t(c)].erased;
  if (std::all_of(now.begin(), now.end(), [](uint8_t e) { return e != 0; }))
    return "erased the " + curve_title(c) + ": draw it again along its grey line";
  return "erased part of the " + curve_title(c) + ": draw from one circle to the other to redraw it";
}

}  // namespace

bool run_ui_command(Session& s, const UiCommand& c, const std::string& autosave_path, std::string& message,
                    bool& is_error, std::string& gesture) {
  std::string error;
  bool ok = false;
  const size_t ops_before = s.log.size();
  switch (c.kind) {
    case UiCommand::draw:
      if (s.state.mode == SessionMode::follow_up) {
        ok = follow_up_draw(s, c.stroke, message, error);
        break;
      }
      ok = engine::session_draw(s, c.stroke, error);
      break;
    case UiCommand::erase: {
      const Erased before = erased_of(s.state);
      const size_t wrinkles = s.state.wrinkles.size();
      ok = engine::session_erase(s, c.stroke.points, c.radius, error);
      if (ok && s.state.mode == SessionMode::follow_up) message = follow_up_erased(before, wrinkles, s.state);
      break;
    }
    case UiCommand::brush: ok = engine::session_brush(s, c.stroke, c.radius, c.erase_selection, error); break;
    case UiCommand::lasso: ok = engine::session_lasso(s, c.stroke, error); break;
    case UiCommand::bulge: ok = engine::session_bulge(s, c.strength, error); break;
    case UiCommand::set_mode:
      ok = engine::session_set_mode(s, c.mode, error);
      if (ok)
        message = c.mode == SessionMode::initial     ? "initial sketching: each stroke makes a new face"
                  : c.mode == SessionMode::follow_up ? "follow-up sketching: erase part of a curve, then redraw it"
                                                     : "refinement: draw a gesture (F1 lists them), or mark handles "
                                                       "with the brush (B) and bulge (U) or depress (D) them";
      break;
    case UiCommand::set_view:
      ok = engine::session_set_view(s, c.yaw, error);
      if (ok) {
        char b[120];
        const char* view = c.yaw == 0 ? "front view" : c.yaw == 90 ? "side view" : "turned view";
        if (s.state.mode == SessionMode::refine)
          std::snprintf(b, sizeof b, "%s: a line gesture with no handles marked pulls the silhouette seen here", view);
        else
          std::snprintf(b, sizeof b, "%s (refinement edits the face in it; sketching stays in the front view)", view);
        message = b;
      }
      break;
    case UiCommand::undo: ok = engine::session_undo(s, error); break;
    case UiCommand::redo: ok = engine::session_redo(s, error); break;
    case UiCommand::clear: {
      const bool initial = s.state.mode == SessionMode::initial;
      const size_t n = initial ? s.state.strokes.size() : s.state.wrinkles.size();
      ok = engine::session_clear(s, error);  // one operation: one undo brings them back
      if (ok)
        message = "cleared " + std::to_string(n) + (initial ? " stroke" : " wrinkle line") + (n == 1 ? "" : "s") +
                  " (Ctrl+Z brings them back)";
      break;
    }
    case UiCommand::new_session:
    case UiCommand::from_template:
      engine::session_start(*s.engine, s);
      s.autosave_path = autosave_path;
      // The autosave held the work just discarded: a crash now must not offer it back.
      if (!autosave_path.empty()) std::remove(autosave_path.c_str());
      ok = true;
      if (c.kind == UiCommand::from_template) ok = engine::session_set_mode(s, SessionMode::follow_up, error);
      message = c.kind == UiCommand::new_session ? "new session" : "started from the template face (follow-up mode)";
      break;
    case UiCommand::open:
      ok = engine::session_load(*s.engine, c.path, s, error);
      // The opened file is the work now; the autosave held what it replaced.
      if (ok && !autosave_path.empty()) std::remove(autosave_path.c_str());
      if (ok) message = "opened " + c.path + " (" + std::to_string(s.log.size()) + " operations)";
      else {
        // The reader's message may begin with the path already: say it once.
        const std::string own = c.path + ": ";
        if (error.compare(0, own.size(), own) == 0) error = error.substr(own.size());
        error = "could not open " + c.path + ": " + error + " (the current work stays open)";
      }
      break;
    case UiCommand::save:
      ok = engine::session_save(s, c.path, error);
      if (ok) message = "saved " + c.path;
      break;
    case UiCommand::export_mesh:
      ok = engine::write_face_mesh(c.path, s.state.V, s.engine->infer.model.F, error);
      if (ok) message = "exported " + c.path;
      break;
    case UiCommand::recover:
      ok = engine::session_load(*s.engine, c.path, s, error);
      if (ok)
        message = "recovered " + std::to_string(s.log.size()) + (s.log.size() == 1 ? " operation" : " operations") +
                  " from " + c.path + " (not saved yet)";
      else error = "could not recover " + c.path + ": " + error + " (a blank canvas instead)";
      break;
    case UiCommand::discard_autosave:
      if (!autosave_path.empty()) std::remove(autosave_path.c_str());
      ok = true;
      break;
  }
  if (s.state.mode == SessionMode::refine && c.kind == UiCommand::draw && ok) {
    gesture = applied_gesture(s, ops_before);
    if (message.empty()) message = "gesture: " + gesture_title(gesture);
  }
  if (!ok) {
    is_error = true;
    message = error.empty() ? std::string(ui_command_name(c.kind)) + ": refused" : error;
  } else if (message.empty()) {
    message = std::string(ui_command_name(c.kind)) + " done";
  }
  return ok;
}

SessionWorker::~SessionWorker() { worker_stop(*this); }

void worker_start(SessionWorker& w, const WorkerConfig& config) {
  if (w.thread.joinable()) return;
  w.config = config;
  w.stopping = false;
  w.thread = std::thread(run, &w);
}

void worker_post(SessionWorker& w, const UiCommand& c) {
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    w.queue.push_back(c);
  }
  w.wake.notify_all();
}

bool worker_take_view(SessionWorker& w, SessionView& view) {
  std::lock_guard<std::mutex> lock(w.mutex);
  if (w.view.version == view.version && w.view.loading == view.loading) return false;
  view = w.view;
  return true;
}

bool worker_idle(SessionWorker& w) {
  std::lock_guard<std::mutex> lock(w.mutex);
  return !w.view.loading && w.queue.empty() && !w.running;
}

void worker_wait_idle(SessionWorker& w) {
  std::unique_lock<std::mutex> lock(w.mutex);
  w.done.wait(lock, [&] { return !w.view.loading && w.queue.empty() && !w.running; });
}

void worker_stop(SessionWorker& w) {
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    w.stopping = true;
  }
  w.wake.notify_all();
  if (w.thread.joinable()) w.thread.join();
}

}  // namespace s2f::desktop
