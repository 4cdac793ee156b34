// Weights file: round trip, and every kind of corruption refused with a message.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "base/hash.h"
#include "nn/net.h"
#include "nn/weights.h"
#include "base/source_dirs.h"

using namespace s2f;
using namespace s2f::nn;

namespace {

// A tiny but complete network so sweeps over every byte stay fast.
NetConfig tiny_config() {
  NetConfig c;
  c.kind = "gesture_cnn";
  c.input_size = 16;
  c.convs = {{4, 3, 2, 1, 1, true, true}};
  c.fc = {8};
  c.branches = {{"class", {}, 0, 3, true}};
  c.train_command = "test";
  c.data_version = "none";
  c.seed = 5;
  return c;
}

std::vector<uint8_t> tiny_file() {
  WeightsBuilder b;
  net_config_random_weights(tiny_config(), 1, DType::bf16, b);
  return weights_serialize(b);
}

void put_u64(std::vector<uint8_t>& v, size_t at, uint64_t x) {
  for (int i = 0; i < 8; ++i) v[at + i] = uint8_t(x >> (8 * i));
}
uint64_t get_u64(const std::vector<uint8_t>& v, size_t at) {
  uint64_t x = 0;
  for (int i = 7; i >= 0; --i) x = (x << 8) | v[at + i];
  return x;
}
// Re-seal after an edit so the check under test (not the checksum) fires.
void reseal(std::vector<uint8_t>& v) {
  put_u64(v, kWeightsChecksumOffset, 0);
  put_u64(v, kWeightsChecksumOffset, hash64(v.data(), v.size()));
}

bool parse(const std::vector<uint8_t>& v, WeightsFile& f, std::string& error) {
  return weights_parse(v.data(), v.size(), WeightsParseOptions{}, f, error);
}

// Parses and builds; returns the error ("" if accepted).
std::string load_error(const std::vector<uint8_t>& v) {
  WeightsFile f;
  std::string error;
  if (!parse(v, f, error)) return error;
  Net n;
  if (!net_build(f, *kernels_for(Isa::scalar), {}, n, error)) return error;
  return "";
}

// Offset of the tensor table entry's `offset` field for tensor `name`.
size_t tensor_offset_field(const std::vector<uint8_t>& v, const std::string& name) {
  const char* p = reinterpret_cast<const char*>(v.data());
  size_t at = std::string(p, v.size()).find(name + "");
  // entry: u32 len, name, u32 dtype, u32 ndim, dims, offset
  while (at != std::string::npos) {
    uint32_t len;
    std::memcpy(&len, v.data() + at - 4, 4);
    if (len == name.size()) {
      uint32_t ndim;
      std::memcpy(&ndim, v.data() + at + len + 4, 4);
      return at + len + 8 + 8 * ndim;
    }
    at = std::string(p, v.size()).find(name, at + 1);
  }
  return 0;
}

}  // namespace

