// The int8 face network: calibrated on training sketches only, and close to
// its f32 original on test sketches (cost in mm: nn/README.md, from eval).
#include <catch2/catch.hpp>
#include <cstdio>
#include <set>
#include <unistd.h>

#include "engine/face_regressor.h"
#include "engine/offline/face_eval.h"
#include "engine/offline/face_quantize.h"
#include "engine/face_fixture.h"

using namespace s2f;
using namespace s2f::engine;

TEST_CASE("int8 PixelShapeCNN: calibrated on the training split only, close to f32 on test sketches", "[face_quantize]") {
  const FaceData& d = face_test::face_data();
  const std::set<int> train(d.train.begin(), d.train.end()), test(d.test.begin(), d.test.end());
  const std::vector<int> cal = face_calibration_models(d, 64);
  REQUIRE(cal.size() == 64);
  CHECK(std::set<int>(cal.begin(), cal.end()).size() == cal.size());
  for (int m : cal) CHECK((train.count(m) == 1 && test.count(m) == 0));
  CHECK(cal.back() > cal.front());  // spread over the split, not its first 64

  const std::string in = face_test::committed("pixel_shape_cnn.s2fw");
  FaceQuantizeOptions o;
  o.calibration = 64;  // the CLI's default: 8 gave the shipped network a code nMSE of 1.6e-2
  nn::WeightsBuilder b;
  std::vector<nn::QuantizeLayer> report;
  std::string error;
  REQUIRE(face_quantize_data(d, in, o, b, report, error));
  int int8 = 0;
  for (const auto& l : report) int8 += l.int8;
  CHECK(int8 == 11);  // conv2-5, fc1, the branches' hidden and output FCs
  char path[] = "/tmp/s2f_quant_XXXXXX";
  const int fd = mkstemp(path);
  REQUIRE(fd >= 0);
  close(fd);
  REQUIRE(nn::weights_write(b, path, error));
  FaceRegressor rf, rq;
  REQUIRE(face_regressor_load(in, 1, rf, error));
  REQUIRE(face_regressor_load(path, 1, rq, error));
  std::remove(path);

  std::vector<int> models(d.test.begin(), d.test.begin() + 8);
  SketchSetOptions so;
  so.wrinkles = rf.wrinkles;
  so.seed = face_test_seed(d.seed);
  SketchSet set;
  REQUIRE(sketch_set_make(d, models, so, set, error));
  std::vector<float> img(256 * 256);
  double num = 0, den = 0;
  for (int e = 0; e < set.count(); ++e) {
    set.image(e, img.data());
    Eigen::VectorXf uf, vf, uq, vq;
    REQUIRE(face_regress(rf, img.data(), set.code(e), uf, vf, error));
    REQUIRE(face_regress(rq, img.data(), set.code(e), uq, vq, error));
    num += (uq - uf).squaredNorm() + (vq - vf).squaredNorm();
    den += uf.squaredNorm() + vf.squaredNorm();
  }
  INFO("code nMSE int8 vs f32 " << num / den);
  CHECK(num > 0);          // it ran in int8
  // 5.6e-3 in the gcc release build for the shipped network (24 all-layer
  // epochs; after 4 it was 6.4e-4, its labelled-input predecessor 1.5e-4,
  // 1.2e-3 in the clang sanitizer build with 8 calibration sketches; the
  // compilers render the sketches a little apart, which moves the chosen
  // activation steps). On every test model that is +0.004 / +0.006 ICT mm
  // (new faces / grid, nn/README.md). A broken quantiser is off by order 1.
  CHECK(num / den < 1.5e-2);
}
