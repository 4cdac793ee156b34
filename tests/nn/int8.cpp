// int8 weights: every SIMD int8 kernel against the scalar int8 reference
// (bit-identical: exact int32 sums, one fused multiply-add), the reference
// against a naive sum, the file's int8 checks, and a quantised network
// against its f32 original.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include "base/cpu_features.h"
#include "base/hash.h"
#include "nn/bench_cases.h"
#include "nn/layout.h"
#include "nn/layout_int8.h"
#include "nn/net.h"
#include "nn/quantize.h"
#include "nn_test_util.h"

using namespace s2f;
using namespace s2f::nn;
using s2f::nn::test::nmse;
using s2f::nn::test::random_vec;

namespace {

struct I8Set {
  const char* name;
  int cb;
  ConvI8Fn conv;
  FcI8Fn fc;
};

// Every int8 variant this CPU and build can run, the dispatcher's choice or not.
std::vector<I8Set> i8_sets() {
  std::vector<I8Set> v;
#if defined(__x86_64__)
  if (cpu_supports(SimdLevel::avx2)) v.push_back({"avx2", 8, avx2::conv_i8, avx2::fc_i8});
  if (cpu_supports(SimdLevel::avx512)) {
    v.push_back({"avx512bw", 16, avx512::conv_i8, avx512::fc_i8});
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512vnni")) v.push_back({"vnni", 16, avx512_vnni::conv_i8, avx512_vnni::fc_i8});
  }
#elif defined(__aarch64__)
  v.push_back({"neon", 4, neon::conv_i8, neon::fc_i8});
  if (const Kernels* k = kernels_for(Isa::neon); k && std::string(k->i8_variant) == "dotprod")
    v.push_back({"dotprod", 4, neon_dot::conv_i8, neon_dot::fc_i8});
#endif
  return v;
}

std::vector<int8_t> random_i8(size_t n, uint64_t seed, int lo, int hi) {
  std::mt19937_64 rng(seed);
  std::vector<int8_t> v(n);
  for (int8_t& x : v) x = int8_t(lo + int(rng() % uint64_t(hi - lo + 1)));
  return v;
}

struct ConvCase {
  int ic, ih, oc, k, stride, pad, groups;
};

// Quantised activations (0..127, CHW) through one int8 conv on block `cb`
// (cb = 1: the reference), two calls splitting the rows; output CHW.
std::vector<float> run_conv_i8(ConvI8Fn fn, int cb, const ConvCase& t, const std::vector<int8_t>& act,
                               const std::vector<int8_t>& w, const std::vector<float>& ws, float in_scale,
                               const std::vector<float>& bias, bool relu) {
  ConvDesc d{};
  d.ic = t.ic, d.ih = d.iw = t.ih, d.oc = t.oc, d.kh = d.kw = t.k, d.stride = t.stride, d.pad = t.pad;
  d.oh = d.ow = (t.ih + 2 * t.pad - t.k) / t.stride + 1;
  d.in_cb = cb;
  d.relu = relu;
  std::vector<int8_t> wp;
  std::vector<float> sp, bp;
  conv_pack_i8(w.data(), ws.data(), in_scale, bias.data(), t.groups, cb, d, wp, sp, bp);
  // Activations as floats in steps of 1: pad_quantize_blocked with step 1 gives them back exactly.
  std::vector<float> chw(act.begin(), act.end()), blk(blocked_size(t.ic, t.ih, t.ih, cb));
  to_blocked(chw.data(), t.ic, t.ih, t.ih, cb, blk.data());
  std::vector<int8_t> padded(blocked_size(t.ic, t.ih + 2 * t.pad, t.ih + 2 * t.pad, cb));
  pad_quantize_blocked(blk.data(), t.ic, t.ih, t.ih, cb, t.pad, 1.0f, padded.data());
  std::vector<float> out(blocked_size(t.oc, d.oh, d.ow, cb), -7.0f);
  const int mid = d.oh / 2;
  fn(d, padded.data(), wp.data(), sp.data(), bp.data(), out.data(), 0, mid);
  fn(d, padded.data(), wp.data(), sp.data(), bp.data(), out.data(), mid, d.oh);
  std::vector<float> res(size_t(t.oc) * d.oh * d.ow);
  from_blocked(out.data(), t.oc, d.oh, d.ow, cb, res.data());
  return res;
}

const ConvCase kCases[] = {
    {5, 13, 7, 3, 1, 1, 1},    // odd channel counts, partial blocks
    {24, 15, 48, 5, 1, 2, 1},  // the shipped conv2 shape class
    {32, 9, 32, 3, 2, 1, 1},   // stride 2
    {32, 11, 64, 3, 1, 1, 2},  // block-aligned groups
    {12, 10, 12, 3, 1, 1, 2},  // groups that are not whole blocks (packed densely)
    {48, 14, 40, 3, 1, 1, 1},  // rows of 14 = a full tile and a tail
    {16, 30, 17, 1, 1, 0, 1},  // 1 x 1, no padding, 30-pixel rows
};

}  // namespace

