#include "geom/mesh/write_mesh.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>

#include "base/file.h"
#include "geom/mesh/read_obj.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

void tetrahedron(Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  V.resize(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  F.resize(4, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
}

}  // namespace

TEST_CASE("OBJ keeps vertex order and carries normals", "[mesh_io]") {
  Eigen::MatrixXd V, V2;
  Eigen::MatrixXi F, F2;
  tetrahedron(V, F);
  const std::string path = test_temp_dir("obj") + "/t.obj";
  std::string error, text;
  REQUIRE(write_mesh(path, V, F, error));
  REQUIRE(read_obj_triangles(path, V2, F2, error));
  CHECK((V2 - V).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(F2 == F);
  REQUIRE(read_whole_file(path, text, error));
  CHECK(text.find("vn ") != std::string::npos);
  CHECK(text.find("f 1//1 3//3 2//2") != std::string::npos);
}

TEST_CASE("PLY is binary with the declared counts", "[mesh_io]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  tetrahedron(V, F);
  const std::string path = test_temp_dir("ply") + "/t.ply";
  std::string error, bytes;
  REQUIRE(write_mesh(path, V, F, error));
  REQUIRE(read_whole_file(path, bytes, error));
  const size_t end = bytes.find("end_header\n");
  REQUIRE(end != std::string::npos);
  CHECK(bytes.find("element vertex 4") != std::string::npos);
  CHECK(bytes.find("element face 4") != std::string::npos);
  CHECK(bytes.size() - (end + 11) == 4 * 6 * 4 + 4 * (1 + 12));
}

TEST_CASE("mesh writers refuse bad meshes and unknown formats", "[mesh_io]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  tetrahedron(V, F);
  const std::string dir = test_temp_dir("badmesh");
  std::string error;
  CHECK_FALSE(write_mesh(dir + "/t.stl", V, F, error));
  CHECK(error.find("unknown mesh format") != std::string::npos);
  V(2, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(write_mesh(dir + "/t.obj", V, F, error));
  CHECK(error.find("non-finite") != std::string::npos);
  tetrahedron(V, F);
  F(1, 1) = 9;
  CHECK_FALSE(write_mesh(dir + "/t.ply", V, F, error));
  CHECK(error.find("out of range") != std::string::npos);
  CHECK_FALSE(write_mesh("/nonexistent/dir/t.obj", V, Eigen::MatrixXi(), error));
}

TEST_CASE("read_obj refuses malformed files with the line number", "[mesh_io]") {
  const std::string dir = test_temp_dir("objbad");
  std::ofstream(dir + "/a.obj") << "v 0 0 0\nv 1 0 0\nv 0 1\n";
  std::ofstream(dir + "/b.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n";
  Eigen::MatrixXd V;
  std::vector<std::vector<int>> P;
  std::string error;
  CHECK_FALSE(read_obj(dir + "/a.obj", V, P, error));
  CHECK(error.find(":3:") != std::string::npos);
  CHECK_FALSE(read_obj(dir + "/b.obj", V, P, error));
  CHECK(error.find("vertex 4") != std::string::npos);
}
