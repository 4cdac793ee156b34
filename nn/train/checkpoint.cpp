#include "nn/train/checkpoint.h"

namespace s2f::nn::train {

bool checkpoint_save(const TrainNet& t, const TrainState& s, const std::string& path,
                     std::string& error) {
  WeightsBuilder b;
  train_net_to_builder(t, b);
  weights_builder_set_str(b, "ckpt.kind", "training checkpoint");
  weights_builder_set_i64(b, "ckpt.step", s.step);
  weights_builder_set_i64_array(b, "ckpt.rng", {int64_t(s.rng.s[0]), int64_t(s.rng.s[1]),
                                                int64_t(s.rng.s[2]), int64_t(s.rng.s[3])});
  for (const auto& kv : s.counters) weights_builder_set_i64(b, "ckpt.i." + kv.first, kv.second);
  for (const TrainParam& p : t.params)
    weights_builder_add_f32(b, "momentum." + p.name, DType::f32, p.dims, p.momentum.data());
  for (const TrainParam& p : t.params)
    if (!p.second.empty()) weights_builder_add_f32(b, "adam_s." + p.name, DType::f32, p.dims, p.second.data());
  if (!weights_write(b, path, error)) {
    error = "checkpoint_save: " + error;
    return false;
  }
  return true;
}

bool checkpoint_load(const std::string& path, TrainNet& t, TrainState& s, std::string& error) {
  WeightsFile f;
  if (!weights_open(path, f, error)) return false;
  auto fail = [&](const std::string& what) {
    error = "checkpoint_load: " + path + ": " + what;
    return false;
  };
  std::string kind;
  if (!weights_get_str(f, "ckpt.kind", kind, error)) return fail("not a training checkpoint");
  NetConfig c;
  if (!net_config_from_metadata(f, c, error)) return fail(error);
  if (c.kind != t.config.kind) return fail("checkpoint of a " + c.kind + ", training a " + t.config.kind);
  TrainState ns;
  std::vector<int64_t> rng;
  if (!weights_get_i64(f, "ckpt.step", ns.step, error) || !weights_get_i64_array(f, "ckpt.rng", rng, error))
    return fail(error);
  if (rng.size() != 4) return fail("ckpt.rng must have 4 words");
  for (int i = 0; i < 4; ++i) ns.rng.s[i] = uint64_t(rng[i]);
  for (const WeightsKv& kv : f.kv)
    if (kv.key.compare(0, 7, "ckpt.i.") == 0 && kv.type == KvType::i64) ns.counters[kv.key.substr(7)] = kv.i;
  // Check everything before touching t. Adam's second moments are there
  // only for a run under Adam.
  size_t with_second = 0;
  for (const TrainParam& p : t.params)
    for (const std::string& name : {p.name, "momentum." + p.name, "adam_s." + p.name}) {
      const bool optional = name.compare(0, 7, "adam_s.") == 0;
      const WeightsTensor* w = weights_find_tensor(f, name);
      if (!w && optional) continue;
      if (!w) return fail("missing tensor '" + name + "'");
      if (w->dims != p.dims || w->dtype != DType::f32) return fail("tensor '" + name + "' does not match the network");
      with_second += optional ? 1 : 0;
    }
  if (f.tensors.size() != 2 * t.params.size() + with_second) return fail("holds tensors this network does not have");
  for (TrainParam& p : t.params) {
    const WeightsTensor* w = weights_find_tensor(f, p.name);
    const WeightsTensor* m = weights_find_tensor(f, "momentum." + p.name);
    const float* wv = static_cast<const float*>(w->data);
    const float* mv = static_cast<const float*>(m->data);
    p.value.assign(wv, wv + p.value.size());
    p.momentum.assign(mv, mv + p.momentum.size());
    p.second.clear();
    if (const WeightsTensor* a = weights_find_tensor(f, "adam_s." + p.name)) {
      const float* av = static_cast<const float*>(a->data);
      p.second.assign(av, av + p.value.size());
    }
  }
  s = ns;
  return true;
}

}  // namespace s2f::nn::train