TEST_CASE("int8 reference conv and FC equal a naive integer sum", "[int8]") {
  const ConvCase t{6, 9, 5, 3, 2, 1, 1};
  const int o = (t.ih + 2 * t.pad - t.k) / t.stride + 1;
  auto act = random_i8(size_t(t.ic) * t.ih * t.ih, 1, 0, 127);
  auto w = random_i8(size_t(t.oc) * t.ic * t.k * t.k, 2, -127, 127);
  auto ws = random_vec(size_t(t.oc), 3, 0.001f, 0.01f);
  auto b = random_vec(size_t(t.oc), 4);
  const float in_scale = 0.02f;
  auto out = run_conv_i8(ref::conv_i8, 1, t, act, w, ws, in_scale, b, false);
  for (int oc = 0; oc < t.oc; ++oc)
    for (int y = 0; y < o; ++y)
      for (int x = 0; x < o; ++x) {
        int64_t acc = 0;
        for (int c = 0; c < t.ic; ++c)
          for (int ky = 0; ky < t.k; ++ky)
            for (int kx = 0; kx < t.k; ++kx) {
              const int iy = y * t.stride - t.pad + ky, ix = x * t.stride - t.pad + kx;
              if (iy < 0 || ix < 0 || iy >= t.ih || ix >= t.ih) continue;
              acc += int64_t(w[((size_t(oc) * t.ic + c) * t.k + ky) * t.k + kx]) * act[(size_t(c) * t.ih + iy) * t.ih + ix];
            }
        const double want = double(acc) * double(in_scale * ws[size_t(oc)]) + b[size_t(oc)];
        CHECK(std::fabs(out[(size_t(oc) * o + y) * o + x] - want) <= 1e-5 * (1 + std::fabs(want)));
      }
  auto x = random_i8(kFcI8Align, 5, 0, 127);
  auto fw = random_i8(size_t(3) * kFcI8Align, 6, -127, 127);
  std::vector<float> scale = {0.5f, 0.25f, 2.0f}, bias = {1, -2, 0.5f}, y(3);
  ref::fc_i8({kFcI8Align, 3, DType::i8, false}, x.data(), fw.data(), scale.data(), bias.data(), y.data(), 0, 3);
  for (int r = 0; r < 3; ++r) {
    int64_t acc = 0;
    for (int i = 0; i < kFcI8Align; ++i) acc += int64_t(fw[size_t(r) * kFcI8Align + i]) * x[size_t(i)];
    CHECK(y[size_t(r)] == float(double(acc) * scale[size_t(r)] + bias[size_t(r)]));  // exact: small sums, powers of 2
  }
}

