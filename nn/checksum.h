// s2f_hash64: the weights file checksum (docs/weights_format.md, "Checksum").
#pragma once
#include <cstddef>
#include <cstdint>

namespace s2f::nn {

// Streaming form so a file can be hashed in pieces (the checksum field is
// hashed as zeros). Feed any split of the bytes; the result does not depend on it.
struct hash64_state {
  uint64_t lane[4];
  uint8_t buf[32];
  size_t buf_len;
  uint64_t total;
};

void hash64_init(hash64_state& s);
void hash64_update(hash64_state& s, const void* data, size_t size);
uint64_t hash64_final(const hash64_state& s);
uint64_t hash64(const void* data, size_t size);

}  // namespace s2f::nn
