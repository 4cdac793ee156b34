// libFuzzer target: the training log of `train plot` (engine::read_curve_log)
// and the plot drawn from it (its axis once looped forever; -timeout catches a hang).
#include <string>

#include "engine/offline/plot_curves.h"
#include "fuzz_util.h"

using namespace s2f;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = fuzz::scratch_path(".csv");
  fuzz::write_scratch(path, data, size);
  engine::CurveLog log;
  std::string error;
  const bool ok = engine::read_curve_log(path, log, error);
  fuzz::check_refusal(ok, error);
  if (ok && log.step.size() <= 2000) engine::plot_curves({log});
  return 0;
}
