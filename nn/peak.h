// This machine's measured FMA peak: a register-resident loop of independent
// FMAs on the widest vectors the kernel set uses.
#pragma once
#include "nn/ops.h"

namespace s2f::nn {

// GFLOP/s (2 per FMA lane) of `threads` threads running the loop at once.
double fma_peak_gflops(Isa i, int threads);

namespace avx2 {
double fma_loop(long iters);  // returns a value that depends on the loop (keeps it live)
}
namespace avx512 {
double fma_loop(long iters);
}
namespace neon {
double fma_loop(long iters);
}
// Per iteration: 12 FMAs of the set's lanes, 2 flops each.
constexpr int kFmaLoopFlops(Isa i) {
  return 12 * 2 * (i == Isa::avx512 ? 16 : i == Isa::avx2 ? 8 : i == Isa::neon ? 4 : 1);
}

}  // namespace s2f::nn
