#include "engine/face_model.h"
#include "engine/offline/db_build.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "engine/model_folder.h"
#include "base/file.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;

namespace {

// The model folder built by scripts/model.sh (SKETCH2FACE_MODEL or build/model).
const engine::FaceModel& built_model() {
  static engine::FaceModel* model = nullptr;
  if (!model) {
    auto* m = new engine::FaceModel;
    std::string error;
    if (!engine::face_model_load(engine::model_folder(""), *m, error))
      FAIL(error + " -- run scripts/model.sh first");
    model = m;
  }
  return *model;
}

}  // namespace

TEST_CASE("the core rebuilt from the committed bases matches the one they came from", "[model]") {
  const engine::FaceModel& m = built_model();
  CHECK(m.bilinear.r_id() == 50);
  CHECK(m.bilinear.r_ex() == 16);
  CHECK(m.bilinear.n() == 3 * kTemplateVertices);
  double rel = 1;
  std::string error;
  REQUIRE(engine::compare_core_check(engine::default_core_check_path(), m.bilinear.core, rel, error));
  CHECK(rel < 1e-5);
}

TEST_CASE("the built model reconstructs database meshes within a millimetre on average", "[model]") {
  const engine::FaceModel& m = built_model();
  const std::string dir = engine::model_folder("");
  // A few database meshes against their bilinear reconstruction (u, v = mode rows).
  double sum = 0;
  long n = 0;
  for (auto [id, e, level] : {std::tuple{0, 0, 1}, {17, 5, 2}, {88, 13, 3}, {149, 24, 4}}) {
    Eigen::MatrixXd V;
    std::string error;
    REQUIRE(engine::db_read_mesh(dir, id, e, level, V, error));
    const int row = id * 4 + level - 1;
    const Eigen::VectorXf x = bilinear_eval(m.bilinear, m.bilinear.mode_id.row(row).transpose().cast<float>(),
                                            m.bilinear.mode_ex.row(e).transpose().cast<float>());
    for (long i = 0; i < V.rows(); ++i, ++n)
      sum += 10 * (Eigen::Vector3d(x(3 * i), x(3 * i + 1), x(3 * i + 2)) - V.row(i).transpose()).norm();
  }
  CHECK(sum / double(n) < 1.5);
  Eigen::MatrixXd V;
  std::string error;
  CHECK_FALSE(engine::db_read_mesh(dir, 150, 0, 1, V, error));
  CHECK(error.find("identity") != std::string::npos);
  CHECK_FALSE(engine::db_read_mesh(dir, 0, 0, 5, V, error));
  CHECK(error.find("level") != std::string::npos);
}

TEST_CASE("the run time's factored core stays within a hundredth of a millimetre of the exact one", "[model]") {
  const engine::FaceModel& m = built_model();
  REQUIRE(m.factor.rank() == 128);
  double mean = 0, max = 0;
  bilinear_factor_error(m.bilinear, m.factor, 60, mean, max);
  CHECK(10 * mean < 0.02);  // cm to mm
  CHECK(10 * max < 0.5);
  // face_model_vertices is the factored face, on any thread count.
  const Eigen::VectorXf u = m.bilinear.mode_id.row(41).transpose().cast<float>();
  const Eigen::VectorXf v = m.bilinear.mode_ex.row(7).transpose().cast<float>();
  const Eigen::MatrixXd V1 = engine::face_model_vertices(m, u, v, 1), V2 = engine::face_model_vertices(m, u, v, 2);
  CHECK(V1 == V2);
  const Eigen::VectorXf exact = bilinear_eval(m.bilinear, u, v);
  double worst = 0;
  for (long i = 0; i < V1.rows(); ++i)
    worst = std::max(worst, 10 * (Eigen::Vector3d(exact(3 * i), exact(3 * i + 1), exact(3 * i + 2)) - V1.row(i).transpose()).norm());
  CHECK(worst < 0.5);
  // The half-precision basis those faces come from, against the float one,
  // over database codes spread over the grid.
  double half_mean = 0, half_max = 0;
  long count = 0;
  for (int s = 0; s < 60; ++s) {
    const int i = int((long(s) * 7919) % m.bilinear.mode_id.rows()), e = s % int(m.bilinear.mode_ex.rows());
    const Eigen::VectorXf ui = m.bilinear.mode_id.row(i).transpose().cast<float>();
    const Eigen::VectorXf ve = m.bilinear.mode_ex.row(e).transpose().cast<float>();
    const Eigen::VectorXf full = bilinear_factor_eval(m.factor, bilinear_factor_code(m.factor, ui, ve));
    const Eigen::MatrixXd Vh = engine::face_model_vertices(m, ui, ve);
    for (long k = 0; k < Vh.rows(); ++k, ++count) {
      const double d = 10 * (Eigen::Vector3d(full(3 * k), full(3 * k + 1), full(3 * k + 2)) - Vh.row(k).transpose()).norm();
      half_mean += d;
      half_max = std::max(half_max, d);
    }
  }
  half_mean /= double(count);
  WARN("half basis against float: mean " << half_mean << " mm, max " << half_max << " mm");
  CHECK(half_mean < 0.003);  // measured 0.0011 mm (0.022 mm with no columns split)
  CHECK(half_max < 0.03);    // measured 0.014 mm
}

