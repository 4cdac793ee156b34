// The one input path of the desktop app: GLFW callbacks and replayed
// recordings push the same Event values into one EventQueue, and the frame
// takes them from there (style.md, Polyscope's way), so a recording drives
// the real window: buttons, tools and strokes alike.
//
// Recording file (JSON, nlohmann-json; written by --record, read by --replay):
//   {"format": "sketch2face-events", "version": 1, "window": [1600, 900],
//    "events": [{"type": "move", "frame": 3, "t": 0.05, "x": 812, "y": 140}, ...]}
// Types: move (x, y), button (button 0..2, action 1 press / 0 release, mods),
// both with an optional "pressure" in [0, 1] when a pen reported it (absent:
// a mouse, or recordings made before pressure was read),
// key (key: GLFW key code, action 1 press / 0 release / 2 repeat, mods),
// char (codepoint), scroll (dx, dy), resize (w, h), close, wait (seconds: the
// replay clock moves on that far, e.g. to reach the kiosk's idle reset).
#pragma once
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace s2f::desktop {

enum class EventType { move, button, key, character, scroll, resize, close, wait };
const char* event_type_name(EventType t);

struct Event {
  EventType type = EventType::move;
  long frame = 0;           // frame it arrived in (recording: groups replayed per frame)
  double t = 0;             // seconds since the app started
  double x = 0, y = 0;      // move: window pixels; scroll: dx, dy
  int button = 0;           // button: 0 left, 1 right, 2 middle
  int action = 0;           // button, key: 1 press, 0 release, 2 repeat
  int key = 0;              // key: GLFW key code
  int mods = 0;             // button, key: GLFW modifier bits (1 shift, 2 control, 4 alt)
  uint32_t codepoint = 0;   // character
  int width = 0, height = 0;  // resize
  double seconds = 0;       // wait
  double pressure = -1;     // move, button: pen pressure in [0, 1]; -1 when the device reports none
};

constexpr int kModShift = 1, kModControl = 2, kModAlt = 4;

// FIFO of events. Used from the UI thread only (GLFW calls back on it).
struct EventQueue {
  std::deque<Event> events;
  void push(const Event& e) { events.push_back(e); }
  bool empty() const { return events.empty(); }
  size_t size() const { return events.size(); }
  // Takes the front event; false when empty.
  bool pop(Event& e);
};

// Takes the events of one frame from `q` in order: all pointer moves,
// characters and scrolls up to and including the first button or key event,
// which ends the frame, so a press and its release never fall into one frame
// (Dear ImGui sees button and key state once per frame).
std::vector<Event> event_queue_take_frame(EventQueue& q);

// Recordings.
struct Recording {
  int width = 1600, height = 900;  // window size it was made in
  std::vector<Event> events;
};
std::string recording_dump(const Recording& r);
// Strict: unknown types, missing or wrong-typed fields, non-finite numbers,
// events out of time order and more than kMaxRecordingEvents are refused.
constexpr size_t kMaxRecordingEvents = 1000000;
bool recording_parse(const std::string& text, Recording& r, std::string& error);
bool recording_read(const std::string& path, Recording& r, std::string& error);
bool recording_write(const std::string& path, const Recording& r, std::string& error);

}  // namespace s2f::desktop
