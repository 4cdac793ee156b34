// Networks built from weights-file metadata: output shapes, SIMD vs scalar
// whole-network agreement, thread-count independence, a hand-checkable net.
#include <catch2/catch.hpp>
#include <cmath>

#include "nn/bench_cases.h"
#include "base/hash.h"
#include "nn/net.h"
#include "nn_test_util.h"

using namespace s2f;
using namespace s2f::nn;
using s2f::nn::test::nmse;
using s2f::nn::test::random_vec;

namespace {

bool build(const NetConfig& c, const Kernels& k, Net& n, DType fc = DType::f32, uint64_t seed = 7,
           const NetBuildOptions& opt = {}) {
  WeightsBuilder b;
  net_config_random_weights(c, seed, fc, b);
  static std::vector<std::vector<uint8_t>> keep;  // images must outlive the parsed views
  keep.push_back(weights_serialize(b));
  WeightsFile f;
  std::string error;
  if (!weights_parse(keep.back().data(), keep.back().size(), {}, f, error) ||
      !net_build(f, k, opt, n, error)) {
    FAIL(error);
    return false;
  }
  return true;
}

// A sketch-like input: a few strokes of 1 on 0.
std::vector<float> sketch(int s) {
  std::vector<float> img(size_t(s) * s, 0.0f);
  for (int i = 0; i < s; ++i) {
    img[size_t(i) * s + s / 2] = 1;
    img[size_t(s / 3) * s + i] = 1;
    img[size_t(i) * s + (i * 7) % s] = 1;
  }
  return img;
}

std::vector<float> run(Net& n, ThreadPool* pool = nullptr) {
  auto img = sketch(n.config.input_size > 0 ? n.config.input_size : 1);
  auto shape = random_vec(size_t(std::max(n.config.shape_dim, 1)), 99);
  net_forward(n, img.data(), shape.data(), pool);
  return net_outputs(n);
}

}  // namespace

TEST_CASE("every network kind builds with the right outputs", "[net]") {
  struct expect {
    NetConfig c;
    std::vector<std::pair<const char*, int>> outs;
  };
  std::vector<expect> cases = {
      {net_config_pixel_shape_cnn(false), {{"u", 50}, {"v", 16}}},
      {net_config_pixel_cnn(false), {{"u", 50}, {"v", 16}}},
      {net_config_pixel_cnn_single(false), {{"u", 50}, {"v", 16}}},
      {net_config_shape_nn(false), {{"u", 50}, {"v", 16}}},
      {net_config_classifier(false), {{"id", 600}, {"expr", 25}}},
      {net_config_gesture_cnn(), {{"class", 10}}},
  };
  for (auto& e : cases) {
    INFO(e.c.kind);
    std::string error;
    REQUIRE(net_config_validate(e.c, error));
    Net n;
    REQUIRE(build(e.c, kernels_best(), n));
    auto out = run(n);
    for (auto& [name, count] : e.outs) {
      int got = 0;
      const float* o = net_output(n, name, &got);
      REQUIRE(o);
      CHECK(got == count);
      for (int i = 0; i < got; ++i) CHECK(std::isfinite(o[i]));
      if (e.c.branches[0].softmax) {
        double s = 0;
        for (int i = 0; i < got; ++i) s += o[i];
        CHECK(s == Approx(1.0).epsilon(1e-5));
      }
    }
    CHECK(net_output(n, "nope") == nullptr);
  }
}

TEST_CASE("the shipped-size PixelShapeCNN reads the shape code", "[net]") {
  Net n;
  REQUIRE(build(net_config_pixel_shape_cnn(false), kernels_best(), n));
  auto img = sketch(256);
  auto s1 = random_vec(66, 1), s2 = random_vec(66, 2);
  net_forward(n, img.data(), s1.data(), nullptr);
  std::vector<float> u1(net_output(n, "u"), net_output(n, "u") + 50);
  net_forward(n, img.data(), s2.data(), nullptr);
  std::vector<float> u2(net_output(n, "u"), net_output(n, "u") + 50);
  CHECK(nmse(u1.data(), u2.data(), 50) > 1e-6);
}

