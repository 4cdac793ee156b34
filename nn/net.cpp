#include "nn/net.h"

#include <algorithm>
#include <cmath>
#include <cassert>
#include <chrono>
#include <cstring>
#include <set>

#include "nn/layout.h"
#include "nn/layout_int8.h"

namespace s2f::nn {

namespace {

Node make_node(NodeOp op, const std::string& name, int in0, int in1 = kInputImage) {
  Node nd;
  nd.op = op, nd.name = name, nd.in0 = in0, nd.in1 = in1;
  return nd;
}

// Output-channel slices of a packed conv: up to kSlices parts of whole block
// pairs (the kernels' NOB = 2 tile), never across a group.
std::vector<ConvSlice> conv_slices(const ConvDesc& d, int cb, bool wino) {
  const int kSlices = 8;
  const int icg = d.ic / d.groups, ocg = d.oc / d.groups;
  const int nicb = (icg + d.in_cb - 1) / d.in_cb;
  const int nob = (d.oc + cb - 1) / cb;
  const int nob_g = d.groups == 1 ? nob : ocg / cb;
  const size_t w_ob = size_t(nicb) * (wino ? wino_positions(d) : d.kh * d.kw) * d.in_cb * cb;
  const size_t v_block = wino_v_block(d, d.in_cb);  // floats per transformed in block
  const size_t in_block = size_t(d.ih + 2 * d.pad) * (d.iw + 2 * d.pad) * d.in_cb;
  const size_t out_ob = size_t(d.oh) * d.ow * cb;
  const int pairs_g = (nob_g + 1) / 2;
  const int per_g = std::max(1, std::min(pairs_g, kSlices / d.groups));
  std::vector<ConvSlice> v;
  for (int g = 0; g < d.groups; ++g)
    for (int s = 0; s < per_g; ++s) {
      const int ob0 = g * nob_g + 2 * (pairs_g * s / per_g);
      const int ob1 = std::min(g * nob_g + 2 * (pairs_g * (s + 1) / per_g), (g + 1) * nob_g);
      if (ob0 >= ob1) continue;
      ConvSlice sl;
      sl.d = d;
      sl.d.groups = 1;
      sl.d.ic = icg;
      sl.d.oc = std::min(d.oc, ob1 * cb) - ob0 * cb;
      if (d.groups > 1) sl.d.oc = (ob1 - ob0) * cb;
      sl.in_off = size_t(g) * (icg / d.in_cb) * in_block;
      sl.v_off = size_t(g) * (icg / d.in_cb) * v_block;
      sl.w_off = size_t(ob0) * w_ob;
      sl.b_off = size_t(ob0) * cb;
      sl.out_off = size_t(ob0) * out_ob;
      v.push_back(sl);
    }
  return v;
}

struct Builder {
  const WeightsFile& f;
  const Kernels& k;
  const NetBuildOptions& opt;
  Net& n;
  std::string& error;

  bool fail(const std::string& what) {
    error = "net_build: " + (f.path.empty() ? std::string() : f.path + ": ") + what;
    return false;
  }

  // The tensor `name` with exactly `dims`; f32 unless `any_type`.
  const WeightsTensor* tensor(const std::string& name, const std::vector<int64_t>& dims, bool any_type) {
    const WeightsTensor* t = weights_find_tensor(f, name);
    auto show = [](const std::vector<int64_t>& d) {
      std::string s = "[";
      for (size_t i = 0; i < d.size(); ++i) s += (i ? "," : "") + std::to_string(d[i]);
      return s + "]";
    };
    if (!t) {
      fail("missing tensor '" + name + "'");
      return nullptr;
    }
    if (t->dims != dims) {
      fail("tensor '" + name + "' has shape " + show(t->dims) + ", the network needs " + show(dims));
      return nullptr;
    }
    if (!any_type && t->dtype != DType::f32) {
      fail("tensor '" + name + "' is " + dtype_name(t->dtype) + ", must be f32");
      return nullptr;
    }
    return t;
  }

