// Every op on every SIMD kernel set against the scalar reference (nn/ref/),
// by normalised MSE, on odd sizes; the reference conv against a naive one.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "nn/layout.h"
#include "nn/ops.h"
#include "nn_test_util.h"

using namespace s2f;
using namespace s2f::nn;
using s2f::nn::test::nmse;
using s2f::nn::test::random_vec;

namespace {

// Tolerances: fp32 kernels differ from the double-accumulating reference only
// by summation order (~1e-7 relative per value).
const double kConvTol = 1e-10, kFcTol = 1e-10;

struct conv_case {
  int ic, ih, oc, k, stride, pad, groups;
};

// Runs conv through kernel set `ks` (or the reference for cb = 1): pack,
// block, pad, two calls splitting the rows, unblock. Output CHW.
std::vector<float> run_conv(const Kernels& ks, const conv_case& t, const std::vector<float>& in,
                            const std::vector<float>& w, const std::vector<float>& b, bool relu) {
  ConvDesc d{};
  d.ic = t.ic, d.ih = d.iw = t.ih, d.oc = t.oc, d.kh = d.kw = t.k, d.stride = t.stride, d.pad = t.pad;
  d.oh = d.ow = (t.ih + 2 * t.pad - t.k) / t.stride + 1;
  d.in_cb = t.ic == 1 ? 1 : ks.cb;
  d.relu = relu;
  std::vector<float> wp, bp;
  conv_pack(w.data(), b.data(), t.groups, ks.cb, d, wp, bp);
  std::vector<float> blk(blocked_size(t.ic, t.ih, t.ih, d.in_cb));
  to_blocked(in.data(), t.ic, t.ih, t.ih, d.in_cb, blk.data());
  std::vector<float> padded(blocked_size(t.ic, t.ih + 2 * t.pad, t.ih + 2 * t.pad, d.in_cb));
  pad_blocked(blk.data(), t.ic, t.ih, t.ih, d.in_cb, t.pad, padded.data());
  std::vector<float> out(blocked_size(t.oc, d.oh, d.ow, ks.cb), -7.0f);
  const int mid = d.oh / 2;
  ks.conv(d, padded.data(), wp.data(), bp.data(), out.data(), 0, mid);
  ks.conv(d, padded.data(), wp.data(), bp.data(), out.data(), mid, d.oh);
  std::vector<float> chw(size_t(t.oc) * d.oh * d.ow);
  from_blocked(out.data(), t.oc, d.oh, d.ow, ks.cb, chw.data());
  return chw;
}

// Straight from the definition, bounds-checked: validates the reference.
std::vector<float> naive_conv(const conv_case& t, const std::vector<float>& in,
                              const std::vector<float>& w, const std::vector<float>& b) {
  const int o = (t.ih + 2 * t.pad - t.k) / t.stride + 1, icg = t.ic / t.groups, ocg = t.oc / t.groups;
  std::vector<float> out(size_t(t.oc) * o * o);
  for (int oc = 0; oc < t.oc; ++oc)
    for (int y = 0; y < o; ++y)
      for (int x = 0; x < o; ++x) {
        double acc = b[oc];
        for (int c = 0; c < icg; ++c)
          for (int ky = 0; ky < t.k; ++ky)
            for (int kx = 0; kx < t.k; ++kx) {
              int iy = y * t.stride - t.pad + ky, ix = x * t.stride - t.pad + kx;
              if (iy < 0 || ix < 0 || iy >= t.ih || ix >= t.ih) continue;
              int ic = (oc / ocg) * icg + c;
              acc += double(w[((size_t(oc) * icg + c) * t.k + ky) * t.k + kx]) * in[(size_t(ic) * t.ih + iy) * t.ih + ix];
            }
        out[(size_t(oc) * o + y) * o + x] = float(acc);
      }
  return out;
}

const conv_case kConvCases[] = {
    {1, 37, 19, 11, 4, 0, 1},   // one-channel first layer, odd sizes
    {1, 64, 32, 11, 4, 0, 1},   // first layer, two full oc blocks
    {1, 23, 8, 3, 1, 1, 1},     // one channel, stride 1, padded
    {5, 13, 7, 3, 1, 1, 1},     // odd channel counts, partial blocks
    {24, 15, 48, 5, 1, 2, 1},   // the shipped conv2 shape class
    {32, 9, 32, 3, 2, 1, 1},    // stride 2
    {32, 11, 64, 3, 1, 1, 2},   // block-aligned groups
    {12, 10, 18, 3, 1, 1, 2},   // unaligned groups: packed densely
    {17, 7, 33, 1, 1, 0, 1},    // 1x1
    {3, 9, 5, 3, 3, 1, 1},      // stride 3 (generic tile)
    {20, 30, 40, 3, 1, 1, 1},   // row of 30: uneven tiles
    {48, 14, 64, 3, 1, 1, 1},   // 14-wide rows, as in conv3-5
};

}  // namespace

