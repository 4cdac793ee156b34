// Small pieces of the CLI's hand-formatted --json output.
#pragma once
#include <Eigen/Core>
#include <string>

namespace s2f::cli {

// A JSON array of the floats of `x` ("%.6g" each).
std::string json_floats(const Eigen::VectorXf& x);

}  // namespace s2f::cli
