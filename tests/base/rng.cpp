// The portable generator: one sequence per seed, the documented ranges, and
// the trainer's view of the same state.
#include <catch2/catch.hpp>
#include <cmath>

#include "base/rng.h"

using namespace s2f;

TEST_CASE("Rng repeats its sequence for a seed and differs across seeds", "[rng]") {
  Rng a(42), b(42), c(43);
  int same_c = 0;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t x = a.next_u64();
    CHECK(x == b.next_u64());
    same_c += x == c.next_u64();
  }
  CHECK(same_c == 0);
}

TEST_CASE("Rng draws stay in their ranges with the right moments", "[rng]") {
  Rng r(7);
  double sum = 0, sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    const int k = r.uniform_int(5);
    REQUIRE(k >= 0);
    REQUIRE(k < 5);
    const double z = r.normal();
    sum += z, sq += z * z;
  }
  CHECK(std::abs(sum / n) < 0.01);
  CHECK(std::abs(sq / n - 1.0) < 0.02);
  CHECK(r.uniform_int(0) == 0);
}

TEST_CASE("Rng and Xoshiro256 share one generator", "[rng]") {
  Rng r(99);
  Xoshiro256 x(99);
  for (int i = 0; i < 100; ++i) CHECK(r.uniform() == x.uniform());
}
