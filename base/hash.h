// The project's file checksums, detecting corruption, not tampering: hash64
// (docs/weights_format.md, "Checksum"; four lanes, about 20 times FNV-1a's
// speed) is the weights file's, and the mesh pack's and model files' as
// they are written now; fnv1a64 is what those were written with before, and
// is still accepted from them (file_checksum_ok) so that model folders built
// before stay readable.
#pragma once
#include <cstddef>
#include <cstdint>

namespace s2f {

// Streaming form so a file can be hashed in pieces (the checksum field is
// hashed as zeros). Feed any split of the bytes; the result does not depend on it.
struct Hash64State {
  uint64_t lane[4];
  uint8_t buf[32];
  size_t buf_len;
  uint64_t total;
};

void hash64_init(Hash64State& s);
void hash64_update(Hash64State& s, const void* data, size_t size);
uint64_t hash64_final(const Hash64State& s);
uint64_t hash64(const void* data, size_t size);

// FNV-1a, 64 bit; `h` chains a previous result.
uint64_t fnv1a64(const void* data, size_t n, uint64_t h = 0xcbf29ce484222325ull);

// A model file's body checksum, as written (hash64), and the reader's test:
// the stored sum is the body's hash64, or its fnv1a64 (a file written before).
uint64_t file_checksum(const void* data, size_t n);
bool file_checksum_ok(const void* data, size_t n, uint64_t stored);

}  // namespace s2f
