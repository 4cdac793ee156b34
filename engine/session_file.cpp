#include "engine/session_file.h"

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

}  // namespace s2f::engine
