#include "geom/face/face_sample.h"

#include <algorithm>
#include <vector>

#include "base/rng.h"
#include "geom/face/expressions.h"

namespace s2f::geom {

namespace {

// Eye and mouth regions held by the exaggeration (cm around their landmarks).
constexpr double kEyeRadius = 1.6;
constexpr double kMouthRadius = 1.2;

uint64_t face_seed(uint64_t seed, long index) { return seed_mix(seed, uint64_t(index)); }

void draw_mixture(const FaceSampleSpec& spec, Rng& rng, Eigen::VectorXd& expr) {
  const int n = int(expr.size());
  const int k = 1 + rng.uniform_int(std::max(1, std::min(spec.max_blendshapes, n)));
  std::vector<int> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order[size_t(i)] = i;
  for (int i = 0; i < k; ++i) {  // partial Fisher-Yates: k distinct blendshapes
    std::swap(order[size_t(i)], order[size_t(i + rng.uniform_int(n - i))]);
    expr(order[size_t(i)]) = rng.uniform(spec.intensity[0], spec.intensity[1]);
  }
}

}  // namespace

FaceSample face_sample(const IctModel& ict, const FaceSampleSpec& spec, long index) {
  Rng rng(face_seed(spec.seed, index));
  FaceSample s;
  s.sigma = rng.uniform() < spec.strong_fraction ? rng.uniform(spec.strong_sigma[0], spec.strong_sigma[1]) : 1.0;
  s.identity.resize(ict.n_identity);
  for (int i = 0; i < ict.n_identity; ++i) s.identity(i) = s.sigma * rng.normal();
  s.expression = Eigen::VectorXd::Zero(ict.n_expression);
  const double kind = rng.uniform();
  if (kind < spec.recipe_fraction) {
    const auto& recipes = expression_recipes();
    s.recipe = rng.uniform_int(int(recipes.size()));
    std::string error;
    Eigen::VectorXd w;
    if (expression_weights(ict, recipes[size_t(s.recipe)], w, error))
      s.expression = rng.uniform(spec.recipe_scale[0], spec.recipe_scale[1]) * w;
  } else if (kind >= spec.recipe_fraction + spec.neutral_fraction) {
    draw_mixture(spec, rng, s.expression);
  }
  if (rng.uniform() < spec.exaggerated_fraction)
    s.exaggeration = rng.uniform(spec.exaggeration[0], spec.exaggeration[1]);
  return s;
}

Eigen::MatrixXd face_sample_mesh(const IctModel& ict, const ExaggerateData* ex, const FaceSample& s) {
  Eigen::MatrixXd V = ict_synthesize(ict, s.identity, s.expression);
  if (s.exaggeration == 1.0 || !ex) return V;
  Eigen::MatrixXd Y;
  exaggerate(*ex, V, s.exaggeration, Y);
  return Y;
}

bool face_sample_exaggeration(const IctModel& ict, ExaggerateData& ex, std::string& error) {
  const Eigen::MatrixXi F = ict_template_faces(ict);
  const Eigen::MatrixXd V_ref = ict_synthesize(ict, Eigen::VectorXd::Zero(ict.n_identity),
                                               Eigen::VectorXd::Zero(ict.n_expression));
  return exaggerate_precompute(V_ref, F, eye_mouth_region(V_ref, ict.landmarks68, kEyeRadius, kMouthRadius), ex,
                               error);
}

}  // namespace s2f::geom