  std::vector<float> f32(const WeightsTensor& t) {
    std::vector<float> v(static_cast<size_t>(t.numel()));
    if (t.dtype == DType::f32) std::memcpy(v.data(), t.data, v.size() * 4);
    else
      for (size_t i = 0; i < v.size(); ++i) v[i] = weights_tensor_get(t, int64_t(i));
    return v;
  }

  int add(Node&& nd) {
    n.nodes.push_back(std::move(nd));
    return int(n.nodes.size()) - 1;
  }

  // The scales of int8 weight `<p>.weight` (weights_parse checked them).
  bool int8_scales(const std::string& p, int out, std::vector<float>& weight_scale, float& input_scale) {
    const WeightsTensor* ws = tensor(p + ".weight_scale", {out}, false);
    const WeightsTensor* is = tensor(p + ".input_scale", {1}, false);
    if (!ws || !is) return false;
    weight_scale = f32(*ws);
    input_scale = f32(*is)[0];
    return true;
  }

  // Conv (+ fused ReLU) reading node `in` (c, h x h), then an optional pool.
  bool conv(int idx, const ConvLayerConfig& l, int& in, int& c, int& h) {
    const std::string name = "conv" + std::to_string(idx + 1);
    const WeightsTensor* w = tensor(name + ".weight", {l.channels, c / l.groups, l.kernel, l.kernel}, true);
    const WeightsTensor* b = tensor(name + ".bias", {l.channels}, false);
    if (!w || !b) return false;
    if (w->dtype != DType::f32 && w->dtype != DType::i8)
      return fail("tensor '" + w->name + "' is " + dtype_name(w->dtype) + ", must be f32 or i8");
    if (w->dtype == DType::i8 && in == kInputImage)
      return fail("tensor '" + w->name + "' is i8: the first conv (one input channel) must stay f32");
    Node nd = make_node(NodeOp::conv, name, in);
    ConvDesc& d = nd.conv;
    d.ic = c, d.ih = h, d.iw = h, d.oc = l.channels;
    d.kh = d.kw = l.kernel, d.stride = l.stride, d.pad = l.pad;
    d.oh = d.ow = (h + 2 * l.pad - l.kernel) / l.stride + 1;
    d.in_cb = in == kInputImage ? 1 : k.cb;
    d.relu = l.relu;
    nd.conv_groups_file = l.groups;
    std::vector<float> bv = f32(*b);
    if (w->dtype == DType::i8) {
      float in_scale;
      std::vector<float> ws;
      if (!int8_scales(name, l.channels, ws, in_scale)) return false;
      conv_pack_i8(static_cast<const int8_t*>(w->data), ws.data(), in_scale, bv.data(), l.groups, k.cb, d, nd.w_i8,
                   nd.scale_i8, nd.bias);
      nd.int8 = true;
      nd.i8_inv_step = 1.0f / in_scale;
    } else {
      std::vector<float> wv = f32(*w);
      nd.winograd = opt.winograd && in != kInputImage && wino_fits(d, k.cb);
      if (nd.winograd) conv_pack_winograd(wv.data(), bv.data(), l.groups, k.cb, d, nd.w_f32, nd.bias);
      else conv_pack(wv.data(), bv.data(), l.groups, k.cb, d, nd.w_f32, nd.bias);
    }
    nd.c = d.oc, nd.h = d.oh, nd.w = d.ow;
    if (in != kInputImage) nd.slices = conv_slices(d, k.cb, nd.winograd);
    n.flops += 2.0 * d.oc * d.oh * d.ow * (c / l.groups) * l.kernel * l.kernel;
    in = add(std::move(nd));
    c = l.channels, h = d.oh;
    if (l.pool) {
      Node p = make_node(NodeOp::maxpool, name + ".pool", in);
      p.pool = {c, h, h, 0, 0, n.config.pool_size, n.config.pool_stride};
      p.pool.oh = p.pool.ow = (h - p.pool.k) / p.pool.stride + 1;
      p.c = c, p.h = p.w = p.pool.oh;
      h = p.pool.oh;
      in = add(std::move(p));
    }
    return true;
  }

