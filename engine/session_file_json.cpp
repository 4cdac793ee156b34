// Session files as JSON (docs/session_format.md): writing, and reading with
// every check made before anything is returned. Apart from the replay
// (session_file.cpp) so the fuzzer (engine/fuzz/) links only this.
#include <nlohmann/json.hpp>

#include <cinttypes>
#include <cmath>
#include <cstdio>

#include "base/file.h"
#include "base/json_strict.h"
#include "engine/session_file.h"

namespace s2f::engine {

using nlohmann::json;

namespace {

constexpr const char* kFormatName = "sketch2face-session";
// Coordinates a file may hold: the canvas and one canvas beyond each side
// (strokes may leave the canvas while drawing; session.cpp refuses farther).
constexpr double kCoordMin = -256, kCoordMax = 512;

json points_json(const Eigen::MatrixX2d& P) {
  json a = json::array();
  for (Eigen::Index i = 0; i < P.rows(); ++i) a.push_back({P(i, 0), P(i, 1)});
  return a;
}

json op_json(const SessionOp& o) {
  json j;
  j["op"] = session_op_name(o.kind);
  switch (o.kind) {
    case SessionOpKind::stroke:
    case SessionOpKind::gesture:
    case SessionOpKind::brush:
    case SessionOpKind::lasso:
    case SessionOpKind::erase:
      j["points"] = points_json(o.stroke.points);
      if (!o.stroke.times.empty()) j["times"] = o.stroke.times;
      if (!o.stroke.pressure.empty()) j["pressure"] = o.stroke.pressure;
      break;
    default: break;
  }
  if (o.kind == SessionOpKind::erase || o.kind == SessionOpKind::brush) j["radius"] = o.radius;
  if (o.kind == SessionOpKind::brush) j["erase"] = o.erase_selection;
  if (o.kind == SessionOpKind::erase_stroke) j["index"] = o.index;
  if (o.kind == SessionOpKind::mode) j["mode"] = session_mode_name(o.mode);
  if (o.kind == SessionOpKind::view) j["yaw"] = o.yaw;
  if (o.kind == SessionOpKind::gesture) j["class"] = gesture_name(Gesture(o.gesture));
  if (o.kind == SessionOpKind::bulge) j["strength"] = o.strength;
  return j;
}

struct Reader {
  std::string& error;
  size_t total_points = 0;

