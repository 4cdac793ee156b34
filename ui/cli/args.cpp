#include "ui/cli/args.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "engine/pictures.h"

namespace s2f::cli {

bool Args::has(const std::string& flag) const {
  return std::find(flags.begin(), flags.end(), flag) != flags.end();
}

std::string Args::get(const std::string& name, const std::string& fallback) const {
  auto it = values.find(name);
  return it == values.end() ? fallback : it->second;
}

static bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// "-x..." that is not a number ("-1", "-.5").
static bool looks_like_option(const std::string& a) {
  return a.size() > 1 && a[0] == '-' && !(std::isdigit((unsigned char)a[1]) || a[1] == '.');
}

bool parse_args(int argc, char** argv, int first, const std::vector<std::string>& value_names,
                const std::vector<std::string>& flag_names, Args& args, std::string& error,
                int max_positional) {
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (!looks_like_option(a)) {
      if (max_positional >= 0 && int(args.positional.size()) >= max_positional) {
        error = max_positional == 0 ? "unexpected argument '" + a + "' (see --help)"
                                    : "unexpected extra argument '" + a + "' (see --help)";
        return false;
      }
      args.positional.push_back(a);
      continue;
    }
    if (contains(value_names, a)) {
      if (i + 1 >= argc) {
        error = "option " + a + " needs a value";
        return false;
      }
      const std::string v = argv[i + 1];
      if (looks_like_option(v) || v.empty()) {
        error = "option " + a + " needs a value, got " + (v.empty() ? std::string("''") : "option " + v);
        return false;
      }
      if (args.values.count(a)) {
        error = "option " + a + " given twice";
        return false;
      }
      args.values[a] = v;
      ++i;
    } else if (contains(flag_names, a)) {
      args.flags.push_back(a);
    } else {
      error = "unknown option " + a + " (see --help)";
      return false;
    }
  }
  return true;
}

bool parse_int(const std::string& name, const std::string& text, long& out, std::string& error, long lo,
               long hi) {
  errno = 0;
  char* end = nullptr;
  const bool digits = !text.empty() && (std::isdigit((unsigned char)text[0]) ||
                                        ((text[0] == '-' || text[0] == '+') && text.size() > 1 &&
                                         std::isdigit((unsigned char)text[1])));
  const long long v = digits ? std::strtoll(text.c_str(), &end, 10) : 0;
  if (!digits || *end != '\0') {
    error = name + " must be an integer, got '" + text + "'";
    return false;
  }
  if (errno == ERANGE || v < lo || v > hi) {
    error = name + " must be " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + text + "'";
    return false;
  }
  out = long(v);
  return true;
}

bool parse_float(const std::string& name, const std::string& text, double& out,
                 std::string& error) {
  errno = 0;
  char* end = nullptr;
  // Decimal only: strtod would also take hex floats, "inf" and "nan".
  bool plain = !text.empty();
  for (char c : text)
    if (!(std::isdigit((unsigned char)c) || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) plain = false;
  double v = plain ? std::strtod(text.c_str(), &end) : 0;
  if (!plain || *end != '\0' || errno != 0 || !std::isfinite(v)) {
    error = name + " must be a finite number, got '" + text + "'";
    return false;
  }
  out = v;
  return true;
}

bool parse_int_list(const std::string& name, const std::string& text, std::vector<int>& out, std::string& error,
                    long lo, long hi) {
  out.clear();
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    long v = 0;
    if (out.size() == 64 || !parse_int(name, text.substr(start, comma - start), v, error, lo, hi)) {
      if (out.size() == 64) error = name + " takes at most 64 numbers";
      return false;
    }
    out.push_back(int(v));
    if (comma == std::string::npos) return true;
    start = comma + 1;
  }
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

bool parse_float_list(const std::string& name, const std::string& text, std::vector<double>& out,
                      std::string& error) {
  out.clear();
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    double v = 0;
    if (out.size() == 64) return error = name + " takes at most 64 numbers", false;
    if (!parse_float(name, text.substr(start, comma - start), v, error)) return false;
    out.push_back(v);
    if (comma == std::string::npos) return true;
    start = comma + 1;
  }
}

bool output_writable(const std::string& path, std::string& error) {
  if (path.empty()) {
    error = "empty output path";
    return false;
  }
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      error = path + ": exists and is not a regular file";
      return false;
    }
    // No write bit is read-only even for root, who access() lets through.
    if (::access(path.c_str(), W_OK) != 0 || (st.st_mode & 0222) == 0) {
      error = path + ": not writable (read-only file)";
      return false;
    }
  }
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    error = path + ": folder " + dir + " does not exist";
    return false;
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    error = path + ": folder " + dir + " is not writable";
    return false;
  }
  // Known before the work: the file system takes names of at most NAME_MAX bytes.
  const long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  const size_t name = path.size() - (slash == std::string::npos ? 0 : slash + 1);
  if (name_max > 0 && name > size_t(name_max)) {
    error = path.substr(slash == std::string::npos ? 0 : slash + 1, 40) + "...: a file name of " +
            std::to_string(name) + " bytes, longer than the " + std::to_string(name_max) + " this folder takes";
    return false;
  }
  return true;
}

bool output_option(const Args& a, std::string& out, std::string& error) {
  out = a.get("-o", a.get("--out"));
  if (a.values.count("-o") && a.values.count("--out")) return error = "give -o or --out, not both", false;
  return true;
}

bool mesh_output_writable(const std::string& path, std::string& error) {
  return output_writable(path, error) && engine::face_mesh_format_known(path, error);
}

bool same_file(const std::string& a, const std::string& b) {
  if (a == b) return true;
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;
}

bool output_folder_writable(const std::string& dir, std::string& error) {
  struct stat st;
  if (::stat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) {
      error = dir + ": exists and is not a folder";
      return false;
    }
    if (::access(dir.c_str(), W_OK | X_OK) != 0) {
      error = dir + ": folder is not writable";
      return false;
    }
    return true;
  }
  // The nearest existing ancestor must be a writable folder (missing ones are made).
  std::string parent = dir;
  for (;;) {
    while (parent.size() > 1 && parent.back() == '/') parent.pop_back();
    const size_t slash = parent.find_last_of('/');
    parent = slash == std::string::npos ? "." : slash == 0 ? "/" : parent.substr(0, slash);
    if (::stat(parent.c_str(), &st) == 0 || parent == "." || parent == "/") break;
  }
  if (::stat(parent.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || ::access(parent.c_str(), W_OK | X_OK) != 0) {
    error = dir + ": cannot be created (" + parent + " is not a writable folder)";
    return false;
  }
  return true;
}

int fail(const std::string& cmd, const std::string& message, int code) {
  std::string m = message;
  for (char& c : m)  // one line, printable
    if (c == '\n' || c == '\r') c = ' ';
    else if ((unsigned char)c < 32 || (unsigned char)c == 127) c = '?';
  std::fprintf(stderr, "sketch2face %s: %s\n", cmd.c_str(), m.c_str());
  return code;
}

int exit_for(const std::string& error, std::initializer_list<std::string> inputs) {
  for (const std::string& in : inputs)
    if (!in.empty() && error.size() > in.size() && error.compare(0, in.size(), in) == 0 &&
        (in.back() == '/' || error[in.size()] == ':' || error[in.size()] == '/'))
      return kExitBadInput;
  return kExitFailed;
}

}  // namespace s2f::cli
