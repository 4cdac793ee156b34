// Wall-clock timing of a stretch of work (steady clock).
#pragma once
#include <chrono>

namespace s2f {

struct Timer {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  void reset() { t0 = std::chrono::steady_clock::now(); }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
  double ms() const { return 1e3 * seconds(); }
};

}  // namespace s2f
