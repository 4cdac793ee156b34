// engine/offline/plot_curves: training logs the log-scale axis cannot span.
#include "engine/offline/plot_curves.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

using namespace s2f;

namespace {
engine::CurveLog log_with_val(double val) {
  engine::CurveLog L;
  for (int s = 1; s <= 5; ++s) L.stage.push_back(3), L.step.push_back(s), L.loss.push_back(1.0 / s), L.val.push_back(val);
  return L;
}
}  // namespace

TEST_CASE("plot_curves returns on val_rms_mm 1e200, 1e-200, inf and NaN", "[plot]") {
  // val^2 = inf made the axis infinite and the grid loop never ended.
  for (double v : {1e200, 1e-200, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(), 1e-160}) {
    const geom::Image img = engine::plot_curves({log_with_val(v)});
    CHECK(img.width > 0);
    CHECK(img.height > 0);
  }
  engine::CurveLog huge = log_with_val(2);
  huge.loss = {1e300, 1e-300, 1, 2, 3};
  CHECK(engine::plot_curves({huge}).width > 0);
}
