#include "ui/cli/args.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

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

bool parse_args(int argc, char** argv, int first, const std::vector<std::string>& value_names,
                const std::vector<std::string>& flag_names, Args& args, std::string& error) {
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    bool is_option = a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (isdigit(a[1]) || a[1] == '.'));
    if (!is_option) {
      args.positional.push_back(a);
      continue;
    }
    if (contains(value_names, a)) {
      if (i + 1 >= argc) {
        error = "option " + a + " needs a value";
        return false;
      }
      args.values[a] = argv[++i];
    } else if (contains(flag_names, a)) {
      args.flags.push_back(a);
    } else {
      error = "unknown option " + a + " (see --help)";
      return false;
    }
  }
  return true;
}

bool parse_int(const std::string& name, const std::string& text, long& out, std::string& error) {
  errno = 0;
  char* end = nullptr;
  long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0) {
    error = name + " must be an integer, got '" + text + "'";
    return false;
  }
  out = v;
  return true;
}

bool parse_float(const std::string& name, const std::string& text, double& out,
                 std::string& error) {
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
    error = name + " must be a finite number, got '" + text + "'";
    return false;
  }
  out = v;
  return true;
}

int fail(const std::string& cmd, const std::string& message, int code) {
  std::fprintf(stderr, "sketch2face %s: %s\n", cmd.c_str(), message.c_str());
  return code;
}

}  // namespace s2f::cli
