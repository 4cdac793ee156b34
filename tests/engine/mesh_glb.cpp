// engine/mesh_glb: a face written as glTF binary loads back through tinygltf
// with its vertices (as float32), normals and triangles.
#include "engine/mesh_glb.h"

#include <catch2/catch.hpp>

#include "base/file.h"
#include "engine/pictures.h"
#include "geom/face/ict_model.h"
#include "geom/mesh/per_vertex_normals.h"
#include "test_util.h"

using namespace s2f;

TEST_CASE("mesh_glb: a face round-trips through a .glb file", "[glb]") {
  const geom::IctModel& m = test_ict_model();
  const Eigen::MatrixXd V = geom::ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
  const Eigen::MatrixXi F = geom::ict_template_faces(m);
  const std::string path = test_temp_dir("glb") + "/face.glb";
  std::string error;
  REQUIRE(engine::write_face_mesh(path, V, F, error));  // .glb by extension
  Eigen::MatrixXd V2, N2;
  Eigen::MatrixXi F2;
  REQUIRE(engine::read_face_glb(path, V2, N2, F2, error));
  REQUIRE(V2.rows() == V.rows());
  CHECK(V2 == V.cast<float>().cast<double>());
  CHECK(F2 == F);
  const Eigen::MatrixXd N = geom::per_vertex_normals(V, F);
  CHECK((N2 - N.cast<float>().cast<double>()).cwiseAbs().maxCoeff() == 0);
  CHECK_FALSE(engine::write_face_glb(path, Eigen::MatrixXd(), F, error));
  CHECK_FALSE(engine::read_face_glb(path + ".missing", V2, N2, F2, error));
}

TEST_CASE("mesh_glb: a .gltf file is JSON with its buffer embedded, and round-trips the same", "[glb]") {
  const geom::IctModel& m = test_ict_model();
  const Eigen::MatrixXd V = geom::ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
  const Eigen::MatrixXi F = geom::ict_template_faces(m);
  const std::string dir = test_temp_dir("gltf");
  std::string error;
  REQUIRE(engine::write_face_mesh(dir + "/face.gltf", V, F, error));
  std::string text;
  REQUIRE(read_whole_file(dir + "/face.gltf", text, error));
  CHECK(text.rfind("{", 0) == 0);  // JSON, not the binary's "glTF" magic
  CHECK(text.find("data:application/octet-stream;base64,") != std::string::npos);
  Eigen::MatrixXd V2, N2;
  Eigen::MatrixXi F2;
  REQUIRE(engine::read_face_glb(dir + "/face.gltf", V2, N2, F2, error));
  CHECK(V2 == V.cast<float>().cast<double>());
  CHECK(F2 == F);
  // An extension no writer knows is refused, naming the ones it takes.
  CHECK_FALSE(engine::write_face_mesh(dir + "/face.stl", V, F, error));
  CHECK(error.find(".obj, .ply, .glb or .gltf") != std::string::npos);
}
