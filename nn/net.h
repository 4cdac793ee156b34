// A network ready to run: the graph built from a NetConfig, its weights
// pre-packed for one kernel set, and the activation buffers (llama2.c-style
// plain structs: config, weights, run state).
//
//   Net n;  net_build(file, kernels_best(), {}, n, error);
//   net_forward(n, image, shape_code, pool);  net_output(n, "u") -> 50 floats
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "nn/net_config.h"
#include "nn/ops.h"
#include "base/thread_pool.h"
#include "nn/weights.h"

namespace s2f::nn {

enum class NodeOp { conv, maxpool, fc, concat, softmax };

// Graph inputs, used as node input indices.
constexpr int kInputImage = -1;  // [input_size][input_size], 1 = line, 0 = background
constexpr int kInputShape = -2;  // [shape_dim] shape code

// A conv split along output channels, for threads: a whole-block, single-group
// part of the layer with offsets into the input, weights, bias and output.
// Small maps with large weights (conv2-5) split this way so each thread
// streams only its share of the weights; the first layer splits by rows.
struct ConvSlice {
  ConvDesc d;
  size_t in_off, w_off, b_off, out_off;  // floats
  size_t v_off;                          // Winograd: into the transformed input
};

struct Node {
  NodeOp op;
  std::string name;         // parameter prefix ("conv1", "u.fc2") or output name
  int in0 = kInputImage, in1 = kInputImage;  // producer nodes (in1: concat only)
  ConvDesc conv{};
  PoolDesc pool{};
  FcDesc fc{};
  int c = 0, h = 1, w = 1;  // output shape; spatial outputs are channel-blocked
  size_t offset = 0, size = 0;  // output buffer: arena[offset, offset + size)
  int conv_groups_file = 1;     // groups as stored (conv.groups is as packed)
  std::vector<ConvSlice> slices;  // empty: split by output rows
  bool winograd = false;          // conv through Kernels::wino_in + wino (w_f32 packed for it)
  // Parameters in kernel layout (pre-packed at build).
  std::vector<float> w_f32;     // conv: layout.h packing (conv_pack or _winograd); fc f32: [out][in (blocked order)]
  std::vector<uint16_t> w_half; // fc f16/bf16: [out][in (blocked order)]
  std::vector<float> bias;      // [out, padded to the channel block]
  // int8 weights (file dtype i8): conv packed by conv_pack_i8, fc [out][fc.in]
  // with fc.in padded to kFcI8Align; the input is quantised with i8_inv_step.
  bool int8 = false;
  std::vector<int8_t> w_i8;
  std::vector<float> scale_i8;  // input_scale x weight_scale, per output
  float i8_inv_step = 0;
  int i8_in = 0;                // fc: inputs actually read (fc.in minus padding)
};

struct NetBuildOptions {
  bool override_fc_dtype = false;  // convert every float FC weight to fc_dtype at load (int8 ones stay)
  DType fc_dtype = DType::f32;
  // Winograd F(2x2, 3x3) for the 3x3 stride-1 convs; false: the direct kernel
  // for every conv (the previous path, kept for the bench's A/B).
  bool winograd = true;
};

struct Net {
  NetConfig config;
  const Kernels* k = nullptr;
  std::vector<Node> nodes;        // in execution order
  std::vector<int> outputs;       // per branch: node holding its final output
  std::vector<float> arena;       // every node's output
  std::vector<float> scratch;     // zero-padded conv input
  std::vector<int8_t> scratch_i8; // quantised input of an int8 layer
  std::vector<float> wino_v;      // Winograd-transformed conv input
  // Optional tensor "shape.fill" (shape_dim): what a NaN shape input reads
  // as (a missing part of the input, e.g. a curve not drawn); empty: none.
  std::vector<float> shape_fill, shape_in;
  double flops = 0;               // multiply-adds x 2 of one forward pass
};

// Builds from an opened file: reads and validates the metadata, checks that
// the file holds exactly the tensors this network needs with the right shapes
// and dtypes, and packs them for `k`. False with "function: what is wrong".
bool net_build(const WeightsFile& f, const Kernels& k, const NetBuildOptions& opt, Net& out,
               std::string& error);

// One forward pass (batch 1). `image` may be null for networks without one,
// `shape` for networks without a shape code; `pool` may be null (1 thread).
// `node_ms`, when given, receives each node's wall time (profiling).
void net_forward(Net& n, const float* image, const float* shape, ThreadPool* pool,
                 std::vector<double>* node_ms = nullptr);

// Output of branch `name` (null if none); size in *count.
const float* net_output(const Net& n, const std::string& name, int* count = nullptr);

// Every branch's outputs, in the config's order, one after the other.
std::vector<float> net_outputs(const Net& n);

}  // namespace s2f::nn
