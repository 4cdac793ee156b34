#include "base/cpu_features.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace s2f {

const char* simd_level_name(SimdLevel l) {
  switch (l) {
    case SimdLevel::scalar: return "scalar";
    case SimdLevel::avx2: return "avx2";
    case SimdLevel::avx512: return "avx512";
    case SimdLevel::neon: return "neon";
  }
  return "scalar";
}

// This architecture's levels, worst first: a request picks the best supported
// one at or below it on this ladder.
#if defined(__x86_64__) || defined(__i386__)
static const SimdLevel kLadder[] = {SimdLevel::scalar, SimdLevel::avx2, SimdLevel::avx512};
#elif defined(__aarch64__)
static const SimdLevel kLadder[] = {SimdLevel::scalar, SimdLevel::neon};
#else
static const SimdLevel kLadder[] = {SimdLevel::scalar};
#endif
static constexpr int kLadderSize = int(sizeof kLadder / sizeof kLadder[0]);

static int ladder_index(SimdLevel l) {
  for (int i = 0; i < kLadderSize; ++i)
    if (kLadder[i] == l) return i;
  return -1;
}

#if defined(__x86_64__) || defined(__i386__)
// F16C from CPUID leaf 1 (ECX bit 29): clang's __builtin_cpu_supports lacks it.
static bool cpu_has_f16c() {
  unsigned a, b, c, d;
  return __get_cpuid(1, &a, &b, &c, &d) && (c & (1u << 29));
}
#endif

bool cpu_supports(SimdLevel l) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  switch (l) {
    case SimdLevel::scalar: return true;
    case SimdLevel::avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && cpu_has_f16c();
    case SimdLevel::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("fma");
    case SimdLevel::neon: return false;
  }
  return false;
#elif defined(__aarch64__)
  // Advanced SIMD (with fused multiply-add and f16 conversion) is part of
  // every ARMv8-A core, so there is nothing to probe.
  return l == SimdLevel::scalar || l == SimdLevel::neon;
#else
  return l == SimdLevel::scalar;
#endif
}

static SimdLevel read_requested() {
  const SimdLevel best = kLadder[kLadderSize - 1];
  const char* env = std::getenv("S2F_ISA");
  if (!env) return best;
  for (int i = 0; i < kLadderSize; ++i)
    if (!std::strcmp(env, simd_level_name(kLadder[i]))) return kLadder[i];
  std::string names;
  for (int i = 0; i < kLadderSize; ++i) names += (i ? "|" : "") + std::string(simd_level_name(kLadder[i]));
  std::fprintf(stderr, "sketch2face: ignoring S2F_ISA=%s (this build knows %s)\n", env, names.c_str());
  return best;
}

SimdLevel simd_level_requested() {
  static const SimdLevel l = read_requested();
  return l;
}

static SimdLevel choose() {
  for (int i = ladder_index(simd_level_requested()); i > 0; --i)
    if (cpu_supports(kLadder[i])) return kLadder[i];
  return SimdLevel::scalar;
}

SimdLevel simd_level() {
  static const SimdLevel l = choose();
  return l;
}

}  // namespace s2f
