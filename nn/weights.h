// The sketch2face weights file: a flat, versioned, self-describing container
// (full spec: docs/weights_format.md).
//
//   offset  size  field
//   0       4     magic "S2FW"
//   4       4     u32 version (1)
//   8       8     u64 file_size      total bytes, must equal the file's size
//   16      8     u64 n_kv           metadata entries
//   24      8     u64 n_tensors      tensor table entries
//   32      8     u64 data_offset    start of the data blob, multiple of 64
//   40      8     u64 checksum       hash64 (base/hash.h) of the file with this field zeroed
//   48      16    reserved, zero
//   64      ...   n_kv      x { u32 key_len, key, u32 type, value }
//           ...   n_tensors x { u32 name_len, name, u32 dtype, u32 ndim,
//                               u64 dims[ndim], u64 offset, u64 nbytes }
//   data_offset   tensor data, each at data_offset + offset (offset % 64 == 0)
//
// All integers little-endian. Reading memory-maps the file and checks every
// length, offset and size against it before anything is used; on failure the
// reader returns false with "function: what is wrong" and no half-read file.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "nn/dtype.h"

namespace s2f::nn {

// Version 2 adds int8 tensors (dtype i8 with their scale tensors); a file
// without them is still written as version 1, so older readers keep reading it.
constexpr uint32_t kWeightsVersion = 2;
constexpr uint32_t kWeightsVersionMin = 1;
constexpr size_t kWeightsAlign = 64;
constexpr size_t kWeightsHeaderSize = 64;
constexpr size_t kWeightsChecksumOffset = 40;

// Metadata value types (file format values: never renumber).
enum class KvType : uint32_t { i64 = 1, f64 = 2, str = 3, i64_array = 4 };

struct WeightsKv {
  std::string key;
  KvType type = KvType::i64;
  int64_t i = 0;
  double f = 0;
  std::string s;
  std::vector<int64_t> a;
};

// A tensor as found in the file: `data` points into the mapping (or the
// builder's memory), dims are outermost first (row-major, C order).
struct WeightsTensor {
  std::string name;
  nn::DType dtype = nn::DType::f32;
  std::vector<int64_t> dims;
  uint64_t offset = 0;  // relative to data_offset
  uint64_t nbytes = 0;
  const void* data = nullptr;

  int64_t numel() const;
};

// An opened weights file. Owns its memory mapping (move-only).
struct WeightsFile {
  std::string path;
  uint32_t version = 0;
  std::vector<WeightsKv> kv;
  std::vector<WeightsTensor> tensors;

  WeightsFile() = default;
  WeightsFile(const WeightsFile&) = delete;
  WeightsFile& operator=(const WeightsFile&) = delete;
  WeightsFile(WeightsFile&& o) noexcept;
  WeightsFile& operator=(WeightsFile&& o) noexcept;
  ~WeightsFile();

  void* map_addr = nullptr;  // mmap region, unmapped on destruction
  size_t map_size = 0;
};

struct WeightsParseOptions {
  bool verify_checksum = true;  // the fuzzer turns it off to reach deeper checks
};

// Memory-maps `path` and parses it. False with `error` on any problem.
bool weights_open(const std::string& path, WeightsFile& out, std::string& error);
// Parses an in-memory image (not copied: `data` must outlive `out`).
bool weights_parse(const uint8_t* data, size_t size, const WeightsParseOptions& opt,
                   WeightsFile& out, std::string& error);

const WeightsKv* weights_find_kv(const WeightsFile& f, const std::string& key);
const WeightsTensor* weights_find_tensor(const WeightsFile& f, const std::string& name);

// Typed metadata getters: false with `error` naming the key when it is missing
// or of another type.
bool weights_get_i64(const WeightsFile& f, const std::string& key, int64_t& out,
                     std::string& error);
bool weights_get_str(const WeightsFile& f, const std::string& key, std::string& out,
                     std::string& error);
bool weights_get_i64_array(const WeightsFile& f, const std::string& key,
                           std::vector<int64_t>& out, std::string& error);

// Writer: collect metadata and tensors, then write one file. Used by the
// training code and by tests/bench (random weights).
struct WeightsBuilder {
  std::vector<WeightsKv> kv;
  struct Tensor {
    std::string name;
    nn::DType dtype;
    std::vector<int64_t> dims;
    std::vector<uint8_t> bytes;
  };
  std::vector<Tensor> tensors;
};

void weights_builder_set_i64(WeightsBuilder& b, const std::string& key, int64_t v);
void weights_builder_set_f64(WeightsBuilder& b, const std::string& key, double v);
void weights_builder_set_str(WeightsBuilder& b, const std::string& key, const std::string& v);
void weights_builder_set_i64_array(WeightsBuilder& b, const std::string& key,
                                   const std::vector<int64_t>& v);
// Adds a tensor from fp32 values, converted to `type` (f32, f16 or bf16).
// `values` has prod(dims) entries. Replaces a tensor of the same name.
void weights_builder_add_f32(WeightsBuilder& b, const std::string& name, nn::DType type,
                             const std::vector<int64_t>& dims, const float* values);
// The serialised file image (what weights_write writes).
std::vector<uint8_t> weights_serialize(const WeightsBuilder& b);
bool weights_write(const WeightsBuilder& b, const std::string& path, std::string& error);

// Reads element `i` of a tensor as fp32 whatever its dtype (i8: the stored
// integer, not multiplied by its scale).
float weights_tensor_get(const WeightsTensor& t, int64_t i);

// An int8 weight `<p>.weight` comes with `<p>.weight_scale` (f32 [dims[0]],
// one per output channel) and `<p>.input_scale` (f32 [1], the activation
// step); weights_parse checks the pairing. Adds all three from int8 values.
void weights_builder_add_i8(WeightsBuilder& b, const std::string& prefix, const std::vector<int64_t>& dims,
                            const int8_t* values, const std::vector<float>& weight_scale, float input_scale);

}  // namespace s2f::nn
