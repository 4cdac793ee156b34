// Minimal flag parser for the sketch2face subcommands.
// Flags are `--name value` or `--flag`; everything else is positional.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace s2f::cli {

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;  // "--name value" (also "-o value")
  std::vector<std::string> flags;             // "--flag"

  bool has(const std::string& flag) const;
  // Value of --name, or `fallback` when absent.
  std::string get(const std::string& name, const std::string& fallback = "") const;
};

// Parses argv[first..argc). `value_names` are the options that take a value;
// any other "--x" is a flag. Returns false with `error` set on a missing value
// or an option not in `value_names` or `flag_names`.
bool parse_args(int argc, char** argv, int first, const std::vector<std::string>& value_names,
                const std::vector<std::string>& flag_names, Args& args, std::string& error);

// Parses an integer or a float; false (with `error`) when `text` is not one.
bool parse_int(const std::string& name, const std::string& text, long& out, std::string& error);
bool parse_float(const std::string& name, const std::string& text, double& out,
                 std::string& error);

// Prints "sketch2face <cmd>: <message>" to stderr and returns 2 (bad input) or 1.
int fail(const std::string& cmd, const std::string& message, int code = 1);

}  // namespace s2f::cli
