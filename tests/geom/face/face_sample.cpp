#include "geom/face/face_sample.h"

#include <catch2/catch.hpp>

#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

TEST_CASE("face_sample: a face depends on its stream and index only", "[face_sample]") {
  const IctModel& ict = test_ict_model();
  FaceSampleSpec a;
  a.seed = 11;
  const FaceSample s5 = face_sample(ict, a, 5), again = face_sample(ict, a, 5), s6 = face_sample(ict, a, 6);
  CHECK(s5.identity == again.identity);
  CHECK(s5.expression == again.expression);
  CHECK(s5.identity != s6.identity);
  FaceSampleSpec b = a;
  b.seed = 12;
  CHECK(face_sample(ict, b, 5).identity != s5.identity);
  CHECK(s5.identity.size() == ict.n_identity);
  CHECK(s5.expression.size() == ict.n_expression);
}

TEST_CASE("face_sample: ordinary and strong identities, sparse mixtures, recipes when asked", "[face_sample]") {
  const IctModel& ict = test_ict_model();
  FaceSampleSpec spec;
  spec.seed = 3;
  spec.recipe_fraction = 0;
  spec.max_blendshapes = 3;
  int strong = 0, neutral = 0, exaggerated = 0;
  double ordinary_sq = 0;
  long ordinary_n = 0;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const FaceSample s = face_sample(ict, spec, i);
    CHECK(s.recipe == -1);
    const long used = (s.expression.array() != 0).count();
    CHECK(used <= 3);
    CHECK(s.expression.minCoeff() >= 0);
    CHECK(s.expression.maxCoeff() <= spec.intensity[1]);
    neutral += used == 0;
    if (s.sigma > 1) {
      ++strong;
      CHECK(s.sigma >= spec.strong_sigma[0]);
      CHECK(s.sigma <= spec.strong_sigma[1]);
    } else {
      ordinary_sq += s.identity.squaredNorm(), ordinary_n += s.identity.size();
    }
    if (s.exaggeration != 1) {
      ++exaggerated;
      CHECK(s.exaggeration >= spec.exaggeration[0]);
      CHECK(s.exaggeration <= spec.exaggeration[1]);
    }
  }
  CHECK(strong > 0.15 * n);
  CHECK(strong < 0.35 * n);
  CHECK(neutral > 0);
  CHECK(neutral < 0.2 * n);
  CHECK(exaggerated > 0.15 * n);
  CHECK(std::abs(ordinary_sq / double(ordinary_n) - 1.0) < 0.05);  // N(0, 1) weights
  spec.recipe_fraction = 1;
  const FaceSample r = face_sample(ict, spec, 0);
  CHECK(r.recipe >= 0);
}

TEST_CASE("face_sample_mesh: the ICT face, exaggerated when the sample says so", "[face_sample]") {
  const IctModel& ict = test_ict_model();
  ExaggerateData ex;
  std::string error;
  REQUIRE(face_sample_exaggeration(ict, ex, error));
  FaceSampleSpec spec;
  spec.seed = 9;
  spec.exaggerated_fraction = 1;
  const FaceSample s = face_sample(ict, spec, 0);
  REQUIRE(s.exaggeration > 1);
  const Eigen::MatrixXd plain = ict_synthesize(ict, s.identity, s.expression);
  const Eigen::MatrixXd V = face_sample_mesh(ict, &ex, s);
  REQUIRE(V.rows() == kTemplateVertices);
  CHECK(V.allFinite());
  CHECK((V - plain).rowwise().norm().maxCoeff() > 0.05);  // cm: the exaggeration moved it
  FaceSample flat = s;
  flat.exaggeration = 1;
  CHECK((face_sample_mesh(ict, &ex, flat) - plain).norm() == 0);
}
