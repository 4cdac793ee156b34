// A network ready to run: the graph built from a net_config, its weights
// pre-packed for one kernel set, and the activation buffers (llama2.c-style
// plain structs: config, weights, run state).
//
//   net n;  net_build(file, kernels_best(), {}, n, error);
//   net_forward(n, image, shape_code, pool);  net_output(n, "u") -> 50 floats
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "nn/net_config.h"
#include "nn/ops.h"
#include "nn/thread_pool.h"
#include "nn/weights.h"

namespace s2f::nn {

enum class node_op { conv, maxpool, fc, concat, softmax };

// Graph inputs, used as node input indices.
constexpr int kInputImage = -1;  // [input_size][input_size], 1 = line, 0 = background
constexpr int kInputShape = -2;  // [shape_dim] shape code

// A conv split along output channels, for threads: a whole-block, single-group
// part of the layer with offsets into the input, weights, bias and output.
// Small maps with large weights (conv2-5) split this way so each thread
// streams only its share of the weights; the first layer splits by rows.
struct conv_slice {
  conv_desc d;
  size_t in_off, w_off, b_off, out_off;  // floats
};

struct node {
  node_op op;
  std::string name;         // parameter prefix ("conv1", "u.fc2") or output name
  int in0 = kInputImage, in1 = kInputImage;  // producer nodes (in1: concat only)
  conv_desc conv{};
  pool_desc pool{};
  fc_desc fc{};
  int c = 0, h = 1, w = 1;  // output shape; spatial outputs are channel-blocked
  size_t offset = 0, size = 0;  // output buffer: arena[offset, offset + size)
  int conv_groups_file = 1;     // groups as stored (conv.groups is as packed)
  std::vector<conv_slice> slices;  // empty: split by output rows
  // Parameters in kernel layout (pre-packed at build).
  std::vector<float> w_f32;     // conv: layout.h packing; fc f32: [out][in (blocked order)]
  std::vector<uint16_t> w_half; // fc f16/bf16: [out][in (blocked order)]
  std::vector<float> bias;      // [out, padded to the channel block]
};

struct net_build_options {
  bool override_fc_dtype = false;  // convert every FC weight to fc_dtype at load
  dtype fc_dtype = dtype::f32;
};

struct net {
  net_config config;
  const kernels* k = nullptr;
  std::vector<node> nodes;        // in execution order
  std::vector<int> outputs;       // per branch: node holding its final output
  std::vector<float> arena;       // every node's output
  std::vector<float> scratch;     // zero-padded conv input
  double flops = 0;               // multiply-adds x 2 of one forward pass
};

// Builds from an opened file: reads and validates the metadata, checks that
// the file holds exactly the tensors this network needs with the right shapes
// and dtypes, and packs them for `k`. False with "function: what is wrong".
bool net_build(const weights_file& f, const kernels& k, const net_build_options& opt, net& out,
               std::string& error);

// One forward pass (batch 1). `image` may be null for networks without one,
// `shape` for networks without a shape code; `pool` may be null (1 thread).
// `node_ms`, when given, receives each node's wall time (profiling).
void net_forward(net& n, const float* image, const float* shape, thread_pool* pool,
                 std::vector<double>* node_ms = nullptr);

// Output of branch `name` (null if none); size in *count.
const float* net_output(const net& n, const std::string& name, int* count = nullptr);

}  // namespace s2f::nn