  // FC from node `in` of `width` inputs. `spatial` (c, hw): input is a blocked
  // conv output, so the columns are permuted to read it in place.
  bool fc(const std::string& name, int& in, int64_t width, int out, bool relu, int sc, int sh) {
    const WeightsTensor* w = tensor(name + ".weight", {out, width}, true);
    const WeightsTensor* b = tensor(name + ".bias", {out}, false);
    if (!w || !b) return false;
    Node nd = make_node(NodeOp::fc, name, in);
    const DType t = opt.override_fc_dtype && w->dtype != DType::i8 ? opt.fc_dtype : w->dtype;
    std::vector<long> cols;
    if (sc > 0) cols = fc_blocked_columns(sc, sh, sh, k.cb);
    const int in_k = sc > 0 ? int(cols.size()) : int(width);
    if (t == DType::i8) return fc_i8(nd, *w, *b, cols, in, width, in_k, out, relu);
    nd.fc = {in_k, out, t, relu};
    // Packed row-major [out][in_k]; a padding column (-1) gets weight 0.
    const bool same = t == w->dtype;
    if (t == DType::f32) nd.w_f32.assign(size_t(out) * in_k, 0.0f);
    else nd.w_half.assign(size_t(out) * in_k, 0);
    for (int o = 0; o < out; ++o)
      for (int i = 0; i < in_k; ++i) {
        const long src = sc > 0 ? cols[i] : i;
        if (src < 0) continue;
        const size_t at = size_t(o) * width + size_t(src), to = size_t(o) * in_k + i;
        if (t == DType::f32) {
          nd.w_f32[to] = weights_tensor_get(*w, int64_t(at));
        } else if (same) {
          std::memcpy(&nd.w_half[to], static_cast<const uint16_t*>(w->data) + at, 2);
        } else {
          float v = weights_tensor_get(*w, int64_t(at));
          nd.w_half[to] = t == DType::f16 ? f16_from_f32(v) : bf16_from_f32(v);
        }
      }
    nd.bias = f32(*b);
    nd.c = out;
    n.flops += 2.0 * double(out) * double(width);
    in = add(std::move(nd));
    return true;
  }

  // An int8 FC: rows padded to kFcI8Align columns (zero weights), columns
  // permuted as the float path does.
  bool fc_i8(Node& nd, const WeightsTensor& w, const WeightsTensor& b, const std::vector<long>& cols, int& in,
             int64_t width, int in_k, int out, bool relu) {
    float in_scale;
    std::vector<float> ws;
    if (!int8_scales(nd.name, out, ws, in_scale)) return false;
    const int in_pad = (in_k + kFcI8Align - 1) / kFcI8Align * kFcI8Align;
    nd.fc = {in_pad, out, DType::i8, relu};
    nd.int8 = true;
    nd.i8_in = in_k;
    nd.i8_inv_step = 1.0f / in_scale;
    nd.w_i8.assign(size_t(out) * in_pad, 0);
    const int8_t* src = static_cast<const int8_t*>(w.data);
    for (int o = 0; o < out; ++o)
      for (int i = 0; i < in_k; ++i) {
        const long c = cols.empty() ? i : cols[size_t(i)];
        if (c >= 0) nd.w_i8[size_t(o) * in_pad + i] = src[size_t(o) * width + size_t(c)];
      }
    nd.scale_i8.resize(size_t(out));
    for (int o = 0; o < out; ++o) nd.scale_i8[size_t(o)] = in_scale * ws[size_t(o)];
    nd.bias = f32(b);
    nd.c = out;
    n.flops += 2.0 * double(out) * double(width);
    in = add(std::move(nd));
    return true;
  }

