// The one dispatch point: a kernel table per ISA, the best chosen once from CPUID.
#include "base/cpu_features.h"
#include "nn/ops.h"

namespace s2f::nn {

const char* isa_name(Isa i) {
  return i == Isa::avx512 ? "avx512" : i == Isa::avx2 ? "avx2" : "scalar";
}

static const Kernels kScalar = {Isa::scalar, 1, ref::conv, ref::fc, ref::maxpool, ref::relu};
static const Kernels kAvx2 = {Isa::avx2, 8, avx2::conv, avx2::fc, avx2::maxpool, avx2::relu};
static const Kernels kAvx512 = {Isa::avx512, 16, avx512::conv, avx512::fc, avx512::maxpool,
                                avx512::relu};

static bool cpu_has(Isa i) { return cpu_supports(SimdLevel(int(i))); }

const Kernels* kernels_for(Isa i) {
  if (!cpu_has(i)) return nullptr;
  return i == Isa::avx512 ? &kAvx512 : i == Isa::avx2 ? &kAvx2 : &kScalar;
}

// S2F_ISA (base/cpu_features.h) caps the choice; the best set the CPU has below it.
static const Kernels& choose() {
  for (int i = int(simd_level_requested()); i >= 0; --i)
    if (const Kernels* k = kernels_for(Isa(i))) return *k;
  return kScalar;
}

const Kernels& kernels_best() {
  static const Kernels& k = choose();  // once, at first use
  return k;
}

}  // namespace s2f::nn
