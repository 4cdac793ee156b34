// The one dispatch point: a kernel table per ISA, the best chosen once from CPUID.
#include <cpuid.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "nn/ops.h"

namespace s2f::nn {

const char* isa_name(isa i) {
  return i == isa::avx512 ? "avx512" : i == isa::avx2 ? "avx2" : "scalar";
}

static const kernels kScalar = {isa::scalar, 1, ref::conv, ref::fc, ref::maxpool, ref::relu};
static const kernels kAvx2 = {isa::avx2, 8, avx2::conv, avx2::fc, avx2::maxpool, avx2::relu};
static const kernels kAvx512 = {isa::avx512, 16, avx512::conv, avx512::fc, avx512::maxpool,
                                avx512::relu};

// F16C from CPUID leaf 1 (ECX bit 29): clang's __builtin_cpu_supports lacks it.
static bool cpu_has_f16c() {
  unsigned a, b, c, d;
  return __get_cpuid(1, &a, &b, &c, &d) && (c & (1u << 29));
}

static bool cpu_has(isa i) {
  __builtin_cpu_init();
  switch (i) {
    case isa::scalar: return true;
    case isa::avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && cpu_has_f16c();
    case isa::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("fma");
  }
  return false;
}

const kernels* kernels_for(isa i) {
  if (!cpu_has(i)) return nullptr;
  return i == isa::avx512 ? &kAvx512 : i == isa::avx2 ? &kAvx2 : &kScalar;
}

static const kernels& choose() {
  isa want = isa::avx512;
  if (const char* env = std::getenv("S2F_ISA")) {
    if (!std::strcmp(env, "scalar")) want = isa::scalar;
    else if (!std::strcmp(env, "avx2")) want = isa::avx2;
    else if (!std::strcmp(env, "avx512")) want = isa::avx512;
    else std::fprintf(stderr, "s2f::nn: ignoring S2F_ISA=%s (scalar|avx2|avx512)\n", env);
  }
  for (int i = int(want); i >= 0; --i)
    if (const kernels* k = kernels_for(isa(i))) return *k;
  return kScalar;
}

const kernels& kernels_best() {
  static const kernels& k = choose();  // once, at first use
  return k;
}

}  // namespace s2f::nn
