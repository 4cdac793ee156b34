// Atomic writes: the new bytes or the old ones, never a half file, no
// temporary left behind.
#include <catch2/catch.hpp>
#include <cstdio>
#include <string>

#include "base/file.h"

using namespace s2f;

namespace {
std::string temp_path(const char* name) { return std::string("/tmp/s2f_test_base_") + name; }
}  // namespace

TEST_CASE("write_file_atomically replaces the file and leaves no temporary", "[file]") {
  const std::string p = temp_path("atomic.txt");
  std::string error, back;
  REQUIRE(write_file_atomically(p, std::string("first"), error));
  REQUIRE(write_file_atomically(p, std::string("second"), error));
  REQUIRE(read_whole_file(p, back, error));
  CHECK(back == "second");
  CHECK_FALSE(file_exists(p + ".tmp"));
  std::remove(p.c_str());
}

TEST_CASE("a failed atomic write keeps the old file and says why", "[file]") {
  const std::string p = temp_path("keep.txt");
  std::string error, back;
  REQUIRE(write_file_atomically(p, std::string("old"), error));
  CHECK_FALSE(write_file_atomically(p, [](FILE* f) { return std::fputs("half", f) >= 0 && false; }, error));
  CHECK(error.find(p) != std::string::npos);
  REQUIRE(read_whole_file(p, back, error));
  CHECK(back == "old");
  CHECK_FALSE(file_exists(p + ".tmp"));
  CHECK_FALSE(write_file_atomically("/nonexistent-dir/x.txt", std::string("x"), error));
  CHECK(error.find("cannot open for writing") != std::string::npos);
  CHECK_FALSE(read_whole_file("/nonexistent-dir/x.txt", back, error));
  std::remove(p.c_str());
}
