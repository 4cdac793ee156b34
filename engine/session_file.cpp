#include "engine/session_file.h"

#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdio>

#include "base/file.h"

namespace s2f::engine {

bool session_replay(SessionEngine& e, const std::vector<SessionOp>& ops, const uint64_t* expect_hash, Session& out,
                    std::string& error) {
  Session s;
  session_start(e, s);
  s.snap_gap_px = out.snap_gap_px;
  s.fill_curve_px = out.fill_curve_px;
  for (size_t k = 0; k < ops.size(); ++k)
    if (!session_apply(s, ops[k], error)) {
      error = "op " + std::to_string(k) + " (" + session_op_name(ops[k].kind) + "): " + error;
      return false;
    }
  if (expect_hash && session_mesh_hash(s.state.V) != *expect_hash) {
    char a[24], b[24];
    std::snprintf(a, sizeof a, "%016" PRIx64, session_mesh_hash(s.state.V));
    std::snprintf(b, sizeof b, "%016" PRIx64, *expect_hash);
    error = std::string("the replayed mesh has checksum ") + a + ", the file says " + b;
    return false;
  }
  s.autosave_path = out.autosave_path;
  out = std::move(s);
  return true;
}

bool session_load(SessionEngine& e, const std::string& path, Session& out, std::string& error) {
  std::vector<SessionOp> ops;
  uint64_t hash = 0;
  if (!session_file_read(path, ops, hash, error)) return false;
  if (!session_replay(e, ops, &hash, out, error)) {
    error = path + ": " + error;
    return false;
  }
  return true;
}

bool session_save(const Session& s, const std::string& path, std::string& error) {
  return session_file_write(path, s.log, session_mesh_hash(s.state.V), error);
}

namespace {

bool is_hex16(const std::string& t, size_t at) {
  if (at + 17 > t.size() || t[at + 16] != '"') return false;
  for (size_t k = at; k < at + 16; ++k)
    if (!((t[k] >= '0' && t[k] <= '9') || (t[k] >= 'a' && t[k] <= 'f'))) return false;
  return true;
}

// Where the 16 digits of the one `"mesh_hash": "<hex>"` in `text` begin, or npos.
size_t checksum_digits(const std::string& text) {
  size_t found = std::string::npos, count = 0;
  const std::string key = "\"mesh_hash\"";
  for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    size_t k = at + key.size();
    while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
    if (k >= text.size() || text[k] != ':') continue;
    ++k;
    while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
    if (k < text.size() && text[k] == '"' && is_hex16(text, k + 1)) found = k + 1, ++count;
  }
  return count == 1 ? found : std::string::npos;
}

}  // namespace

bool session_file_restamp(SessionEngine& e, const std::string& path, uint64_t& old_hash, uint64_t& new_hash,
                          std::string& error) {
  std::string text;
  if (!read_whole_file(path, text, error)) return false;
  std::vector<SessionOp> ops;
  if (!session_file_parse(text, ops, old_hash, error)) {
    error = path + ": " + error;
    return false;
  }
  const size_t at = checksum_digits(text);
  if (at == std::string::npos) {
    error = path + ": the checksum is not one \"mesh_hash\": \"<16 hex digits>\" in the text";
    return false;
  }
  Session s;
  if (!session_replay(e, ops, nullptr, s, error)) {
    error = path + ": " + error;
    return false;
  }
  new_hash = session_mesh_hash(s.state.V);
  char hex[24];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, new_hash);
  text.replace(at, 16, hex);
  // The digits found must be the file's own checksum, not a field of the same
  // spelling inside an op: read back, the file has to carry the new one.
  std::vector<SessionOp> check;
  uint64_t stamped = 0;
  if (!session_file_parse(text, check, stamped, error) || stamped != new_hash) {
    error = path + ": the \"mesh_hash\" in the text is not the file's checksum (written with escapes?); not restamped";
    return false;
  }
  return write_file_atomically(path, text, error);
}

}  // namespace s2f::engine
