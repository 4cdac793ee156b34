// Whole-file reads and atomic writes (temp file, then rename), and a checksum.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace s2f {

bool read_whole_file(const std::string& path, std::string& bytes, std::string& error);
// Writes `bytes` to path + ".tmp" and renames it over `path`.
bool write_file_atomically(const std::string& path, const std::string& bytes, std::string& error);
// FNV-1a, 64 bit: detects corruption, not tampering.
uint64_t fnv1a64(const void* data, size_t n, uint64_t h = 0xcbf29ce484222325ull);

}  // namespace s2f
