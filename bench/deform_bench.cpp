// bench/deform_bench: per-edit, factorisation and 100-edit figures of the
// prefactored Laplacian deformation on the ICT template.
//   deform_bench [--ict DIR] [--repeats N] [--json]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench/deform_cases.h"

int main(int argc, char** argv) {
  std::string ict;
  int repeats = 50;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--ict") && i + 1 < argc) ict = argv[++i];
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: deform_bench [--ict DIR] [--repeats N] [--json]\n");
      return 2;
    }
  }
  if (repeats < 1) {
    std::fprintf(stderr, "deform_bench: --repeats must be at least 1\n");
    return 2;
  }
  s2f::bench::DeformBenchResult r;
  std::string error;
  if (!s2f::bench::bench_deform(ict, repeats, r, error)) {
    std::fprintf(stderr, "deform_bench: %s\n", error.c_str());
    return 1;
  }
  if (json) {
    std::printf("%s\n", s2f::bench::json_line(s2f::bench::bench_deform_json(r)).c_str());
    return 0;
  }
  std::fputs(s2f::bench::bench_deform_text(r).c_str(), stdout);
  return 0;
}