TEST_CASE("every SIMD int8 conv gives the reference's outputs bit for bit", "[int8]") {
  const auto sets = i8_sets();
  INFO("int8 variants on this CPU: " << sets.size());
  uint64_t seed = 10;
  for (const ConvCase& t : kCases)
    for (bool relu : {false, true}) {
      auto act = random_i8(size_t(t.ic) * t.ih * t.ih, seed++, 0, 127);
      auto w = random_i8(size_t(t.oc) * (t.ic / t.groups) * t.k * t.k, seed++, -127, 127);
      auto ws = random_vec(size_t(t.oc), seed++, 1e-4f, 1e-2f);
      auto b = random_vec(size_t(t.oc), seed++);
      auto want = run_conv_i8(ref::conv_i8, 1, t, act, w, ws, 0.01f, b, relu);
      for (const I8Set& s : sets) {
        auto got = run_conv_i8(s.conv, s.cb, t, act, w, ws, 0.01f, b, relu);
        INFO(s.name << " ic " << t.ic << " ih " << t.ih << " oc " << t.oc << " k " << t.k << " groups " << t.groups);
        size_t diff = 0;
        for (size_t i = 0; i < want.size(); ++i) diff += got[i] != want[i];
        CHECK(diff == 0);
      }
    }
  // The extremes: every product 127 x +-127, the largest sums a layer can make.
  const ConvCase t{32, 6, 16, 3, 1, 1, 1};
  std::vector<int8_t> act(size_t(t.ic) * t.ih * t.ih, 127), w(size_t(t.oc) * t.ic * 9, 127);
  for (size_t i = 0; i < w.size(); i += 2) w[i] = -127;
  for (size_t i = 0; i < w.size(); i += 7) w[i] = 127;
  std::vector<float> ws(16, 1.0f), b(16, 0.0f);
  auto want = run_conv_i8(ref::conv_i8, 1, t, act, w, ws, 1.0f, b, false);
  for (const I8Set& s : sets) {
    INFO(s.name);
    CHECK(run_conv_i8(s.conv, s.cb, t, act, w, ws, 1.0f, b, false) == want);
  }
}

TEST_CASE("every SIMD int8 FC gives the reference's outputs bit for bit", "[int8]") {
  uint64_t seed = 100;
  for (int in : {64, 192, 1728})
    for (int out : {1, 3, 4, 13, 64})
      for (bool relu : {false, true}) {
        auto x = random_i8(size_t(in), seed++, 0, 127);
        auto w = random_i8(size_t(in) * out, seed++, -127, 127);
        auto s = random_vec(size_t(out), seed++, 1e-4f, 1e-2f);
        auto b = random_vec(size_t(out), seed++);
        const FcDesc d{in, out, DType::i8, relu};
        std::vector<float> want(static_cast<size_t>(out));
        ref::fc_i8(d, x.data(), w.data(), s.data(), b.data(), want.data(), 0, out);
        for (const I8Set& k : i8_sets()) {
          std::vector<float> got(static_cast<size_t>(out), -7.0f);
          const int mid = out / 8 * 4;  // two calls, split on a 4-row boundary as net_forward does
          k.fc(d, x.data(), w.data(), s.data(), b.data(), got.data(), 0, mid);
          k.fc(d, x.data(), w.data(), s.data(), b.data(), got.data(), mid, out);
          INFO(k.name << " in " << in << " out " << out);
          CHECK(got == want);
        }
      }
}

TEST_CASE("activation quantisation rounds, clamps to 0..127 and pads with zeros", "[int8]") {
  CHECK(quantize_act(0.0f, 10) == 0);
  CHECK(quantize_act(-3.0f, 10) == 0);
  CHECK(quantize_act(0.149f, 10) == 1);
  CHECK(quantize_act(0.151f, 10) == 2);
  CHECK(quantize_act(12.6f, 10) == 126);
  CHECK(quantize_act(1e9f, 10) == 127);
  const float in[2 * 2 * 4] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  std::vector<int8_t> out(4 * 4 * 4, -1);
  pad_quantize_blocked(in, 4, 2, 2, 4, 1, 1.0f, out.data());
  int nonzero = 0;
  for (int8_t v : out) nonzero += v != 0;
  CHECK(nonzero == 16);
  CHECK(out[(1 * 4 + 1) * 4] == 1);  // first pixel inside the border
  CHECK(out[(2 * 4 + 2) * 4 + 3] == 16);
  std::vector<float> w = {0.5f, -1.0f, 0.25f, 0, 0, 0};
  std::vector<int8_t> q;
  std::vector<float> sc;
  quantize_rows(w.data(), 2, 3, q, sc);
  CHECK(sc[0] == 1.0f / 127.0f);
  CHECK(sc[1] == 1.0f);  // all-zero row: scale 1, not 0
  CHECK(q[1] == -127);
  CHECK(q[0] == 64);  // 63.5 rounds to even
}

