// The benchmark's networks and input, shared by `sketch2face bench` and the
// peer program (bench/nn_peers.cpp) so every engine runs the same case.
#pragma once
#include <string>
#include <vector>

#include "nn/net_config.h"

namespace s2f::nn {

struct BenchCase {
  std::string name;   // "pixel_shape_cnn_full", ...
  NetConfig config;
  int threads;
  DType fc_type;      // FC weight storage
};

// The bench table: full-width PixelShapeCNN on 1 and 2 threads (f32, and
// bf16 on 2 threads; and without AlexNet's conv groups on 2 threads), the
// shipped network and the gesture CNN on 1 thread.
std::vector<BenchCase> bench_cases();
constexpr uint64_t kBenchSeed = 2017;

// A deterministic 256 x 256 sketch-like image (1 = line, 0 = background) and a
// shape code; the same bytes for every engine.
std::vector<float> bench_image(int size);
std::vector<float> bench_shape_code(int dim);

}  // namespace s2f::nn
