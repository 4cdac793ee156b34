#include "nn/train/train_net.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "nn/train/gemm.h"

namespace s2f::nn::train {

// ---------------------------------------------------------------- rng

double TrainRng::normal() {
  const double u1 = 1.0 - uniform(), u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// ---------------------------------------------------------------- build

namespace {

int64_t numel(const std::vector<int64_t>& d) {
  int64_t n = 1;
  for (int64_t x : d) n *= x;
  return n;
}

struct NetBuilder {
  TrainNet& t;
  std::vector<ParamSpec> specs;
  int find(const std::string& name) {
    for (size_t i = 0; i < t.params.size(); ++i)
      if (t.params[i].name == name) return int(i);
    return -1;
  }
  int add(TrainLayer&& l) {
    t.layers.push_back(std::move(l));
    return int(t.layers.size()) - 1;
  }
  int fc(const std::string& name, int in, int width, int out, bool relu) {
    TrainLayer l;
    l.op = LayerOp::fc, l.name = name, l.in0 = in, l.in = width, l.c = out, l.relu = relu;
    l.weight = find(name + ".weight"), l.bias = find(name + ".bias");
    return add(std::move(l));
  }
};

}  // namespace

bool train_net_init(const NetConfig& config, const TrainOptions& opt, uint64_t seed,
                    TrainNet& out, std::string& error) {
  if (!net_config_validate(config, error)) return false;
  if (opt.shards < 1 || opt.shards > 64) {
    error = "train_net_init: shards must be 1..64";
    return false;
  }
  TrainNet t;
  t.config = config, t.options = opt;
  for (const ParamSpec& p : net_config_params(config)) {
    TrainParam q;
    q.name = p.name, q.dims = p.dims;
    const size_t n = size_t(numel(p.dims));
    q.value.assign(n, 0.0f), q.grad.assign(n, 0.0f), q.momentum.assign(n, 0.0f);
    q.decay = p.dims.size() > 1;
    t.params.push_back(std::move(q));
  }
  // He-normal for ReLU layers, drawn in parameter order.
  TrainRng rng(seed);
  for (TrainParam& q : t.params) {
    if (q.dims.size() == 1) continue;
    const double sd = std::sqrt(2.0 / double(numel(q.dims) / q.dims[0]));
    for (float& v : q.value) v = float(sd * rng.normal());
  }
  NetBuilder b{t, {}};
  const NetConfig& c = config;
  int in = c.convs.empty() ? kTrainShape : kTrainImage;
  int ch = 1, h = c.input_size;
  for (size_t i = 0; i < c.convs.size(); ++i) {
    const ConvLayerConfig& cl = c.convs[i];
    const std::string name = "conv" + std::to_string(i + 1);
    TrainLayer l;
    l.op = LayerOp::conv, l.name = name, l.in0 = in;
    l.ic = ch, l.ih = l.iw = h, l.k = cl.kernel, l.stride = cl.stride, l.pad = cl.pad;
    l.groups = cl.groups, l.relu = cl.relu;
    l.c = cl.channels, l.h = l.w = (h + 2 * cl.pad - cl.kernel) / cl.stride + 1;
    l.weight = b.find(name + ".weight"), l.bias = b.find(name + ".bias");
    ch = l.c, h = l.h;
    in = b.add(std::move(l));
    if (cl.pool) {
      TrainLayer p;
      p.op = LayerOp::maxpool, p.name = name + ".pool", p.in0 = in;
      p.ic = ch, p.ih = p.iw = h, p.pool_k = c.pool_size, p.pool_stride = c.pool_stride;
      p.c = ch, p.h = p.w = (h - c.pool_size) / c.pool_stride + 1;
      h = p.h;
      in = b.add(std::move(p));
    }
  }
  int width = c.convs.empty() ? c.shape_dim : ch * h * h;
  for (size_t i = 0; i < c.fc.size(); ++i) {
    in = b.fc("fc" + std::to_string(i + 1), in, width, c.fc[i], true);
    width = c.fc[i];
  }
  const int trunk = in, trunk_width = width;
  for (const BranchConfig& br : c.branches) {
    int x = trunk, w = trunk_width;
    for (size_t i = 0; i < br.fc.size(); ++i) {
      x = b.fc(br.name + ".fc" + std::to_string(i + 1), x, w, br.fc[i], true);
      w = br.fc[i];
    }
    if (br.shape_fc) {
      int s = kTrainShape;
      for (int d = 0; d < br.shape_depth; ++d) s = b.fc(shape_fc_name(br.name, d), s, d ? br.shape_fc : c.shape_dim, br.shape_fc, true);
      TrainLayer cat;
      cat.op = LayerOp::concat, cat.name = br.name + ".concat", cat.in0 = x, cat.in1 = s;
      cat.c = w + br.shape_fc;
      x = b.add(std::move(cat));
      w += br.shape_fc;
    }
    x = b.fc(br.name + ".out", x, w, br.out, false);
    t.branch_out.push_back(x);
  }
  for (const TrainLayer& l : t.layers)
    if ((l.op == LayerOp::conv || l.op == LayerOp::fc) && (l.weight < 0 || l.bias < 0)) {
      error = "train_net_init: no parameters for layer " + l.name;
      return false;
    }
  t.outputs.resize(c.branches.size());
  t.d_outputs.resize(c.branches.size());
  out = std::move(t);
  return true;
}

bool train_net_load_params(const WeightsFile& f, bool required, TrainNet& t, std::string& error) {
  for (TrainParam& p : t.params) {
    const WeightsTensor* w = weights_find_tensor(f, p.name);
    if (!w) {
      if (!required) continue;
      error = "train_net_load_params: " + f.path + ": missing tensor '" + p.name + "'";
      return false;
    }
    if (w->dims != p.dims) {
      error = "train_net_load_params: " + f.path + ": tensor '" + p.name + "' has another shape";
      return false;
    }
    if (w->dtype == DType::i8) {  // trains from float weights only
      error = "train_net_load_params: " + f.path + ": tensor '" + p.name + "' is int8 (train from the f32 file)";
      return false;
    }
    for (size_t i = 0; i < p.value.size(); ++i) p.value[i] = weights_tensor_get(*w, int64_t(i));
  }
  return true;
}

TrainParam* train_net_find(TrainNet& t, const std::string& name) {
  for (TrainParam& p : t.params)
    if (p.name == name) return &p;
  return nullptr;
}

void train_net_freeze(TrainNet& t, const std::string& prefix, bool frozen) {
  for (TrainParam& p : t.params)
    if (p.name.compare(0, prefix.size(), prefix) == 0) p.frozen = frozen;
}

// ---------------------------------------------------------------- kernels

namespace {

// col[(c*k + ky)*k + kx][oy*ow + ox] = x[c][oy*s - p + ky][ox*s - p + kx] (0 outside).
void im2col(const float* x, int ic, int ih, int iw, int k, int s, int p, int oh, int ow, float* col) {
  for (int c = 0; c < ic; ++c)
    for (int ky = 0; ky < k; ++ky)
      for (int kx = 0; kx < k; ++kx) {
        float* row = col + size_t((c * k + ky) * k + kx) * oh * ow;
        const float* plane = x + size_t(c) * ih * iw;
        for (int oy = 0; oy < oh; ++oy) {
          const int iy = oy * s - p + ky;
          float* r = row + size_t(oy) * ow;
          if (iy < 0 || iy >= ih) {
            std::fill(r, r + ow, 0.0f);
            continue;
          }
          const float* src = plane + size_t(iy) * iw;
          for (int ox = 0; ox < ow; ++ox) {
            const int ix = ox * s - p + kx;
            r[ox] = ix >= 0 && ix < iw ? src[ix] : 0.0f;
          }
        }
      }
}

// The adjoint of im2col: dx += scatter(dcol).
void col2im(const float* dcol, int ic, int ih, int iw, int k, int s, int p, int oh, int ow, float* dx) {
  for (int c = 0; c < ic; ++c)
    for (int ky = 0; ky < k; ++ky)
      for (int kx = 0; kx < k; ++kx) {
        const float* row = dcol + size_t((c * k + ky) * k + kx) * oh * ow;
        float* plane = dx + size_t(c) * ih * iw;
        for (int oy = 0; oy < oh; ++oy) {
          const int iy = oy * s - p + ky;
          if (iy < 0 || iy >= ih) continue;
          const float* r = row + size_t(oy) * ow;
          float* dst = plane + size_t(iy) * iw;
          for (int ox = 0; ox < ow; ++ox) {
            const int ix = ox * s - p + kx;
            if (ix >= 0 && ix < iw) dst[ix] += r[ox];
          }
        }
      }
}

// Input block of layer input `idx` for a shard: count rows of `width`.
const float* shard_input(const TrainNet& t, const TrainShard& sh, int idx) {
  if (idx == kTrainImage) return t.images + size_t(sh.begin) * t.config.input_size * t.config.input_size;
  if (idx == kTrainShape) return t.shapes + size_t(sh.begin) * t.config.shape_dim;
  return sh.act[idx].data();
}

int64_t input_width(const TrainNet& t, int idx) {
  if (idx == kTrainImage) return int64_t(t.config.input_size) * t.config.input_size;
  if (idx == kTrainShape) return t.config.shape_dim;
  return t.layers[idx].size();
}

// Runs layers [first, end) of the shard.
void forward_shard(TrainNet& t, TrainShard& sh, size_t first, size_t end) {
  const int n = sh.count;
  for (size_t li = first; li < end; ++li) {
    const TrainLayer& l = t.layers[li];
    float* y = sh.act[li].data();
    const float* x = shard_input(t, sh, l.in0);
    const int64_t xw = input_width(t, l.in0), yw = l.size();
    switch (l.op) {
      case LayerOp::conv: {
        const int icg = l.ic / l.groups, ocg = l.c / l.groups, K = icg * l.k * l.k, N = l.h * l.w;
        const float* W = t.params[l.weight].value.data();
        const float* B = t.params[l.bias].value.data();
        for (int j = 0; j < n; ++j) {
          for (int g = 0; g < l.groups; ++g) {
            im2col(x + j * xw + size_t(g) * icg * l.ih * l.iw, icg, l.ih, l.iw, l.k, l.stride, l.pad,
                   l.h, l.w, sh.col.data());
            sgemm(false, false, ocg, N, K, 1.0f, W + size_t(g) * ocg * K, K, sh.col.data(), N, 0.0f,
                  y + j * yw + size_t(g) * ocg * N, N);
          }
          for (int o = 0; o < l.c; ++o) {
            float* r = y + j * yw + size_t(o) * N;
            const float bo = B[o];
            if (l.relu)
              for (int i = 0; i < N; ++i) r[i] = std::max(r[i] + bo, 0.0f);
            else
              for (int i = 0; i < N; ++i) r[i] += bo;
          }
        }
        break;
      }
      case LayerOp::maxpool: {
        int32_t* arg = sh.arg[li].data();
        for (int j = 0; j < n; ++j)
          for (int c = 0; c < l.c; ++c) {
            const float* plane = x + j * xw + size_t(c) * l.ih * l.iw;
            for (int oy = 0; oy < l.h; ++oy)
              for (int ox = 0; ox < l.w; ++ox) {
                int best = (oy * l.pool_stride) * l.iw + ox * l.pool_stride;
                for (int ky = 0; ky < l.pool_k; ++ky)
                  for (int kx = 0; kx < l.pool_k; ++kx) {
                    const int at = (oy * l.pool_stride + ky) * l.iw + ox * l.pool_stride + kx;
                    if (plane[at] > plane[best]) best = at;
                  }
                const size_t o = j * yw + (size_t(c) * l.h + oy) * l.w + ox;
                y[o] = plane[best];
                arg[o] = int32_t(c * l.ih * l.iw + best);
              }
          }
        break;
      }
      case LayerOp::fc: {
        const float* W = t.params[l.weight].value.data();
        const float* B = t.params[l.bias].value.data();
        if (n > 0) sgemm(false, true, n, l.c, l.in, 1.0f, x, l.in, W, l.in, 0.0f, y, l.c);
        for (int j = 0; j < n; ++j) {
          float* r = y + size_t(j) * l.c;
          for (int o = 0; o < l.c; ++o) r[o] = l.relu ? std::max(r[o] + B[o], 0.0f) : r[o] + B[o];
        }
        break;
      }
      case LayerOp::concat: {
        const float* x1 = shard_input(t, sh, l.in1);
        const int64_t w1 = input_width(t, l.in1);
        for (int j = 0; j < n; ++j) {
          std::memcpy(y + j * yw, x + j * xw, size_t(xw) * 4);
          std::memcpy(y + j * yw + xw, x1 + j * w1, size_t(w1) * 4);
        }
        break;
      }
    }
  }
}

// Which layers have a trainable parameter at or upstream of them.
std::vector<char> live_layers(const TrainNet& t) {
  std::vector<char> live(t.layers.size(), 0);
  for (size_t i = 0; i < t.layers.size(); ++i) {
    const TrainLayer& l = t.layers[i];
    bool v = (l.weight >= 0 && !t.params[l.weight].frozen) || (l.bias >= 0 && !t.params[l.bias].frozen);
    if (l.in0 >= 0) v = v || live[l.in0];
    if (l.op == LayerOp::concat && l.in1 >= 0) v = v || live[l.in1];
    live[i] = v;
  }
  return live;
}

void backward_shard(TrainNet& t, TrainShard& sh, const std::vector<char>& live) {
  const int n = sh.count;
  for (size_t p = 0; p < t.params.size(); ++p)
    if (!t.params[p].frozen) std::fill(sh.grad[p].begin(), sh.grad[p].end(), 0.0f);
  for (auto& d : sh.dact) std::fill(d.begin(), d.end(), 0.0f);
  if (n == 0) return;
  for (size_t b = 0; b < t.branch_out.size(); ++b) {
    const int out = t.config.branches[b].out;
    std::memcpy(sh.dact[t.branch_out[b]].data(), t.d_outputs[b].data() + size_t(sh.begin) * out,
                size_t(n) * out * 4);
  }
  for (int li = int(t.layers.size()) - 1; li >= 0; --li) {
    if (!live[li]) continue;
    const TrainLayer& l = t.layers[li];
    float* dy = sh.dact[li].data();
    const float* y = sh.act[li].data();
    const int64_t yw = l.size();
    const bool dx_needed = l.in0 >= 0 && live[l.in0];
    if (l.relu)
      for (int64_t i = 0; i < n * yw; ++i)
        if (y[i] <= 0) dy[i] = 0;
    switch (l.op) {
      case LayerOp::conv: {
        const float* x = shard_input(t, sh, l.in0);
        const int64_t xw = input_width(t, l.in0);
        const int icg = l.ic / l.groups, ocg = l.c / l.groups, K = icg * l.k * l.k, N = l.h * l.w;
        const TrainParam& Wp = t.params[l.weight];
        const bool gw = !Wp.frozen, gb = !t.params[l.bias].frozen;
        float* dW = sh.grad[l.weight].data();
        float* dB = sh.grad[l.bias].data();
        float* dx = dx_needed ? sh.dact[l.in0].data() : nullptr;
        for (int j = 0; j < n; ++j) {
          const float* dyj = dy + j * yw;
          if (gb)
            for (int o = 0; o < l.c; ++o) {
              float s = 0;
              for (int i = 0; i < N; ++i) s += dyj[size_t(o) * N + i];
              dB[o] += s;
            }
          for (int g = 0; g < l.groups; ++g) {
            const float* dyg = dyj + size_t(g) * ocg * N;
            if (gw) {
              im2col(x + j * xw + size_t(g) * icg * l.ih * l.iw, icg, l.ih, l.iw, l.k, l.stride, l.pad,
                     l.h, l.w, sh.col.data());
              sgemm(false, true, ocg, K, N, 1.0f, dyg, N, sh.col.data(), N, 1.0f, dW + size_t(g) * ocg * K, K);
            }
            if (dx) {
              sgemm(true, false, K, N, ocg, 1.0f, Wp.value.data() + size_t(g) * ocg * K, K, dyg, N, 0.0f,
                    sh.dcol.data(), N);
              col2im(sh.dcol.data(), icg, l.ih, l.iw, l.k, l.stride, l.pad, l.h, l.w,
                     dx + j * xw + size_t(g) * icg * l.ih * l.iw);
            }
          }
        }
        break;
      }
      case LayerOp::maxpool: {
        if (!dx_needed) break;
        float* dx = sh.dact[l.in0].data();
        const int64_t xw = input_width(t, l.in0);
        const int32_t* arg = sh.arg[li].data();
        for (int j = 0; j < n; ++j)
          for (int64_t o = 0; o < yw; ++o) dx[j * xw + arg[j * yw + o]] += dy[j * yw + o];
        break;
      }
      case LayerOp::fc: {
        const float* x = shard_input(t, sh, l.in0);
        const TrainParam& Wp = t.params[l.weight];
        if (!Wp.frozen) sgemm(true, false, l.c, l.in, n, 1.0f, dy, l.c, x, l.in, 1.0f, sh.grad[l.weight].data(), l.in);
        if (!t.params[l.bias].frozen) {
          float* dB = sh.grad[l.bias].data();
          for (int j = 0; j < n; ++j)
            for (int o = 0; o < l.c; ++o) dB[o] += dy[size_t(j) * l.c + o];
        }
        if (dx_needed)
          sgemm(false, false, n, l.in, l.c, 1.0f, dy, l.c, Wp.value.data(), l.in, 1.0f,
                sh.dact[l.in0].data(), l.in);
        break;
      }
      case LayerOp::concat: {
        const int64_t w0 = input_width(t, l.in0), w1 = input_width(t, l.in1);
        for (int j = 0; j < n; ++j) {
          if (dx_needed) {
            float* d0 = sh.dact[l.in0].data() + j * w0;
            for (int64_t i = 0; i < w0; ++i) d0[i] += dy[j * yw + i];
          }
          if (l.in1 >= 0 && live[l.in1]) {
            float* d1 = sh.dact[l.in1].data() + j * w1;
            for (int64_t i = 0; i < w1; ++i) d1[i] += dy[j * yw + w0 + i];
          }
        }
        break;
      }
    }
  }
}

// The output FCs of every shard into t.outputs.
void copy_outputs(TrainNet& t) {
  for (size_t b = 0; b < t.branch_out.size(); ++b) {
    const int out = t.config.branches[b].out;
    for (const TrainShard& sh : t.shards)
      std::memcpy(t.outputs[b].data() + size_t(sh.begin) * out, sh.act[t.branch_out[b]].data(),
                  size_t(sh.count) * out * 4);
  }
}

void run_shards(TrainNet& t, ThreadPool* pool, const std::function<void(TrainShard&)>& fn) {
  const int s = int(t.shards.size());
  if (pool) pool->run(s, [&](int i) { fn(t.shards[i]); });
  else
    for (int i = 0; i < s; ++i) fn(t.shards[i]);
}

void prepare(TrainNet& t, int batch) {
  if (t.batch == batch && !t.shards.empty()) return;
  t.batch = batch;
  const int S = t.options.shards;
  t.shards.assign(S, TrainShard{});
  size_t col = 1;
  for (const TrainLayer& l : t.layers)
    if (l.op == LayerOp::conv)
      col = std::max(col, size_t(l.ic / l.groups) * l.k * l.k * l.h * l.w);
  for (int s = 0; s < S; ++s) {
    TrainShard& sh = t.shards[s];
    sh.begin = int(int64_t(batch) * s / S);
    sh.count = int(int64_t(batch) * (s + 1) / S) - sh.begin;
    for (size_t li = 0; li < t.layers.size(); ++li) {
      const size_t n = size_t(sh.count) * t.layers[li].size();
      sh.act.emplace_back(n, 0.0f);
      sh.dact.emplace_back(n, 0.0f);
      sh.arg.emplace_back(t.layers[li].op == LayerOp::maxpool ? n : 0, 0);
    }
    for (const TrainParam& p : t.params) sh.grad.emplace_back(p.value.size(), 0.0f);
    sh.col.assign(col, 0.0f);
    sh.dcol.assign(col, 0.0f);
  }
  for (size_t b = 0; b < t.branch_out.size(); ++b) {
    t.outputs[b].assign(size_t(batch) * t.config.branches[b].out, 0.0f);
    t.d_outputs[b].assign(size_t(batch) * t.config.branches[b].out, 0.0f);
  }
}

}  // namespace

void train_forward(TrainNet& t, int batch, const float* images, const float* shapes, ThreadPool* pool) {
  prepare(t, batch);
  t.images = images, t.shapes = shapes;
  run_shards(t, pool, [&](TrainShard& sh) { forward_shard(t, sh, 0, t.layers.size()); });
  copy_outputs(t);
}

int train_net_feature_layer(const TrainNet& t) {
  int f = -1;
  for (size_t i = 0; i < t.layers.size(); ++i)
    if (t.layers[i].op == LayerOp::conv || t.layers[i].op == LayerOp::maxpool) f = int(i);
  return f;
}

void train_features(TrainNet& t, int batch, const float* images, float* features, ThreadPool* pool) {
  const int f = train_net_feature_layer(t);
  if (f < 0) return;
  prepare(t, batch);
  t.images = images, t.shapes = nullptr;
  const int64_t w = t.layers[size_t(f)].size();
  run_shards(t, pool, [&](TrainShard& sh) {
    forward_shard(t, sh, 0, size_t(f) + 1);
    std::memcpy(features + size_t(sh.begin) * w, sh.act[size_t(f)].data(), size_t(sh.count) * w * 4);
  });
}

void train_forward_features(TrainNet& t, int batch, const float* features, const float* shapes, ThreadPool* pool) {
  const int f = train_net_feature_layer(t);
  prepare(t, batch);
  t.images = nullptr, t.shapes = shapes;
  const int64_t w = f < 0 ? 0 : t.layers[size_t(f)].size();
  run_shards(t, pool, [&](TrainShard& sh) {
    if (f >= 0) std::memcpy(sh.act[size_t(f)].data(), features + size_t(sh.begin) * w, size_t(sh.count) * w * 4);
    forward_shard(t, sh, size_t(f + 1), t.layers.size());
  });
  copy_outputs(t);
}

void train_backward(TrainNet& t, ThreadPool* pool) {
  const std::vector<char> live = live_layers(t);
  run_shards(t, pool, [&](TrainShard& sh) { backward_shard(t, sh, live); });
  // Shard sums in shard order: the same bits for any thread count.
  auto reduce = [&](int p0, int p1) {
    for (int p = p0; p < p1; ++p) {
      TrainParam& q = t.params[p];
      if (q.frozen) {
        std::fill(q.grad.begin(), q.grad.end(), 0.0f);
        continue;
      }
      std::copy(t.shards[0].grad[p].begin(), t.shards[0].grad[p].end(), q.grad.begin());
      for (size_t s = 1; s < t.shards.size(); ++s) {
        const float* g = t.shards[s].grad[p].data();
        for (size_t i = 0; i < q.grad.size(); ++i) q.grad[i] += g[i];
      }
    }
  };
  parallel_for(pool, int(t.params.size()), reduce);
}

void train_net_output(const TrainNet& t, int branch, int sample, float* out) {
  const BranchConfig& b = t.config.branches[branch];
  const float* z = t.outputs[branch].data() + size_t(sample) * b.out;
  if (!b.softmax) {
    std::copy(z, z + b.out, out);
    return;
  }
  float m = z[0];
  for (int i = 1; i < b.out; ++i) m = std::max(m, z[i]);
  double s = 0;
  for (int i = 0; i < b.out; ++i) s += std::exp(double(z[i] - m));
  for (int i = 0; i < b.out; ++i) out[i] = float(std::exp(double(z[i] - m)) / s);
}

void train_net_to_builder(const TrainNet& t, WeightsBuilder& b) {
  net_config_to_metadata(t.config, b);
  for (const TrainParam& p : t.params) weights_builder_add_f32(b, p.name, DType::f32, p.dims, p.value.data());
}

bool train_net_save_weights(const TrainNet& t, const std::string& path, std::string& error) {
  WeightsBuilder b;
  train_net_to_builder(t, b);
  return weights_write(b, path, error);
}

}  // namespace s2f::nn::train
