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
constexpr int kFmaLoopFlops(Isa i) { return i == Isa::avx512 ? 12 * 16 * 2 : 12 * 8 * 2; }  // per iteration

}  // namespace s2f::nn
