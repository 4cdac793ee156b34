// The SIMD level in force is one the CPU supports and no higher than S2F_ISA asks.
#include <catch2/catch.hpp>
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
