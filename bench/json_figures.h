// The bench programs' JSON: nlohmann's ordered objects (keys as written) and
// figures rounded as the tables print them.
#pragma once
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

namespace s2f::bench {

using Json = nlohmann::ordered_json;

// `x` as "%.Nf" (fixed) or "%.Ng" (significant) printed it, back as a number.
inline double json_printed(const char* format, int n, double x) {
  if (!(std::fabs(x) < 1e15)) return x;  // nan, inf (dumped as null) and figures past any precision
  char b[64];
  std::snprintf(b, sizeof b, format, n, x);
  return std::strtod(b, nullptr);
}
inline double fixed(double x, int decimals) { return json_printed("%.*f", decimals, x); }
inline double sig(double x, int digits) { return json_printed("%.*g", digits, x); }

// One line, compact; bytes that are not UTF-8 become U+FFFD.
inline std::string json_line(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

}  // namespace s2f::bench
