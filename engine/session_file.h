// Session files (docs/session_format.md): the operations of a session in
// order and the checksum of the mesh they give, as JSON. Loading validates the
// whole file before anything replays, and replays into a fresh session that
// replaces the open one only when every operation applied and the checksum
// matched, so a refused file leaves the open session as it was.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/session.h"

namespace s2f::engine {

constexpr int kSessionFormatVersion = 1;
// Limits a file must keep (docs/session_format.md, "Limits").
constexpr size_t kSessionMaxFileBytes = size_t(64) << 20;
constexpr size_t kSessionMaxOps = 100000;
constexpr size_t kSessionMaxStrokePoints = 20000;
constexpr size_t kSessionMaxTotalPoints = 4000000;

// The JSON text of `log` with the mesh checksum `mesh_hash`.
std::string session_file_dump(const std::vector<SessionOp>& log, uint64_t mesh_hash);
// The same text from each operation's own (session_op_text, what the
// autosave keeps per operation so that it serialises each one once):
// session_file_compose(texts of log, h) == session_file_dump(log, h).
std::string session_op_text(const SessionOp& op);
std::string session_file_compose(const std::vector<std::string>& op_texts, uint64_t mesh_hash);
// Writes it atomically (temporary, fsync, rename).
bool session_file_write(const std::string& path, const std::vector<SessionOp>& log, uint64_t mesh_hash,
                        std::string& error);
// Parses and validates JSON text; `ops` and `mesh_hash` are set only on success.
bool session_file_parse(const std::string& text, std::vector<SessionOp>& ops, uint64_t& mesh_hash,
                        std::string& error);
bool session_file_read(const std::string& path, std::vector<SessionOp>& ops, uint64_t& mesh_hash,
                       std::string& error);

// Replays `ops` on a fresh session of engine `e` into `out` (replaced only on
// success). `expect_hash` non-null: the final mesh must have that checksum.
bool session_replay(SessionEngine& e, const std::vector<SessionOp>& ops, const uint64_t* expect_hash, Session& out,
                    std::string& error);
// session_file_read + session_replay with the file's checksum. `out`'s
// autosave path and snapping settings are kept.
bool session_load(SessionEngine& e, const std::string& path, Session& out, std::string& error);
// Writes s.log with the checksum of s.state.V.
bool session_save(const Session& s, const std::string& path, std::string& error);

// Re-stamps a session file's checksum after the engine's numerics changed
// (docs/session_format.md, "Checksums"): the file is validated, its ops are
// replayed without checking the old checksum, and only the 16 hex digits of
// its "mesh_hash" value are rewritten (atomically); every other byte stays.
// Refused, with the file unchanged: a file that does not parse, an op the
// session refuses, a text whose checksum is not one `"mesh_hash": "<hex>"`.
bool session_file_restamp(SessionEngine& e, const std::string& path, uint64_t& old_hash, uint64_t& new_hash,
                          std::string& error);

}  // namespace s2f::engine
