// geom/face/linear_face_model: the linear face space file of the model folder.
#include "geom/face/linear_face_model.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <iterator>

#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

LinearFaceModel small_model() {
  LinearFaceModel m;
  m.n_identity = 2;
  m.mean = Eigen::VectorXf::LinSpaced(12, -1, 1);  // 4 vertices
  m.basis = Eigen::MatrixXf::Random(12, 5);
  return m;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

}  // namespace

TEST_CASE("linear face model: written, read back exactly, and its face", "[linear_face_model]") {
  const std::string path = test_temp_dir("linear_face") + "/linear_model.bin";
  const LinearFaceModel m = small_model();
  std::string error;
  REQUIRE(write_linear_face(path, m, error));
  LinearFaceModel r;
  REQUIRE(read_linear_face(path, r, error));
  CHECK(r.n_identity == 2);
  CHECK(r.k() == 5);
  CHECK(r.mean == m.mean);
  CHECK(r.basis == m.basis);
  Eigen::VectorXd w(5);
  w << 1, 0, 0, 0, -2;
  const Eigen::MatrixXd V = linear_face_vertices(r, w);
  REQUIRE(V.rows() == 4);
  CHECK(V(3, 2) == Approx(double(m.mean(11) + m.basis(11, 0) - 2 * m.basis(11, 4))).margin(1e-6));
}

TEST_CASE("linear face model: a damaged file is refused with its name", "[linear_face_model]") {
  const std::string path = test_temp_dir("linear_face_bad") + "/linear_model.bin";
  std::string error;
  REQUIRE(write_linear_face(path, small_model(), error));
  const std::string good = slurp(path);
  LinearFaceModel r;
  auto refused = [&](const std::string& bytes, const char* why) {
    spit(path, bytes);
    error.clear();
    INFO(why);
    CHECK_FALSE(read_linear_face(path, r, error));
    CHECK(error.find(path) != std::string::npos);
    return error;
  };
  refused(good.substr(0, 10), "truncated header");
  refused(good.substr(0, good.size() - 20), "truncated body");
  std::string flipped = good;
  flipped[40] ^= 0x40;
  CHECK(refused(flipped, "checksum").find("checksum") != std::string::npos);
  std::string magic = good;
  magic[0] = 'X';
  CHECK(refused(magic, "magic").find("not a sketch2face linear face model") != std::string::npos);
  CHECK_FALSE(read_linear_face(path + ".missing", r, error));
}