TEST_CASE("reference conv matches the naive definition", "[ops]") {
  const Kernels& ref = *kernels_for(Isa::scalar);
  for (const conv_case& t : kConvCases) {
    auto in = random_vec(size_t(t.ic) * t.ih * t.ih, 1);
    auto w = random_vec(size_t(t.oc) * (t.ic / t.groups) * t.k * t.k, 2);
    auto b = random_vec(size_t(t.oc), 3);
    auto got = run_conv(ref, t, in, w, b, false);
    auto want = naive_conv(t, in, w, b);
    INFO("ic " << t.ic << " ih " << t.ih << " oc " << t.oc << " k " << t.k << " groups " << t.groups);
    CHECK(nmse(got.data(), want.data(), want.size()) < 1e-12);
  }
}

TEST_CASE("SIMD conv matches the reference on every ISA", "[ops]") {
  const Kernels& ref = *kernels_for(Isa::scalar);
  auto sets = s2f::nn::test::simd_kernels();
  WARN("SIMD kernel sets on this CPU: " << sets.size());
  for (const Kernels* ks : sets)
    for (const conv_case& t : kConvCases)
      for (bool relu : {false, true}) {
        auto in = random_vec(size_t(t.ic) * t.ih * t.ih, 4);
        auto w = random_vec(size_t(t.oc) * (t.ic / t.groups) * t.k * t.k, 5);
        auto b = random_vec(size_t(t.oc), 6);
        auto want = run_conv(ref, t, in, w, b, relu);
        auto got = run_conv(*ks, t, in, w, b, relu);
        INFO(isa_name(ks->isa) << " ic " << t.ic << " ih " << t.ih << " oc " << t.oc << " k " << t.k
                               << " stride " << t.stride << " groups " << t.groups << " relu " << relu);
        CHECK(nmse(got.data(), want.data(), want.size()) < kConvTol);
        if (relu) CHECK(*std::min_element(got.begin(), got.end()) >= 0.0f);
      }
}

namespace {

// Winograd F(2x2, 3x3 or 5x5) through kernel set `ks`: pack, block, pad, the input
// transform in two calls (as two threads split it), one GEMM call per group
// (aligned groups; unaligned ones are packed densely), unblock. Output CHW.
std::vector<float> run_wino(const Kernels& ks, const conv_case& t, const std::vector<float>& in,
                            const std::vector<float>& w, const std::vector<float>& b, bool relu) {
  ConvDesc d{};
  d.ic = t.ic, d.ih = d.iw = t.ih, d.oc = t.oc, d.kh = d.kw = t.k, d.stride = 1, d.pad = t.k / 2;
  d.oh = d.ow = t.ih, d.in_cb = ks.cb, d.relu = relu;
  REQUIRE(wino_fits(d, ks.cb));
  std::vector<float> wp, bp;
  conv_pack_winograd(w.data(), b.data(), t.groups, ks.cb, d, wp, bp);
  std::vector<float> blk(blocked_size(t.ic, t.ih, t.ih, ks.cb));
  to_blocked(in.data(), t.ic, t.ih, t.ih, ks.cb, blk.data());
  std::vector<float> padded(blocked_size(t.ic, t.ih + 2 * d.pad, t.ih + 2 * d.pad, ks.cb));
  pad_blocked(blk.data(), t.ic, t.ih, t.ih, ks.cb, d.pad, padded.data());
  std::vector<float> v(wino_v_size(d, ks.cb), -5.0f), out(blocked_size(t.oc, d.oh, d.ow, ks.cb), -7.0f);
  const int nb = div_up(t.ic, ks.cb);
  ks.wino_in(d, padded.data(), v.data(), 0, nb / 2);
  ks.wino_in(d, padded.data(), v.data(), nb / 2, nb);
  const int icg = d.ic / d.groups, ocg = d.oc / d.groups, nicb = div_up(icg, ks.cb);
  for (int g = 0; g < d.groups; ++g) {
    ConvDesc s = d;
    s.groups = 1, s.ic = icg, s.oc = ocg;
    const int ob0 = g * ocg / ks.cb;
    ks.wino(s, v.data() + size_t(g) * (icg / ks.cb) * wino_v_block(d, ks.cb),
            wp.data() + size_t(ob0) * wino_positions(d) * nicb * ks.cb * ks.cb, bp.data() + size_t(ob0) * ks.cb,
            out.data() + size_t(ob0) * d.oh * d.ow * ks.cb);
  }
  std::vector<float> chw(size_t(t.oc) * d.oh * d.ow);
  from_blocked(out.data(), t.oc, d.oh, d.ow, ks.cb, chw.data());
  return chw;
}

double max_abs(const std::vector<float>& a) {
  double m = 0;
  for (float x : a) m = std::max(m, double(std::fabs(x)));
  return m;
}

double max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(double(a[i]) - b[i]));
  return m;
}

