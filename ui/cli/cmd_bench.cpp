// sketch2face bench: speed figures, one section per subsystem.
//
//   sketch2face bench [--json] [--only nn] [--runs N] [--isa scalar|avx2|avx512|neon]
//
// The sections live in bench/sections.h (bench_sections()); this file parses,
// runs the chosen ones and prints. Peers (libtorch, OpenCV dnn, CHOLMOD, CGAL)
// run in the bench programs, never here.
#include <cstdio>
#include <string>

#include "bench/sections.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

namespace {

void print_help() {
  std::printf(
      "usage: sketch2face bench [--json] [--only SECTION] [--runs N] [--isa scalar|avx2|avx512|neon]\n"
      "Speed figures per subsystem (sections:");
  for (const bench::Section& s : bench::bench_sections()) std::printf(" %s", s.name);
  std::printf(
      ").\n  --json   one JSON object on stdout, a key per section\n"
      "  --only   run one section\n  --runs   timed runs per case (default 200, at least 10)\n"
      "  --isa    force the nn kernel set (default: the best this CPU has)\n"
      "Peers (libtorch, OpenCV dnn): bench/run_nn.sh\n");
}

}  // namespace

int cmd_bench(int argc, char** argv) {
  Args args;
  std::string error;
  if (!parse_args(argc, argv, 1, {"--only", "--runs", "--isa"}, {"--json", "--help", "-h"}, args, error, 0))
    return fail("bench", error, 2);
  if (args.has("--help") || args.has("-h")) {
    print_help();
    return 0;
  }
  if (!args.positional.empty()) return fail("bench", "unexpected argument '" + args.positional[0] + "'", 2);
  bench::BenchOptions opt;
  opt.json = args.has("--json");
  opt.isa = args.get("--isa");
  if (!opt.isa.empty() && opt.isa != "scalar" && opt.isa != "avx2" && opt.isa != "avx512" && opt.isa != "neon")
    return fail("bench", "--isa must be scalar, avx2, avx512 or neon, got '" + opt.isa + "'", 2);
  if (args.values.count("--runs")) {
    if (!parse_int("--runs", args.get("--runs"), opt.runs, error, 10, 100000)) return fail("bench", error, 2);
  }
  const std::string only = args.get("--only");
  bool known = only.empty();
  for (const bench::Section& s : bench::bench_sections()) known = known || only == s.name;
  if (!known) return fail("bench", "unknown section '" + only + "' (see --help)", 2);
  Json js = Json::object();
  for (const bench::Section& s : bench::bench_sections()) {
    if (!only.empty() && only != s.name) continue;
    bench::SectionResult r;
    if (!s.run(opt, r, error)) return fail("bench", std::string(s.name) + ": " + error);
    js[s.name] = r.json;
    if (!opt.json) std::fputs(r.text.c_str(), stdout);
  }
  if (opt.json) print_json(js);
  return 0;
}

}  // namespace s2f::cli
