#include "base/cpu_features.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace s2f {

const char* simd_level_name(SimdLevel l) {
  return l == SimdLevel::avx512 ? "avx512" : l == SimdLevel::avx2 ? "avx2" : "scalar";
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
  }
  return false;
#else
  return l == SimdLevel::scalar;
#endif
}

static SimdLevel read_requested() {
  const char* env = std::getenv("S2F_ISA");
  if (!env) return SimdLevel::avx512;
  if (!std::strcmp(env, "scalar")) return SimdLevel::scalar;
  if (!std::strcmp(env, "avx2")) return SimdLevel::avx2;
  if (!std::strcmp(env, "avx512")) return SimdLevel::avx512;
  std::fprintf(stderr, "sketch2face: ignoring S2F_ISA=%s (scalar|avx2|avx512)\n", env);
  return SimdLevel::avx512;
}

SimdLevel simd_level_requested() {
  static const SimdLevel l = read_requested();
  return l;
}

static SimdLevel choose() {
  for (int i = int(simd_level_requested()); i > 0; --i)
    if (cpu_supports(SimdLevel(i))) return SimdLevel(i);
  return SimdLevel::scalar;
}

SimdLevel simd_level() {
  static const SimdLevel l = choose();
  return l;
}

}  // namespace s2f