TEST_CASE("weights round trip: metadata and tensors", "[weights]") {
  WeightsBuilder b;
  weights_builder_set_i64(b, "a.int", -42);
  weights_builder_set_f64(b, "a.float", 0.25);
  weights_builder_set_str(b, "a.str", "hello");
  weights_builder_set_i64_array(b, "a.arr", {1, 2, 3});
  weights_builder_set_i64_array(b, "a.empty", {});
  std::vector<float> t1 = {1.5f, -2.0f, 3.25f, 0.0f, 7.0f, 8.0f};
  weights_builder_add_f32(b, "t.f32", DType::f32, {2, 3}, t1.data());
  weights_builder_add_f32(b, "t.f16", DType::f16, {6}, t1.data());
  weights_builder_add_f32(b, "t.bf16", DType::bf16, {3, 2}, t1.data());
  const std::string path = s2f::binary_dir() + "/test_nn_roundtrip.s2fw";
  std::string error;
  REQUIRE(weights_write(b, path, error));
  WeightsFile f;
  REQUIRE(weights_open(path, f, error));
  CHECK(f.version == 1);  // no int8 tensor: still written as version 1
  int64_t i;
  std::string s;
  std::vector<int64_t> a;
  REQUIRE(weights_get_i64(f, "a.int", i, error));
  CHECK(i == -42);
  CHECK(weights_find_kv(f, "a.float")->f == 0.25);
  REQUIRE(weights_get_str(f, "a.str", s, error));
  CHECK(s == "hello");
  REQUIRE(weights_get_i64_array(f, "a.arr", a, error));
  CHECK(a == std::vector<int64_t>{1, 2, 3});
  REQUIRE(weights_get_i64_array(f, "a.empty", a, error));
  CHECK(a.empty());
  CHECK_FALSE(weights_get_i64(f, "a.str", i, error));  // wrong type
  CHECK(error.find("a.str") != std::string::npos);
  CHECK_FALSE(weights_get_i64(f, "missing", i, error));
  for (const char* name : {"t.f32", "t.f16", "t.bf16"}) {
    const WeightsTensor* t = weights_find_tensor(f, name);
    REQUIRE(t);
    CHECK(reinterpret_cast<uintptr_t>(t->data) % kWeightsAlign == 0);  // mmap is page aligned
    for (int k = 0; k < 6; ++k) CHECK(weights_tensor_get(*t, k) == t1[k]);  // exact in all three
  }
  CHECK(weights_find_tensor(f, "t.f32")->dims == std::vector<int64_t>{2, 3});
  std::remove(path.c_str());
}

TEST_CASE("weights: a network round-trips through a file", "[weights]") {
  WeightsBuilder b;
  NetConfig c = tiny_config();
  net_config_random_weights(c, 3, DType::f16, b);
  WeightsFile f;
  std::string error;
  auto v = weights_serialize(b);
  REQUIRE(parse(v, f, error));
  NetConfig back;
  REQUIRE(net_config_from_metadata(f, back, error));
  CHECK(back.kind == c.kind);
  CHECK(back.train_command == "test");
  CHECK(back.data_version == "none");
  CHECK(back.seed == 5);
  CHECK(back.convs.size() == 1);
  CHECK(back.convs[0].channels == 4);
  CHECK(back.branches[0].softmax);
  CHECK(weights_find_tensor(f, "fc1.weight")->dtype == DType::f16);
  CHECK(weights_find_tensor(f, "conv1.weight")->dtype == DType::f32);
}

TEST_CASE("weights: corrupt files are refused with a message", "[weights]") {
  const auto good = tiny_file();
  REQUIRE(load_error(good) == "");

  SECTION("missing file") {
    WeightsFile f;
    std::string error;
    CHECK_FALSE(weights_open("/nonexistent/x.s2fw", f, error));
    CHECK(error.find("weights_open") == 0);
  }
  SECTION("truncated file on disk (mmap path)") {
    const std::string path = s2f::binary_dir() + "/test_nn_truncated.s2fw";
    FILE* fp = std::fopen(path.c_str(), "wb");
    REQUIRE(fp);
    std::fwrite(good.data(), 1, good.size() - 100, fp);
    std::fclose(fp);
    WeightsFile f;
    std::string error;
    CHECK_FALSE(weights_open(path, f, error));
    CHECK(error.find("truncated") != std::string::npos);
    CHECK(error.find(path) != std::string::npos);  // names the file
    std::remove(path.c_str());
  }
  SECTION("truncated at every length") {
    for (size_t n = 0; n < good.size(); ++n) {
      std::vector<uint8_t> v(good.begin(), good.begin() + long(n));
      INFO("length " << n);
      CHECK(load_error(v) != "");
    }
  }
  SECTION("truncated, header patched to match") {
    auto v = good;
    v.resize(v.size() - 64);
    put_u64(v, 8, v.size());
    reseal(v);
    CHECK(load_error(v).find("runs past the end") != std::string::npos);
  }
  SECTION("every single-byte change") {
    for (size_t i = 0; i < good.size(); ++i) {
      auto v = good;
      v[i] ^= 0x20;
      INFO("byte " << i);
      CHECK(load_error(v) != "");
    }
  }
  SECTION("bad magic") {
    auto v = good;
    v[0] = 'X';
    CHECK(load_error(v).find("bad magic") != std::string::npos);
  }
  SECTION("bad version") {
    auto v = good;
    v[4] = uint8_t(kWeightsVersion + 1);
    reseal(v);
    CHECK(load_error(v).find("unsupported version " + std::to_string(kWeightsVersion + 1)) != std::string::npos);
    v[4] = 0;
    reseal(v);
    CHECK(load_error(v).find("unsupported version 0") != std::string::npos);
  }
  SECTION("bad checksum") {
    auto v = good;
    v.back() ^= 1;
    CHECK(load_error(v).find("checksum") != std::string::npos);
  }
  SECTION("tensor offset out of range") {
    auto v = good;
    size_t at = tensor_offset_field(v, "fc1.weight");
    REQUIRE(at);
    put_u64(v, at, get_u64(v, at) + (uint64_t(1) << 20));
    reseal(v);
    CHECK(load_error(v).find("runs past the end") != std::string::npos);
  }
  SECTION("tensor offset misaligned") {
    auto v = good;
    size_t at = tensor_offset_field(v, "fc1.weight");
    put_u64(v, at, get_u64(v, at) + 4);
    reseal(v);
    CHECK(load_error(v).find("not 64-aligned") != std::string::npos);
  }
  SECTION("tensor size does not match its shape") {
    auto v = good;
    size_t at = tensor_offset_field(v, "fc1.weight");
    put_u64(v, at + 8, get_u64(v, at + 8) - 2);
    reseal(v);
    CHECK(load_error(v).find("do not match its shape") != std::string::npos);
  }
  SECTION("overlapping tensors") {
    auto v = good;
    put_u64(v, tensor_offset_field(v, "conv1.bias"), get_u64(v, tensor_offset_field(v, "conv1.weight")));
    reseal(v);
    CHECK(load_error(v).find("overlap") != std::string::npos);
  }
}

