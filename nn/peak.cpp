#include "nn/peak.h"

#include "base/thread_pool.h"

#include <algorithm>
#include <ctime>
#include <thread>
#include <vector>

namespace s2f::nn {

// Each thread times itself in CPU time, not wall time: the 2 cores are shared
// with other processes, and time spent descheduled says nothing about the
// hardware. The peak of n threads is the sum of their rates.
static double thread_cpu_s() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

// Only this architecture's loops are in the build (nn/CMakeLists.txt).
static double (*fma_loop_for(Isa i))(long) {
#if defined(__x86_64__)
  if (i == Isa::avx512) return avx512::fma_loop;
  if (i == Isa::avx2) return avx2::fma_loop;
#elif defined(__aarch64__)
  if (i == Isa::neon) return neon::fma_loop;
#endif
  return nullptr;
}

double fma_peak_gflops(Isa i, int threads) {
  if (i == Isa::scalar || !kernels_for(i)) return 0;
  auto loop = fma_loop_for(i);
  if (!loop) return 0;
  const long iters = 10'000'000;  // ~0.05 s per thread at ~4 GHz
  std::vector<double> rate(static_cast<size_t>(threads), 0.0);
  run_threads(threads, [&](int t) {
    for (int rep = 0; rep < 3; ++rep) {  // best of 3
      double t0 = thread_cpu_s();
      volatile double sink = loop(iters);
      (void)sink;
      double s = thread_cpu_s() - t0;
      rate[size_t(t)] = std::max(rate[size_t(t)], double(iters) * kFmaLoopFlops(i) / s * 1e-9);
    }
  });
  double sum = 0;
  for (double r : rate) sum += r;
  return sum;
}

}  // namespace s2f::nn