  bool fail(size_t k, const std::string& why) {
    error = "op " + std::to_string(k) + ": " + why;
    return false;
  }
  bool number(const json& j, const char* key, size_t k, double lo, double hi, double& out) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_number()) return fail(k, std::string("'") + key + "' must be a number");
    const double x = it->get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      return fail(k, std::string("'") + key + "' must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = x;
    return true;
  }
  bool integer(const json& j, const char* key, size_t k, long lo, long hi, long& out) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_number_integer()) return fail(k, std::string("'") + key + "' must be an integer");
    // An unsigned value above LONG_MAX would wrap to a negative one in range.
    const bool huge = it->is_number_unsigned() && it->get<unsigned long long>() > (unsigned long long)(hi);
    const long x = huge ? hi : it->get<long>();
    if (huge || x < lo || x > hi)
      return fail(k, std::string("'") + key + "' must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = x;
    return true;
  }
  bool values(const json& j, const char* key, size_t k, size_t n, double lo, double hi, std::vector<double>& out) {
    auto it = j.find(key);
    if (it == j.end()) return true;  // optional
    if (!it->is_array() || it->size() != n)
      return fail(k, std::string("'") + key + "' must be an array of one number per point");
    out.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const json& x = (*it)[i];
      if (!x.is_number() || !std::isfinite(x.get<double>()) || x.get<double>() < lo || x.get<double>() > hi)
        return fail(k, std::string("'") + key + "'[" + std::to_string(i) + "] must be a number in [" +
                           std::to_string(lo) + ", " + std::to_string(hi) + "]");
      out[i] = x.get<double>();
    }
    return true;
  }
  bool stroke(const json& j, size_t k, size_t min_points, Stroke& s) {
    auto it = j.find("points");
    if (it == j.end() || !it->is_array()) return fail(k, "'points' must be an array of [x, y]");
    const size_t n = it->size();
    if (n < min_points || n > kSessionMaxStrokePoints)
      return fail(k, "'points' must hold " + std::to_string(min_points) + " to " +
                         std::to_string(kSessionMaxStrokePoints) + " points, has " + std::to_string(n));
    total_points += n;
    if (total_points > kSessionMaxTotalPoints)
      return fail(k, "more than " + std::to_string(kSessionMaxTotalPoints) + " points in the file");
    s.points.resize(Eigen::Index(n), 2);
    for (size_t i = 0; i < n; ++i) {
      const json& p = (*it)[i];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
        return fail(k, "point " + std::to_string(i) + " must be [x, y]");
      for (int c = 0; c < 2; ++c) {
        const double x = p[size_t(c)].get<double>();
        if (!std::isfinite(x) || x < kCoordMin || x > kCoordMax)
          return fail(k, "point " + std::to_string(i) + " lies outside [-256, 512] pixels or is not finite");
        s.points(Eigen::Index(i), c) = x;
      }
    }
    return values(j, "times", k, n, 0, 1e7, s.times) && values(j, "pressure", k, n, 0, 1, s.pressure);
  }
  bool op(const json& j, size_t k, SessionOp& o) {
    if (!j.is_object()) return fail(k, "must be an object");
    auto it = j.find("op");
    if (it == j.end() || !it->is_string()) return fail(k, "'op' must be a string");
    const std::string name = it->get<std::string>();
    bool known = false;
    for (int i = 0; i <= int(SessionOpKind::clear); ++i)
      if (name == session_op_name(SessionOpKind(i))) o.kind = SessionOpKind(i), known = true;
    if (!known) return fail(k, "unknown op '" + name + "'");
    long x = 0;
    switch (o.kind) {
      case SessionOpKind::stroke: return stroke(j, k, 2, o.stroke);
      case SessionOpKind::erase: return stroke(j, k, 1, o.stroke) && number(j, "radius", k, 1e-3, 256, o.radius);
      case SessionOpKind::erase_stroke:
        if (!integer(j, "index", k, 0, long(kSessionMaxOps), x)) return false;
        o.index = int(x);
        return true;
      case SessionOpKind::mode: {
        auto m = j.find("mode");
        if (m == j.end() || !m->is_string() || !session_mode_parse(m->get<std::string>(), o.mode))
          return fail(k, "'mode' must be initial, follow_up or refine");
        return true;
      }
      case SessionOpKind::view: return number(j, "yaw", k, -180, 180, o.yaw);
      case SessionOpKind::gesture: {
        auto c = j.find("class");
        o.gesture = -1;
        if (c != j.end() && c->is_string())
          for (int g = 0; g < kGestureClasses; ++g)
            if (c->get<std::string>() == gesture_name(Gesture(g))) o.gesture = g;
        if (o.gesture < 0) return fail(k, "'class' must name one of the 10 gestures");
        return stroke(j, k, 1, o.stroke);
      }
      case SessionOpKind::brush: {
        auto e = j.find("erase");
        if (e != j.end() && !e->is_boolean()) return fail(k, "'erase' must be true or false");
        o.erase_selection = e != j.end() && e->get<bool>();
        return stroke(j, k, 1, o.stroke) && number(j, "radius", k, 1e-3, 256, o.radius);
      }
      case SessionOpKind::lasso: return stroke(j, k, 3, o.stroke);
      case SessionOpKind::bulge:
        if (!integer(j, "strength", k, -3, 3, x)) return false;
        if (x == 0) return fail(k, "'strength' must not be 0");
        o.strength = int(x);
        return true;
      case SessionOpKind::undo:
      case SessionOpKind::redo:
      case SessionOpKind::clear: return true;
    }
    return fail(k, "unknown op");
  }
};

}  // namespace

std::string session_file_dump(const std::vector<SessionOp>& log, uint64_t mesh_hash) {
  json j;
  j["format"] = kFormatName;
  j["version"] = kSessionFormatVersion;
  j["canvas"] = 256;
  json ops = json::array();
  for (const SessionOp& o : log) ops.push_back(op_json(o));
  j["ops"] = std::move(ops);
  char hex[24];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, mesh_hash);
  j["mesh_hash"] = hex;
  return j.dump(1) + "\n";
}

