#include "nn/quantize.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "nn/layout_int8.h"

namespace s2f::nn {

namespace {

// Max and min of each conv / FC node's input over the calibration set, and
// its positive values (every `stride`-th, at most ~kKeep per sample).
constexpr size_t kKeep = 1 << 15;
void calibrate(Net& n, const std::vector<QuantizeSample>& cal, ThreadPool* pool, std::vector<float>& hi,
               std::vector<float>& lo, std::vector<std::vector<float>>& values) {
  hi.assign(n.nodes.size(), 0.0f);
  lo.assign(n.nodes.size(), 0.0f);
  values.assign(n.nodes.size(), {});
  for (const QuantizeSample& s : cal) {
    net_forward(n, s.image.empty() ? nullptr : s.image.data(), s.shape.empty() ? nullptr : s.shape.data(), pool);
    for (size_t i = 0; i < n.nodes.size(); ++i) {
      const Node& nd = n.nodes[i];
      if ((nd.op != NodeOp::conv && nd.op != NodeOp::fc) || nd.in0 < 0) continue;
      const Node& src = n.nodes[size_t(nd.in0)];
      const float* x = n.arena.data() + src.offset;
      for (size_t j = 0; j < src.size; ++j) hi[i] = std::max(hi[i], x[j]), lo[i] = std::min(lo[i], x[j]);
      const size_t stride = std::max<size_t>(1, src.size / kKeep);
      for (size_t j = 0; j < src.size; j += stride)
        if (x[j] > 0) values[i].push_back(x[j]);
    }
  }
}

// Squared error of quantising `v` with `step` (0..127 steps, clamped).
double quant_error(const std::vector<float>& v, float step) {
  const float inv = 1.0f / step;
  double e = 0;
  for (float x : v) {
    const double d = double(x) - double(quantize_act(x, inv)) * step;
    e += d * d;
  }
  return e;
}

// The activation step of a layer whose inputs reach `hi`.
float choose_step(const std::vector<float>& v, float hi, QuantizeClip clip) {
  if (!(hi > 0)) return 1.0f;
  float best = hi / 127.0f;
  if (clip == QuantizeClip::max || v.empty()) return best;
  double best_e = quant_error(v, best);
  for (int k = 1; k <= 80; ++k) {  // clip levels hi x (1 - 0.01 k)
    const float step = hi * (1.0f - 0.01f * float(k)) / 127.0f;
    const double e = quant_error(v, step);
    if (e < best_e) best_e = e, best = step;
  }
  return best;
}

// out <- f as it is: its metadata and every tensor's bytes.
void copy_file(const WeightsFile& f, WeightsBuilder& out) {
  out = WeightsBuilder();
  out.kv = f.kv;
  for (const WeightsTensor& t : f.tensors) {
    const uint8_t* p = static_cast<const uint8_t*>(t.data);
    out.tensors.push_back({t.name, t.dtype, t.dims, std::vector<uint8_t>(p, p + t.nbytes)});
  }
}

}  // namespace

bool net_quantize(const WeightsFile& f, const std::vector<QuantizeSample>& calibration, const QuantizeOptions& opt,
                  ThreadPool* pool, WeightsBuilder& out, std::vector<QuantizeLayer>& report, std::string& error) {
  const std::string fn = "net_quantize: ";
  for (const WeightsTensor& t : f.tensors)
    if (t.dtype == DType::i8) return error = fn + "'" + t.name + "' is int8 already", false;
  if (calibration.empty()) return error = fn + "no calibration samples", false;
  Net n;
  if (!net_build(f, kernels_best(), {}, n, error)) return error = fn + error, false;
  for (const QuantizeSample& s : calibration)
    if (s.image.size() != size_t(n.config.input_size) * n.config.input_size ||
        s.shape.size() != size_t(n.config.shape_dim))
      return error = fn + "a calibration sample does not fit the network's inputs", false;
  std::vector<float> hi, lo;
  std::vector<std::vector<float>> values;
  calibrate(n, calibration, pool, hi, lo, values);

  copy_file(f, out);
  report.clear();
  for (size_t i = 0; i < n.nodes.size(); ++i) {
    const Node& nd = n.nodes[i];
    if (nd.op != NodeOp::conv && nd.op != NodeOp::fc) continue;
    QuantizeLayer l;
    l.name = nd.name;
    l.input_max = hi[i];
    if (nd.in0 == kInputImage) l.why = "reads the image (one channel)";
    else if (nd.in0 == kInputShape) l.why = "reads the shape code (signed)";
    else if (lo[i] < 0) l.why = "input below zero";
    else if (std::find(opt.keep.begin(), opt.keep.end(), nd.name) != opt.keep.end()) l.why = "kept (--keep)";
    else if (!opt.shape_path && nd.name.find(".shape") != std::string::npos) l.why = "on the shape-code path";
    if (l.why.empty()) {
      const WeightsTensor* w = weights_find_tensor(f, nd.name + ".weight");
      std::vector<float> v(size_t(w->numel()));
      for (size_t j = 0; j < v.size(); ++j) v[j] = weights_tensor_get(*w, int64_t(j));
      std::vector<int8_t> q;
      std::vector<float> scale;
      quantize_rows(v.data(), w->dims[0], w->numel() / w->dims[0], q, scale);
      l.step = choose_step(values[i], hi[i], opt.clip);
      weights_builder_add_i8(out, nd.name, w->dims, q.data(), scale, l.step);
      l.int8 = true;
    }
    report.push_back(l);
  }
  for (const std::string& k : opt.keep)
    if (std::none_of(report.begin(), report.end(), [&](const QuantizeLayer& l) { return l.name == k; }))
      return error = fn + "no conv or FC layer '" + k + "' to keep", false;
  weights_builder_set_str(out, "quant.calibration", opt.calibration);
  weights_builder_set_str(out, "quant.clip", opt.clip == QuantizeClip::max ? "max" : "mse");
  weights_builder_set_i64(out, "quant.calibration_count", int64_t(calibration.size()));
  return true;
}

bool net_round_fc(const WeightsFile& f, DType type, WeightsBuilder& out, std::string& error) {
  const std::string fn = "net_round_fc: ";
  if (type != DType::bf16 && type != DType::f16) return error = fn + "the FC weights can be rounded to bf16 or f16 only", false;
  Net n;
  if (!net_build(f, *kernels_for(Isa::scalar), {}, n, error)) return error = fn + error, false;
  copy_file(f, out);
  for (const Node& nd : n.nodes) {
    if (nd.op != NodeOp::fc) continue;
    const WeightsTensor* w = weights_find_tensor(f, nd.name + ".weight");
    if (w->dtype == DType::i8) return error = fn + "'" + w->name + "' is int8", false;
    std::vector<float> v(size_t(w->numel()));
    for (size_t j = 0; j < v.size(); ++j) v[j] = weights_tensor_get(*w, int64_t(j));
    // f16 tops out at 65504: a larger weight would be written as inf, which the loader refuses.
    constexpr float kF16Max = 65504.f;
    if (type == DType::f16)
      for (float x : v)
        if (std::fabs(x) > kF16Max)
          return error = fn + "'" + w->name + "' holds " + std::to_string(x) +
                         ", beyond f16's range (65504); round to bf16 instead",
                 false;
    weights_builder_add_f32(out, w->name, type, w->dims, v.data());
  }
  return true;
}

}  // namespace s2f::nn
