#include "nn/weights.h"

#include "base/file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>

#include "base/hash.h"

namespace s2f::nn {

// Limits that keep a hostile file from asking for absurd allocations.
static const uint64_t kMaxEntries = 4096;
static const uint32_t kMaxName = 256;
static const uint32_t kMaxString = 1 << 20;
static const uint32_t kMaxArray = 4096;
static const uint32_t kMaxDims = 4;

int64_t WeightsTensor::numel() const {
  int64_t n = 1;
  for (int64_t d : dims) n *= d;
  return n;
}

WeightsFile::WeightsFile(WeightsFile&& o) noexcept { *this = std::move(o); }
WeightsFile& WeightsFile::operator=(WeightsFile&& o) noexcept {
  if (this != &o) {
    if (map_addr) munmap(map_addr, map_size);
    path = std::move(o.path);
    version = o.version;
    kv = std::move(o.kv);
    tensors = std::move(o.tensors);
    map_addr = o.map_addr;
    map_size = o.map_size;
    o.map_addr = nullptr;
    o.map_size = 0;
  }
  return *this;
}
WeightsFile::~WeightsFile() {
  if (map_addr) munmap(map_addr, map_size);
}

namespace {

// Bounds-checked little-endian reader over the file image.
struct Cursor {
  const uint8_t* p;
  size_t size;
  size_t pos;
  bool need(size_t n) const { return n <= size && pos <= size - n; }
  bool u32(uint32_t& v) {
    if (!need(4)) return false;
    v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | p[pos + i];
    pos += 4;
    return true;
  }
  bool u64(uint64_t& v) {
    if (!need(8)) return false;
    v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | p[pos + i];
    pos += 8;
    return true;
  }
  bool bytes(std::string& s, uint32_t n) {
    if (!need(n)) return false;
    s.assign(reinterpret_cast<const char*>(p + pos), n);
    pos += n;
    return true;
  }
};

bool fail(std::string& error, const std::string& where, const std::string& what) {
  error = where + ": " + what;
  return false;
}

bool mul_overflows(uint64_t a, uint64_t b, uint64_t& out) {
  if (a != 0 && b > UINT64_MAX / a) return true;
  out = a * b;
  return false;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// One scale tensor of an int8 weight: f32 of shape `dims`, every value > 0
// (finiteness was checked with the tensor).
bool check_scale(const WeightsFile& f, const std::string& name, const std::vector<int64_t>& dims,
                 const std::string& at, std::string& error) {
  const WeightsTensor* s = nullptr;
  for (const WeightsTensor& t : f.tensors)
    if (t.name == name) s = &t;
  if (!s) return fail(error, at, "int8 weight needs its scale tensor '" + name + "'");
  if (s->dtype != DType::f32 || s->dims != dims)
    return fail(error, at, "tensor '" + name + "' must be f32 of shape [" + std::to_string(dims[0]) + "]");
  for (int64_t i = 0; i < s->numel(); ++i) {
    float v;
    std::memcpy(&v, static_cast<const uint8_t*>(s->data) + 4 * i, 4);
    if (!(v > 0)) return fail(error, at, "tensor '" + name + "': value " + std::to_string(i) + " is not > 0");
  }
  return true;
}

// Every i8 tensor `<p>.weight` has `<p>.weight_scale` [out] and
// `<p>.input_scale` [1]; a scale tensor belongs to an i8 weight.
bool check_int8_scales(const WeightsFile& f, const std::string& at, std::string& error) {
  for (const WeightsTensor& t : f.tensors) {
    if (t.dtype == DType::i8) {
      if (!ends_with(t.name, ".weight")) return fail(error, at, "int8 tensor '" + t.name + "' is not a .weight");
      const std::string p = t.name.substr(0, t.name.size() - 7);
      if (!check_scale(f, p + ".weight_scale", {t.dims[0]}, at, error) ||
          !check_scale(f, p + ".input_scale", {1}, at, error))
        return false;
    }
    for (const char* tail : {".weight_scale", ".input_scale"})
      if (ends_with(t.name, tail)) {
        const std::string w = t.name.substr(0, t.name.size() - std::strlen(tail)) + ".weight";
        bool paired = false;
        for (const WeightsTensor& u : f.tensors) paired = paired || (u.name == w && u.dtype == DType::i8);
        if (!paired) return fail(error, at, "scale tensor '" + t.name + "' without an int8 '" + w + "'");
      }
  }
  return true;
}

}  // namespace

bool weights_parse(const uint8_t* data, size_t size, const WeightsParseOptions& opt,
                   WeightsFile& out, std::string& error) {
  const std::string fn = "weights_parse";
  const std::string at = out.path.empty() ? fn : fn + ": " + out.path;
  out.kv.clear();
  out.tensors.clear();
  if (!data || size < kWeightsHeaderSize)
    return fail(error, at, "file is " + std::to_string(size) + " bytes, shorter than the " +
                               std::to_string(kWeightsHeaderSize) + "-byte header");
  if (std::memcmp(data, "S2FW", 4) != 0) return fail(error, at, "bad magic (not a weights file)");
  Cursor c{data, size, 4};
  uint32_t version;
  uint64_t file_size, n_kv, n_tensors, data_offset, checksum;
  c.u32(version);
  c.u64(file_size);
  c.u64(n_kv);
  c.u64(n_tensors);
  c.u64(data_offset);
  c.u64(checksum);
  if (version < kWeightsVersionMin || version > kWeightsVersion)
    return fail(error, at, "unsupported version " + std::to_string(version) + " (reader knows " +
                               std::to_string(kWeightsVersionMin) + " to " + std::to_string(kWeightsVersion) + ")");
  if (file_size != size)
    return fail(error, at, "header says " + std::to_string(file_size) + " bytes but file has " +
                               std::to_string(size) + " (truncated or padded)");
  for (size_t i = 48; i < 64; ++i)
    if (data[i] != 0) return fail(error, at, "reserved header bytes are not zero");
  if (n_kv > kMaxEntries) return fail(error, at, "too many metadata entries: " + std::to_string(n_kv));
  if (n_tensors > kMaxEntries)
    return fail(error, at, "too many tensors: " + std::to_string(n_tensors));
  if (data_offset % kWeightsAlign != 0 || data_offset < kWeightsHeaderSize || data_offset > size)
    return fail(error, at, "data offset " + std::to_string(data_offset) +
                               " is not a 64-aligned offset inside the file");
  if (opt.verify_checksum) {
    Hash64State h;
    hash64_init(h);
    const uint8_t zeros[8] = {0};
    hash64_update(h, data, kWeightsChecksumOffset);
    hash64_update(h, zeros, 8);
    hash64_update(h, data + kWeightsChecksumOffset + 8, size - kWeightsChecksumOffset - 8);
    if (hash64_final(h) != checksum) return fail(error, at, "checksum mismatch (file is corrupt)");
  }

  // Metadata and the tensor table must end before the data blob.
  Cursor m{data, size_t(data_offset), kWeightsHeaderSize};
  std::set<std::string> seen;
  for (uint64_t k = 0; k < n_kv; ++k) {
    WeightsKv e;
    uint32_t len, type;
    std::string where = "metadata entry " + std::to_string(k);
    if (!m.u32(len) || len == 0 || len > kMaxName || !m.bytes(e.key, len))
      return fail(error, at, where + ": key runs past the table or has a bad length");
    if (!seen.insert(e.key).second) return fail(error, at, "duplicate metadata key '" + e.key + "'");
    if (!m.u32(type)) return fail(error, at, "metadata '" + e.key + "': truncated type");
    uint64_t v;
    switch (type) {
      case uint32_t(KvType::i64):
        if (!m.u64(v)) return fail(error, at, "metadata '" + e.key + "': truncated value");
        e.type = KvType::i64;
        e.i = int64_t(v);
        break;
      case uint32_t(KvType::f64):
        if (!m.u64(v)) return fail(error, at, "metadata '" + e.key + "': truncated value");
        e.type = KvType::f64;
        std::memcpy(&e.f, &v, 8);
        if ((v & 0x7ff0000000000000ull) == 0x7ff0000000000000ull)
          return fail(error, at, "metadata '" + e.key + "': value is not finite (inf or NaN)");
        break;
      case uint32_t(KvType::str):
        if (!m.u32(len) || len > kMaxString || !m.bytes(e.s, len))
          return fail(error, at, "metadata '" + e.key + "': string runs past the table");
        e.type = KvType::str;
        break;
      case uint32_t(KvType::i64_array):
        if (!m.u32(len) || len > kMaxArray || !m.need(size_t(len) * 8))
          return fail(error, at, "metadata '" + e.key + "': array runs past the table");
        e.type = KvType::i64_array;
        e.a.resize(len);
        for (uint32_t j = 0; j < len; ++j) {
          m.u64(v);
          e.a[j] = int64_t(v);
        }
        break;
      default:
        return fail(error, at, "metadata '" + e.key + "': unknown type " + std::to_string(type));
    }
    out.kv.push_back(std::move(e));
  }

  const uint64_t data_size = size - data_offset;
  seen.clear();
  // Tensors may not overlap: keep the claimed ranges and check them sorted.
  std::vector<std::pair<uint64_t, uint64_t>> ranges;
  for (uint64_t k = 0; k < n_tensors; ++k) {
    WeightsTensor t;
    uint32_t len, type, ndim;
    std::string where = "tensor entry " + std::to_string(k);
    if (!m.u32(len) || len == 0 || len > kMaxName || !m.bytes(t.name, len))
      return fail(error, at, where + ": name runs past the table or has a bad length");
    where = "tensor '" + t.name + "'";
    if (!seen.insert(t.name).second) return fail(error, at, "duplicate tensor name '" + t.name + "'");
    if (!m.u32(type) || !m.u32(ndim)) return fail(error, at, where + ": truncated entry");
    if (!dtype_valid(type)) return fail(error, at, where + ": unknown dtype " + std::to_string(type));
    t.dtype = nn::DType(type);
    if (t.dtype == DType::i8 && version < 2)
      return fail(error, at, where + ": int8 tensor in a version " + std::to_string(version) + " file");
    if (ndim == 0 || ndim > kMaxDims)
      return fail(error, at, where + ": " + std::to_string(ndim) + " dimensions (1 to 4 allowed)");
    uint64_t count = 1;
    for (uint32_t d = 0; d < ndim; ++d) {
      uint64_t dim;
      if (!m.u64(dim)) return fail(error, at, where + ": truncated dimensions");
      if (dim == 0 || dim > (uint64_t(1) << 32) || mul_overflows(count, dim, count))
        return fail(error, at, where + ": bad dimension " + std::to_string(dim));
      t.dims.push_back(int64_t(dim));
    }
    uint64_t expect = 0;
    if (!m.u64(t.offset) || !m.u64(t.nbytes)) return fail(error, at, where + ": truncated entry");
    if (mul_overflows(count, dtype_size(t.dtype), expect) || expect != t.nbytes)
      return fail(error, at, where + ": " + std::to_string(t.nbytes) + " bytes do not match its shape (" +
                                 std::to_string(expect) + " expected)");
    if (t.offset % kWeightsAlign != 0)
      return fail(error, at, where + ": offset " + std::to_string(t.offset) + " is not 64-aligned");
    if (t.offset > data_size || t.nbytes > data_size - t.offset)
      return fail(error, at, where + ": data [" + std::to_string(t.offset) + ", +" +
                                 std::to_string(t.nbytes) + ") runs past the end of the file");
    t.data = data + data_offset + t.offset;
    // A weight that is inf or NaN makes every output NaN: refuse it here
    // (by the exponent bits: all ones is inf or NaN in f32, f16 and bf16).
    const uint8_t* td = static_cast<const uint8_t*>(t.data);
    int64_t bad = -1;
    if (t.dtype == DType::f32) {
      for (uint64_t i = 0; i < count && bad < 0; ++i) {
        uint32_t u;
        std::memcpy(&u, td + 4 * i, 4);
        if ((u & 0x7f800000u) == 0x7f800000u) bad = int64_t(i);
      }
    } else if (t.dtype == DType::i8) {
      // Symmetric range: -128 is refused so |w| <= 127 holds for the kernels.
      for (uint64_t i = 0; i < count && bad < 0; ++i)
        if (td[i] == 0x80) return fail(error, at, where + ": value " + std::to_string(i) + " is -128 (int8 range is -127..127)");
    } else {
      const uint16_t mask = t.dtype == DType::f16 ? 0x7c00u : 0x7f80u;
      for (uint64_t i = 0; i < count && bad < 0; ++i) {
        uint16_t h;
        std::memcpy(&h, td + 2 * i, 2);
        if ((h & mask) == mask) bad = int64_t(i);
      }
    }
    if (bad >= 0) return fail(error, at, where + ": value " + std::to_string(bad) + " is not finite (inf or NaN)");
    ranges.push_back({t.offset, t.nbytes});
    out.tensors.push_back(std::move(t));
  }
  std::sort(ranges.begin(), ranges.end());
  for (size_t i = 1; i < ranges.size(); ++i)
    if (ranges[i - 1].first + ranges[i - 1].second > ranges[i].first)
      return fail(error, at, "tensor data ranges overlap");
  if (!check_int8_scales(out, at, error)) return false;
  out.version = version;
  return true;
}

bool weights_open(const std::string& path, WeightsFile& out, std::string& error) {
  const std::string fn = "weights_open";
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail(error, fn, path + ": cannot open (" + std::strerror(errno) + ")");
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return fail(error, fn, path + ": not a regular file");
  }
  size_t size = size_t(st.st_size);
  void* addr = nullptr;
  if (size > 0) {
    addr = mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (addr == MAP_FAILED) {
      ::close(fd);
      return fail(error, fn, path + ": mmap failed (" + std::strerror(errno) + ")");
    }
  }
  ::close(fd);
  WeightsFile f;
  f.path = path;
  f.map_addr = addr;
  f.map_size = size;
  if (!weights_parse(static_cast<const uint8_t*>(addr), size, WeightsParseOptions{}, f, error))
    return false;  // f unmaps
  out = std::move(f);
  return true;
}

const WeightsKv* weights_find_kv(const WeightsFile& f, const std::string& key) {
  for (const WeightsKv& e : f.kv)
    if (e.key == key) return &e;
  return nullptr;
}

const WeightsTensor* weights_find_tensor(const WeightsFile& f, const std::string& name) {
  for (const WeightsTensor& t : f.tensors)
    if (t.name == name) return &t;
  return nullptr;
}

static const WeightsKv* get_typed(const WeightsFile& f, const std::string& key, KvType type,
                                   const char* type_name, std::string& error) {
  const WeightsKv* e = weights_find_kv(f, key);
  if (!e) {
    error = "weights metadata: missing key '" + key + "'";
    return nullptr;
  }
  if (e->type != type) {
    error = "weights metadata: key '" + key + "' is not " + type_name;
    return nullptr;
  }
  return e;
}

bool weights_get_i64(const WeightsFile& f, const std::string& key, int64_t& out,
                     std::string& error) {
  const WeightsKv* e = get_typed(f, key, KvType::i64, "an integer", error);
  if (e) out = e->i;
  return e != nullptr;
}
bool weights_get_str(const WeightsFile& f, const std::string& key, std::string& out,
                     std::string& error) {
  const WeightsKv* e = get_typed(f, key, KvType::str, "a string", error);
  if (e) out = e->s;
  return e != nullptr;
}
bool weights_get_i64_array(const WeightsFile& f, const std::string& key,
                           std::vector<int64_t>& out, std::string& error) {
  const WeightsKv* e = get_typed(f, key, KvType::i64_array, "an integer array", error);
  if (e) out = e->a;
  return e != nullptr;
}

static WeightsKv& builder_slot(WeightsBuilder& b, const std::string& key) {
  size_t i = 0;
  while (i < b.kv.size() && b.kv[i].key != key) ++i;
  if (i == b.kv.size()) b.kv.emplace_back();
  b.kv[i] = WeightsKv();
  b.kv[i].key = key;
  return b.kv[i];
}
void weights_builder_set_i64(WeightsBuilder& b, const std::string& key, int64_t v) {
  WeightsKv& e = builder_slot(b, key);
  e.type = KvType::i64;
  e.i = v;
}
void weights_builder_set_f64(WeightsBuilder& b, const std::string& key, double v) {
  WeightsKv& e = builder_slot(b, key);
  e.type = KvType::f64;
  e.f = v;
}
void weights_builder_set_str(WeightsBuilder& b, const std::string& key, const std::string& v) {
  WeightsKv& e = builder_slot(b, key);
  e.type = KvType::str;
  e.s = v;
}
void weights_builder_set_i64_array(WeightsBuilder& b, const std::string& key,
                                   const std::vector<int64_t>& v) {
  WeightsKv& e = builder_slot(b, key);
  e.type = KvType::i64_array;
  e.a = v;
}

void weights_builder_add_f32(WeightsBuilder& b, const std::string& name, nn::DType type,
                             const std::vector<int64_t>& dims, const float* values) {
  WeightsBuilder::Tensor t{name, type, dims, {}};
  int64_t n = 1;
  for (int64_t d : dims) n *= d;
  t.bytes.resize(size_t(n) * dtype_size(type));
  for (int64_t i = 0; i < n; ++i) {
    if (type == DType::f32) {
      std::memcpy(&t.bytes[size_t(i) * 4], &values[i], 4);
    } else {
      uint16_t h = type == DType::f16 ? f16_from_f32(values[i]) : bf16_from_f32(values[i]);
      std::memcpy(&t.bytes[size_t(i) * 2], &h, 2);
    }
  }
  for (auto& old : b.tensors)
    if (old.name == name) {
      old = std::move(t);
      return;
    }
  b.tensors.push_back(std::move(t));
}

void weights_builder_add_i8(WeightsBuilder& b, const std::string& prefix, const std::vector<int64_t>& dims,
                            const int8_t* values, const std::vector<float>& weight_scale, float input_scale) {
  WeightsBuilder::Tensor t{prefix + ".weight", DType::i8, dims, {}};
  int64_t n = 1;
  for (int64_t d : dims) n *= d;
  t.bytes.resize(size_t(n));
  std::memcpy(t.bytes.data(), values, size_t(n));
  bool replaced = false;
  for (auto& old : b.tensors)
    if (old.name == t.name) old = t, replaced = true;
  if (!replaced) b.tensors.push_back(std::move(t));
  weights_builder_add_f32(b, prefix + ".weight_scale", DType::f32, {int64_t(weight_scale.size())}, weight_scale.data());
  weights_builder_add_f32(b, prefix + ".input_scale", DType::f32, {1}, &input_scale);
}

namespace {
struct Sink {
  std::vector<uint8_t>& v;
  void u32(uint32_t x) {
    for (int i = 0; i < 4; ++i) v.push_back(uint8_t(x >> (8 * i)));
  }
  void u64(uint64_t x) {
    for (int i = 0; i < 8; ++i) v.push_back(uint8_t(x >> (8 * i)));
  }
  void str(const std::string& s) {
    u32(uint32_t(s.size()));
    v.insert(v.end(), s.begin(), s.end());
  }
  void align() {
    while (v.size() % kWeightsAlign) v.push_back(0);
  }
};
void put_u64_at(std::vector<uint8_t>& v, size_t at, uint64_t x) {
  for (int i = 0; i < 8; ++i) v[at + i] = uint8_t(x >> (8 * i));
}
}  // namespace

std::vector<uint8_t> weights_serialize(const WeightsBuilder& b) {
  std::vector<uint8_t> v;
  Sink s{v};
  v.reserve(kWeightsHeaderSize);
  for (char ch : {'S', '2', 'F', 'W'}) v.push_back(uint8_t(ch));
  bool has_i8 = false;
  for (const auto& t : b.tensors) has_i8 = has_i8 || t.dtype == DType::i8;
  s.u32(has_i8 ? 2 : 1);
  for (int i = 0; i < 7; ++i) s.u64(0);  // sizes, offsets, checksum, reserved: patched below
  for (const WeightsKv& e : b.kv) {
    s.str(e.key);
    s.u32(uint32_t(e.type));
    switch (e.type) {
      case KvType::i64: s.u64(uint64_t(e.i)); break;
      case KvType::f64: {
        uint64_t bits;
        std::memcpy(&bits, &e.f, 8);
        s.u64(bits);
        break;
      }
      case KvType::str: s.str(e.s); break;
      case KvType::i64_array:
        s.u32(uint32_t(e.a.size()));
        for (int64_t x : e.a) s.u64(uint64_t(x));
        break;
    }
  }
  uint64_t offset = 0;
  for (const auto& t : b.tensors) {
    s.str(t.name);
    s.u32(uint32_t(t.dtype));
    s.u32(uint32_t(t.dims.size()));
    for (int64_t d : t.dims) s.u64(uint64_t(d));
    s.u64(offset);
    s.u64(t.bytes.size());
    offset += (t.bytes.size() + kWeightsAlign - 1) / kWeightsAlign * kWeightsAlign;
  }
  s.align();
  const size_t data_offset = v.size();
  for (const auto& t : b.tensors) {
    v.insert(v.end(), t.bytes.begin(), t.bytes.end());
    s.align();
  }
  put_u64_at(v, 8, v.size());
  put_u64_at(v, 16, b.kv.size());
  put_u64_at(v, 24, b.tensors.size());
  put_u64_at(v, 32, data_offset);
  put_u64_at(v, kWeightsChecksumOffset, hash64(v.data(), v.size()));  // field is still zero
  return v;
}

bool weights_write(const WeightsBuilder& b, const std::string& path, std::string& error) {
  std::vector<uint8_t> v = weights_serialize(b);
  std::string why;
  if (!write_file_atomically(path, [&](FILE* f) { return std::fwrite(v.data(), 1, v.size(), f) == v.size(); }, why))
    return fail(error, "weights_write", why);
  return true;
}

float weights_tensor_get(const WeightsTensor& t, int64_t i) {
  const uint8_t* p = static_cast<const uint8_t*>(t.data);
  if (t.dtype == DType::f32) {
    float f;
    std::memcpy(&f, p + 4 * i, 4);
    return f;
  }
  if (t.dtype == DType::i8) return float(static_cast<const int8_t*>(t.data)[i]);
  uint16_t h;
  std::memcpy(&h, p + 2 * i, 2);
  return t.dtype == DType::f16 ? f16_to_f32(h) : bf16_to_f32(h);
}

}  // namespace s2f::nn
