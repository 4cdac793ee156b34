// Shared by the libFuzzer targets of tests/fuzz: the readers take paths, so
// each input is written to one scratch file per process first.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace s2f::fuzz {

inline std::string scratch_path(const char* ext) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp && *tmp ? tmp : "/tmp") + "/s2f_fuzz_" + std::to_string(::getpid()) + ext;
}

inline void write_scratch(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

// A refusal must say why.
inline void check_refusal(bool ok, const std::string& error) {
  if (!ok && error.empty()) std::abort();
}

}  // namespace s2f::fuzz
