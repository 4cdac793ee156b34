// Training checkpoints: the parameters, their momentum, the step counter, the
// trainer's RNG and any caller counters, in one .s2fw file (the weights
// format, so it is checksummed and validated on load) written atomically
// (temporary file, then rename): an interrupted write leaves the last good
// checkpoint. Tensors: "<param>", "momentum.<param>" and, under Adam,
// "adam_s.<param>" (its second moments); metadata: the net
// config, ckpt.step, ckpt.rng (4 words), ckpt.i.<name> for caller counters.
#pragma once
#include <cstdint>
#include <map>
#include <string>

#include "nn/train/train_net.h"

namespace s2f::nn::train {

struct TrainState {
  int64_t step = 0;
  TrainRng rng;
  std::map<std::string, int64_t> counters;  // caller's (epoch, data seed, ...)
};

bool checkpoint_save(const TrainNet& t, const TrainState& s, const std::string& path,
                     std::string& error);
// Loads into `t`, which must already be built for the same network (same
// parameter names and shapes): false with error otherwise, `t` unchanged.
bool checkpoint_load(const std::string& path, TrainNet& t, TrainState& s, std::string& error);

}  // namespace s2f::nn::train
