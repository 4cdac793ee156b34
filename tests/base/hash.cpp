// Checksums: the streaming hash does not depend on how the bytes are split,
// and one flipped bit changes either hash.
#include <catch2/catch.hpp>
#include <vector>

#include "base/hash.h"

using namespace s2f;

TEST_CASE("hash64 streaming equals one shot for any split", "[hash]") {
  std::vector<uint8_t> v(1000);
  for (size_t i = 0; i < v.size(); ++i) v[i] = uint8_t(i * 37 + 11);
  const uint64_t whole = hash64(v.data(), v.size());
  for (size_t cut : {size_t(0), size_t(1), size_t(31), size_t(32), size_t(33), size_t(999), size_t(1000)}) {
    Hash64State s;
    hash64_init(s);
    hash64_update(s, v.data(), cut);
    hash64_update(s, v.data() + cut, v.size() - cut);
    CHECK(hash64_final(s) == whole);
  }
  v[500] ^= 1;
  CHECK(hash64(v.data(), v.size()) != whole);
}

TEST_CASE("hash64 takes empty pieces with a null pointer (an empty vector's data)", "[hash]") {
  // The sanitizer suite caught memcpy(dst, nullptr, 0) here: undefined even for 0 bytes.
  const std::vector<uint8_t> empty, v = {1, 2, 3};
  Hash64State s;
  hash64_init(s);
  hash64_update(s, empty.data(), 0);
  hash64_update(s, v.data(), v.size());
  hash64_update(s, nullptr, 0);
  CHECK(hash64_final(s) == hash64(v.data(), v.size()));
}

TEST_CASE("fnv1a64 chains and detects a flipped bit", "[hash]") {
  const char a[] = "sketch", b[] = "2face", ab[] = "sketch2face";
  CHECK(fnv1a64(b, 5, fnv1a64(a, 6)) == fnv1a64(ab, 11));
  const char c[] = "sketch2facf";
  CHECK(fnv1a64(c, 11) != fnv1a64(ab, 11));
}
