#include "ui/desktop/events.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "engine/text_file.h"

namespace s2f::desktop {

namespace {

using nlohmann::json;

const char* const kTypeNames[] = {"move", "button", "key", "char", "scroll", "resize", "close", "wait"};

bool type_parse(const std::string& name, EventType& t) {
  for (int k = 0; k < 8; ++k)
    if (name == kTypeNames[k]) return t = EventType(k), true;
  return false;
}

// Field readers: each refuses a missing, wrong-typed or non-finite value.
bool get_number(const json& o, const char* name, double& out, std::string& error) {
  auto it = o.find(name);
  if (it == o.end() || !it->is_number()) return error = std::string("missing number \"") + name + "\"", false;
  out = it->get<double>();
  if (!std::isfinite(out)) return error = std::string("\"") + name + "\" is not finite", false;
  return true;
}

bool get_int(const json& o, const char* name, long lo, long hi, long& out, std::string& error) {
  double d = 0;
  if (!get_number(o, name, d, error)) return false;
  if (d != std::floor(d) || d < lo || d > hi)
    return error = std::string("\"") + name + "\" must be an integer in [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "]",
           false;
  out = long(d);
  return true;
}

// The optional pen pressure of move and button events: absent is none.
bool get_pressure(const json& o, Event& e, std::string& error) {
  if (!o.contains("pressure")) return true;
  if (!get_number(o, "pressure", e.pressure, error)) return false;
  if (e.pressure < 0 || e.pressure > 1) return error = "\"pressure\" must be in [0, 1]", false;
  return true;
}

bool event_parse(const json& o, Event& e, std::string& error) {
  if (!o.is_object()) return error = "not an object", false;
  auto ty = o.find("type");
  if (ty == o.end() || !ty->is_string()) return error = "missing string \"type\"", false;
  if (!type_parse(ty->get<std::string>(), e.type)) return error = "unknown type \"" + ty->get<std::string>() + "\"", false;
  long v = 0;
  if (!get_int(o, "frame", 0, 1L << 40, e.frame, error) || !get_number(o, "t", e.t, error)) return false;
  if (e.t < 0) return error = "\"t\" is negative", false;
  switch (e.type) {
    case EventType::move:
      return get_number(o, "x", e.x, error) && get_number(o, "y", e.y, error) && get_pressure(o, e, error);
    case EventType::scroll:
      return get_number(o, "dx", e.x, error) && get_number(o, "dy", e.y, error);
    case EventType::button:
      if (!get_int(o, "button", 0, 7, v, error)) return false;
      e.button = int(v);
      if (!get_int(o, "action", 0, 1, v, error)) return false;
      e.action = int(v);
      if (!get_int(o, "mods", 0, 255, v, error)) return false;
      e.mods = int(v);
      return get_pressure(o, e, error);
    case EventType::key:
      if (!get_int(o, "key", -1, 511, v, error)) return false;
      e.key = int(v);
      if (!get_int(o, "action", 0, 2, v, error)) return false;
      e.action = int(v);
      if (!get_int(o, "mods", 0, 255, v, error)) return false;
      e.mods = int(v);
      return true;
    case EventType::character:
      if (!get_int(o, "codepoint", 1, 0x10FFFF, v, error)) return false;
      e.codepoint = uint32_t(v);
      return true;
    case EventType::resize:
      if (!get_int(o, "w", 1, 16384, v, error)) return false;
      e.width = int(v);
      if (!get_int(o, "h", 1, 16384, v, error)) return false;
      e.height = int(v);
      return true;
    case EventType::close: return true;
    case EventType::wait:
      if (!get_number(o, "seconds", e.seconds, error)) return false;
      if (e.seconds < 0 || e.seconds > 86400) return error = "\"seconds\" must be in [0, 86400]", false;
      return true;
  }
  return error = "unknown type", false;
}

json event_json(const Event& e) {
  json o = {{"type", event_type_name(e.type)}, {"frame", e.frame}, {"t", e.t}};
  switch (e.type) {
    case EventType::move: o["x"] = e.x, o["y"] = e.y; break;
    case EventType::scroll: o["dx"] = e.x, o["dy"] = e.y; break;
    case EventType::button: o["button"] = e.button, o["action"] = e.action, o["mods"] = e.mods; break;
    case EventType::key: o["key"] = e.key, o["action"] = e.action, o["mods"] = e.mods; break;
    case EventType::character: o["codepoint"] = e.codepoint; break;
    case EventType::resize: o["w"] = e.width, o["h"] = e.height; break;
    case EventType::close: break;
    case EventType::wait: o["seconds"] = e.seconds; break;
  }
  if ((e.type == EventType::move || e.type == EventType::button) && e.pressure >= 0) o["pressure"] = e.pressure;
  return o;
}

}  // namespace

const char* event_type_name(EventType t) { return kTypeNames[int(t)]; }

bool EventQueue::pop(Event& e) {
  if (events.empty()) return false;
  e = events.front();
  events.pop_front();
  return true;
}

std::vector<Event> event_queue_take_frame(EventQueue& q) {
  std::vector<Event> out;
  Event e;
  while (q.pop(e)) {
    out.push_back(e);
    if (e.type == EventType::button || e.type == EventType::key || e.type == EventType::resize ||
        e.type == EventType::close || e.type == EventType::wait)
      break;
  }
  return out;
}

std::string recording_dump(const Recording& r) {
  json events = json::array();
  for (const Event& e : r.events) events.push_back(event_json(e));
  json o = {{"format", "sketch2face-events"}, {"version", 1}, {"window", {r.width, r.height}}, {"events", events}};
  return o.dump(1) + "\n";
}

bool recording_parse(const std::string& text, Recording& r, std::string& error) {
  json o;
  if (!engine::parse_json(text, o, error)) return false;
  if (!o.is_object() || o.value("format", json()) != "sketch2face-events")
    return error = "not a sketch2face event recording (\"format\": \"sketch2face-events\")", false;
  if (o.value("version", json()) != 1) return error = "unsupported \"version\" (this build reads 1)", false;
  Recording out;
  auto win = o.find("window");
  if (win == o.end() || !win->is_array() || win->size() != 2 || !(*win)[0].is_number_integer() ||
      !(*win)[1].is_number_integer())
    return error = "\"window\" must be [width, height]", false;
  out.width = (*win)[0].get<int>(), out.height = (*win)[1].get<int>();
  if (out.width < 64 || out.height < 64 || out.width > 16384 || out.height > 16384)
    return error = "\"window\" size out of range", false;
  auto ev = o.find("events");
  if (ev == o.end() || !ev->is_array()) return error = "missing array \"events\"", false;
  if (ev->size() > kMaxRecordingEvents) return error = "more than " + std::to_string(kMaxRecordingEvents) + " events", false;
  for (size_t k = 0; k < ev->size(); ++k) {
    Event e;
    if (!event_parse((*ev)[k], e, error)) return error = "event " + std::to_string(k) + ": " + error, false;
    if (!out.events.empty() && (e.t < out.events.back().t || e.frame < out.events.back().frame))
      return error = "event " + std::to_string(k) + ": out of order (\"t\" and \"frame\" must not decrease)", false;
    out.events.push_back(e);
  }
  r = std::move(out);
  return true;
}

bool recording_read(const std::string& path, Recording& r, std::string& error) {
  std::string text;
  if (!engine::read_text_file(path, text, error)) return false;
  if (!recording_parse(text, r, error)) return error = path + ": " + error, false;
  return true;
}

bool recording_write(const std::string& path, const Recording& r, std::string& error) {
  return engine::write_text_file(path, recording_dump(r), error);
}

}  // namespace s2f::desktop