namespace {

std::vector<float> outputs(Net& n, const std::vector<float>& img, const std::vector<float>& shape) {
  net_forward(n, img.data(), shape.data(), nullptr);
  return net_outputs(n);
}

uint32_t get_u64_version(const std::vector<uint8_t>& v) {
  uint32_t x;
  std::memcpy(&x, v.data() + 4, 4);
  return x;
}

// Random-weight network `c` and its int8 version, quantised on bench-like images.
void quantised_pair(const NetConfig& c, std::vector<uint8_t>& f32_image, std::vector<uint8_t>& i8_image,
                    std::vector<QuantizeLayer>& report, WeightsBuilder* builder = nullptr, bool shape_path = true) {
  WeightsBuilder b;
  net_config_random_weights(c, 3, DType::f32, b);
  f32_image = weights_serialize(b);
  WeightsFile f;
  std::string error;
  REQUIRE(weights_parse(f32_image.data(), f32_image.size(), {}, f, error));
  std::vector<QuantizeSample> cal;
  for (int i = 0; i < 4; ++i) {
    QuantizeSample s;
    s.image = bench_image(c.input_size);
    for (size_t p = 0; p < s.image.size(); p += size_t(13 + i)) s.image[p] = 1.0f;  // a little variety
    s.shape = random_vec(size_t(c.shape_dim), uint64_t(20 + i));
    cal.push_back(s);
  }
  WeightsBuilder q;
  QuantizeOptions opt;
  opt.calibration = "test";
  opt.shape_path = shape_path;
  REQUIRE(net_quantize(f, cal, opt, nullptr, q, report, error));
  i8_image = weights_serialize(q);
  if (builder) *builder = q;
}

std::string load_error(const std::vector<uint8_t>& v, bool checksum = true) {
  WeightsFile f;
  std::string error;
  WeightsParseOptions o;
  o.verify_checksum = checksum;
  if (!weights_parse(v.data(), v.size(), o, f, error)) return error;
  Net n;
  if (!net_build(f, *kernels_for(Isa::scalar), {}, n, error)) return error;
  return "";
}

WeightsBuilder::Tensor* find(WeightsBuilder& b, const std::string& name) {
  for (auto& t : b.tensors)
    if (t.name == name) return &t;
  FAIL("no tensor " << name);
  return nullptr;
}

}  // namespace

TEST_CASE("a quantised PixelShapeCNN: int8 where the input is >= 0, close to f32 on every ISA", "[int8][net]") {
  const NetConfig c = net_config_pixel_shape_cnn(false);
  std::vector<uint8_t> fimg, qimg;
  std::vector<QuantizeLayer> report;
  quantised_pair(c, fimg, qimg, report);
  int int8 = 0;
  for (const QuantizeLayer& l : report) {
    INFO(l.name << " " << l.why);
    int8 += l.int8;
    if (l.name == "conv1" || l.name == "u.shape" || l.name == "v.shape") CHECK(!l.int8);
    else CHECK(l.int8);
  }
  CHECK(int8 == 15);  // every conv and FC but conv1 and the two that read the shape code
  // By default the shape-code path stays as it was.
  std::vector<uint8_t> fimg2, qimg2;
  std::vector<QuantizeLayer> report2;
  quantised_pair(c, fimg2, qimg2, report2, nullptr, false);
  for (const QuantizeLayer& l : report2) {
    INFO(l.name << " " << l.why);
    CHECK(l.int8 == (l.name != "conv1" && l.name.find(".shape") == std::string::npos));
  }
  CHECK(get_u64_version(qimg) == 2);
  CHECK(get_u64_version(fimg) == 1);
  WeightsFile ff, qf;
  std::string error;
  REQUIRE(weights_parse(fimg.data(), fimg.size(), {}, ff, error));
  REQUIRE(weights_parse(qimg.data(), qimg.size(), {}, qf, error));
  auto img = bench_image(c.input_size);  // not one of the calibration images
  auto shape = bench_shape_code(c.shape_dim);
  Net nf;
  REQUIRE(net_build(ff, kernels_best(), {}, nf, error));
  const auto want = outputs(nf, img, shape);
  std::vector<float> scalar_out;
  for (Isa i : {Isa::scalar, Isa::avx2, Isa::avx512, Isa::neon}) {
    const Kernels* k = kernels_for(i);
    if (!k) continue;
    Net nq;
    REQUIRE(net_build(qf, *k, {}, nq, error));
    const auto got = outputs(nq, img, shape);
    const double e = nmse(got.data(), want.data(), want.size());
    INFO(isa_name(i) << " (" << k->i8_variant << ") output nMSE vs f32 " << e);
    CHECK(e < 3e-3);   // random weights, 7-bit activations, 8-bit weights over 9 layers
    CHECK(e > 0);      // it did run in int8
    if (i == Isa::scalar) scalar_out = got;
    else CHECK(nmse(got.data(), scalar_out.data(), got.size()) < 1e-6);  // ISAs differ only in conv1's f32 rounding
  }
  // Two threads split the int8 layers like the float ones: same result.
  Net nq;
  REQUIRE(net_build(qf, kernels_best(), {}, nq, error));
  const auto one = outputs(nq, img, shape);
  ThreadPool pool(2);
  net_forward(nq, img.data(), shape.data(), &pool);
  int count = 0;
  const float* u = net_output(nq, "u", &count);
  CHECK(std::vector<float>(u, u + count) == std::vector<float>(one.begin(), one.begin() + count));
}

