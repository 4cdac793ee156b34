// The one dispatch point: a kernel table per ISA, the best chosen once from
// the CPU's features (base/cpu_features.h). A build holds the tables of its
// architecture only (nn/CMakeLists.txt compiles avx2/ and avx512/ on x86-64,
// neon/ on aarch64); every build has the scalar reference.
#include "base/cpu_features.h"
#include "nn/ops.h"

#if defined(__x86_64__)
#define S2F_NN_X86 1
#elif defined(__aarch64__)
#define S2F_NN_NEON 1
#include <asm/hwcap.h>
#include <sys/auxv.h>
#endif

namespace s2f::nn {

const char* isa_name(Isa i) { return simd_level_name(SimdLevel(int(i))); }

static const Kernels kScalar = {Isa::scalar, 1, ref::conv, ref::fc, ref::maxpool, ref::relu,
                                ref::conv_i8, ref::fc_i8, "scalar", ref::wino_in, ref::wino};
#if S2F_NN_X86
// int8: vpdpbusd where the CPU has AVX-512 VNNI, else vpmaddubsw + vpmaddwd
// (same integers: ops_int8.h).
static bool cpu_has_vnni() {
  __builtin_cpu_init();  // static initialisation may run before the libc's
  return __builtin_cpu_supports("avx512vnni");
}
static const Kernels kAvx2 = {Isa::avx2, 8, avx2::conv, avx2::fc, avx2::maxpool, avx2::relu,
                              avx2::conv_i8, avx2::fc_i8, "avx2", avx2::wino_in, avx2::wino};
static const Kernels kAvx512 = {Isa::avx512, 16, avx512::conv, avx512::fc, avx512::maxpool,
                                avx512::relu,
                                cpu_has_vnni() ? avx512_vnni::conv_i8 : avx512::conv_i8,
                                cpu_has_vnni() ? avx512_vnni::fc_i8 : avx512::fc_i8,
                                cpu_has_vnni() ? "vnni" : "avx512bw", avx512::wino_in, avx512::wino};
#endif
#if S2F_NN_NEON
// 4 lanes of float32x4_t: the channel block is 4. int8: sdot where the CPU
// has the ARMv8.2 dot product (HWCAP_ASIMDDP), else smull + pairwise adds.
static bool cpu_has_dotprod() { return (getauxval(AT_HWCAP) & HWCAP_ASIMDDP) != 0; }
static const Kernels kNeon = {Isa::neon, 4, neon::conv, neon::fc, neon::maxpool, neon::relu,
                              cpu_has_dotprod() ? neon_dot::conv_i8 : neon::conv_i8,
                              cpu_has_dotprod() ? neon_dot::fc_i8 : neon::fc_i8,
                              cpu_has_dotprod() ? "dotprod" : "neon", neon::wino_in, neon::wino};
#endif

static bool cpu_has(Isa i) { return cpu_supports(SimdLevel(int(i))); }

const Kernels* kernels_for(Isa i) {
  if (!cpu_has(i)) return nullptr;
  switch (i) {
    case Isa::scalar: return &kScalar;
#if S2F_NN_X86
    case Isa::avx2: return &kAvx2;
    case Isa::avx512: return &kAvx512;
#endif
#if S2F_NN_NEON
    case Isa::neon: return &kNeon;
#endif
    default: return nullptr;  // another architecture's set: not in this build
  }
}

// S2F_ISA caps the choice (base/cpu_features.h decides, for every SIMD user
// alike); the scalar reference when this build lacks the level's table.
static const Kernels& choose() {
  if (const Kernels* k = kernels_for(Isa(int(simd_level())))) return *k;
  return kScalar;
}

const Kernels& kernels_best() {
  static const Kernels& k = choose();  // once, at first use
  return k;
}

}  // namespace s2f::nn
