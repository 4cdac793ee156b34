#include "engine/offline/run_util.h"

#include <cstdio>

namespace s2f::engine {

std::string format_hms(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  char b[32];
  const long t = long(s + 0.5);
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return b;
}

}  // namespace s2f::engine