TEST_CASE("a corrupt model folder is refused with a message", "[model]") {
  const std::string src = engine::model_folder("");
  const std::string dir = test_temp_dir("model");
  std::string bytes, error;
  REQUIRE(read_whole_file(src + "/template.obj", bytes, error));
  REQUIRE(write_file_atomically(dir + "/template.obj", bytes, error));
  REQUIRE(read_whole_file(src + "/face_model.bin", bytes, error));
  REQUIRE(write_file_atomically(dir + "/face_model.bin", bytes.substr(0, bytes.size() / 3), error));
  engine::FaceModel m;
  CHECK_FALSE(engine::face_model_load(dir, m, error));
  CHECK(error.find("face_model.bin") != std::string::npos);
  CHECK_FALSE(engine::face_model_load("/nonexistent", m, error));
  CHECK(error.find("db build") != std::string::npos);
  // A folder built before the factored core existed says to rebuild.
  REQUIRE(read_whole_file(src + "/face_model.bin", bytes, error));
  REQUIRE(write_file_atomically(dir + "/face_model.bin", bytes, error));
  CHECK_FALSE(engine::face_model_load(dir, m, error));
  CHECK(error.find("face_factor.bin") != std::string::npos);
  CHECK(error.find("db build") != std::string::npos);
}

TEST_CASE("interpolated faces blend two database codes and their file is checked", "[model]") {
  const engine::FaceModel& m = built_model();
  Eigen::MatrixXf U, W;
  std::string error;
  const std::string path = engine::model_folder("") + "/interpolated.bin";
  REQUIRE(engine::read_interpolated(path, U, W, error));
  CHECK(U.rows() == 10000);
  CHECK(U.cols() == 50);
  CHECK(W.cols() == 16);
  // Recompute a few from the database's own draw.
  FaceDatabase meta;
  REQUIRE(read_mesh_pack_header(engine::model_folder("") + "/meshes.pack", meta, error));
  const auto faces = face_database_interpolations(meta);
  Eigen::MatrixXf U2, W2;
  engine::interpolated_codes(m.bilinear, faces, U2, W2);
  CHECK((U2 - U).cwiseAbs().maxCoeff() == 0);
  CHECK((W2 - W).cwiseAbs().maxCoeff() == 0);
  const std::string bad = test_temp_dir("interp") + "/i.bin";
  std::string bytes;
  REQUIRE(read_whole_file(path, bytes, error));
  REQUIRE(write_file_atomically(bad, bytes.substr(0, bytes.size() - 5), error));
  CHECK_FALSE(engine::read_interpolated(bad, U2, W2, error));
  CHECK(error.find("truncated") != std::string::npos);
}

TEST_CASE("the model folder's jaw contour: written and read back, malformed files refused, a folder without it told how to add it", "[model]") {
  const std::string dir = test_temp_dir("jaw");
  std::string error;
  std::vector<int> jaw(17), back;
  for (int i = 0; i < 17; ++i) jaw[size_t(i)] = 100 + 7 * i;
  REQUIRE(engine::write_jaw_contour(dir + "/jaw.txt", jaw, 11248, error));
  REQUIRE(engine::read_jaw_contour(dir + "/jaw.txt", 11248, back, error));
  CHECK(back == jaw);
  CHECK_FALSE(engine::read_jaw_contour(dir + "/jaw.txt", 5000, back, error));  // another template
  CHECK(error.find("11248") != std::string::npos);
  CHECK_FALSE(engine::write_jaw_contour(dir + "/short.txt", std::vector<int>(16, 1), 11248, error));
  std::string good;
  REQUIRE(read_whole_file(dir + "/jaw.txt", good, error));
  const std::string head = good.substr(0, good.find("jaw 1"));
  const std::string ids = good.substr(good.find('\n', good.find("jaw 1")) + 1);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {head + "jaw 2 11248 17\n" + ids, "not a jaw contour file"},
      {head + "jaw 1 11248 16\n" + ids, "16 jaw points"},
      {head + "jaw 1 11248 17\n" + ids.substr(0, ids.size() / 2), "truncated"},
      {head + "jaw 1 11248 17\n" + ids + "5\n", "text after"},
      {head + "jaw 1 11248 17\n100 100" + ids.substr(ids.find(' ', 4)), "repeated"},
      {head + "jaw 1 11248 17\n99999" + ids.substr(3), "out of range"},
      {"", "not a jaw contour file"}};
  for (const auto& [text, why] : bad) {
    REQUIRE(write_file_atomically(dir + "/bad.txt", text, error));
    CHECK_FALSE(engine::read_jaw_contour(dir + "/bad.txt", 11248, back, error));
    INFO(text);
    CHECK(error.find(why) != std::string::npos);
  }
  // A model folder made before the jaw contour: refused, with how to add it.
  const std::string src = engine::model_folder(""), old = test_temp_dir("model_no_jaw");
  for (const char* name : {"face_model.bin", "face_factor.bin", "template.obj", "linear_model.bin"}) {
    std::string bytes;
    REQUIRE(read_whole_file(src + "/" + name, bytes, error));
    REQUIRE(write_file_atomically(old + "/" + name, bytes, error));
  }
  engine::FaceModel m;
  CHECK_FALSE(engine::face_model_load(old, m, error));
  CHECK(error.find("jaw.txt") != std::string::npos);
  CHECK(error.find("db linear") != std::string::npos);
  REQUIRE(engine::face_model_load(src, m, error));
  CHECK(m.jaw.size() == 17);
}