// Stride-1 shapes padded to keep their size, 3x3 and 5x5: odd sizes (a
// clipped last tile row and column), partial channel blocks, an odd oc block
// count, aligned and unaligned groups, conv3-5's 14 x 14 maps, conv2's 30 x 30
// (shipped widths, and AlexNet's 48 channels per group), a 1 x 1 map.
const conv_case kWinoCases[] = {
    {5, 13, 7, 3, 1, 1, 1},   {16, 7, 48, 3, 1, 1, 1},  {32, 11, 64, 3, 1, 1, 2},
    {12, 10, 18, 3, 1, 1, 2}, {20, 30, 40, 3, 1, 1, 1}, {48, 14, 64, 3, 1, 1, 1},
    {64, 14, 48, 3, 1, 1, 2}, {2, 1, 3, 3, 1, 1, 1},    {96, 14, 64, 3, 1, 1, 1},
    {5, 13, 7, 5, 1, 2, 1},   {24, 30, 48, 5, 1, 2, 1}, {96, 15, 64, 5, 1, 2, 2},
    {12, 9, 18, 5, 1, 2, 2},  {3, 2, 5, 5, 1, 2, 1},
};

// Winograd changes the rounding (values pass through the 4x4 transforms), so
// it is held to the direct reference by nMSE and by the largest difference
// relative to the largest output (inputs and weights in [-1, 1]).
const double kWinoNmse = 1e-11, kWinoMaxRel = 1e-5;

}  // namespace

TEST_CASE("Winograd reference matches the direct reference conv", "[ops][winograd]") {
  const Kernels& ref = *kernels_for(Isa::scalar);
  double worst = 0;
  for (const conv_case& t : kWinoCases) {
    auto in = random_vec(size_t(t.ic) * t.ih * t.ih, 21);
    auto w = random_vec(size_t(t.oc) * (t.ic / t.groups) * t.k * t.k, 22);
    auto b = random_vec(size_t(t.oc), 23);
    auto want = run_conv(ref, t, in, w, b, false);
    auto got = run_wino(ref, t, in, w, b, false);
    worst = std::max(worst, max_abs_diff(got, want) / max_abs(want));
    INFO("ic " << t.ic << " ih " << t.ih << " oc " << t.oc << " k " << t.k << " groups " << t.groups << ": max |diff| "
               << max_abs_diff(got, want) << " of range " << max_abs(want));
    CHECK(nmse(got.data(), want.data(), want.size()) < kWinoNmse);
    CHECK(max_abs_diff(got, want) < kWinoMaxRel * max_abs(want));
  }
  WARN("scalar Winograd vs direct reference: worst max |diff| / max |output| " << worst);
}

