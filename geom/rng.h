// Portable seeded random numbers: the same sequence on every machine and
// compiler (std::normal_distribution is not specified bit-for-bit).
#pragma once
#include <cstdint>

namespace s2f {

class Rng {
 public:
  explicit Rng(uint64_t seed);
  uint64_t next_u64();             // xoshiro256**
  double uniform();                // [0, 1), 53 bits
  double uniform(double lo, double hi);
  int uniform_int(int n);          // [0, n)
  double normal();                 // N(0, 1), Box-Muller with cached pair

 private:
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace s2f
