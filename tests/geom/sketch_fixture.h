// Shared set-up for the sketch tests: the ICT template, the committed curve
// handles and the render set-up, built once per test process.
#pragma once
#include <catch2/catch.hpp>
#include <memory>
#include <string>

#include "geom/sketch/curve_handles.h"
#include "geom/face/expressions.h"
#include "geom/face/ict_model.h"
#include "geom/sketch/render_sketch.h"
#include "test_util.h"
#include "base/source_dirs.h"

namespace s2f::sketch_test {
using namespace s2f::geom;

struct Fixture {
  Eigen::MatrixXd V0;  // neutral template
  Eigen::MatrixXi F;
  CurveHandles handles;  // weights/curve_handles.txt
  SketchRenderData render;
};

inline const Fixture& fixture() {
  static std::unique_ptr<Fixture> f;
  if (!f) {
    auto x = std::make_unique<Fixture>();
    const IctModel& m = test_ict_model();
    x->F = ict_template_faces(m);
    x->V0 = m.neutral.topRows(kTemplateVertices).cast<double>();
    std::string error;
    if (!read_curve_handles(s2f::source_dir() + "/weights/curve_handles.txt", x->F,
                            x->handles, error))
      FAIL(error);
    if (!render_sketch_precompute(x->V0, x->F, x->handles, x->render, error)) FAIL(error);
    f = std::move(x);
  }
  return *f;
}

// Template positions of the face with identity weights `id` (empty: zero) and
// the database expression recipe `expression`.
inline Eigen::MatrixXd face(const std::string& expression, const Eigen::VectorXd& id = {}) {
  const IctModel& m = test_ict_model();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(m.n_expression);
  for (const auto& r : expression_recipes())
    if (r.name == expression) {
      std::string error;
      if (!expression_weights(m, r, w, error)) FAIL(error);
    }
  return ict_synthesize(m, id.size() ? id : Eigen::VectorXd::Zero(m.n_identity), w);
}

}  // namespace s2f::sketch_test
