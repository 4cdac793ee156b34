#include "geom/face/ict_model.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

TEST_CASE("ict model loads the shared data with the template topology", "[ict]") {
  const IctModel& m = test_ict_model();
  CHECK(m.n_vertices() == 26719);
  CHECK(m.n_identity == 100);
  CHECK(m.n_expression == 53);
  CHECK(m.expression_index("jawOpen") >= 100);
  CHECK(m.landmarks68.size() == 68);
  const Eigen::MatrixXi F = ict_template_faces(m);
  CHECK(F.minCoeff() == 0);
  CHECK(F.maxCoeff() == kTemplateVertices - 1);
  const Eigen::MatrixXd V = ict_synthesize(m, Eigen::VectorXd::Zero(100), Eigen::VectorXd::Zero(53));
  CHECK(V.rows() == kTemplateVertices);
  CHECK((V - m.neutral.topRows(kTemplateVertices).cast<double>()).cwiseAbs().maxCoeff() == 0);
  // The neutral head is about 25 cm wide (README of the data).
  const double width = V.col(0).maxCoeff() - V.col(0).minCoeff();
  CHECK(width > 15);
  CHECK(width < 35);
}

namespace {

// Copies the shared ICT folder into a temp folder with ict_shapes.bin replaced by `bytes`.
std::string fake_ict_dir(const std::string& bytes) {
  std::string dir = test_temp_dir("ict_bad");
  const std::string src = test_ict_dir();
  for (const char* f : {"vertex_indices.json", "generic_neutral_mesh.obj"}) {
    std::ifstream in(src + "/" + f, std::ios::binary);
    std::ofstream out(dir + "/" + f, std::ios::binary);
    out << in.rdbuf();
  }
  std::ofstream(dir + "/ict_shapes.bin", std::ios::binary) << bytes;
  return dir;
}

std::string shared_pack() {
  std::ifstream in(test_ict_dir() + "/ict_shapes.bin", std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("ict loader refuses truncated, mislabelled and wrong-sized packs", "[ict]") {
  const std::string good = shared_pack();
  IctModel m;
  std::string error;
  SECTION("truncated") {
    REQUIRE_FALSE(ict_load(fake_ict_dir(good.substr(0, good.size() - 100)), m, error));
    CHECK(error.find("ict_shapes.bin") != std::string::npos);
    CHECK(error.find("truncated") != std::string::npos);
  }
  SECTION("trailing bytes") {
    REQUIRE_FALSE(ict_load(fake_ict_dir(good + "xx"), m, error));
    CHECK(error.find("trailing") != std::string::npos);
  }
  SECTION("bad magic") {
    std::string b = good;
    b[3] = 'X';
    REQUIRE_FALSE(ict_load(fake_ict_dir(b), m, error));
    CHECK(error.find("magic") != std::string::npos);
  }
  SECTION("mislabelled shape") {
    std::string b = good;
    const size_t p = b.find("identity007");
    REQUIRE(p != std::string::npos);
    b[p + 10] = '8';
    REQUIRE_FALSE(ict_load(fake_ict_dir(b), m, error));
    CHECK(error.find("labelled") != std::string::npos);
  }
  SECTION("wrong vertex count") {
    std::string b = good;
    b[8] = char(b[8] + 1);
    REQUIRE_FALSE(ict_load(fake_ict_dir(b), m, error));
    CHECK(error.find("vertices") != std::string::npos);
  }
  SECTION("header only") {
    REQUIRE_FALSE(ict_load(fake_ict_dir(good.substr(0, 12)), m, error));
    CHECK(error.find("truncated header") != std::string::npos);
  }
}

TEST_CASE("ict_locate explains where to get the data", "[ict]") {
  std::string dir, error;
  REQUIRE_FALSE(ict_locate("/nonexistent/ict", dir, error));
  CHECK(error.find("ICT-FaceKit") != std::string::npos);
  REQUIRE(ict_locate(test_ict_dir(), dir, error));
}

TEST_CASE("an upstream FaceXModel folder of OBJs gives the same model as the pack", "[ict]") {
  const IctModel& packed = test_ict_model();
  const std::string parent = test_temp_dir("facexmodel"), dir = parent + "/FaceXModel";
  REQUIRE(std::system(("mkdir -p " + dir).c_str()) == 0);
  for (const char* f : {"vertex_indices.json", "generic_neutral_mesh.obj"}) {
    std::ifstream in(test_ict_dir() + "/" + f, std::ios::binary);
    std::ofstream out(dir + "/" + f, std::ios::binary);
    out << in.rdbuf();
  }
  // Write each shape as upstream does: full positions (neutral + delta).
  for (size_t j = 0; j < packed.mode_names.size(); ++j) {
    FILE* f = std::fopen((dir + "/" + packed.mode_names[j] + ".obj").c_str(), "w");
    REQUIRE(f);
    for (int i = 0; i < packed.n_vertices(); ++i)
      std::fprintf(f, "v %.7f %.7f %.7f\n", packed.neutral(i, 0) + packed.modes(3 * i, long(j)),
                   packed.neutral(i, 1) + packed.modes(3 * i + 1, long(j)),
                   packed.neutral(i, 2) + packed.modes(3 * i + 2, long(j)));
    std::fclose(f);
  }
  std::string found, error;
  REQUIRE(ict_locate(parent, found, error));  // finds FaceXModel/ inside
  CHECK(found == dir);
  IctModel m;
  INFO(error);
  REQUIRE(ict_load(found, m, error));
  CHECK(m.mode_names == packed.mode_names);
  CHECK((m.neutral - packed.neutral).cwiseAbs().maxCoeff() < 1e-5);
  CHECK((m.modes - packed.modes).cwiseAbs().maxCoeff() < 1e-4);
  // A missing shape is named.
  std::remove((dir + "/jawOpen.obj").c_str());
  CHECK_FALSE(ict_load(found, m, error));
  CHECK(error.find("jawOpen.obj") != std::string::npos);
  REQUIRE(std::system(("rm -rf " + parent).c_str()) == 0);
}
