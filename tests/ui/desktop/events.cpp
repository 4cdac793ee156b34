// The event queue and recordings (ui/desktop/events.h).
#include "ui/desktop/events.h"

#include <catch2/catch.hpp>

#include "engine/model_folder.h"

using namespace s2f::desktop;

namespace {

Event key(int k, int action) {
  Event e;
  e.type = EventType::key, e.key = k, e.action = action;
  return e;
}
Event move(double x, double y) {
  Event e;
  e.type = EventType::move, e.x = x, e.y = y;
  return e;
}

}  // namespace

TEST_CASE("a frame takes moves up to the first button or key, so a press and its release fall in two frames") {
  EventQueue q;
  q.push(move(1, 2));
  q.push(move(3, 4));
  Event press;
  press.type = EventType::button, press.action = 1;
  q.push(press);
  Event release = press;
  release.action = 0;
  q.push(release);
  q.push(key(65, 1));
  auto f1 = event_queue_take_frame(q);
  REQUIRE(f1.size() == 3);
  CHECK(f1[2].type == EventType::button);
  auto f2 = event_queue_take_frame(q);
  REQUIRE(f2.size() == 1);
  CHECK(f2[0].action == 0);
  CHECK(event_queue_take_frame(q).size() == 1);
  CHECK(event_queue_take_frame(q).empty());
}

TEST_CASE("a recording survives dump and parse unchanged") {
  Recording r;
  r.width = 1280, r.height = 720;
  Event e = move(812.5, 140.25);
  e.frame = 3, e.t = 0.05;
  r.events.push_back(e);
  Event k = key(90, 1);
  k.mods = kModControl, k.frame = 4, k.t = 0.06;
  r.events.push_back(k);
  Event c;
  c.type = EventType::character, c.codepoint = 0x263A, c.frame = 5, c.t = 0.07;
  r.events.push_back(c);
  Event w;
  w.type = EventType::wait, w.seconds = 31, w.frame = 6, w.t = 0.08;
  r.events.push_back(w);
  Recording back;
  std::string error;
  REQUIRE(recording_parse(recording_dump(r), back, error));
  REQUIRE(back.events.size() == 4);
  CHECK(back.width == 1280);
  CHECK(back.events[0].x == 812.5);
  CHECK(back.events[1].mods == kModControl);
  CHECK(back.events[2].codepoint == 0x263A);
  CHECK(back.events[3].seconds == 31);
}

TEST_CASE("malformed recordings are refused with the reason") {
  Recording r;
  std::string error;
  const std::string head = R"({"format": "sketch2face-events", "version": 1, "window": [1600, 900], "events": )";
  CHECK_FALSE(recording_parse("{\"format\": ", r, error));
  CHECK(error == "not valid JSON");
  CHECK_FALSE(recording_parse(R"({"format": "sketch2face-session", "version": 1})", r, error));
  CHECK(error.find("not a sketch2face event recording") != std::string::npos);
  CHECK_FALSE(recording_parse(head + R"([{"type": "teleport", "frame": 0, "t": 0}]})", r, error));
  CHECK(error.find("unknown type \"teleport\"") != std::string::npos);
  CHECK_FALSE(recording_parse(head + R"([{"type": "move", "frame": 0, "t": 0, "x": 1, "y": 2, "x": 3}]})", r, error));
  CHECK(error.find("the key \"x\" appears twice") != std::string::npos);
  CHECK_FALSE(recording_read(s2f::engine::model_folder("") + "/..", r, error));  // a folder
  CHECK(error.find("is a folder") != std::string::npos);
  CHECK_FALSE(recording_parse(head + R"([{"type": "move", "frame": 0, "t": 0, "x": 1}]})", r, error));
  CHECK(error.find("\"y\"") != std::string::npos);
  CHECK_FALSE(recording_parse(head + R"([{"type": "key", "frame": 0, "t": 0, "key": 65, "action": 7, "mods": 0}]})", r, error));
  CHECK(error.find("\"action\"") != std::string::npos);
  CHECK_FALSE(recording_parse(
      head + R"([{"type": "move", "frame": 5, "t": 1, "x": 1, "y": 1}, {"type": "move", "frame": 4, "t": 1, "x": 1, "y": 1}]})",
      r, error));
  CHECK(error.find("out of order") != std::string::npos);
  CHECK_FALSE(recording_parse(R"({"format": "sketch2face-events", "version": 1, "window": [10, 900], "events": []})", r, error));
  CHECK_FALSE(recording_parse(head + R"([{"type": "move", "frame": 0, "t": 1e999, "x": 1, "y": 1}]})", r, error));
  CHECK(r.events.empty());  // nothing half-read
}

TEST_CASE("pen pressure on pointer events is recorded and replayed, recordings without it replay as before") {
  Recording r;
  Event m = move(10, 20);
  m.pressure = 0.625;
  r.events.push_back(m);
  Event b;
  b.type = EventType::button, b.action = 1, b.pressure = 0.25;
  r.events.push_back(b);
  r.events.push_back(move(11, 21));  // a mouse: no pressure
  Event k = key(65, 1);
  k.pressure = 0.5;                  // keys carry none: not written
  r.events.push_back(k);
  const std::string text = recording_dump(r);
  CHECK(text.find("\"pressure\": 0.625") != std::string::npos);
  CHECK(text.find("\"pressure\": 0.5") == std::string::npos);
  Recording back;
  std::string error;
  REQUIRE(recording_parse(text, back, error));
  REQUIRE(back.events.size() == 4);
  CHECK(back.events[0].pressure == 0.625);
  CHECK(back.events[1].pressure == 0.25);
  CHECK(back.events[2].pressure == -1);
  CHECK(back.events[3].pressure == -1);

  // A recording made before pressure was read (no field) parses with none.
  const std::string head = R"({"format": "sketch2face-events", "version": 1, "window": [1600, 900], "events": )";
  REQUIRE(recording_parse(head + R"([{"type": "move", "frame": 0, "t": 0, "x": 1, "y": 2},
      {"type": "button", "frame": 1, "t": 0, "button": 0, "action": 1, "mods": 0}]})", back, error));
  CHECK(back.events[0].pressure == -1);
  CHECK(back.events[1].pressure == -1);
  // Out of range or not a number: refused with the reason.
  for (const char* bad : {R"("pressure": 1.5)", R"("pressure": -0.1)", R"("pressure": "hard")", R"("pressure": null)"}) {
    INFO(bad);
    CHECK_FALSE(recording_parse(head + R"([{"type": "move", "frame": 0, "t": 0, "x": 1, "y": 2, )" + bad + "}]}", back, error));
    CHECK(error.find("pressure") != std::string::npos);
  }
}
