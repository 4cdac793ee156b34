// The argument layer of the sketch2face subcommands.
// Flags are `--name value` or `--flag`; everything else is positional.
// Value options never take an option as their value (`-o --json` is refused),
// numbers are parsed as 64-bit and then checked against their range, and
// unknown options and stray arguments are refused at parse time.
#pragma once
#include <cstdint>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

namespace s2f::cli {

// Exit codes of every subcommand (README "Command line", docs/reliability.md).
enum ExitCode : int {
  kExitOk = 0,         // done, or --help
  kExitFailed = 1,     // the work failed: model folder, weights, ICT data, an output that cannot be written
  kExitUsage = 2,      // bad command line: unknown command or option, missing or out-of-range value, stray argument
  kExitBadInput = 3,   // an input file is refused: unreadable, malformed, or not a plausible sketch
  kExitInternal = 70,  // an internal error (an exception escaped, out of memory)
};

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
// (or one that is itself an option), an option not in `value_names` or
// `flag_names`, an option given twice, or more than `max_positional`
// positional arguments (-1: any number).
bool parse_args(int argc, char** argv, int first, const std::vector<std::string>& value_names,
                const std::vector<std::string>& flag_names, Args& args, std::string& error,
                int max_positional = -1);

// Parses a decimal integer (64-bit) and checks lo <= value <= hi; false (with
// `error`) when `text` is not one or is out of range. The default range is int's.
bool parse_int(const std::string& name, const std::string& text, long& out, std::string& error,
               long lo = -2147483647L - 1, long hi = 2147483647L);
// Parses "a,b,c" (1 to 64 integers, each in lo..hi).
bool parse_int_list(const std::string& name, const std::string& text, std::vector<int>& out, std::string& error,
                    long lo, long hi);
// Parses a finite decimal number (no hex, no inf / nan).
bool parse_float(const std::string& name, const std::string& text, double& out,
                 std::string& error);
// "a,b,,c" as {"a", "b", "c"}: the comma-separated items, empty ones left out.
std::vector<std::string> split_list(const std::string& text);
// Parses "a,b,c" (1 to 64 finite numbers).
bool parse_float_list(const std::string& name, const std::string& text, std::vector<double>& out,
                      std::string& error);

// True when `path` can be written: its folder exists and is writable and, if
// the file exists, it is a writable regular file. Checked before long work.
bool output_writable(const std::string& path, std::string& error);
// The output named by -o or its long form --out ("" when neither); false,
// with `error`, when both are given.
bool output_option(const Args& a, std::string& out, std::string& error);
// output_writable, and an extension engine::write_face_mesh takes (.obj,
// .ply, .glb, .gltf): a bad name is refused before the work, not after.
bool mesh_output_writable(const std::string& path, std::string& error);
// True when `a` and `b` name the same file: the same path, or one existing
// file reached through links or another spelling. Inputs are never overwritten.
bool same_file(const std::string& a, const std::string& b);

// True when folder `dir` is writable, or does not exist and can be made in a
// writable parent folder.
bool output_folder_writable(const std::string& dir, std::string& error);

// Prints "sketch2face <cmd>: <message>" to stderr (one line) and returns `code`.
int fail(const std::string& cmd, const std::string& message, int code = kExitFailed);
// kExitBadInput when `error` names one of the input files or folders first
// (readers say "PATH: why", "DIR/FILE: why"), else kExitFailed: a refused input is told from a failed run.
int exit_for(const std::string& error, std::initializer_list<std::string> inputs);

}  // namespace s2f::cli
