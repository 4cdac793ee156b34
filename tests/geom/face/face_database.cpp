#include "geom/face/face_database.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "geom/face/expressions.h"
#include "base/file.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

FaceDatabaseSpec small_spec(uint64_t seed) {
  FaceDatabaseSpec spec;
  spec.seed = seed;
  spec.n_identities = 2;
  spec.exaggeration = {1.0, 1.2};
  spec.n_interpolated = 50;
  return spec;
}

}  // namespace

TEST_CASE("expression recipes: 11 everyday then 14 caricature, stronger and asymmetric", "[database]") {
  const auto& r = expression_recipes();
  REQUIRE(r.size() == 25);
  CHECK(r[0].name == "neutral");
  CHECK(r[0].weights.empty());
  for (size_t e = 0; e < r.size(); ++e) {
    CHECK(r[e].caricature == (e >= 11));
    Eigen::VectorXd w;
    std::string error;
    REQUIRE(expression_weights(test_ict_model(), r[e], w, error));
    if (!r[e].caricature) continue;
    CHECK(w.maxCoeff() > 1.0);
    // Asymmetric: some _L shape differs from its _R partner.
    bool asym = false;
    const IctModel& m = test_ict_model();
    for (int j = 0; j < m.n_expression; ++j) {
      const std::string& n = m.mode_names[size_t(m.n_identity + j)];
      if (n.size() > 2 && n.substr(n.size() - 2) == "_L") {
        const int k = m.expression_index(n.substr(0, n.size() - 2) + "_R") - m.n_identity;
        asym = asym || w(j) != w(k);
      }
    }
    CHECK(asym);
  }
}

TEST_CASE("the database is deterministic for a seed and level 1 is the original", "[database]") {
  const IctModel& m = test_ict_model();
  FaceDatabase a, b, c;
  std::string error;
  REQUIRE(face_database_build(m, small_spec(11), a, error, {}, 2));
  REQUIRE(face_database_build(m, small_spec(11), b, error, {}, 1));
  REQUIRE(face_database_build(m, small_spec(12), c, error, {}, 2));
  CHECK(a.n_meshes() == 2 * 2 * 25);
  CHECK(a.vertices == b.vertices);
  CHECK(a.vertices != c.vertices);
  // Level 1 (row level 0) equals the ICT face itself.
  Eigen::VectorXd ex;
  REQUIRE(expression_weights(m, expression_recipes()[3], ex, error));
  const Eigen::MatrixXd X = ict_synthesize(m, a.identity_weights.row(1).transpose(), ex);
  const float* mesh = a.mesh(a.row(1, 0), 3);
  double worst = 0;
  for (int i = 0; i < kTemplateVertices; ++i)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(double(mesh[3 * i + k]) - X(i, k)));
  CHECK(worst < 1e-5);
  // Level 2 differs.
  const float* ex2 = a.mesh(a.row(1, 1), 3);
  CHECK(std::abs(ex2[3 * 100 + 1] - mesh[3 * 100 + 1]) + std::abs(ex2[3 * 5000] - mesh[3 * 5000]) > 1e-3);
  const auto interp = face_database_interpolations(a);
  CHECK(interp.size() == 50);
  const auto interp2 = face_database_interpolations(b);
  CHECK(interp2[7].row_b == interp[7].row_b);
  CHECK(interp2[7].t_ex == interp[7].t_ex);
}

TEST_CASE("mesh pack round-trips and refuses truncation and corruption, also streamed", "[database]") {
  const IctModel& m = test_ict_model();
  FaceDatabase a, r;
  std::string error;
  FaceDatabaseSpec spec = small_spec(3);
  spec.n_identities = 1;
  REQUIRE(face_database_build(m, spec, a, error));
  const std::string path = test_temp_dir("pack") + "/meshes.pack";
  REQUIRE(write_mesh_pack(path, a, error));
  REQUIRE(read_mesh_pack(path, r, error));
  CHECK(r.vertices == a.vertices);
  CHECK(r.spec.exaggeration == a.spec.exaggeration);
  Eigen::MatrixXd V;
  REQUIRE(read_mesh_pack_entry(path, 1, 7, V, error));
  CHECK(V(10, 2) == Approx(a.mesh(1, 7)[3 * 10 + 2]));
  CHECK_FALSE(read_mesh_pack_entry(path, 2, 0, V, error));
  CHECK(check_mesh_pack(path, error));

  std::string bytes;
  REQUIRE(read_whole_file(path, bytes, error));
  REQUIRE(write_file_atomically(path, bytes.substr(0, bytes.size() - 1000), error));
  CHECK_FALSE(read_mesh_pack(path, r, error));
  CHECK(error.find("truncated") != std::string::npos);
  CHECK_FALSE(read_mesh_pack_entry(path, 0, 0, V, error));
  std::string bad = bytes;
  bad[bytes.size() / 2] ^= 1;
  REQUIRE(write_file_atomically(path, bad, error));
  CHECK_FALSE(read_mesh_pack(path, r, error));
  CHECK(error.find("checksum") != std::string::npos);
  // A single entry reads in place either way; the streamed check tells.
  CHECK_FALSE(check_mesh_pack(path, error));
  CHECK(error.find("checksum mismatch") != std::string::npos);
  REQUIRE(write_file_atomically(path, bytes.substr(0, 20), error));
  CHECK_FALSE(read_mesh_pack(path, r, error));
  CHECK(error.find("truncated header") != std::string::npos);
}
