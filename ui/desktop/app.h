// The desktop app's frame: events in, one Dear ImGui frame out. It keeps no
// model state (style.md, Dear ImGui's way): it draws the session worker's
// last published SessionView and sends UiCommands; what it keeps is the
// window's own state (tools, camera, panes, dialogs, clocks).
//
// Sections: app.cpp (state, events, actions, live preview, mesh sync),
// app_draw.cpp (toolbar, canvas, 3D pane, status line, dialogs, help).
// The window (window.cpp) owns GLFW and GL and calls app_frame once a frame;
// the tests call it with a mock renderer and no display.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/reference_image.h"
#include "engine/session_live.h"
#include "ui/desktop/events.h"
#include "ui/desktop/renderer.h"
#include "ui/desktop/session_worker.h"
#include "ui/desktop/shortcuts.h"
#include "ui/desktop/tools.h"

namespace s2f::desktop {

struct AppOptions {
  bool kiosk = false;
  double idle_reset_s = 90;       // kiosk: back to a blank canvas after this long without input
  std::string export_dir;         // kiosk: exports go here only (empty: exporting is off)
  bool replay = false;            // driven by a recording: deterministic clock, closing never asks
  // The autosave file a session that was not closed left behind: the app
  // opens with the recovery offer (Enter recovers it, N starts blank).
  std::string recover_path;
  bool live = true;               // live faces while a stroke is drawn
  float ui_scale = 0;             // controls and text; 0: the window's content scale (1 without one)
};

enum class Dialog { none, open, save, export_mesh, screenshot, reference, confirm_close, confirm_new, recover };

struct App {
  AppOptions opt;
  SessionWorker* worker = nullptr;
  FaceRenderer* renderer = nullptr;
  engine::LiveUpdater live;
  SessionView view;                   // the last view taken from the worker
  engine::SessionMode mode = engine::SessionMode::initial;  // as asked for (the view catches up)
  int width = 1600, height = 900;
  Panes panes = Panes::both;
  Layout layout;
  float toolbar_h = 0;                // the toolbar's rows last frame (they wrap when narrow)
  ToolState tools;
  Camera camera;
  DrawOptions draw;
  bool cmap_from_template = false;    // colour map: from the template instead of the last operation
  // Input.
  double mouse_x = -1, mouse_y = -1;
  enum class Drag { none, canvas, orbit, pan, reference } drag = Drag::none;
  double now = 0, last_input = 0;
  // Dialogs and panels.
  Dialog dialog = Dialog::none;
  bool dialog_opened = false;         // the ImGui popup was opened for `dialog`
  bool dialog_focus = false;          // the path field takes the keyboard on the next frame
  std::string popup_open;             // title of the ImGui popup now open ("" none)
  std::string dialog_path;
  Action confirm_action = Action::none;  // confirm_new: what the unsaved work would be discarded for
  bool help = false, frame_readout = false;
  // Initial mode: the template face's curves, faint, where and how large the
  // canvas expects a face (a drawing off that scale reads as a face of
  // another size).
  bool guide = true;
  // A picture to trace, under the strokes (Ctrl+I). The view's, not the
  // session's: the engine never sees it, and a saved session does not hold it.
  struct Reference {
    std::string path;
    int width = 0, height = 0;  // 0: none
    uintptr_t texture = 0;      // the renderer's (0 with the mock)
    double cx = 128, cy = 128;  // its centre on the canvas (canvas px)
    double scale = 1;           // canvas px per image px
    float opacity = 0.4f;
    bool shown = true;
    double changed_at = -1;  // app.now of a change not yet written beside the autosave (-1: none)
  } reference;
  float help_overflow = 0;  // how far the help's content ran past its window last frame (px; 0: all of it seen)
  std::map<std::string, float> panel_h;  // a panel's content height last frame (help, messages)
  // What the window does after the frame.
  bool should_close = false;
  std::string screenshot_path;        // non-empty: the window saves the frame there, then clears it
  int screenshot_wait = 0;            // frames to wait first (the dialog that asked closes)
  // Messages the app makes itself (screenshots, kiosk reset), shown like the worker's.
  std::string local_message;
  bool local_is_error = false;
  double local_until = 0;
  uint64_t seen_message = 0, seen_gesture = 0, seen_opened = 0;
  // Every message shown, newest last (the status line shows one for a few
  // seconds; F3 lists them all, so none is lost to a user who looked away).
  struct LoggedMessage {
    double at = 0;  // app.now when it came
    std::string text;
    bool error = false;
  };
  std::vector<LoggedMessage> message_log;
  bool messages = false;  // the message list is open
  double message_until = 0, gesture_until = 0;
  // Live preview and the mesh the renderer holds.
  uint64_t uploaded_version = ~uint64_t(0);
  bool preview_shown = false, draw_dirty = true;
  double last_live_post = -1;
  Eigen::Index live_points = 0;
  long mesh_uploads = 0;              // tests: how often the renderer got a mesh
  bool canvas_face_shown = false;     // refinement: the canvas shows the face in its view (tests, layout file)
  // Frame times (ms) the window measured, newest last; the readout shows them.
  std::vector<float> frame_ms;
  // Rectangles of named controls from the last frame (layout file, tests).
  std::map<std::string, Rect> controls;
  int exports = 0;
  bool kiosk_reset_done = false;      // tests: an idle reset happened
  long kiosk_resets = 0;
  bool imgui_ready = false;
};

// Sets up the ImGui context's input mapping and style (kiosk: larger). Call
// after ImGui::CreateContext.
void app_init(App& app);
// One frame: `events` (this frame's, from event_queue_take_frame) applied to
// ImGui and the tools, then the UI built and ImGui::Render called. `now` in
// seconds (the replay clock in replays).
void app_frame(App& app, const std::vector<Event>& events, double now, double dt);
// Asks to close (window close button, Ctrl+Q): closes, or asks first when the
// work is unsaved; never in kiosk mode.
void app_request_close(App& app);
void app_action(App& app, Action a);
// The same with the unsaved-work question already answered ("discard").
void app_action_discarding(App& app, Action a);
// The recovery offer's two answers (its buttons and keys): recover the
// autosave as unsaved work, or start blank and remove the autosave file.
void app_recover(App& app, bool accept);
void app_post(App& app, const UiCommand& c);
// Reads `path` as the picture to trace, fitted to the canvas; on failure the
// status line says why and the picture before stays.
bool app_load_reference(App& app, const std::string& path);
// The same with the picture already read (the command line reads it before the window opens).
void app_show_reference(App& app, const std::string& path, const engine::ReferenceImage& img);
// Scales the picture by 1.1^steps about canvas point (px, py).
void app_zoom_reference(App& app, double steps, double px, double py);
// The picture and its placement beside the autosave (AUTOSAVE.picture.json,
// "" without an autosave), so a recovered session gets its picture back;
// removed with the autosave. A change is written once the picture has kept
// still for kPictureStateDelay s (a drag or a turn of the wheel is one write,
// not one a frame); app_write_reference_state writes it now.
std::string app_picture_state_path(const App& app);
// The picture's state as JSON text ("" with no picture), and shown from such
// text (false, said on the status line, when it is not one or its picture
// does not read; `source` names where the text came from).
std::string app_reference_state(const App& app);
bool app_apply_reference_state(App& app, const std::string& text, const std::string& source);
constexpr double kPictureStateDelay = 0.3;
void app_reference_changed(App& app);
void app_write_reference_state(App& app);
// After the recovery offer was accepted: the picture the crashed run showed, where it lay.
void app_restore_reference(App& app);
// A clean close or a declined recovery: the autosave and the picture's state go.
void app_discard_autosave(App& app);
// A message of the app's own on the status line (screenshots, kiosk reset), logged with the worker's.
void app_say(App& app, const std::string& text, bool error = false);
// Adds a message to the log (at most kMessageLogSize kept).
void app_log_message(App& app, const std::string& text, bool error);
constexpr size_t kMessageLogSize = 200;
// The layout and controls as JSON (what the window tests read with a screenshot).
std::string app_layout_json(const App& app);
// Per-vertex displacement in [0, 1] (length of V - ref over its maximum, at least 0.3 cm).
std::vector<float> displacement_scalars(const Eigen::MatrixXd& V, const Eigen::MatrixXd& ref);
// Canvas points of vertices `ids` of V seen at `yaw` (the session's view convention).
Eigen::MatrixX2d project_to_canvas(const Eigen::MatrixXd& V, const std::vector<int>& ids, double yaw);

// Internal: app_draw.cpp.
void app_draw_ui(App& app);
void app_sync_mesh(App& app);

}  // namespace s2f::desktop
