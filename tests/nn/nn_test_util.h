// Shared helpers for the nn tests: seeded data and the normalised error.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "nn/ops.h"

namespace s2f::nn::test {

inline std::vector<float> random_vec(size_t n, uint64_t seed, float lo = -1, float hi = 1) {
  std::mt19937_64 rng(seed);
  std::vector<float> v(n);
  for (float& x : v) x = lo + (hi - lo) * float(double(rng() >> 11) * 0x1.0p-53);
  return v;
}

// sum (a - b)^2 / sum b^2: the error measure every SIMD-vs-reference test uses.
inline double nmse(const float* a, const float* ref, size_t n) {
  double num = 0, den = 0;
  for (size_t i = 0; i < n; ++i) {
    double d = double(a[i]) - ref[i];
    num += d * d;
    den += double(ref[i]) * ref[i];
  }
  return den > 0 ? num / den : num;
}

// Every SIMD kernel set this CPU and build can run (the scalar reference
// excluded): avx2 and avx512 on x86-64, neon on aarch64.
inline std::vector<const Kernels*> simd_kernels() {
  std::vector<const Kernels*> v;
  for (Isa i : {Isa::avx2, Isa::avx512, Isa::neon})
    if (const Kernels* k = kernels_for(i)) v.push_back(k);
  return v;
}

}  // namespace s2f::nn::test