TEST_CASE("whole networks agree across ISAs and thread counts", "[net]") {
  const Kernels& ref = *kernels_for(Isa::scalar);
  // Grouped convs as in AlexNet: block-aligned groups (run as groups, sliced
  // per group for threads) and unaligned ones (packed densely).
  NetConfig grouped = net_config_pixel_cnn(false), unaligned = net_config_pixel_cnn(false);
  const int widths[5] = {32, 64, 64, 64, 32}, groups[5] = {1, 2, 1, 2, 2};
  for (int i = 0; i < 5; ++i) {
    grouped.convs[size_t(i)].channels = widths[i];
    grouped.convs[size_t(i)].groups = groups[i];
    unaligned.convs[size_t(i)].groups = groups[i];  // 24-48-64-64-48: 12 channels per group in conv2
  }
  for (NetConfig c : {net_config_pixel_shape_cnn(false), net_config_gesture_cnn(), net_config_shape_nn(false),
                       grouped, unaligned}) {
    Net nr;
    REQUIRE(build(c, ref, nr));
    auto want = run(nr);
    for (const Kernels* k : s2f::nn::test::simd_kernels()) {
      Net n;
      REQUIRE(build(c, *k, n));
      auto one = run(n);
      ThreadPool pool(2);
      auto two = run(n, &pool);
      INFO(c.kind << " on " << isa_name(k->isa));
      CHECK(nmse(one.data(), want.data(), want.size()) < 1e-9);
      CHECK(one == two);  // rows and outputs are split, never a reduction
    }
  }
}

TEST_CASE("Winograd convs: whole networks agree with the direct kernel", "[net][winograd]") {
  // conv2-5 of the PixelShapeCNN and conv2-3 of the gesture CNN take Winograd;
  // the direct scalar reference is the truth for every set.
  NetBuildOptions direct;
  direct.winograd = false;
  for (NetConfig c : {net_config_pixel_shape_cnn(false), net_config_gesture_cnn()}) {
    Net nr;
    REQUIRE(build(c, *kernels_for(Isa::scalar), nr, DType::f32, 7, direct));
    auto want = run(nr);
    std::vector<const Kernels*> sets = s2f::nn::test::simd_kernels();
    sets.push_back(kernels_for(Isa::scalar));
    for (const Kernels* k : sets) {
      Net n;
      REQUIRE(build(c, *k, n));
      int wino = 0;
      for (const Node& nd : n.nodes) wino += nd.winograd;
      CHECK(wino == (c.kind == "gesture_cnn" ? 2 : 4));
      auto got = run(n);
      ThreadPool pool(2);
      INFO(c.kind << " on " << isa_name(k->isa));
      CHECK(nmse(got.data(), want.data(), want.size()) < 1e-9);
      CHECK(run(n, &pool) == got);  // threads split channel blocks and slices, never a sum
    }
  }
}

TEST_CASE("bf16 and f16 FC weights: whole-network error vs f32", "[net]") {
  NetConfig c = net_config_pixel_shape_cnn(false);
  Net n32, n16, nb;
  REQUIRE(build(c, kernels_best(), n32, DType::f32));
  REQUIRE(build(c, kernels_best(), n16, DType::f16));
  REQUIRE(build(c, kernels_best(), nb, DType::bf16));
  auto y = run(n32), y16 = run(n16), yb = run(nb);
  const double e16 = nmse(y16.data(), y.data(), y.size()), eb = nmse(yb.data(), y.data(), y.size());
  WARN("shipped PixelShapeCNN output nMSE vs f32 FC weights: f16 " << e16 << ", bf16 " << eb);
  CHECK(e16 < 1e-5);
  CHECK(eb < 1e-3);
}

TEST_CASE("the full AlexNet-width PixelShapeCNN builds and runs", "[net][full]") {
  NetConfig c = net_config_pixel_shape_cnn(true);
  Net n;
  REQUIRE(build(c, kernels_best(), n, DType::bf16));
  CHECK(n.config.convs[1].channels == 256);
  CHECK(n.config.fc[0] == 4096);
  // 2 x multiply-adds: convs (grouped as in AlexNet) + FCs.
  CHECK(n.flops > 1.3e9);
  ThreadPool pool(2);
  auto out = run(n, &pool);
  REQUIRE(out.size() == 66);
  for (float v : out) CHECK(std::isfinite(v));
}

