// The engine off the UI thread. One worker thread owns the engine and the
// Session and runs the UI's commands in order; after each it publishes a
// SessionView (a copy of what the frame draws). The frame never waits: it
// draws the last published view until the next one is there.
//
//   SessionWorker w;  worker_start(w, {model_dir, weights_dir, autosave});
//   worker_post(w, cmd);                 // from the UI thread, never blocks on the engine
//   if (worker_take_view(w, view)) ...   // a newer view, copied under the lock
#pragma once
#include <Eigen/Core>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/session.h"
#include "engine/session_live.h"

namespace s2f::desktop {

// What the UI asks of the session. Stroke points are canvas pixels.
struct UiCommand {
  enum Kind {
    draw, erase, brush, lasso, bulge, set_mode, set_view, undo, redo,
    clear,          // erases every stroke (initial) or wrinkle (follow-up), one undoable step each
    from_template,  // a new session on the template face, in follow-up mode
    new_session, open, save, export_mesh,
    discard_autosave,  // removes the autosave file (a clean close, or recovery declined)
    recover,           // opens the autosave file `path` as unsaved work: no file name, dirty when it has ops
  };
  Kind kind = draw;
  engine::Stroke stroke;
  double radius = 0;
  bool erase_selection = false;   // brush: unmark
  int strength = 0;               // bulge: -3..3
  engine::SessionMode mode = engine::SessionMode::initial;
  double yaw = 0;
  std::string path;               // open, save, export_mesh, recover
  // save: the picture to trace and its place (the app's JSON text), written
  // beside the saved file (PATH.picture.json) once it is saved; "" removes one.
  std::string picture_state;
};
const char* ui_command_name(UiCommand::Kind k);
// Where the picture to trace is kept beside a session or autosave file: PATH.picture.json ("" for "").
std::string picture_state_path(const std::string& session_path);
// What a user reads for an applied gesture (SessionView::gesture holds the
// class name, e.g. "up_roll_2" -> "bulge x2 (up roll, 2 loops)").
std::string gesture_title(const std::string& gesture);
// An engine message as a user reads it: without the leading function name
// ("session_undo: nothing to undo" -> "nothing to undo").
std::string user_message(const std::string& message);

// What the frame draws: a copy of the session's state and facts about it.
struct SessionView {
  uint64_t version = 0;            // bumps with every publication
  bool loading = true;             // the engine is still loading
  std::string load_error;          // non-empty: the engine did not load (the window says why)
  engine::SessionState state;
  Eigen::MatrixXd N;               // #V by 3 normals of state.V
  Eigen::MatrixXd V_before;        // #V by 3 mesh before the last command that moved it
  bool can_undo = false, can_redo = false;
  size_t ops = 0;                  // operations in the session's log
  bool dirty = false;              // operations since the last new / open / save
  std::string session_path;        // the file it was opened from or saved to
  std::string message;             // the last command's result or refusal, for the status line
  bool message_is_error = false;
  uint64_t message_serial = 0;     // bumps with each message (the UI times its display)
  // The last messages with their serials, oldest first: the worker may run
  // several commands between two frames, and the UI's log keeps each one.
  struct Message {
    uint64_t serial = 0;
    std::string text;
    bool error = false;
  };
  std::vector<Message> recent_messages;  // at most kRecentMessages
  static constexpr size_t kRecentMessages = 32;
  std::string gesture;             // the last recognised gesture ("" none)
  uint64_t gesture_serial = 0;
  // open: the picture state found beside the file opened ("" none), for the
  // app to show; the serial bumps with each successful open.
  std::string opened_picture_state;
  uint64_t opened_serial = 0;
  std::vector<engine::SessionGap> gaps;  // follow-up: where a redrawn stroke snaps
  double snap_gap_px = 0;          // how near a gap's end a stroke must start or end
  uint64_t mesh_hash = 0;          // session_mesh_hash(state.V)
  double last_ms = 0;              // the last command's time
  bool live_ready = false;         // the live updater runs (posting to it is safe)
};

struct WorkerConfig {
  std::string model_dir, weights_dir;
  std::string autosave_path;       // empty: no autosave
  // Started by the worker thread once the engine is loaded, so it runs at the
  // worker's lower priority (null: no live previews).
  engine::LiveUpdater* live = nullptr;
};

struct SessionWorker {
  std::thread thread;
  std::mutex mutex;
  std::condition_variable wake, done;
  std::deque<UiCommand> queue;
  bool running = false;            // a command is being run
  bool stopping = false;
  SessionView view;                // published (guarded by mutex)
  WorkerConfig config;
  // Owned by the worker thread once started; `engine` is read-only and safe
  // to share (live previews) after view.loading turned false without an error.
  engine::SessionEngine engine;
  engine::Session session;
  size_t saved_ops = 0;            // log size at the last new / open / save
  std::string session_path;        // worker thread's; copied into the view
  SessionWorker() = default;
  SessionWorker(const SessionWorker&) = delete;
  SessionWorker& operator=(const SessionWorker&) = delete;
  ~SessionWorker();
};

void worker_start(SessionWorker& w, const WorkerConfig& config);
void worker_post(SessionWorker& w, const UiCommand& c);
// The published view when its version is newer than `view.version`.
bool worker_take_view(SessionWorker& w, SessionView& view);
// Nothing queued, nothing running, and the engine loaded (or failed to).
bool worker_idle(SessionWorker& w);
// Blocks until worker_idle (replays and tests only; the frame never calls it).
void worker_wait_idle(SessionWorker& w);
void worker_stop(SessionWorker& w);

// The worker and live threads run below the UI thread's priority (Linux: nice
// +8 for the calling thread; the networks' thread pool, made while loading,
// inherits it), so on a busy machine the frame gets the CPU first.
void lower_thread_priority();

// Runs one command on a session (what the worker thread does; tests call it
// directly). Sets `message` and returns whether the session changed.
bool run_ui_command(engine::Session& s, const UiCommand& c, const std::string& autosave_path,
                    std::string& message, bool& is_error, std::string& gesture);

}  // namespace s2f::desktop