  bool build() {
    const NetConfig& c = n.config;
    int in = c.convs.empty() ? kInputShape : kInputImage;
    int ch = 1, h = c.input_size;
    for (size_t i = 0; i < c.convs.size(); ++i)
      if (!conv(int(i), c.convs[i], in, ch, h)) return false;
    int64_t width = c.convs.empty() ? c.shape_dim : int64_t(ch) * h * h;
    int sc = c.convs.empty() ? 0 : ch, sh = h;  // spatial input of the next FC
    for (size_t i = 0; i < c.fc.size(); ++i) {
      if (!fc("fc" + std::to_string(i + 1), in, width, c.fc[i], true, sc, sh)) return false;
      width = c.fc[i], sc = 0;
    }
    const int trunk = in;
    const int64_t trunk_width = width;
    const int trunk_sc = sc;
    for (const BranchConfig& b : c.branches) {
      int x = trunk, bsc = trunk_sc;
      int64_t w = trunk_width;
      for (size_t i = 0; i < b.fc.size(); ++i) {
        if (!fc(b.name + ".fc" + std::to_string(i + 1), x, w, b.fc[i], true, bsc, sh)) return false;
        w = b.fc[i], bsc = 0;
      }
      if (b.shape_fc) {
        if (bsc) return fail("branch " + b.name + ": shape FC needs a hidden FC before it");
        int s = kInputShape;
        for (int d = 0; d < b.shape_depth; ++d)
          if (!fc(shape_fc_name(b.name, d), s, d ? b.shape_fc : c.shape_dim, b.shape_fc, true, 0, 0)) return false;
        Node cat = make_node(NodeOp::concat, b.name + ".concat", x, s);
        cat.c = int(w) + b.shape_fc;
        x = add(std::move(cat));
        w += b.shape_fc;
      }
      if (!fc(b.name + ".out", x, w, b.out, false, bsc, sh)) return false;
      if (b.softmax) {
        Node sm = make_node(NodeOp::softmax, b.name + ".softmax", x);
        sm.c = b.out;
        x = add(std::move(sm));
      }
      n.outputs.push_back(x);
    }
    // Every tensor in the file must be one the network uses.
    std::set<std::string> expect;
    for (const ParamSpec& p : net_config_params(c)) expect.insert(p.name);
    for (const WeightsTensor& t : f.tensors)  // an int8 weight's scales (paired by weights_parse)
      if (t.dtype == DType::i8 && expect.count(t.name)) {
        const std::string p = t.name.substr(0, t.name.size() - 7);
        expect.insert(p + ".weight_scale");
        expect.insert(p + ".input_scale");
      }
    if (const WeightsTensor* t = weights_find_tensor(f, "shape.fill")) {
      if (c.shape_dim <= 0) return fail("tensor 'shape.fill' in a " + c.kind + ", which reads no shape input");
      if (!tensor("shape.fill", {c.shape_dim}, false)) return false;
      n.shape_fill.resize(size_t(c.shape_dim));
      for (int64_t i = 0; i < c.shape_dim; ++i)
        if (!std::isfinite(n.shape_fill[size_t(i)] = weights_tensor_get(*t, i)))
          return fail("tensor 'shape.fill' has a non-finite value");
      n.shape_in.resize(size_t(c.shape_dim));
      expect.insert("shape.fill");
    }
    for (const WeightsTensor& t : f.tensors)
      if (!expect.count(t.name)) return fail("tensor '" + t.name + "' is not part of a " + c.kind);
    // Buffers: spatial outputs blocked, vectors plain; 64-byte aligned offsets.
    size_t off = 0, scratch = 0, scratch_i8 = 0, wino_v = 0;
    for (Node& nd : n.nodes) {
      nd.size = nd.op == NodeOp::conv || nd.op == NodeOp::maxpool ? blocked_size(nd.c, nd.h, nd.w, k.cb)
                                                                     : size_t(nd.c);
      nd.offset = off;
      off += (nd.size + 15) / 16 * 16;
      if (nd.op == NodeOp::conv && nd.conv.pad > 0 && !nd.int8) {
        const ConvDesc& d = nd.conv;
        scratch = std::max(scratch, blocked_size(d.ic, d.ih + 2 * d.pad, d.iw + 2 * d.pad, d.in_cb));
      }
      if (nd.int8) {
        const ConvDesc& d = nd.conv;
        scratch_i8 = std::max(scratch_i8, nd.op == NodeOp::fc ? size_t(nd.fc.in)
                                                              : blocked_size(d.ic, d.ih + 2 * d.pad, d.iw + 2 * d.pad, d.in_cb));
      }
      if (nd.winograd) wino_v = std::max(wino_v, wino_v_size(nd.conv, k.cb));
    }
    n.arena.assign(off, 0.0f);
    n.scratch.assign(scratch, 0.0f);
    n.scratch_i8.assign(scratch_i8, 0);
    n.wino_v.assign(wino_v, 0.0f);
    return true;
  }
};

}  // namespace

bool net_build(const WeightsFile& f, const Kernels& k, const NetBuildOptions& opt, Net& out,
               std::string& error) {
  Net n;
  n.k = &k;
  if (!net_config_from_metadata(f, n.config, error)) {
    error = "net_build: " + (f.path.empty() ? std::string() : f.path + ": ") + error;
    return false;
  }
  Builder b{f, k, opt, n, error};
  if (!b.build()) return false;
  out = std::move(n);
  return true;
}

// An int8 conv or FC: quantise the input (padded, for a conv), then the
// kernel, split across threads as the float path is.
static void forward_i8(Net& n, const Node& nd, const float* in, float* out, ThreadPool* pool) {
  const Kernels& k = *n.k;
  int8_t* q = n.scratch_i8.data();
  if (nd.op == NodeOp::fc) {
    const FcDesc& d = nd.fc;
    quantize_acts(in, size_t(nd.i8_in), nd.i8_inv_step, q);
    std::fill(q + nd.i8_in, q + d.in, int8_t(0));
    parallel_for(pool, (d.out + 3) / 4, [&](int b, int e) {
      k.fc_i8(d, q, nd.w_i8.data(), nd.scale_i8.data(), nd.bias.data(), out, b * 4, std::min(e * 4, d.out));
    });
    return;
  }
  const ConvDesc& d = nd.conv;
  pad_quantize_blocked(in, d.ic, d.ih, d.iw, d.in_cb, d.pad, nd.i8_inv_step, q);
  if (nd.slices.empty()) {
    parallel_for(pool, d.oh, [&](int y0, int y1) {
      k.conv_i8(d, q, nd.w_i8.data(), nd.scale_i8.data(), nd.bias.data(), out, y0, y1);
    });
    return;
  }
  parallel_for(pool, int(nd.slices.size()), [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      const ConvSlice& s = nd.slices[size_t(i)];
      k.conv_i8(s.d, q + s.in_off, nd.w_i8.data() + s.w_off, nd.scale_i8.data() + s.b_off, nd.bias.data() + s.b_off,
                out + s.out_off, 0, s.d.oh);
    }
  });
}