TEST_CASE("int8 tensors: version 2, scales checked at load, bad files refused with a message", "[int8][weights]") {
  NetConfig c;
  c.kind = "gesture_cnn";
  c.input_size = 24;
  c.convs = {{8, 3, 2, 1, 1, true, true}, {8, 3, 1, 1, 1, true, false}};
  c.fc = {8};
  c.branches = {{"class", {}, 0, 3, true}};
  std::vector<uint8_t> fimg, qimg;
  std::vector<QuantizeLayer> report;
  WeightsBuilder q;
  quantised_pair(c, fimg, qimg, report, &q);
  REQUIRE(load_error(qimg) == "");
  CHECK(get_u64_version(qimg) == 2);
  auto edited = [&](const std::function<void(WeightsBuilder&)>& edit) {
    WeightsBuilder b = q;
    edit(b);
    return load_error(weights_serialize(b));
  };
  auto has = [](const std::string& e, const char* what) {
    INFO(e);
    return e.find(what) != std::string::npos;
  };
  CHECK(has(edited([](WeightsBuilder& b) { b.tensors.erase(b.tensors.begin() + (find(b, "conv2.weight_scale") - b.tensors.data())); }),
            "needs its scale tensor 'conv2.weight_scale'"));
  CHECK(has(edited([](WeightsBuilder& b) { std::memset(find(b, "fc1.input_scale")->bytes.data(), 0, 4); }), "is not > 0"));
  CHECK(has(edited([](WeightsBuilder& b) {
              const float neg = -0.5f;
              std::memcpy(find(b, "conv2.weight_scale")->bytes.data() + 4, &neg, 4);
            }),
            "value 1 is not > 0"));
  CHECK(has(edited([](WeightsBuilder& b) { find(b, "conv2.weight_scale")->dims = {4}, find(b, "conv2.weight_scale")->bytes.resize(16); }),
            "must be f32 of shape [8]"));
  CHECK(has(edited([](WeightsBuilder& b) { find(b, "conv2.weight")->bytes[5] = 0x80; }), "is -128"));
  CHECK(has(edited([](WeightsBuilder& b) {
              float one = 1;
              weights_builder_add_f32(b, "conv1.input_scale", DType::f32, {1}, &one);
            }),
            "scale tensor 'conv1.input_scale' without an int8 'conv1.weight'"));
  CHECK(has(edited([](WeightsBuilder& b) {
              auto* t = find(b, "conv1.weight");  // the image's conv: int8 refused at build
              std::vector<float> ws(size_t(t->dims[0]), 0.01f);
              std::vector<int8_t> v(t->bytes.size() / 4, 1);
              weights_builder_add_i8(b, "conv1", t->dims, v.data(), ws, 0.01f);
            }),
            "the first conv (one input channel) must stay f32"));
  CHECK(has(edited([](WeightsBuilder& b) { find(b, "fc1.weight")->name = "fc1.weightx"; }), "is not a .weight"));
  // An int8 tensor in a version 1 file, and a version this reader does not know.
  for (uint32_t ver : {1u, 3u}) {
    std::vector<uint8_t> v = qimg;
    std::memcpy(v.data() + 4, &ver, 4);
    CHECK(has(load_error(v, false), ver == 1 ? "int8 tensor in a version 1 file" : "unsupported version 3"));
  }
  // Without int8 nothing changes: version 1, read by every reader.
  CHECK(get_u64_version(fimg) == 1);
  CHECK(load_error(fimg) == "");
}

