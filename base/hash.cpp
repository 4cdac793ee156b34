#include "base/hash.h"

#include <cstring>

namespace s2f {

// Four independent multiply-rotate lanes over 32-byte blocks: several GB/s,
// so checking a 150 MB full-width file costs a few tens of milliseconds.
static const uint64_t P1 = 0x9E3779B185EBCA87ull;
static const uint64_t P2 = 0xC2B2AE3D27D4EB4Full;

static inline uint64_t rotl(uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
static inline uint64_t load_le64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
static inline void block(uint64_t lane[4], const uint8_t* p) {
  for (int i = 0; i < 4; ++i) lane[i] = rotl(lane[i] ^ (load_le64(p + 8 * i) * P2), 31) * P1;
}

void hash64_init(Hash64State& s) {
  s.lane[0] = P1 + P2;
  s.lane[1] = P2;
  s.lane[2] = 0;
  s.lane[3] = 0 - P1;
  s.buf_len = 0;
  s.total = 0;
}

void hash64_update(Hash64State& s, const void* data, size_t size) {
  if (size == 0) return;  // data may then be null (an empty vector's), which memcpy must not get
  const uint8_t* p = static_cast<const uint8_t*>(data);
  s.total += size;
  if (s.buf_len) {
    size_t take = 32 - s.buf_len < size ? 32 - s.buf_len : size;
    std::memcpy(s.buf + s.buf_len, p, take);
    s.buf_len += take;
    p += take;
    size -= take;
    if (s.buf_len < 32) return;
    block(s.lane, s.buf);
    s.buf_len = 0;
  }
  for (; size >= 32; size -= 32, p += 32) block(s.lane, p);
  std::memcpy(s.buf, p, size);
  s.buf_len = size;
}

uint64_t hash64_final(const Hash64State& s) {
  uint64_t lane[4] = {s.lane[0], s.lane[1], s.lane[2], s.lane[3]};
  if (s.buf_len) {  // last partial block, zero-padded
    uint8_t tail[32] = {0};
    std::memcpy(tail, s.buf, s.buf_len);
    block(lane, tail);
  }
  uint64_t h = rotl(lane[0], 1) + rotl(lane[1], 7) + rotl(lane[2], 12) + rotl(lane[3], 18);
  h ^= s.total * P1;
  h ^= h >> 33;
  h *= P2;
  h ^= h >> 29;
  return h;
}

uint64_t hash64(const void* data, size_t size) {
  Hash64State s;
  hash64_init(s);
  hash64_update(s, data, size);
  return hash64_final(s);
}

uint64_t fnv1a64(const void* data, size_t n, uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

uint64_t file_checksum(const void* data, size_t n) { return hash64(data, n); }

bool file_checksum_ok(const void* data, size_t n, uint64_t stored) {
  return hash64(data, n) == stored || fnv1a64(data, n) == stored;
}

}  // namespace s2f