TEST_CASE("SIMD Winograd matches the references on every ISA", "[ops][winograd]") {
  const Kernels& ref = *kernels_for(Isa::scalar);
  double worst = 0;
  for (const Kernels* ks : s2f::nn::test::simd_kernels())
    for (const conv_case& t : kWinoCases)
      for (bool relu : {false, true}) {
        auto in = random_vec(size_t(t.ic) * t.ih * t.ih, 24);
        auto w = random_vec(size_t(t.oc) * (t.ic / t.groups) * t.k * t.k, 25);
        auto b = random_vec(size_t(t.oc), 26);
        auto direct = run_conv(ref, t, in, w, b, relu);
        auto wref = run_wino(ref, t, in, w, b, relu);
        auto got = run_wino(*ks, t, in, w, b, relu);
        const double range = std::max(max_abs(direct), 1e-30);
        worst = std::max(worst, max_abs_diff(got, direct) / range);
        INFO(isa_name(ks->isa) << " ic " << t.ic << " ih " << t.ih << " oc " << t.oc << " k " << t.k
                               << " groups " << t.groups << " relu " << relu << ": max |diff| vs direct " << max_abs_diff(got, direct)
                               << " of range " << range);
        CHECK(nmse(got.data(), wref.data(), wref.size()) < kConvTol);  // same transforms, fp32 sums
        CHECK(nmse(got.data(), direct.data(), direct.size()) < kWinoNmse);
        CHECK(max_abs_diff(got, direct) < kWinoMaxRel * range);
        if (relu) CHECK(*std::min_element(got.begin(), got.end()) >= 0.0f);
      }
  WARN("SIMD Winograd vs direct reference: worst max |diff| / max |output| " << worst);
}

TEST_CASE("SIMD fc matches the reference for f32, f16 and bf16 weights", "[ops]") {
  const Kernels& ref = *kernels_for(Isa::scalar);
  for (const Kernels* ks : s2f::nn::test::simd_kernels())
    for (int in : {1, 3, 17, 100, 1027})
      for (int out : {1, 5, 13, 64})
        for (DType t : {DType::f32, DType::f16, DType::bf16}) {
          auto x = random_vec(size_t(in), 7);
          auto wf = random_vec(size_t(in) * out, 8);
          auto b = random_vec(size_t(out), 9);
          std::vector<uint16_t> wh(wf.size());
          for (size_t i = 0; i < wf.size(); ++i)
            wh[i] = t == DType::f16 ? f16_from_f32(wf[i]) : bf16_from_f32(wf[i]);
          const void* w = t == DType::f32 ? static_cast<const void*>(wf.data()) : wh.data();
          FcDesc d{in, out, t, true};
          std::vector<float> want(static_cast<size_t>(out)), got(static_cast<size_t>(out), -3.0f);
          ref.fc(d, x.data(), w, b.data(), want.data(), 0, out);
          ks->fc(d, x.data(), w, b.data(), got.data(), 0, out / 2);  // split like two threads
          ks->fc(d, x.data(), w, b.data(), got.data(), out / 2, out);
          INFO(isa_name(ks->isa) << " in " << in << " out " << out << " " << dtype_name(t));
          CHECK(nmse(got.data(), want.data(), want.size()) < kFcTol);
        }
}

TEST_CASE("half-precision FC weights cost bounded accuracy", "[ops]") {
  // The loss that storing FC weights in 16 bits causes, against f32 weights.
  const Kernels& ref = *kernels_for(Isa::scalar);
  const int in = 4096, out = 256;
  auto x = random_vec(size_t(in), 10, 0, 1);  // post-ReLU-like input
  auto wf = random_vec(size_t(in) * out, 11);
  auto b = random_vec(size_t(out), 12);
  std::vector<float> y32(out), y16(out), yb(out);
  std::vector<uint16_t> h(wf.size()), bh(wf.size());
  for (size_t i = 0; i < wf.size(); ++i) h[i] = f16_from_f32(wf[i]), bh[i] = bf16_from_f32(wf[i]);
  ref.fc({in, out, DType::f32, false}, x.data(), wf.data(), b.data(), y32.data(), 0, out);
  ref.fc({in, out, DType::f16, false}, x.data(), h.data(), b.data(), y16.data(), 0, out);
  ref.fc({in, out, DType::bf16, false}, x.data(), bh.data(), b.data(), yb.data(), 0, out);
  const double e16 = nmse(y16.data(), y32.data(), out), eb = nmse(yb.data(), y32.data(), out);
  WARN("FC nMSE vs f32 weights: f16 " << e16 << ", bf16 " << eb);
  CHECK(e16 < 1e-6);
  CHECK(eb < 1e-4);
  CHECK(e16 > 0);  // the conversion really happened
}

