#include "nn/net_config.h"

#include <cmath>
#include <algorithm>
#include <random>
#include <sstream>

namespace s2f::nn {

namespace {

// Caps on what a (possibly hostile) file may ask for, generous for the paper's sizes.
const int kMaxChannels = 8192, kMaxKernel = 15, kMaxStride = 8, kMaxWidth = 65536;
const int kMaxInput = 4096, kMaxShapeDim = 4096;
const size_t kMaxActivation = size_t(16) << 20;  // floats in one tensor

std::vector<ConvLayerConfig> alexnet_convs(bool full) {
  // Kernels 11/5/3/3/3, stride 4 then 1, pool after conv 1, 2, 5. Padding
  // 0/2/1/1/1 takes 256 -> 62 -> 30 -> 30 -> 14 -> 14 -> 6: AlexNet's 6x6 fc6 input.
  const int w_full[5] = {96, 256, 384, 384, 256}, w_small[5] = {24, 48, 64, 64, 48};
  const int g_full[5] = {1, 2, 1, 2, 2};  // AlexNet's two-GPU grouping
  const int k[5] = {11, 5, 3, 3, 3}, s[5] = {4, 1, 1, 1, 1}, p[5] = {0, 2, 1, 1, 1};
  const bool pool[5] = {true, true, false, false, true};
  std::vector<ConvLayerConfig> v;
  for (int i = 0; i < 5; ++i)
    v.push_back({full ? w_full[i] : w_small[i], k[i], s[i], p[i], full ? g_full[i] : 1, true, pool[i]});
  return v;
}

NetConfig pixel_base(const char* kind, bool full) {
  NetConfig c;
  c.kind = kind;
  c.input_size = 256;
  c.convs = alexnet_convs(full);
  c.fc = {full ? 4096 : 512};
  return c;
}

bool fail(std::string& error, const std::string& what) {
  error = "net_config_validate: " + what;
  return false;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

std::vector<int64_t> to64(const std::vector<int>& v) { return std::vector<int64_t>(v.begin(), v.end()); }

}  // namespace

NetConfig net_config_pixel_shape_cnn(bool full) {
  NetConfig c = pixel_base("pixel_shape_cnn", full);
  c.shape_dim = 66;
  const int h = full ? 1024 : 256, s = full ? 512 : 256;
  c.branches = {{"u", {h, h, h}, s, 50, false}, {"v", {h}, s, 16, false}};
  // The paper's single shape FC in full; ours takes the code through three
  // (it carries most of the identity, and one layer underfits it).
  if (!full)
    for (auto& b : c.branches) b.shape_depth = 3;
  return c;
}

NetConfig net_config_pixel_cnn(bool full) {
  NetConfig c = net_config_pixel_shape_cnn(full);
  c.kind = "pixel_cnn";
  c.shape_dim = 0;
  for (auto& b : c.branches) b.shape_fc = 0;
  return c;
}

NetConfig net_config_pixel_cnn_single(bool full) {
  // One stack of three FCs feeds both output layers (paper, ablation study).
  NetConfig c = pixel_base("pixel_cnn_single", full);
  const int h = full ? 1024 : 256;
  c.fc.insert(c.fc.end(), {h, h, h});
  c.branches = {{"u", {}, 0, 50, false}, {"v", {}, 0, 16, false}};
  return c;
}

NetConfig net_config_shape_nn(bool full) {
  NetConfig c;
  c.kind = "shape_nn";
  c.input_size = 0;
  c.shape_dim = 66;
  const int h = full ? 1024 : 256;
  c.fc = {full ? 512 : 128, h};
  c.branches = {{"u", {h, h}, 0, 50, false}, {"v", {}, 0, 16, false}};
  return c;
}

NetConfig net_config_classifier(bool full) {
  NetConfig c = net_config_pixel_cnn(full);
  c.kind = "classifier";
  c.branches[0].name = "id", c.branches[0].out = 600, c.branches[0].softmax = true;
  c.branches[1].name = "expr", c.branches[1].out = 25, c.branches[1].softmax = true;
  return c;
}

NetConfig net_config_gesture_cnn() {
  // Paper 6.2; strides ours: conv 11x11 stride 4, pools 3x3 stride 2, so
  // 256 -> 62 -> 30 -> 30 -> 14 -> 14 -> 6 and FC-256 reads 16 x 6 x 6.
  NetConfig c;
  c.kind = "gesture_cnn";
  c.input_size = 256;
  c.convs = {{32, 11, 4, 0, 1, true, true}, {64, 5, 1, 2, 1, true, true}, {16, 3, 1, 1, 1, true, true}};
  c.fc = {256};
  c.branches = {{"class", {}, 0, 10, true}};
  return c;
}

bool net_config_preset(const std::string& kind, bool full, NetConfig& out) {
  if (kind == "pixel_shape_cnn") out = net_config_pixel_shape_cnn(full);
  else if (kind == "pixel_cnn") out = net_config_pixel_cnn(full);
  else if (kind == "pixel_cnn_single") out = net_config_pixel_cnn_single(full);
  else if (kind == "shape_nn") out = net_config_shape_nn(full);
  else if (kind == "classifier") out = net_config_classifier(full);
  else if (kind == "gesture_cnn") out = net_config_gesture_cnn();
  else return false;
  return true;
}

bool net_config_validate(const NetConfig& c, std::string& error) {
  const bool has_image = !c.convs.empty();
  if ((c.input_size == 0) != c.convs.empty())
    return fail(error, "input_size " + std::to_string(c.input_size) + " with " +
                           std::to_string(c.convs.size()) + " conv layers (an image needs convs)");
  if (c.input_size < 0 || c.input_size > kMaxInput) return fail(error, "bad input_size");
  if (c.shape_dim < 0 || c.shape_dim > kMaxShapeDim) return fail(error, "bad shape_dim");
  if (!has_image && c.shape_dim == 0) return fail(error, "network has no input");
  if (c.pool_size < 1 || c.pool_size > kMaxKernel || c.pool_stride < 1 || c.pool_stride > kMaxStride)
    return fail(error, "bad pool size/stride");
  int ch = 1, size = c.input_size;
  for (size_t i = 0; i < c.convs.size(); ++i) {
    const ConvLayerConfig& l = c.convs[i];
    const std::string n = "conv" + std::to_string(i + 1);
    if (l.channels < 1 || l.channels > kMaxChannels) return fail(error, n + ": bad channel count");
    if (l.kernel < 1 || l.kernel > kMaxKernel) return fail(error, n + ": bad kernel");
    if (l.stride < 1 || l.stride > kMaxStride) return fail(error, n + ": bad stride");
    if (l.pad < 0 || l.pad >= l.kernel) return fail(error, n + ": bad padding");
    if (l.groups < 1 || ch % l.groups || l.channels % l.groups)
      return fail(error, n + ": groups " + std::to_string(l.groups) + " do not divide the channels");
    if (size + 2 * l.pad < l.kernel) return fail(error, n + ": input smaller than the kernel");
    size = (size + 2 * l.pad - l.kernel) / l.stride + 1;
    ch = l.channels;
    if (size_t(ch) * size * size > kMaxActivation) return fail(error, n + ": output too large");
    if (l.pool) {
      if (size < c.pool_size) return fail(error, n + ": output smaller than the pool window");
      size = (size - c.pool_size) / c.pool_stride + 1;
    }
  }
  size_t width = has_image ? size_t(ch) * size * size : size_t(c.shape_dim);
  if (width > kMaxActivation) return fail(error, "flattened features too large");
  for (int w : c.fc)
    if (w < 1 || w > kMaxWidth) return fail(error, "bad shared FC width " + std::to_string(w));
  if (c.branches.empty() || c.branches.size() > 8) return fail(error, "needs 1 to 8 branches");
  for (size_t i = 0; i < c.branches.size(); ++i) {
    const BranchConfig& b = c.branches[i];
    if (b.name.empty() || b.name.size() > 32 || b.name.find_first_of(",. ") != std::string::npos)
      return fail(error, "bad branch name '" + b.name + "'");
    for (size_t j = 0; j < i; ++j)
      if (c.branches[j].name == b.name) return fail(error, "duplicate branch '" + b.name + "'");
    for (int w : b.fc)
      if (w < 1 || w > kMaxWidth) return fail(error, "branch " + b.name + ": bad FC width");
    if (b.out < 1 || b.out > kMaxWidth) return fail(error, "branch " + b.name + ": bad output width");
    if (b.shape_fc < 0 || b.shape_fc > kMaxWidth) return fail(error, "branch " + b.name + ": bad shape FC");
    if (b.shape_depth < 1 || b.shape_depth > 8) return fail(error, "branch " + b.name + ": bad shape FC depth");
    if (b.shape_fc && (!has_image || c.shape_dim == 0))
      return fail(error, "branch " + b.name + ": shape FC without an image and a shape code");
  }

  // The network has to be the one its kind names.
  auto names = [&] {
    std::vector<std::string> v;
    for (auto& b : c.branches) v.push_back(b.name);
    return join(v);
  }();
  auto all = [&](auto pred) {
    for (auto& b : c.branches)
      if (!pred(b)) return false;
    return true;
  };
  const std::string k = c.kind;
  const std::string bad = "kind " + k + ": ";
  if (k == "pixel_shape_cnn" || k == "pixel_cnn" || k == "pixel_cnn_single") {
    if (!has_image) return fail(error, bad + "needs conv layers");
    if (names != "u,v") return fail(error, bad + "needs branches u,v (has " + names + ")");
    if (!all([](const BranchConfig& b) { return !b.softmax; })) return fail(error, bad + "regression outputs only");
    if (k == "pixel_shape_cnn" && !all([](const BranchConfig& b) { return b.shape_fc > 0; }))
      return fail(error, bad + "each branch needs a shape FC");
    if (k != "pixel_shape_cnn" && (c.shape_dim || !all([](const BranchConfig& b) { return b.shape_fc == 0; })))
      return fail(error, bad + "takes no shape code");
    if (k == "pixel_cnn_single" && (c.fc.empty() || !all([](const BranchConfig& b) { return b.fc.empty(); })))
      return fail(error, bad + "both outputs must read the last shared FC");
  } else if (k == "shape_nn") {
    if (has_image) return fail(error, bad + "takes no image");
    if (names != "u,v") return fail(error, bad + "needs branches u,v (has " + names + ")");
  } else if (k == "classifier") {
    if (!has_image) return fail(error, bad + "needs conv layers");
    if (names != "id,expr") return fail(error, bad + "needs branches id,expr (has " + names + ")");
    if (!all([](const BranchConfig& b) { return b.softmax; })) return fail(error, bad + "softmax outputs only");
  } else if (k == "gesture_cnn") {
    if (!has_image || c.shape_dim) return fail(error, bad + "takes an image only");
    if (names != "class" || !c.branches[0].softmax) return fail(error, bad + "needs one softmax branch 'class'");
  } else {
    return fail(error, "unknown network kind '" + k + "'");
  }
  return true;
}

void net_config_to_metadata(const NetConfig& c, WeightsBuilder& b) {
  weights_builder_set_str(b, "net.kind", c.kind);
  weights_builder_set_i64(b, "net.input_size", c.input_size);
  weights_builder_set_i64(b, "net.shape_dim", c.shape_dim);
  weights_builder_set_i64_array(b, "net.pool", {c.pool_size, c.pool_stride});
  std::vector<int64_t> ch, k, s, p, g, pool;
  for (auto& l : c.convs) {
    ch.push_back(l.channels), k.push_back(l.kernel), s.push_back(l.stride);
    p.push_back(l.pad), g.push_back(l.groups), pool.push_back(l.pool);
  }
  weights_builder_set_i64_array(b, "net.conv.channels", ch);
  weights_builder_set_i64_array(b, "net.conv.kernel", k);
  weights_builder_set_i64_array(b, "net.conv.stride", s);
  weights_builder_set_i64_array(b, "net.conv.pad", p);
  weights_builder_set_i64_array(b, "net.conv.groups", g);
  weights_builder_set_i64_array(b, "net.conv.pool", pool);
  weights_builder_set_i64_array(b, "net.fc", to64(c.fc));
  std::vector<std::string> names;
  for (auto& br : c.branches) {
    names.push_back(br.name);
    const std::string pre = "net.branch." + br.name + ".";
    weights_builder_set_i64_array(b, pre + "fc", to64(br.fc));
    weights_builder_set_i64(b, pre + "shape_fc", br.shape_fc);
    if (br.shape_depth != 1) weights_builder_set_i64(b, pre + "shape_depth", br.shape_depth);
    weights_builder_set_i64(b, pre + "out", br.out);
    weights_builder_set_i64(b, pre + "softmax", br.softmax);
  }
  weights_builder_set_str(b, "net.branches", join(names));
  weights_builder_set_str(b, "train.command", c.train_command);
  weights_builder_set_i64(b, "train.seed", c.seed);
  weights_builder_set_str(b, "data.version", c.data_version);
}

bool net_config_from_metadata(const WeightsFile& f, NetConfig& c, std::string& error) {
  c = NetConfig{};
  auto i32 = [&](const std::string& key, int& out) {
    int64_t v;
    if (!weights_get_i64(f, key, v, error)) return false;
    if (v < -1 || v > (int64_t(1) << 30)) {
      error = "weights metadata: key '" + key + "' out of range";
      return false;
    }
    out = int(v);
    return true;
  };
  auto arr = [&](const std::string& key, std::vector<int>& out) {
    std::vector<int64_t> v;
    if (!weights_get_i64_array(f, key, v, error)) return false;
    out.clear();
    for (int64_t x : v) {
      if (x < 0 || x > (int64_t(1) << 30)) {
        error = "weights metadata: key '" + key + "' has an out-of-range entry";
        return false;
      }
      out.push_back(int(x));
    }
    return true;
  };
  std::vector<int> pool, ch, k, s, p, g, pl;
  std::string branches;
  if (!weights_get_str(f, "net.kind", c.kind, error) || !i32("net.input_size", c.input_size) ||
      !i32("net.shape_dim", c.shape_dim) || !arr("net.pool", pool) ||
      !arr("net.conv.channels", ch) || !arr("net.conv.kernel", k) || !arr("net.conv.stride", s) ||
      !arr("net.conv.pad", p) || !arr("net.conv.groups", g) || !arr("net.conv.pool", pl) ||
      !arr("net.fc", c.fc) || !weights_get_str(f, "net.branches", branches, error) ||
      !weights_get_str(f, "train.command", c.train_command, error) ||
      !weights_get_i64(f, "train.seed", c.seed, error) ||
      !weights_get_str(f, "data.version", c.data_version, error))
    return false;
  if (pool.size() != 2) {
    error = "weights metadata: net.pool must be {size, stride}";
    return false;
  }
  c.pool_size = pool[0], c.pool_stride = pool[1];
  const size_t n = ch.size();
  if (k.size() != n || s.size() != n || p.size() != n || g.size() != n || pl.size() != n) {
    error = "weights metadata: net.conv.* arrays differ in length";
    return false;
  }
  for (size_t i = 0; i < n; ++i) c.convs.push_back({ch[i], k[i], s[i], p[i], g[i], true, pl[i] != 0});
  std::stringstream ss(branches);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (c.branches.size() >= 8) {
      error = "weights metadata: too many branches";
      return false;
    }
    BranchConfig b;
    b.name = name;
    const std::string pre = "net.branch." + name + ".";
    int softmax;
    if (!arr(pre + "fc", b.fc) || !i32(pre + "shape_fc", b.shape_fc) || !i32(pre + "out", b.out) ||
        !i32(pre + "softmax", softmax))
      return false;
    if (weights_find_kv(f, pre + "shape_depth") && !i32(pre + "shape_depth", b.shape_depth)) return false;  // absent: 1
    b.softmax = softmax != 0;
    c.branches.push_back(b);
  }
  return net_config_validate(c, error);
}

std::string shape_fc_name(const std::string& branch, int d) {
  return branch + ".shape" + (d ? std::to_string(d + 1) : std::string());
}

std::vector<ParamSpec> net_config_params(const NetConfig& c) {
  std::vector<ParamSpec> v;
  int ch = 1, size = c.input_size;
  for (size_t i = 0; i < c.convs.size(); ++i) {
    const ConvLayerConfig& l = c.convs[i];
    const std::string n = "conv" + std::to_string(i + 1);
    v.push_back({n + ".weight", {l.channels, ch / l.groups, l.kernel, l.kernel}, false});
    v.push_back({n + ".bias", {l.channels}, false});
    size = (size + 2 * l.pad - l.kernel) / l.stride + 1;
    if (l.pool) size = (size - c.pool_size) / c.pool_stride + 1;
    ch = l.channels;
  }
  int64_t width = c.convs.empty() ? c.shape_dim : int64_t(ch) * size * size;
  auto fc = [&](const std::string& n, int64_t in, int64_t out) {
    v.push_back({n + ".weight", {out, in}, true});
    v.push_back({n + ".bias", {out}, false});
  };
  for (size_t i = 0; i < c.fc.size(); ++i) {
    fc("fc" + std::to_string(i + 1), width, c.fc[i]);
    width = c.fc[i];
  }
  for (const BranchConfig& b : c.branches) {
    int64_t w = width;
    for (size_t i = 0; i < b.fc.size(); ++i) {
      fc(b.name + ".fc" + std::to_string(i + 1), w, b.fc[i]);
      w = b.fc[i];
    }
    if (b.shape_fc)
      for (int d = 0; d < b.shape_depth; ++d) fc(shape_fc_name(b.name, d), d ? b.shape_fc : c.shape_dim, b.shape_fc);
    fc(b.name + ".out", w + b.shape_fc, b.out);
  }
  return v;
}

void net_config_random_weights(const NetConfig& c, uint64_t seed, DType fc_type,
                               WeightsBuilder& b) {
  net_config_to_metadata(c, b);
  std::mt19937_64 rng(seed);
  for (const ParamSpec& p : net_config_params(c)) {
    int64_t n = 1;
    for (int64_t d : p.dims) n *= d;
    const bool bias = p.dims.size() == 1;
    const int64_t fan_in = bias ? 1 : n / p.dims[0];
    // He-uniform keeps activations O(1) through the ReLU stack; small biases.
    const float lim = bias ? 0.1f : float(std::sqrt(6.0 / double(fan_in)));
    std::vector<float> vals(static_cast<size_t>(n));
    // Own uniform mapping (53 random bits): the same values with every stdlib.
    for (float& x : vals) x = lim * float(2.0 * double(rng() >> 11) * 0x1.0p-53 - 1.0);
    weights_builder_add_f32(b, p.name, p.fc_weight ? fc_type : DType::f32, p.dims, vals.data());
  }
}

}  // namespace s2f::nn
