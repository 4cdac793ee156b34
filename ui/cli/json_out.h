// The pieces every --json output of the CLI shares: the object type (keys in
// insertion order), the old printed precision, and printing.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace s2f::cli {

using Json = nlohmann::ordered_json;

// `x` with `decimals` digits after the point, as "%.Nf" printed it: the
// figures keep the precision readers saw before they were written as JSON.
double json_fixed(double x, int decimals);

// `x` with `digits` significant digits, as "%.Ng" printed it.
double json_sig(double x, int digits);

// The floats of `x`, 6 significant digits each ("%.6g").
Json json_floats(const Eigen::VectorXf& x);

// A mesh checksum as its 16 hex digits (as session files hold it).
std::string json_hash(uint64_t h);

// Prints `j` compactly on one line of stdout. Bytes that are not UTF-8 (a
// path can hold any) become U+FFFD rather than an exception.
void print_json(const Json& j);

}  // namespace s2f::cli
