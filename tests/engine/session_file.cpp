// engine/session_file: recorded sessions replay to the same mesh bit for bit,
// malformed files are refused with the open session unchanged, and the
// autosave survives a killed process. Regenerate the recorded sessions with
//   test_engine "[.generate-sessions]"
// which rewrites the synthetic ones (initial, follow_up, refine) from their
// drivers and re-stamps the checksums of those drawn in the app (app_*.json,
// scripts/record_app_sessions.py) by replaying their own operations.
#include "engine/session_file.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

#include "base/file.h"
#include "engine/session_driver.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::engine;
using namespace s2f::session_test;

namespace {

Session fresh() {
  Session s;
  session_start(test_engine(), s);
  return s;
}

struct Recorded {
  const char* name;
  void (*drive)(Session&);
};
const Recorded kRecorded[] = {
    {"initial.json", drive_initial}, {"follow_up.json", drive_follow_up}, {"refine.json", drive_refine}};

// Every session file in tests/data/sessions, by name: the synthetic ones and those drawn in the app.
std::vector<std::string> recorded_files(const char* prefix = "") {
  std::vector<std::string> out;
  for (const auto& f : std::filesystem::directory_iterator(sessions_dir())) {
    const std::string n = f.path().filename().string();
    if (f.path().extension() == ".json" && n.rfind(prefix, 0) == 0) out.push_back(n);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("session files: the recorded sessions are regenerated", "[.generate-sessions]") {
  std::string error;
  for (const Recorded& r : kRecorded) {
    Session s = fresh();
    r.drive(s);
    REQUIRE(session_save(s, sessions_dir() + "/" + r.name, error));
  }
  // The sessions drawn in the app keep their operations; only their checksums follow the engine.
  for (const std::string& name : recorded_files("app_")) {
    uint64_t was = 0, now = 0;
    INFO(name);
    REQUIRE(session_file_restamp(test_engine(), sessions_dir() + "/" + name, was, now, error));
  }
}

TEST_CASE("session files: every recorded session replays to its checksum", "[session][file]") {
  std::string error;
  const std::vector<std::string> names = recorded_files();
  for (const Recorded& r : kRecorded) CHECK(std::count(names.begin(), names.end(), r.name) == 1);
  CHECK(recorded_files("app_").size() >= 4);  // drawn in the app (docs/session_format.md)
  for (const std::string& name : names) {
    INFO(name);
    Session s = fresh();
    REQUIRE(session_load(test_engine(), sessions_dir() + "/" + name, s, error));
    CHECK(!s.log.empty());
  }
}

TEST_CASE("session files: restamp rewrites only the checksum and refuses a malformed file", "[session][file]") {
  std::string error, text;
  const std::string dir = test_temp_dir("session_restamp");
  const std::vector<std::string> app = recorded_files("app_");
  const std::string src = sessions_dir() + "/" + (app.empty() ? std::string("initial.json") : app.front());
  REQUIRE(read_whole_file(src, text, error));
  uint64_t good = 0;
  {
    std::vector<SessionOp> ops;
    REQUIRE(session_file_parse(text, ops, good, error));
  }
  // The checksum altered (as after a change of the kernels): the file no longer loads.
  const size_t at = text.find("\"mesh_hash\"");
  REQUIRE(at != std::string::npos);
  const size_t digits = text.find('"', text.find(':', at)) + 1;
  std::string altered = text;
  altered.replace(digits, 16, "0123456789abcdef");
  const std::string path = dir + "/restamped.json";
  REQUIRE(write_file_atomically(path, altered, error));
  Session s = fresh();
  CHECK(!session_load(test_engine(), path, s, error));
  uint64_t was = 0, now = 0;
  REQUIRE(session_file_restamp(test_engine(), path, was, now, error));
  CHECK(was == 0x0123456789abcdefull);
  CHECK(now == good);
  std::string back;
  REQUIRE(read_whole_file(path, back, error));
  CHECK(back == text);  // byte for byte: the ops as they were, the checksum the engine gives
  REQUIRE(session_load(test_engine(), path, s, error));
  // Restamping a good file changes nothing.
  REQUIRE(session_file_restamp(test_engine(), path, was, now, error));
  CHECK(was == now);
  // Refused, the file left as it was: malformed JSON, an op the session refuses, no checksum to find.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {text.substr(0, text.size() / 2), "not valid JSON"},
      {R"({"format":"sketch2face-session","version":1,"canvas":256,"ops":[{"op":"undo"}],"mesh_hash":"0000000000000000"})",
       "op 0"},
      {R"({"format":"sketch2face-session","version":2,"canvas":256,"ops":[],"mesh_hash":"0000000000000000"})", "'version'"},
      {R"({"format":"sketch2face-session","version":1,"canvas":256,"ops":[],"x":{"mesh_hash":"0000000000000000"},)"
       R"("mesh_hash":"0000000000000000"})",
       "checksum"},
      // The file's own key spelled with an escape, a decoy of the plain spelling inside another field.
      {R"({"format":"sketch2face-session","version":1,"canvas":256,"ops":[],"x":{"mesh_hash":"0000000000000000"},)"
       R"("mesh_h\u0061sh":"0000000000000000"})",
       "not the file's checksum"},
  };
  for (const auto& [body, why] : bad) {
    INFO(body.substr(0, 80));
    REQUIRE(write_file_atomically(path, body, error));
    CHECK(!session_file_restamp(test_engine(), path, was, now, error));
    CHECK(error.find(why) != std::string::npos);
    REQUIRE(read_whole_file(path, back, error));
    CHECK(back == body);
  }
}

TEST_CASE("session files: a driven session saved and loaded gives the same state bit for bit", "[session][file]") {
  std::string error;
  const std::string dir = test_temp_dir("session_file");
  for (const Recorded& r : kRecorded) {
    INFO(r.name);
    Session s = fresh();
    r.drive(s);
    REQUIRE(session_save(s, dir + "/" + r.name, error));
    Session t = fresh();
    REQUIRE(session_load(test_engine(), dir + "/" + r.name, t, error));
    CHECK(session_state_hash(t.state) == session_state_hash(s.state));
    CHECK(t.state.V == s.state.V);
    CHECK(t.log.size() == s.log.size());
    // Undo works the same after loading (the history is rebuilt by the replay).
    REQUIRE(session_undo(s, error));
    REQUIRE(session_undo(t, error));
    CHECK(session_state_hash(t.state) == session_state_hash(s.state));
  }
}

TEST_CASE("session files: malformed files are refused with the reason, the open session unchanged",
          "[session][file]") {
  std::string error;
  std::string good;
  REQUIRE(read_whole_file(sessions_dir() + "/initial.json", good, error));
  const std::string head = R"({"format":"sketch2face-session","version":1,"canvas":256,"mesh_hash":"0000000000000000","ops":)";
  const std::string pts = R"("points":[[10,10],[20,20]])";
  struct Bad {
    std::string text, why;
  };
  std::string big_points = "[";
  for (int k = 0; k < 20001; ++k) big_points += std::string(k ? "," : "") + "[1,1]";
  big_points += "]";
  const std::vector<Bad> bad = {
      {"", "not valid JSON"},
      {"{\"format\":", "not valid JSON"},
      {"[]", "top level"},
      {R"({"format":"other","version":1})", "'format'"},
      {R"({"format":"sketch2face-session","version":2,"canvas":256})", "'version'"},
      {R"({"format":"sketch2face-session","version":"1","canvas":256})", "'version'"},
      {R"({"format":"sketch2face-session","version":1,"canvas":512})", "'canvas'"},
      {R"({"format":"sketch2face-session","version":1,"canvas":256,"mesh_hash":"xyz","ops":[]})", "'mesh_hash'"},
      {R"({"format":"sketch2face-session","version":1,"canvas":256,"mesh_hash":"0000000000000000"})", "'ops'"},
      {head + R"({"op":"stroke"})", "'ops' must be an array"},
      {head + R"([5])", "op 0: must be an object"},
      {head + R"([{"op":"fly"}])", "unknown op"},
      {head + R"([{"op":"stroke","points":[[10,10]]}])", "'points'"},
      {head + R"([{"op":"stroke","points":[[10,10],[20]]}])", "point 1"},
      {head + R"([{"op":"stroke","points":[[10,10],[20,"a"]]}])", "point 1"},
      {head + R"([{"op":"stroke","points":[[10,10],[20,9000]]}])", "outside"},
      {head + R"([{"op":"stroke","points":[[10,10],[20,1e999]]}])", ""},
      {head + R"([{"op":"stroke",)" + pts + R"(,"times":[0]}])", "'times'"},
      {head + R"([{"op":"stroke",)" + pts + R"(,"pressure":[0,2]}])", "'pressure'"},
      {head + R"([{"op":"stroke","points":)" + big_points + "}]", "'points' must hold"},
      {head + R"([{"op":"erase",)" + pts + R"(,"radius":-1}])", "'radius'"},
      {head + R"([{"op":"erase",)" + pts + R"(}])", "'radius'"},
      {head + R"([{"op":"erase_stroke","index":1.5}])", "'index'"},
      {head + R"([{"op":"mode","mode":"sculpt"}])", "'mode'"},
      {head + R"([{"op":"view","yaw":270}])", "'yaw'"},
      {head + R"([{"op":"gesture","class":"circle",)" + pts + "}]", "'class'"},
      {head + R"([{"op":"brush",)" + pts + R"(,"radius":3,"erase":"yes"}])", "'erase'"},
      {head + R"([{"op":"lasso",)" + pts + "}]", "'points'"},
      {head + R"([{"op":"bulge","strength":0}])", "'strength'"},
      {head + R"([{"op":"bulge","strength":7}])", "'strength'"},
      {head + R"([{"op":"bulge","strength":18446744073709551615}])", "'strength'"},  // 2^64 - 1 would wrap to -1
      {head + R"([{"op":"erase_stroke","index":18446744073709551615}])", "'index'"},
      // Valid syntax that does not replay or does not match its checksum.
      {head + R"([{"op":"undo"}])", "nothing to undo"},
      {head + R"([{"op":"mode","mode":"refine"},{"op":"bulge","strength":1}])", "mark handles"},
      {head + "[]", "checksum"},
  };
  Session open = fresh();
  drive_initial(open);
  const uint64_t before = session_fingerprint(open);
  const std::string dir = test_temp_dir("session_bad");
  for (size_t k = 0; k < bad.size(); ++k) {
    const std::string path = dir + "/bad" + std::to_string(k) + ".json";
    const bool wrapped = bad[k].text.compare(0, head.size(), head) == 0;
    REQUIRE(write_file_atomically(path, bad[k].text + (wrapped ? "}" : ""), error));
    error.clear();
    INFO("case " << k << ": " << bad[k].text.substr(0, 160));
    CHECK_FALSE(session_load(test_engine(), path, open, error));
    INFO("error: " << error);
    CHECK(!error.empty());
    CHECK(error.find(bad[k].why) != std::string::npos);
    CHECK(session_fingerprint(open) == before);
  }
  // A recorded session with one byte of its checksum changed.
  std::string flipped = good;
  const size_t at = flipped.find("\"mesh_hash\": \"");
  REQUIRE(at != std::string::npos);
  char& c = flipped[at + 14];
  c = c == '0' ? '1' : '0';
  REQUIRE(write_file_atomically(dir + "/flipped.json", flipped, error));
  CHECK_FALSE(session_load(test_engine(), dir + "/flipped.json", open, error));
  CHECK(error.find("checksum") != std::string::npos);
  CHECK(session_fingerprint(open) == before);
  CHECK_FALSE(session_load(test_engine(), dir + "/missing.json", open, error));
  CHECK(session_fingerprint(open) == before);
}

TEST_CASE("session files: a killed session is recovered from its autosave, all but the stroke being drawn",
          "[session][file]") {
  std::string error;
  const std::string dir = test_temp_dir("session_crash");
  const std::string recovery = dir + "/recovery.json";
  const std::vector<Stroke> strokes = face_strokes(test_engine().infer.model.V_template);
  int fds[2];
  REQUIRE(pipe(fds) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {  // draws strokes forever, telling the parent after each committed one
    close(fds[0]);
    Session s;
    session_start(test_engine(), s);
    s.autosave_path = recovery;
    std::string e;
    for (int k = 0;; ++k) {
      if (!session_draw(s, strokes[size_t(k) % strokes.size()], e)) _exit(3);
      const int done = k + 1;
      if (write(fds[1], &done, sizeof done) != sizeof done) _exit(4);
    }
  }
  close(fds[1]);
  int done = 0, got = 0;
  while (got < 5 && read(fds[0], &got, sizeof got) == sizeof got) done = got;
  REQUIRE(done >= 5);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  CHECK(WIFSIGNALED(status));
  // Drain what was reported before the kill.
  while (read(fds[0], &got, sizeof got) == sizeof got) done = got;
  close(fds[0]);
  Session s = fresh();
  REQUIRE(session_load(test_engine(), recovery, s, error));
  INFO("reported " << done << " strokes, recovered " << s.log.size());
  // Every stroke the child finished is there; at most the one in flight beyond.
  CHECK(s.log.size() >= size_t(done));
  CHECK(s.log.size() <= size_t(done) + 1);
  // No temporary left half-written beside it is read: the file parsed and replayed to its checksum.
}

TEST_CASE("session files: the text made from each operation's own is the whole file's dump, byte for byte",
          "[session][file]") {
  std::string error;
  CHECK(session_file_compose({}, 0x0123456789abcdefull) == session_file_dump({}, 0x0123456789abcdefull));
  for (const std::string& name : recorded_files()) {
    INFO(name);
    std::vector<SessionOp> ops;
    uint64_t hash = 0;
    REQUIRE(session_file_read(sessions_dir() + "/" + name, ops, hash, error));
    std::vector<std::string> texts;
    for (const SessionOp& o : ops) texts.push_back(session_op_text(o));
    CHECK(session_file_compose(texts, hash) == session_file_dump(ops, hash));
  }
}

TEST_CASE("session files: the autosave after every operation, undo and redo included, is the session's whole dump",
          "[session][file]") {
  std::string error;
  const std::string dir = test_temp_dir("session_autosave_text");
  Session s = fresh();
  s.autosave_path = dir + "/autosave.json";
  // Strokes, a mode change and follow-up edits, undo and redo: every kind of write.
  drive_follow_up(s);
  REQUIRE(session_undo(s, error));
  REQUIRE(session_undo(s, error));
  REQUIRE(session_redo(s, error));
  REQUIRE(s.log.size() > 5);
  CHECK(s.log_text.size() == s.log.size());
  std::string written;
  REQUIRE(read_whole_file(s.autosave_path, written, error));
  CHECK(written == session_file_dump(s.log, session_mesh_hash(s.state.V)));
  // A session that starts afresh starts its texts afresh too.
  session_start(test_engine(), s);
  CHECK(s.log_text.empty());
}
