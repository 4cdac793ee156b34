#include "ui/cli/json_out.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace s2f::cli {

namespace {

double via_printf(const char* format, int n, double x) {
  if (!(std::fabs(x) < 1e15)) return x;  // nan, inf (dumped as null) and figures past any fixed precision
  char b[64];
  std::snprintf(b, sizeof b, format, n, x);
  return std::strtod(b, nullptr);
}

}  // namespace

double json_fixed(double x, int decimals) { return via_printf("%.*f", decimals, x); }

double json_sig(double x, int digits) { return via_printf("%.*g", digits, x); }

Json json_floats(const Eigen::VectorXf& x) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < x.size(); ++i) out.push_back(json_sig(double(x[i]), 6));
  return out;
}

std::string json_hash(uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016" PRIx64, h);
  return b;
}

void print_json(const Json& j) {
  std::printf("%s\n", j.dump(-1, ' ', false, Json::error_handler_t::replace).c_str());
}

}  // namespace s2f::cli
