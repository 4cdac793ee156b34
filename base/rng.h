// Portable seeded random numbers: the same sequence on every machine and
// compiler (std::normal_distribution is not specified bit-for-bit).
#pragma once
#include <cstdint>

namespace s2f {

// xoshiro256** seeded by splitmix64. The whole state is `s`, so a trainer can
// checkpoint it as four words.
struct Xoshiro256 {
  uint64_t s[4];
  explicit Xoshiro256(uint64_t seed = 0);
  uint64_t next();
  double uniform();  // [0, 1), 53 bits
};

class Rng {
 public:
  explicit Rng(uint64_t seed) : g_(seed) {}
  uint64_t next_u64() { return g_.next(); }
  double uniform() { return g_.uniform(); }
  double uniform(double lo, double hi);
  int uniform_int(int n);  // [0, n)
  double normal();         // N(0, 1), Box-Muller with cached pair

 private:
  Xoshiro256 g_;
  bool has_spare_ = false;
  double spare_ = 0;
};

// A seed for stream `b` of seed `a` (splitmix64's finaliser of the pair):
// neighbouring pairs get unrelated streams.
inline uint64_t seed_mix(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace s2f
