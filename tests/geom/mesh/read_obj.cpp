#include "geom/mesh/read_obj.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {
std::string obj(const std::string& name, const std::string& text) {
  const std::string p = test_temp_dir("read_obj") + "/" + name;
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST_CASE("obj reader: triangles, polygons, relative and slashed indices", "[mesh]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  std::string error;
  REQUIRE(read_obj_triangles(obj("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1/1 2//2 3\nf -4 -2 -1\n"), V, F, error));
  CHECK(V.rows() == 4);
  REQUIRE(F.rows() == 2);
  CHECK(F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(F.row(1) == Eigen::RowVector3i(0, 2, 3));
}

TEST_CASE("obj reader: face indices past int refused, not wrapped", "[mesh]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  std::string error;
  // 4294967299 = 2^32 + 3 used to wrap to vertex 3 and load quietly.
  CHECK_FALSE(read_obj_triangles(obj("w.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967299\n"), V, F, error));
  CHECK(error.find("bad face index '4294967299'") != std::string::npos);
  CHECK_FALSE(read_obj_triangles(obj("x.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n"), V, F, error));
  CHECK_FALSE(read_obj_triangles(obj("y.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"), V, F, error));
  CHECK_FALSE(read_obj_triangles(obj("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n"), V, F, error));
  CHECK_FALSE(read_obj_triangles(obj("n.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), V, F, error));
  CHECK(error.find("not a finite number") != std::string::npos);
  CHECK_FALSE(read_obj_triangles(obj("i.obj", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), V, F, error));
}
