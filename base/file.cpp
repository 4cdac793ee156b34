#include "base/file.h"

#include "base/hash.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace s2f {

bool file_exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

namespace {

// A stream of no stated length (/dev/zero, a pipe) is read at most this far:
// every input the project reads from such a file (a sketch, a session, a
// stroke file, /proc's figures) is far smaller.
constexpr size_t kMaxStreamedBytes = size_t(256) << 20;

// A file whose length cannot be told (not a regular file, or one that says
// it is empty): streamed, in blocks, up to kMaxStreamedBytes.
bool stream_whole_file(const std::string& path, std::ifstream& in, std::string& bytes, std::string& error) {
  in.clear();
  in.seekg(0);
  in.clear();  // a pipe cannot seek: read it from where it is
  bytes.clear();
  char block[1 << 16];
  while (in.read(block, sizeof block) || in.gcount() > 0) {
    if (bytes.size() + size_t(in.gcount()) > kMaxStreamedBytes) {
      bytes.clear();
      error = path + ": not a regular file, and more than " + std::to_string(kMaxStreamedBytes >> 20) +
              " MB long (or endless)";
      return false;
    }
    bytes.append(block, size_t(in.gcount()));
  }
  return true;
}

bool fits_in_memory(std::streamoff size) {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages <= 0 || page <= 0 || double(size) <= double(pages) * double(page);
}

}  // namespace

bool read_whole_file(const std::string& path, std::string& bytes, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  // A regular file is read once into a string of its length (a 2 GB pack is
  // not copied through a growing stream).
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return error = path + ": is a folder, not a file", false;
  if (!std::filesystem::is_regular_file(path, ec)) return stream_whole_file(path, in, bytes, error);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size <= 0) return stream_whole_file(path, in, bytes, error);  // also /proc's files, which say 0 bytes
  in.seekg(0);
  bytes.clear();
  // More than the machine's memory is refused before any allocation, and an
  // allocation that fails anyway is refused too: a message, not a crash.
  const std::string too_large = path + ": too large to read (" + std::to_string(size) + " bytes)";
  if (!fits_in_memory(size)) return error = too_large, false;
  try {
    bytes.resize(size_t(size));
  } catch (const std::exception&) {
    return error = too_large, false;
  }
  if (size > 0 && !in.read(&bytes[0], size)) {
    bytes.clear();
    return error = path + ": read failed", false;
  }
  return true;
}

bool write_file_atomically(const std::string& path, const std::function<bool(FILE*)>& body,
                           std::string& error, bool binary) {
  // A link is written through: its file gets the new bytes and the link stays.
  std::string target = path;
  std::error_code ec;
  if (std::filesystem::is_symlink(path, ec)) {
    const std::filesystem::path real = std::filesystem::canonical(path, ec);
    if (!ec) target = real.string();
  }
  // The temporary beside the target; a name near the file system's limit
  // gets a shorter temporary (its head and a hash of the whole).
  std::string tmp = target + ".tmp";
  const size_t slash = target.find_last_of('/');
  const size_t name = target.size() - (slash == std::string::npos ? 0 : slash + 1);
  if (name + 4 > 255) {  // NAME_MAX of Linux's file systems
    char tag[24];
    std::snprintf(tag, sizeof tag, ".%016llx.tmp", static_cast<unsigned long long>(std::hash<std::string>()(target)));
    tmp = target.substr(0, target.size() - name + 200) + tag;
  }
  FILE* f = std::fopen(tmp.c_str(), binary ? "wb" : "w");
  if (!f) {
    error = path + ": cannot open for writing (" + std::strerror(errno) + ")";
    return false;
  }
  // A file written again keeps its permissions (a private file stays private).
  struct stat old;
  if (::stat(target.c_str(), &old) == 0 && S_ISREG(old.st_mode)) ::fchmod(fileno(f), old.st_mode & 07777);
  bool ok = body(f) && !std::ferror(f) && std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
  ok = std::fclose(f) == 0 && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    error = path + ": write failed";
    return false;
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    std::remove(tmp.c_str());
    error = path + ": cannot rename the temporary file into place";
    return false;
  }
  return true;
}

bool write_file_atomically(const std::string& path, const std::string& bytes, std::string& error) {
  return write_file_atomically(
      path, [&](FILE* f) { return std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size(); }, error);
}

bool write_framed_file(const std::string& path, std::string bytes, size_t header, std::string& error) {
  const uint64_t sum = file_checksum(bytes.data() + header, bytes.size() - header);
  bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return write_file_atomically(path, bytes, error);
}

bool check_framed_file(const std::string& path, const std::string& bytes, size_t header, size_t need,
                       std::string& error) {
  if (bytes.size() != need) {
    error = path + ": size " + std::to_string(bytes.size()) + " bytes, expected " + std::to_string(need) +
            (bytes.size() < need ? " (truncated)" : "");
    return false;
  }
  uint64_t sum;
  std::memcpy(&sum, bytes.data() + need - sizeof sum, sizeof sum);
  if (!file_checksum_ok(bytes.data() + header, need - header - sizeof sum, sum)) {
    error = path + ": checksum mismatch (corrupt file)";
    return false;
  }
  return true;
}

}  // namespace s2f
