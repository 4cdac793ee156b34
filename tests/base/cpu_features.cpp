// The SIMD level in force is one the CPU supports and no higher than S2F_ISA asks.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>

#include "base/cpu_features.h"

using namespace s2f;

TEST_CASE("simd_level is supported and capped by the request", "[cpu]") {
  CHECK(cpu_supports(SimdLevel::scalar));
  CHECK(cpu_supports(simd_level()));
  CHECK(int(simd_level()) <= int(simd_level_requested()));
  CHECK(std::strcmp(simd_level_name(SimdLevel::avx2), "avx2") == 0);
  for (int i = int(simd_level()) + 1; i <= int(simd_level_requested()); ++i) CHECK_FALSE(cpu_supports(SimdLevel(i)));
}

// The emulated aarch64 run (scripts/test_aarch64.sh) must exercise the NEON
// kernels, not fall back to scalar unnoticed.
TEST_CASE("aarch64 runs NEON unless S2F_ISA=scalar, x86 never does", "[cpu]") {
  CHECK(std::strcmp(simd_level_name(SimdLevel::neon), "neon") == 0);
#if defined(__aarch64__)
  const char* env = std::getenv("S2F_ISA");
  const bool want_scalar = env && !std::strcmp(env, "scalar");
  CHECK(cpu_supports(SimdLevel::neon));
  CHECK(simd_level() == (want_scalar ? SimdLevel::scalar : SimdLevel::neon));
  CHECK_FALSE(cpu_supports(SimdLevel::avx2));
#else
  CHECK_FALSE(cpu_supports(SimdLevel::neon));
#endif
}