TEST_CASE("SIMD maxpool and relu match the reference", "[ops]") {
  const Kernels& ref = *kernels_for(Isa::scalar);
  for (const Kernels* ks : s2f::nn::test::simd_kernels())
    for (int c : {1, 7, 16, 19, 40})
      for (int h : {3, 13, 30}) {
        PoolDesc d{c, h, h, (h - 3) / 2 + 1, (h - 3) / 2 + 1, 3, 2};
        auto in = random_vec(size_t(c) * h * h, 13);
        std::vector<float> want(size_t(c) * d.oh * d.ow);
        ref.maxpool(d, in.data(), want.data(), 0, d.oh);
        std::vector<float> blk(blocked_size(c, h, h, ks->cb)), out(blocked_size(c, d.oh, d.ow, ks->cb));
        to_blocked(in.data(), c, h, h, ks->cb, blk.data());
        ks->maxpool(d, blk.data(), out.data(), 0, d.oh / 2);
        ks->maxpool(d, blk.data(), out.data(), d.oh / 2, d.oh);
        std::vector<float> got(want.size());
        from_blocked(out.data(), c, d.oh, d.ow, ks->cb, got.data());
        INFO(isa_name(ks->isa) << " c " << c << " h " << h);
        CHECK(got == want);  // max is exact
      }
  for (const Kernels* ks : s2f::nn::test::simd_kernels())
    for (size_t n : {size_t(1), size_t(15), size_t(16), size_t(37), size_t(1000)}) {
      auto a = random_vec(n, 14), b = a;
      ref.relu(a.data(), n);
      ks->relu(b.data(), n);
      CHECK(a == b);
    }
}

TEST_CASE("softmax and concat", "[ops]") {
  auto x = random_vec(25, 15, -30, 30);
  std::vector<float> y(25);
  softmax(x.data(), y.data(), 25);
  double sum = 0, m = *std::max_element(x.begin(), x.end()), z = 0;
  for (float v : x) z += std::exp(double(v) - m);
  for (int i = 0; i < 25; ++i) {
    sum += y[i];
    CHECK(y[i] == Approx(std::exp(double(x[i]) - m) / z).epsilon(1e-5));
  }
  CHECK(sum == Approx(1.0).epsilon(1e-6));
  std::vector<float> big = {1000.0f, 0.0f};  // no overflow thanks to the max shift
  softmax(big.data(), big.data(), 2);
  CHECK(big[0] == Approx(1.0f));
  float a[2] = {1, 2}, b[3] = {3, 4, 5}, c[5];
  concat(a, 2, b, 3, c);
  CHECK(std::vector<float>(c, c + 5) == std::vector<float>{1, 2, 3, 4, 5});
}

TEST_CASE("fp16 and bf16 conversions round to nearest even", "[ops]") {
  CHECK(f16_to_f32(f16_from_f32(1.0f)) == 1.0f);
  CHECK(f16_from_f32(65504.0f) == 0x7bff);
  CHECK(f16_from_f32(1e6f) == 0x7c00);
  CHECK(f16_from_f32(5.9604645e-8f) == 0x0001);  // smallest subnormal
  CHECK(f16_to_f32(0x0001) == 5.9604645e-8f);
  CHECK(f16_from_f32(1.0f + 1.0f / 2048) == 0x3c00);  // tie -> even
  CHECK(f16_from_f32(1.0f + 3.0f / 2048) == 0x3c02);
  CHECK(bf16_from_f32(1.0f + 1.0f / 256) == 0x3f80);  // tie -> even
  CHECK(bf16_to_f32(bf16_from_f32(-2.5f)) == -2.5f);
  for (float v : {0.1f, -3.7f, 1234.5f, 1e-5f}) {
    CHECK(std::fabs(f16_to_f32(f16_from_f32(v)) - v) <= std::fabs(v) * 0.0005f + 6e-8f);
    CHECK(std::fabs(bf16_to_f32(bf16_from_f32(v)) - v) <= std::fabs(v) * 0.004f);
  }
}

// scripts/test_aarch64.sh runs this suite under qemu-aarch64: there the SIMD
// tests above must have the NEON set to compare, and the product must pick it.
TEST_CASE("an aarch64 build tests and picks its NEON kernels, x86 has none", "[ops]") {
#if defined(__aarch64__)
  const Kernels* k = kernels_for(Isa::neon);
  REQUIRE(k != nullptr);
  CHECK(k->cb == 4);
  auto sets = s2f::nn::test::simd_kernels();
  REQUIRE(sets.size() == 1);
  CHECK(sets[0]->isa == Isa::neon);
  const char* env = std::getenv("S2F_ISA");
  if (!env || std::strcmp(env, "scalar")) CHECK(kernels_best().isa == Isa::neon);
#else
  CHECK(kernels_for(Isa::neon) == nullptr);
#endif
}