TEST_CASE("a hand-checkable network gives the computed answer", "[net]") {
  // One 1x1 conv (weight 2, bias 1), global 2x2 max pool, FC summing the 1x1
  // map, softmax over two classes: input max m gives logits (2m+1, -(2m+1)).
  NetConfig c;
  c.kind = "gesture_cnn";
  c.input_size = 2;
  c.pool_size = 2;
  c.convs = {{1, 1, 1, 0, 1, true, true}};
  c.fc = {1};
  c.branches = {{"class", {}, 0, 2, true}};
  WeightsBuilder b;
  net_config_to_metadata(c, b);
  float w = 2, bias = 1, one = 1, zero = 0, out_w[2] = {1, -1}, out_b[2] = {0, 0};
  weights_builder_add_f32(b, "conv1.weight", DType::f32, {1, 1, 1, 1}, &w);
  weights_builder_add_f32(b, "conv1.bias", DType::f32, {1}, &bias);
  weights_builder_add_f32(b, "fc1.weight", DType::f32, {1, 1}, &one);
  weights_builder_add_f32(b, "fc1.bias", DType::f32, {1}, &zero);
  weights_builder_add_f32(b, "class.out.weight", DType::f32, {2, 1}, out_w);
  weights_builder_add_f32(b, "class.out.bias", DType::f32, {2}, out_b);
  auto img = weights_serialize(b);
  for (Isa i : {Isa::scalar, Isa::avx2, Isa::avx512, Isa::neon}) {
    const Kernels* k = kernels_for(i);
    if (!k) continue;
    WeightsFile f;
    std::string error;
    REQUIRE(weights_parse(img.data(), img.size(), {}, f, error));
    Net n;
    REQUIRE(net_build(f, *k, {}, n, error));
    float input[4] = {0, 1, 0.5f, 0};
    net_forward(n, input, nullptr, nullptr);
    const float* p = net_output(n, "class");
    const double z = 2 * (2 * 1.0 + 1);  // logit difference
    CHECK(p[0] == Approx(1 / (1 + std::exp(-z))).epsilon(1e-6));
    CHECK(p[1] == Approx(1 / (1 + std::exp(z))).epsilon(1e-5));
  }
}

TEST_CASE("golden: the shipped PixelShapeCNN on the bench input gives the recorded output", "[net][golden]") {
  // Recorded from the scalar reference when this test was written. A change
  // means the weights format, the seeded generator, the bench input or the
  // forward pass changed: check which before re-recording.
  // The network as first shipped: one shape FC of 128 per branch.
  NetConfig c = net_config_pixel_shape_cnn(false);
  for (auto& br : c.branches) br.shape_fc = 128, br.shape_depth = 1;
  WeightsBuilder b;
  net_config_random_weights(c, kBenchSeed, DType::f32, b);
  auto image = weights_serialize(b);
  CHECK(hash64(image.data(), image.size()) == 0x0dfa2910ad1a0e3cull);
  const float u_want[6] = {1.083952f, 1.664223f, -1.53442f, 0.69841f, -0.8967502f, -1.309284f};
  const float v_want[4] = {-0.667604f, -1.238474f, -0.380706f, 0.5110683f};
  auto img = bench_image(256);
  auto shape = bench_shape_code(66);
  for (Isa i : {Isa::scalar, Isa::avx2, Isa::avx512, Isa::neon}) {
    const Kernels* k = kernels_for(i);
    if (!k) continue;
    WeightsFile f;
    std::string error;
    REQUIRE(weights_parse(image.data(), image.size(), {}, f, error));
    Net n;
    REQUIRE(net_build(f, *k, {}, n, error));
    net_forward(n, img.data(), shape.data(), nullptr);
    const float* u = net_output(n, "u");
    const float* v = net_output(n, "v");
    INFO(isa_name(i));
    for (int j = 0; j < 6; ++j) CHECK(u[j] == Approx(u_want[j]).epsilon(1e-4).margin(1e-5));
    for (int j = 0; j < 4; ++j) CHECK(v[j] == Approx(v_want[j]).epsilon(1e-4).margin(1e-5));
    double su = 0, sv = 0;
    for (int j = 0; j < 50; ++j) su += u[j];
    for (int j = 0; j < 16; ++j) sv += v[j];
    CHECK(su == Approx(2.05343904).epsilon(1e-4));
    CHECK(sv == Approx(0.907738104).epsilon(1e-4));
  }
}

TEST_CASE("shape_depth: in the file only when not 1, read back, absent reads as 1, out of range refused", "[net]") {
  std::string error;
  for (int depth : {1, 3}) {
    INFO("depth " << depth);
    NetConfig c = net_config_pixel_shape_cnn(false);
    for (auto& br : c.branches) br.shape_depth = depth;
    WeightsBuilder b;
    net_config_random_weights(c, 1, DType::f32, b);
    auto image = weights_serialize(b);
    WeightsFile f;
    REQUIRE(weights_parse(image.data(), image.size(), {}, f, error));
    CHECK((weights_find_kv(f, "net.branch.u.shape_depth") != nullptr) == (depth != 1));
    CHECK((weights_find_tensor(f, "v.shape3.weight") != nullptr) == (depth == 3));
    NetConfig back;
    REQUIRE(net_config_from_metadata(f, back, error));
    CHECK(back.branches[0].shape_depth == depth);
    CHECK(back.branches[1].shape_depth == depth);
  }
  NetConfig c = net_config_pixel_shape_cnn(false);
  c.branches[0].shape_depth = 0;
  CHECK_FALSE(net_config_validate(c, error));
  c.branches[0].shape_depth = 9;
  CHECK_FALSE(net_config_validate(c, error));
  CHECK(error.find("depth") != std::string::npos);
}
