// The sections of `sketch2face bench`: each fills one JSON object and a
// human-readable table. Add one by writing a function and a row in
// bench_sections(). Peers (libtorch, OpenCV dnn, CHOLMOD, CGAL) run in the
// bench programs, never here.
#pragma once
#include <string>
#include <vector>

#include "bench/json_figures.h"

namespace s2f::bench {

struct BenchOptions {
  bool json = false;
  long runs = 200;
  std::string isa;  // empty: the dispatcher's choice
};

// One section's result: a JSON object and human-readable lines.
struct SectionResult {
  Json json;
  std::string text;
};

struct Section {
  const char* name;
  bool (*run)(const BenchOptions&, SectionResult&, std::string&);
};

const std::vector<Section>& bench_sections();

}  // namespace s2f::bench
