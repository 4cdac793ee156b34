// Whole-file reads and atomic writes: a temporary file beside the target,
// flushed to disk, then renamed over it, so a crash leaves the old file or the
// new one, never half of either.
#pragma once
#include <cstdio>
#include <functional>
#include <string>

namespace s2f {

bool file_exists(const std::string& path);
bool read_whole_file(const std::string& path, std::string& bytes, std::string& error);

// `body` writes the contents to the open temporary file and returns false on
// its own failure. On any failure the temporary is removed, `path` is left as
// it was and `error` says "PATH: why".
bool write_file_atomically(const std::string& path, const std::function<bool(FILE*)>& body,
                           std::string& error, bool binary = true);
bool write_file_atomically(const std::string& path, const std::string& bytes, std::string& error);

// The binary model files' framing: `bytes` (the whole file at `path`) must be
// exactly `need` bytes, a header of `header` bytes, a body, and the body's
// checksum (base/hash.h, file_checksum_ok) as the last 8. False with "PATH:
// why" otherwise.
bool check_framed_file(const std::string& path, const std::string& bytes, size_t header, size_t need,
                       std::string& error);
// The same framing written: `bytes` (a header of `header` bytes, then the
// body) with the body's file_checksum appended, atomically.
bool write_framed_file(const std::string& path, std::string bytes, size_t header, std::string& error);

}  // namespace s2f
