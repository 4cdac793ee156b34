// libFuzzer target for the weights loader and network builder: whatever the
// bytes, parsing and building must refuse cleanly or succeed, never read out
// of bounds (ASan/UBSan watch). Checksums are skipped on most inputs so that
// mutations reach the table and network checks behind them.
//
// S2F_FUZZ_SEED_DIR=<dir>: write seed files (small valid networks) there first.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "nn/net.h"
#include "nn/quantize.h"
#include "nn/weights.h"

using namespace s2f::nn;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("S2F_FUZZ_SEED_DIR");
  if (!dir) return 0;
  NetConfig tiny;
  tiny.kind = "gesture_cnn";
  tiny.input_size = 12;
  tiny.convs = {{3, 3, 2, 1, 1, true, true}};
  tiny.fc = {4};
  tiny.branches = {{"class", {}, 0, 2, true}};
  NetConfig shape = net_config_shape_nn(false);
  shape.fc = {4};
  shape.branches = {{"u", {3}, 0, 2, false}, {"v", {}, 0, 2, false}};
  NetConfig deep = tiny;  // two convs and an FC: int8 conv, FC and the f32 conv1
  deep.convs = {{4, 3, 2, 1, 1, true, true}, {4, 3, 1, 1, 1, true, false}};
  int i = 0;
  for (const NetConfig* c : {&tiny, &shape, &deep})
    for (DType t : {DType::f32, DType::bf16, DType::i8}) {
      WeightsBuilder b;
      std::string error;
      net_config_random_weights(*c, 1, t == DType::i8 ? DType::f32 : t, b);
      if (t == DType::i8) {  // its int8 version (version 2, scale tensors)
        std::vector<uint8_t> image = weights_serialize(b);
        WeightsFile f;
        QuantizeSample s{std::vector<float>(size_t(c->input_size) * c->input_size, 1.0f),
                         std::vector<float>(size_t(c->shape_dim), 0.5f)};
        std::vector<QuantizeLayer> report;
        if (!weights_parse(image.data(), image.size(), {}, f, error) || !net_quantize(f, {s}, {}, nullptr, b, report, error))
          continue;
      }
      weights_write(b, std::string(dir) + "/seed" + std::to_string(i++) + ".s2fw", error);
    }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  WeightsFile f;
  std::string error;
  WeightsParseOptions opt;
  opt.verify_checksum = size > 0 && (data[size - 1] & 7) == 0;  // 1 in 8 inputs
  if (!weights_parse(data, size, opt, f, error)) {
    if (error.empty()) std::abort();  // refusals must say why
    return 0;
  }
  Net n;
  if (!net_build(f, *kernels_for(Isa::scalar), {}, n, error)) {
    if (error.empty()) std::abort();
    return 0;
  }
  if (n.flops < 2e7) {  // run small networks too: shapes derived from the file must hold
    std::vector<float> image(size_t(n.config.input_size) * n.config.input_size, 1.0f);
    std::vector<float> shape(size_t(n.config.shape_dim) + 1, 0.5f);
    net_forward(n, image.data(), shape.data(), nullptr);
    const Kernels& k = kernels_best();
    Net m;
    if (!net_build(f, k, {}, m, error)) std::abort();  // same file, other ISA: must also build
    net_forward(m, image.data(), shape.data(), nullptr);
  }
  return 0;
}