TEST_CASE("weights: a file that is not the network it claims is refused", "[weights]") {
  NetConfig c = tiny_config();
  auto build_error = [](WeightsBuilder& b) {
    return load_error(weights_serialize(b));
  };
  SECTION("shape mismatch") {
    WeightsBuilder b;
    net_config_random_weights(c, 1, DType::f32, b);
    std::vector<float> z(4 * 1 * 5 * 5, 0.0f);
    weights_builder_add_f32(b, "conv1.weight", DType::f32, {4, 1, 5, 5}, z.data());
    CHECK(build_error(b).find("'conv1.weight' has shape [4,1,5,5], the network needs [4,1,3,3]") !=
          std::string::npos);
  }
  SECTION("missing tensor") {
    WeightsBuilder b;
    net_config_random_weights(c, 1, DType::f32, b);
    b.tensors.pop_back();
    CHECK(build_error(b).find("missing tensor") != std::string::npos);
  }
  SECTION("extra tensor") {
    WeightsBuilder b;
    net_config_random_weights(c, 1, DType::f32, b);
    float x = 1;
    weights_builder_add_f32(b, "stray", DType::f32, {1}, &x);
    CHECK(build_error(b).find("'stray' is not part of") != std::string::npos);
  }
  SECTION("a shape input's fill in a network without one") {
    WeightsBuilder b;
    net_config_random_weights(c, 1, DType::f32, b);
    float x = 1;
    weights_builder_add_f32(b, "shape.fill", DType::f32, {1}, &x);
    CHECK(build_error(b).find("'shape.fill' in a gesture_cnn, which reads no shape input") != std::string::npos);
  }
  SECTION("conv weights must be f32") {
    WeightsBuilder b;
    net_config_random_weights(c, 1, DType::f32, b);
    std::vector<float> z(4 * 9, 0.0f);
    weights_builder_add_f32(b, "conv1.weight", DType::bf16, {4, 1, 3, 3}, z.data());
    CHECK(build_error(b).find("must be f32") != std::string::npos);
  }
  SECTION("missing metadata") {
    WeightsBuilder b;
    net_config_random_weights(c, 1, DType::f32, b);
    b.kv.erase(b.kv.begin());
    CHECK(build_error(b).find("missing key 'net.kind'") != std::string::npos);
  }
  SECTION("kind does not match the layers") {
    WeightsBuilder b;
    net_config_random_weights(c, 1, DType::f32, b);
    weights_builder_set_str(b, "net.kind", "pixel_shape_cnn");
    CHECK(build_error(b).find("kind pixel_shape_cnn") != std::string::npos);
  }
  SECTION("layers that do not fit the input") {
    WeightsBuilder b;
    net_config_random_weights(c, 1, DType::f32, b);
    weights_builder_set_i64(b, "net.input_size", 1);
    CHECK(build_error(b).find("smaller than") != std::string::npos);
  }
  SECTION("absurd sizes are refused before allocating") {
    WeightsBuilder b;
    net_config_random_weights(c, 1, DType::f32, b);
    weights_builder_set_i64(b, "net.input_size", 4000);
    weights_builder_set_i64_array(b, "net.conv.channels", {8000});
    weights_builder_set_i64_array(b, "net.conv.stride", {1});
    CHECK(build_error(b).find("too large") != std::string::npos);
  }
}

