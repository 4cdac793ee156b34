// bench/deform_bench: per-edit, factorisation and 100-edit figures of the
// prefactored Laplacian deformation on the ICT template (issue 6).
//   deform_bench [--ict DIR] [--repeats N] [--json]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "geom/deform_bench.h"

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
  s2f::DeformBenchResult r;
  std::string error;
  if (!s2f::bench_deform(ict, repeats, r, error)) {
    std::fprintf(stderr, "deform_bench: %s\n", error.c_str());
    return 1;
  }
  if (json) {
    std::printf("%s\n", s2f::bench_deform_json(r).c_str());
    return 0;
  }
  std::fputs(s2f::bench_deform_text(r).c_str(), stdout);
  return 0;
}