TEST_CASE("FC weights rounded to bf16: every FC stored so, the convs untouched, outputs as bf16 at load", "[bf16][weights]") {
  const NetConfig c = net_config_pixel_shape_cnn(false);
  std::vector<uint8_t> fimg, qimg;
  std::vector<QuantizeLayer> report;
  WeightsBuilder q;
  quantised_pair(c, fimg, qimg, report, &q);
  WeightsFile ff;
  std::string error;
  REQUIRE(weights_parse(fimg.data(), fimg.size(), {}, ff, error));
  WeightsBuilder r;
  REQUIRE(net_round_fc(ff, DType::bf16, r, error));
  int fc = 0;
  for (const auto& t : r.tensors) {
    INFO(t.name);
    const WeightsTensor* was = weights_find_tensor(ff, t.name);
    REQUIRE(was);
    const bool fc_weight = t.dims.size() == 2 && t.name.size() > 7 && t.name.substr(t.name.size() - 7) == ".weight";
    if (fc_weight) {
      ++fc;
      CHECK(t.dtype == DType::bf16);
      CHECK(t.bytes.size() == size_t(was->numel()) * 2);
    } else {
      CHECK(t.dtype == was->dtype);
      CHECK(std::memcmp(t.bytes.data(), was->data, t.bytes.size()) == 0);
    }
  }
  CHECK(fc == 13);  // fc1; u: fc1-3, shape, shape2-3, out; v: fc1, shape, shape2-3, out
  const std::vector<uint8_t> rimg = weights_serialize(r);
  CHECK(get_u64_version(rimg) == 1);
  WeightsFile rf;
  REQUIRE(weights_parse(rimg.data(), rimg.size(), {}, rf, error));
  auto img = bench_image(c.input_size);
  auto shape = bench_shape_code(c.shape_dim);
  Net nf, nr, nl;
  REQUIRE(net_build(ff, kernels_best(), {}, nf, error));
  REQUIRE(net_build(rf, kernels_best(), {}, nr, error));
  NetBuildOptions at_load;  // the same rounding done when the f32 file is loaded
  at_load.override_fc_dtype = true;
  at_load.fc_dtype = DType::bf16;
  REQUIRE(net_build(ff, kernels_best(), at_load, nl, error));
  const auto want = outputs(nf, img, shape), got = outputs(nr, img, shape);
  const double e = nmse(got.data(), want.data(), want.size());
  INFO("output nMSE vs f32 " << e);
  CHECK(e > 0);
  CHECK(e < 1e-4);
  CHECK(got == outputs(nl, img, shape));
  // Refused: int8 FCs, and a type that is not a half.
  WeightsFile qf;
  REQUIRE(weights_parse(qimg.data(), qimg.size(), {}, qf, error));
  CHECK(!net_round_fc(qf, DType::bf16, r, error));
  CHECK(error.find("is int8") != std::string::npos);
  CHECK(!net_round_fc(ff, DType::f32, r, error));
  CHECK(error.find("bf16 or f16") != std::string::npos);
  // A weight beyond f16's range is refused for f16 (it would be written as
  // inf, which the loader refuses), and bf16 takes it.
  const WeightsTensor* w = weights_find_tensor(ff, "fc1.weight");
  REQUIRE(w);
  REQUIRE(w->dtype == DType::f32);
  const float big = 1e6f;
  std::memcpy(const_cast<void*>(static_cast<const void*>(w->data)), &big, sizeof big);  // ff reads fimg's bytes
  WeightsBuilder h;
  CHECK(!net_round_fc(ff, DType::f16, h, error));
  CHECK(error.find("beyond f16's range") != std::string::npos);
  WeightsBuilder bf;
  CHECK(net_round_fc(ff, DType::bf16, bf, error));
}