std::string session_op_text(const SessionOp& op) {
  // As dump(1) writes an element of the top object's "ops" array: two more
  // spaces on every line (a JSON string holds no raw newline).
  const std::string t = op_json(op).dump(1);
  std::string out = "  ";
  out.reserve(t.size() + t.size() / 8);
  for (char c : t) {
    out += c;
    if (c == '\n') out += "  ";
  }
  return out;
}

std::string session_file_compose(const std::vector<std::string>& op_texts, uint64_t mesh_hash) {
  // The file without its operations, then the array spliced in where dump(1) wrote "[]".
  std::string frame = session_file_dump({}, mesh_hash);
  if (op_texts.empty()) return frame;
  const std::string empty = "\"ops\": []";
  const size_t at = frame.find(empty);
  size_t n = 0;
  for (const std::string& t : op_texts) n += t.size() + 2;
  std::string ops = "\"ops\": [\n";
  ops.reserve(n + 16);
  for (size_t k = 0; k < op_texts.size(); ++k) {
    ops += op_texts[k];
    ops += k + 1 < op_texts.size() ? ",\n" : "\n";
  }
  ops += " ]";
  return frame.replace(at, empty.size(), ops);
}

bool session_file_write(const std::string& path, const std::vector<SessionOp>& log, uint64_t mesh_hash,
                        std::string& error) {
  return write_file_atomically(path, session_file_dump(log, mesh_hash), error);
}

bool session_file_parse(const std::string& text, std::vector<SessionOp>& ops_out, uint64_t& hash_out,
                        std::string& error) {
  if (text.size() > kSessionMaxFileBytes) {
    error = "larger than " + std::to_string(kSessionMaxFileBytes >> 20) + " MB";
    return false;
  }
  try {
    json j;
    if (!json_parse_strict(text, j, error)) return false;
    if (!j.is_object()) {
      error = "the top level must be an object";
      return false;
    }
    auto f = j.find("format");
    if (f == j.end() || !f->is_string() || f->get<std::string>() != kFormatName) {
      error = std::string("'format' must be \"") + kFormatName + "\"";
      return false;
    }
    auto v = j.find("version");
    if (v == j.end() || !v->is_number_integer() || v->get<long>() != kSessionFormatVersion) {
      error = "'version' must be " + std::to_string(kSessionFormatVersion) + " (this build reads no other)";
      return false;
    }
    auto c = j.find("canvas");
    if (c == j.end() || !c->is_number_integer() || c->get<long>() != 256) {
      error = "'canvas' must be 256";
      return false;
    }
    auto h = j.find("mesh_hash");
    uint64_t hash = 0;
    if (h == j.end() || !h->is_string() || h->get<std::string>().size() != 16 ||
        h->get<std::string>().find_first_not_of("0123456789abcdef") != std::string::npos) {
      error = "'mesh_hash' must be 16 lowercase hex digits";
      return false;
    }
    hash = std::strtoull(h->get<std::string>().c_str(), nullptr, 16);
    auto o = j.find("ops");
    if (o == j.end() || !o->is_array()) {
      error = "'ops' must be an array";
      return false;
    }
    if (o->size() > kSessionMaxOps) {
      error = "more than " + std::to_string(kSessionMaxOps) + " ops";
      return false;
    }
    std::vector<SessionOp> ops(o->size());
    Reader r{error};
    for (size_t k = 0; k < ops.size(); ++k)
      if (!r.op((*o)[k], k, ops[k])) return false;
    ops_out = std::move(ops);
    hash_out = hash;
    return true;
  } catch (const std::exception& e) {  // nlohmann throws on what the checks above missed
    error = std::string("malformed: ") + e.what();
    return false;
  }
}

bool session_file_read(const std::string& path, std::vector<SessionOp>& ops, uint64_t& mesh_hash,
                       std::string& error) {
  std::string text;
  if (!read_whole_file(path, text, error)) return false;
  if (!session_file_parse(text, ops, mesh_hash, error)) {
    error = path + ": " + error;
    return false;
  }
  return true;
}

}  // namespace s2f::engine