TEST_CASE("weights that are inf or NaN are refused at load, checksum or not", "[weights]") {
  for (DType t : {DType::f32, DType::f16, DType::bf16})
    for (float bad : {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                      std::numeric_limits<float>::quiet_NaN()}) {
      WeightsBuilder b;
      const std::vector<float> w = {0.5f, -1.0f, bad, 2.0f};
      weights_builder_add_f32(b, "w", t, {4}, w.data());
      const std::vector<uint8_t> v = weights_serialize(b);  // sealed: the checksum holds
      WeightsFile f;
      std::string error;
      CHECK_FALSE(parse(v, f, error));
      INFO(error);
      CHECK(error.find("tensor 'w': value 2 is not finite") != std::string::npos);
    }
  WeightsBuilder b;
  weights_builder_set_f64(b, "gesture.threshold", std::numeric_limits<double>::quiet_NaN());
  const std::vector<uint8_t> v = weights_serialize(b);
  WeightsFile f;
  std::string error;
  CHECK_FALSE(parse(v, f, error));
  CHECK(error.find("'gesture.threshold': value is not finite") != std::string::npos);
  // A finite file still loads.
  CHECK(load_error(tiny_file()).empty());
}

TEST_CASE("weights: a shape input's NaN reads as the file's shape.fill", "[weights]") {
  NetConfig c = net_config_shape_nn(false);
  c.shape_dim = 6;
  c.train_command = "test", c.data_version = "none";
  auto file_with = [&](std::vector<float> fill, std::vector<int64_t> dims) {
    WeightsBuilder b;
    net_config_random_weights(c, 3, DType::f32, b);
    weights_builder_add_f32(b, "shape.fill", DType::f32, dims, fill.data());
    return weights_serialize(b);
  };
  const std::vector<float> fill = {0.5f, -1.0f, 2.0f, 0.25f, 0.0f, -0.75f};
  const std::vector<uint8_t> good = file_with(fill, {6});
  WeightsFile f;
  std::string error;
  REQUIRE(parse(good, f, error));
  Net n;
  REQUIRE(net_build(f, kernels_best(), {}, n, error));
  std::vector<float> x = {0.1f, 0.2f, NAN, 0.4f, NAN, 0.6f}, filled = x;
  filled[2] = fill[2], filled[4] = fill[4];
  net_forward(n, nullptr, x.data(), nullptr);
  const std::vector<float> a = net_outputs(n);
  net_forward(n, nullptr, filled.data(), nullptr);
  CHECK(net_outputs(n) == a);
  for (float y : a) CHECK(std::isfinite(y));
  filled[2] += 1;  // the filled entry does reach the outputs
  net_forward(n, nullptr, filled.data(), nullptr);
  CHECK(net_outputs(n) != a);
  std::vector<float> bad = fill;
  bad[1] = INFINITY;
  const std::string e_inf = load_error(file_with(bad, {6}));
  INFO(e_inf);
  CHECK(e_inf.find("'shape.fill': value 1 is not finite") != std::string::npos);  // as any tensor
  CHECK(load_error(file_with({1, 2, 3}, {3})).find("'shape.fill' has shape [3], the network needs [6]") !=
        std::string::npos);
}
