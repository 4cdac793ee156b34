#include "ui/cli/json_out.h"

#include <cstdio>

namespace s2f::cli {

std::string json_floats(const Eigen::VectorXf& x) {
  std::string out = "[";
  char b[32];
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    std::snprintf(b, sizeof b, "%s%.6g", i ? ", " : "", double(x[i]));
    out += b;
  }
  return out + "]";
}

}  // namespace s2f::cli