void net_forward(Net& n, const float* image, const float* shape, ThreadPool* pool,
                 std::vector<double>* node_ms) {
  assert((image || n.config.convs.empty()) && (shape || n.config.shape_dim == 0));
  if (node_ms) node_ms->assign(n.nodes.size(), 0.0);
  if (shape && !n.shape_fill.empty()) {  // NaN: a missing input, read as its fill value
    for (size_t i = 0; i < n.shape_fill.size(); ++i) n.shape_in[i] = std::isnan(shape[i]) ? n.shape_fill[i] : shape[i];
    shape = n.shape_in.data();
  }
  size_t index = 0;
  const Kernels& k = *n.k;
  float* arena = n.arena.data();
  auto src = [&](int idx) -> const float* {
    return idx == kInputImage ? image : idx == kInputShape ? shape : arena + n.nodes[idx].offset;
  };
  for (Node& nd : n.nodes) {
    const auto t0 = node_ms ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point();
    float* out = arena + nd.offset;
    const float* in = src(nd.in0);
    if (nd.int8) {
      forward_i8(n, nd, in, out, pool);
    } else switch (nd.op) {
      case NodeOp::conv: {
        const ConvDesc& d = nd.conv;
        if (d.pad > 0) {  // zero border so the kernels need no bounds tests
          pad_blocked(in, d.ic, d.ih, d.iw, d.in_cb, d.pad, n.scratch.data());
          in = n.scratch.data();
        }
        if (nd.winograd) {  // transform the input once, then each slice's GEMMs
          float* v = n.wino_v.data();
          parallel_for(pool, div_up(d.ic, d.in_cb), [&](int b, int e) { k.wino_in(d, in, v, b, e); });
          parallel_for(pool, int(nd.slices.size()), [&](int b, int e) {
            for (int i = b; i < e; ++i) {
              const ConvSlice& s = nd.slices[size_t(i)];
              k.wino(s.d, v + s.v_off, nd.w_f32.data() + s.w_off, nd.bias.data() + s.b_off, out + s.out_off);
            }
          });
        } else if (nd.slices.empty()) {
          parallel_for(pool, d.oh, [&](int y0, int y1) { k.conv(d, in, nd.w_f32.data(), nd.bias.data(), out, y0, y1); });
        } else {
          parallel_for(pool, int(nd.slices.size()), [&](int b, int e) {
            for (int i = b; i < e; ++i) {
              const ConvSlice& s = nd.slices[size_t(i)];
              k.conv(s.d, in + s.in_off, nd.w_f32.data() + s.w_off, nd.bias.data() + s.b_off, out + s.out_off, 0, s.d.oh);
            }
          });
        }
        break;
      }
      case NodeOp::maxpool:
        parallel_for(pool, nd.pool.oh, [&](int y0, int y1) { k.maxpool(nd.pool, in, out, y0, y1); });
        break;
      case NodeOp::fc: {
        const FcDesc& d = nd.fc;
        const void* w = d.wtype == DType::f32 ? static_cast<const void*>(nd.w_f32.data())
                                              : static_cast<const void*>(nd.w_half.data());
        // Split in whole groups of 4 rows (the SIMD kernels' row block).
        parallel_for(pool, (d.out + 3) / 4, [&](int b, int e) {
          k.fc(d, in, w, nd.bias.data(), out, b * 4, std::min(e * 4, d.out));
        });
        break;
      }
      case NodeOp::concat: {
        const Node& a = n.nodes[nd.in0];
        const Node& b = n.nodes[nd.in1];
        concat(in, a.c, src(nd.in1), b.c, out);
        break;
      }
      case NodeOp::softmax:
        softmax(in, out, nd.c);
        break;
    }
    if (node_ms)
      (*node_ms)[index] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++index;
  }
}

const float* net_output(const Net& n, const std::string& name, int* count) {
  for (size_t i = 0; i < n.config.branches.size(); ++i)
    if (n.config.branches[i].name == name) {
      const Node& nd = n.nodes[n.outputs[i]];
      if (count) *count = nd.c;
      return n.arena.data() + nd.offset;
    }
  return nullptr;
}

std::vector<float> net_outputs(const Net& n) {
  std::vector<float> all;
  for (size_t i = 0; i < n.config.branches.size(); ++i) {
    const Node& nd = n.nodes[n.outputs[i]];
    const float* o = n.arena.data() + nd.offset;
    all.insert(all.end(), o, o + nd.c);
  }
  return all;
}

}  // namespace s2f::nn
