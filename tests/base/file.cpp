// Atomic writes: the new bytes or the old ones, never a half file, no
// temporary left behind; the model files' framing and its checksums.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "base/file.h"
#include "base/hash.h"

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

TEST_CASE("write_file_atomically takes a name at the file system's limit (its temporary is shorter)", "[file]") {
  namespace fs = std::filesystem;
  const std::string dir = temp_path("long_names");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string p = dir + "/" + std::string(251, 'n') + ".obj";  // 255 bytes
  std::string error, back;
  REQUIRE(write_file_atomically(p, std::string("x"), error));
  REQUIRE(read_whole_file(p, back, error));
  CHECK(back == "x");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);  // no temporary left
  fs::remove_all(dir);
}

TEST_CASE("write_file_atomically writes through a link and keeps the file's permissions", "[file]") {
  namespace fs = std::filesystem;
  const std::string real = temp_path("linked.txt"), link = temp_path("link.txt");
  std::string error, back;
  std::remove(link.c_str());
  REQUIRE(write_file_atomically(real, std::string("first"), error));
  fs::permissions(real, fs::perms::owner_read | fs::perms::owner_write);  // 0600
  fs::create_symlink(real, link);
  REQUIRE(write_file_atomically(link, std::string("second"), error));
  CHECK(fs::is_symlink(link));  // still a link
  REQUIRE(read_whole_file(real, back, error));
  CHECK(back == "second");      // its file got the bytes
  CHECK((fs::status(real).permissions() & fs::perms::all) == (fs::perms::owner_read | fs::perms::owner_write));
  CHECK_FALSE(file_exists(real + ".tmp"));
  CHECK_FALSE(file_exists(link + ".tmp"));
  std::remove(link.c_str());
  std::remove(real.c_str());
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

TEST_CASE("framed files are written with hash64 and read with it or with an older file's FNV-1a", "[file]") {
  const std::string p = temp_path("framed.bin");
  const std::string head = "HEAD", body = "a model file's body, any bytes";
  std::string error, back;
  REQUIRE(write_framed_file(p, head + body, head.size(), error));
  REQUIRE(read_whole_file(p, back, error));
  uint64_t sum;
  std::memcpy(&sum, back.data() + back.size() - 8, 8);
  CHECK(sum == hash64(body.data(), body.size()));
  CHECK(check_framed_file(p, back, head.size(), back.size(), error));
  // The same body framed as files were before, with its FNV-1a: still read.
  std::string old = head + body;
  const uint64_t fnv = fnv1a64(body.data(), body.size());
  old.append(reinterpret_cast<const char*>(&fnv), 8);
  CHECK(check_framed_file(p, old, head.size(), old.size(), error));
  // One flipped bit of the body is refused under either sum.
  for (std::string* f : {&back, &old}) {
    (*f)[head.size() + 3] ^= 1;
    error.clear();
    CHECK_FALSE(check_framed_file(p, *f, head.size(), f->size(), error));
    CHECK(error.find("checksum mismatch") != std::string::npos);
  }
  std::remove(p.c_str());
}

TEST_CASE("read_whole_file refuses a file too large to hold and a folder, and reads an empty one and /proc's", "[file]") {
  const std::string p = temp_path("huge.bin");
  std::string error, bytes;
  {
    std::FILE* f = std::fopen(p.c_str(), "wb");
    REQUIRE(f);
    std::fclose(f);
  }
  CHECK(read_whole_file(p, bytes, error));
  CHECK(bytes.empty());
  // A file that says 0 bytes but has some (/proc's) is streamed.
  REQUIRE(read_whole_file("/proc/self/status", bytes, error));
  CHECK(bytes.find("Name:") != std::string::npos);
  // 4 TiB, sparse: no disk is used, and no memory can hold it.
  std::error_code ec;
  std::filesystem::resize_file(p, uintmax_t(4) << 40, ec);
  REQUIRE_FALSE(ec);
  CHECK_FALSE(read_whole_file(p, bytes, error));
  CHECK(error.find("too large to read") != std::string::npos);
  std::remove(p.c_str());
  // A folder is said to be one, not read as an empty file.
  CHECK_FALSE(read_whole_file("/tmp", bytes, error));
  CHECK(error.find("is a folder") != std::string::npos);
  // An endless device is read only so far, then refused.
  CHECK_FALSE(read_whole_file("/dev/zero", bytes, error));
  CHECK(error.find("endless") != std::string::npos);
  CHECK(bytes.empty());
}
