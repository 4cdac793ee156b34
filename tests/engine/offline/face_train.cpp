// Face-network data, vertex loss, training resumption and the committed
// weights' recorded figure (paper 4.4 and 6.3).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "engine/offline/face_eval.h"
#include "nn/quantize.h"
#include "nn/weights.h"
#include "engine/offline/face_train.h"
#include "engine/model_folder.h"
#include "engine/face_fixture.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;
using s2f::face_test::committed;
using s2f::face_test::face_data;

namespace {

std::vector<char> file_bytes(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// A ShapeNN small enough to train in a test: the first `models` training
// models, one sketch each, one epoch of steps 2 and 3, written to `out`.
engine::FaceTrainOptions small_shape_nn(int models, const std::string& out) {
  engine::FaceTrainOptions o;
  o.variant = "shape_nn";
  o.model_dir = engine::model_folder("");
  o.limit_models = models, o.val_models = models / 10, o.sketch_variants = 1;
  o.epochs[0] = 0, o.epochs[1] = 1, o.epochs[2] = 1;
  o.batch = 10;
  o.out = out;
  return o;
}

}  // namespace

TEST_CASE("the split holds out 10 percent of the 25000 models disjoint and seeded", "[face_train]") {
  const engine::FaceData& d = face_data();
  CHECK(d.n_models == 25000);
  CHECK(d.test.size() == 2500);
  CHECK(d.train.size() == 22500);
  std::vector<int> all = d.train;
  all.insert(all.end(), d.test.begin(), d.test.end());
  std::sort(all.begin(), all.end());
  CHECK(std::adjacent_find(all.begin(), all.end()) == all.end());
  int pack = 0;
  for (int m : d.test) pack += d.is_pack(m);
  CHECK(pack > 1300);  // both kinds of model are held out
  CHECK(pack < 1700);
  // Face height and region: a head-sized silhouette, a front region of a few thousand vertices.
  CHECK(d.metric.face_height_cm > 15);
  CHECK(d.metric.face_height_cm < 30);
  CHECK(d.metric.region_count > 1000);
  CHECK(d.metric.region_count < 8000);
}

TEST_CASE("the Gram-matrix vertex loss equals the direct one and its gradient the finite difference", "[face_train]") {
  const engine::FaceData& d = face_data();
  engine::VertexLoss vl;
  std::string error;
  const std::vector<int> models = {d.test[0], d.test[d.test.size() - 1], 7};
  REQUIRE(engine::vertex_loss_build(d, models, 2, vl, error));
  const BilinearModel& bm = d.model.bilinear;
  const int ru = bm.r_id(), rv = bm.r_ex();
  const engine::CodeMap cm =
      engine::code_map_build(vl, d.U.colwise().mean().transpose(), d.W.colwise().mean().transpose());
  REQUIRE(d.is_pack(7));
  REQUIRE(!d.is_pack(d.test.back()));
  for (int m : models) {
    INFO("model " << m);
    // A code near the model's own, so the loss is of the size training sees.
    Eigen::VectorXf u = d.U.row(m).transpose(), v = d.W.row(m).transpose();
    for (int a = 0; a < ru; ++a) u[a] += 0.002f * float(std::sin(a + m));
    for (int b = 0; b < rv; ++b) v[b] += 0.01f * float(std::cos(b * 3 + m));
    std::vector<float> yu(static_cast<size_t>(ru)), yv(static_cast<size_t>(rv)), du(yu.size()), dv(yv.size());
    engine::code_map_outputs(cm, u, v, yu.data(), yv.data());
    Eigen::VectorXf u2, v2;  // the map is inverted exactly
    engine::code_map_codes(cm, yu.data(), yv.data(), u2, v2);
    CHECK((u2 - u).norm() < 1e-4 * u.norm());
    CHECK((v2 - v).norm() < 1e-4 * v.norm());
    const double L = engine::vertex_loss_batch(vl, cm, yu.data(), yv.data(), {m}, du.data(), dv.data());
    // Direct: weighted mean squared vertex distance of the mesh itself, mm^2
    // (no cancellation, so also the reference for the finite differences).
    std::vector<float> g(static_cast<size_t>(bm.n()));
    d.coords(m, g.data());
    auto direct_loss = [&](const std::vector<float>& y_u, const std::vector<float>& y_v) {
      Eigen::VectorXf uu, vv;
      engine::code_map_codes(cm, y_u.data(), y_v.data(), uu, vv);
      const Eigen::VectorXf p = bilinear_eval(bm, uu, vv);
      double sum = 0;
      for (long i = 0; i < bm.n() / 3; ++i) {
        double s = 0;
        for (int c = 0; c < 3; ++c) s += std::pow(double(p[3 * i + c]) - g[size_t(3 * i + c)], 2);
        sum += d.vertex_weight[i] * s;
      }
      return sum * 100.0 / vl.weight_sum;
    };
    const double direct = direct_loss(yu, yv);
    CHECK(L == Approx(direct).epsilon(5e-3));
    CHECK(L > 0.01);
    std::vector<float> t1(yu.size()), t2(yv.size());
    if (m == 7)  // a model the loss was not built for is not silently scored as zero
      CHECK(std::isnan(engine::vertex_loss_batch(vl, cm, yu.data(), yv.data(), {8}, t1.data(), t2.data())));
    // Central differences of the direct loss: y is in loss units, so a 0.05 step is small.
    auto fd = [&](std::vector<float>& y, int j) {
      const float h = 0.05f, keep = y[size_t(j)];
      y[size_t(j)] = keep + h;
      const double lp = direct_loss(yu, yv);
      y[size_t(j)] = keep - h;
      const double lm = direct_loss(yu, yv);
      y[size_t(j)] = keep;
      return (lp - lm) / (2 * h);
    };
    // Whitened: at the mean code, the loss's curvature along any output is
    // about 2 (|dy|^2 in mm^2), whichever mode it is.
    if (m == models[0]) {
      std::vector<float> zu(yu.size(), 0.0f), zv(yv.size(), 0.0f);
      const double l0 = direct_loss(zu, zv);
      auto curvature = [&](std::vector<float>& y, int j) {
        y[size_t(j)] = 1;
        const double lp = direct_loss(zu, zv);
        y[size_t(j)] = -1;
        const double lm = direct_loss(zu, zv);
        y[size_t(j)] = 0;
        return lp + lm - 2 * l0;
      };
      for (int a : {0, 10, 49}) CHECK(curvature(zu, a) == Approx(2.0).epsilon(0.25));
      for (int b : {0, 8, 15}) CHECK(curvature(zv, b) == Approx(2.0).epsilon(0.25));
    }
    for (int a : {0, 7, 31}) CHECK(du[size_t(a)] == Approx(fd(yu, a)).epsilon(2e-2).margin(2e-3 * (1 + L)));
    for (int b : {0, 5, 15}) CHECK(dv[size_t(b)] == Approx(fd(yv, b)).epsilon(2e-2).margin(2e-3 * (1 + L)));
  }
  // The zero output is the mean code.
  std::vector<float> y0u(static_cast<size_t>(ru), 0.0f), y0v(static_cast<size_t>(rv), 0.0f);
  Eigen::VectorXf um, vm;
  engine::code_map_codes(cm, y0u.data(), y0v.data(), um, vm);
  CHECK((um - cm.u_mean).norm() < 1e-6);
  CHECK((vm - cm.v_mean).norm() < 1e-6);
}

TEST_CASE("face training stopped and resumed gives the same weights as one run", "[face_train]") {
  const std::string dir = test_temp_dir("face_train");
  engine::FaceTrainOptions o;
  o.variant = "pixel_shape_cnn";
  o.model_dir = engine::model_folder("");
  o.limit_models = 200, o.val_models = 50, o.sketch_variants = 1;
  o.epochs[0] = 1, o.epochs[1] = 1, o.epochs[2] = 1;
  o.head_epochs = 1;  // step 3 in both parts: convs frozen on cached features, then all layers
  o.batch = 10;
  engine::FaceTrainReport r;
  std::string error;
  o.out = dir + "/one.s2fw";
  REQUIRE(engine::face_train(o, r, error));
  REQUIRE(r.finished);
  o.out = dir + "/two.s2fw";
  o.max_steps = 17;  // stops inside step 1, step 2 (its feature cache rebuilt on resume) and step 3's head
  REQUIRE(engine::face_train(o, r, error));
  REQUIRE(!r.finished);
  REQUIRE(engine::face_train(o, r, error));
  REQUIRE(!r.finished);
  REQUIRE(engine::face_train(o, r, error));
  o.max_steps = -1;
  REQUIRE(engine::face_train(o, r, error));
  REQUIRE(r.finished);
  CHECK(file_bytes(dir + "/one.s2fw") == file_bytes(dir + "/two.s2fw"));
  // The file is a face network the product path runs.
  engine::FaceRegressor reg;
  REQUIRE(engine::face_regressor_load(dir + "/one.s2fw", 1, reg, error));
  CHECK(reg.variant == "pixel_shape_cnn");
  // A changed setting refuses the old checkpoints instead of mixing runs.
  o.seed = 2;
  o.out = dir + "/two.s2fw";
  CHECK_FALSE(engine::face_train(o, r, error));
  CHECK(error.find("other settings") != std::string::npos);
}

TEST_CASE("step 3 under Adam resumes bit for bit and refuses an SGD run's checkpoint", "[face_train]") {
  const std::string dir = test_temp_dir("face_train_adam");
  engine::FaceTrainOptions o = small_shape_nn(200, dir + "/one.s2fw");
  o.epochs[2] = 2;
  o.lr[2] = 1e-3f;
  o.adam = true;
  engine::FaceTrainReport r;
  std::string error;
  REQUIRE(engine::face_train(o, r, error));
  REQUIRE(r.finished);
  o.out = dir + "/two.s2fw";
  o.max_steps = 25;  // step 2 is 18 steps: this stops inside step 3
  REQUIRE(engine::face_train(o, r, error));
  REQUIRE(!r.finished);
  o.max_steps = -1;
  REQUIRE(engine::face_train(o, r, error));
  REQUIRE(r.finished);
  CHECK(file_bytes(dir + "/one.s2fw") == file_bytes(dir + "/two.s2fw"));
  // The same run under SGD ends elsewhere, and its step-3 checkpoint is not Adam's.
  o.adam = false;
  o.out = dir + "/sgd.s2fw";
  REQUIRE(engine::face_train(o, r, error));
  CHECK(file_bytes(dir + "/one.s2fw") != file_bytes(dir + "/sgd.s2fw"));
  o.adam = true;
  o.max_steps = 0;
  CHECK_FALSE(engine::face_train(o, r, error));
  CHECK(error.find("other settings") != std::string::npos);
}

TEST_CASE("the shape-code standardisation folded into the weights gives the trained outputs on raw codes", "[face_train]") {
  namespace tr = nn::train;
  tr::TrainNet t;
  std::string error;
  REQUIRE(tr::train_net_init(nn::net_config_pixel_shape_cnn(false), {}, 3, t, error));
  for (auto& p : t.params)  // non-zero biases everywhere
    if (p.dims.size() == 1)
      for (size_t i = 0; i < p.value.size(); ++i) p.value[i] = 0.05f * float((i * 7) % 11) - 0.25f;
  engine::InputNorm n;
  std::vector<float> raw(2 * kShapeCodeSize), normed(raw.size());
  for (int i = 0; i < kShapeCodeSize; ++i) {
    n.mean.push_back(0.01f * float(i % 5) - 0.02f);
    n.inv_std.push_back(5.0f + float(i % 7));
    raw[size_t(i)] = 0.03f * float(i % 9) - 0.1f, raw[size_t(i + kShapeCodeSize)] = 0.02f * float(i % 4);
  }
  for (int s = 0; s < 2; ++s) engine::normalise_code(n, raw.data() + s * kShapeCodeSize, normed.data() + s * kShapeCodeSize);
  std::vector<float> img(size_t(2) * 256 * 256, 0.0f);
  for (size_t i = 0; i < img.size(); i += 97) img[i] = 1;
  tr::train_forward(t, 2, img.data(), normed.data(), nullptr);
  const auto u0 = t.outputs[0], v0 = t.outputs[1];
  engine::fold_input_norm(t, n);
  tr::train_forward(t, 2, img.data(), raw.data(), nullptr);
  double diff = 0, mag = 0;
  for (size_t i = 0; i < u0.size(); ++i) diff += std::abs(t.outputs[0][i] - u0[i]), mag += std::abs(u0[i]);
  for (size_t i = 0; i < v0.size(); ++i) diff += std::abs(t.outputs[1][i] - v0[i]), mag += std::abs(v0[i]);
  CHECK(mag > 1e-3);
  CHECK(diff < 1e-4 * mag);
  // The code does reach the outputs: another code gives other outputs.
  raw[0] += 1;
  tr::train_forward(t, 2, img.data(), raw.data(), nullptr);
  CHECK(t.outputs[0][0] != u0[0]);
}

TEST_CASE("the committed face networks load and score their recorded figure on the check subset", "[face_train]") {
  const engine::FaceData& d = face_data();
  for (const char* name : {"pixel_shape_cnn.s2fw", "pixel_cnn.s2fw"}) {
    INFO(name);
    engine::FaceRegressor r;
    std::string error;
    REQUIRE(engine::face_regressor_load(committed(name), 1, r, error));
    nn::WeightsFile f;
    REQUIRE(nn::weights_open(committed(name), f, error));
    const nn::WeightsKv* kv = nn::weights_find_kv(f, "face.check_mm");
    REQUIRE(kv);
    engine::FaceEvalResult res;
    REQUIRE(engine::face_check(d, r, 2, res, error));
    CHECK(res.models == engine::kFaceCheckModels);
    // Same data and weights: only the SIMD kernels (AVX-512 here, AVX2 or
    // scalar elsewhere) and PixelShapeCNN's FC weights, rounded to bf16
    // after training (scripts/train.sh), differ, which moves the mean by far
    // less than this.
    CHECK(std::abs(res.mean_mm - kv->f) < 0.02);
    CHECK(res.mean_mm < 4.0);
  }
  // PixelShapeCNN was trained on the shape inputs infer makes (eval scores it on them).
  engine::FaceRegressor full;
  std::string error;
  REQUIRE(engine::face_regressor_load(committed("pixel_shape_cnn.s2fw"), 1, full, error));
  CHECK(full.snapped_labels);
}

TEST_CASE("a network trained on snapped shape inputs says so in its file", "[face_train]") {
  const std::string dir = test_temp_dir("face_snapped");
  engine::FaceTrainOptions o = small_shape_nn(100, dir + "/snapped.s2fw");
  o.snapped_from = committed("pixel_cnn.s2fw");
  engine::FaceTrainReport rep;
  std::string error;
  if (!engine::face_train(o, rep, error)) FAIL(error);
  engine::FaceRegressor r;
  REQUIRE(engine::face_regressor_load(o.out, 1, r, error));
  CHECK(r.snapped_labels);
  CHECK(r.net.config.data_version.find("shape inputs snapped by") != std::string::npos);
  // A label kind the reader does not know is refused, not read as exact.
  nn::WeightsFile f;
  REQUIRE(nn::weights_open(o.out, f, error));
  nn::WeightsBuilder b;
  REQUIRE(nn::net_round_fc(f, nn::DType::bf16, b, error));  // the file's keys and tensors
  nn::weights_builder_set_str(b, "face.shape_labels", "guessed");
  REQUIRE(nn::weights_write(b, dir + "/unknown.s2fw", error));
  CHECK_FALSE(engine::face_regressor_load(dir + "/unknown.s2fw", 1, r, error));
  CHECK(error.find("unknown shape labels 'guessed'") != std::string::npos);
}

TEST_CASE("a corrupt or foreign weights file is refused as a face network", "[face_train]") {
  const std::string dir = test_temp_dir("face_weights");
  engine::FaceRegressor r;
  std::string error;
  CHECK_FALSE(engine::face_regressor_load(committed("gesture_cnn.s2fw"), 1, r, error));
  CHECK(error.find("not a face network") != std::string::npos);
  std::vector<char> bytes = file_bytes(committed("pixel_cnn.s2fw"));
  REQUIRE(bytes.size() > 4096);
  bytes.resize(bytes.size() / 2);
  {
    std::ofstream f(dir + "/cut.s2fw", std::ios::binary);
    f.write(bytes.data(), std::streamsize(bytes.size()));
  }
  CHECK_FALSE(engine::face_regressor_load(dir + "/cut.s2fw", 1, r, error));
  CHECK(!error.empty());
}

TEST_CASE("fresh faces follow the database's models: trained on, or the new-face split, with fitted codes", "[face_train]") {
  engine::FaceDataOptions o;
  o.model_dir = engine::model_folder("");
  o.cache_interpolated = false;
  o.fresh_train = 12;
  o.new_faces = 6;
  o.train_interpolated = false;
  engine::FaceData d;
  std::string error;
  REQUIRE(engine::face_data_load(o, d, error));
  REQUIRE(d.n_grid == 25000);
  REQUIRE(d.n_models == 25018);
  CHECK(d.test.size() == 2500);  // the grid split is as without fresh faces
  CHECK(d.test == face_data().test);
  REQUIRE(d.test_new.size() == 6);
  for (int m : d.test_new) CHECK(d.is_fresh(m));
  int fresh_train = 0;
  for (int m : d.train) {
    CHECK((d.is_pack(m) || d.is_fresh(m)));  // no interpolated face
    fresh_train += d.is_fresh(m);
    CHECK(std::find(d.test_new.begin(), d.test_new.end(), m) == d.test_new.end());
  }
  CHECK(fresh_train == 12);
  // The new faces come from their own stream: not the training faces.
  std::vector<float> a(size_t(d.model.bilinear.n())), b(a.size());
  d.coords(d.test_new[0], a.data());
  d.coords(25000, b.data());
  CHECK(a != b);
  // Fitted codes: far nearer the mesh than the mean code, within a few mm.
  engine::FaceEvalResult fit, mean;
  const std::vector<int> models = d.test_new;
  Eigen::MatrixXf U(6, d.U.cols()), W(6, d.W.cols()), Um(6, d.U.cols()), Wm(6, d.W.cols());
  for (int i = 0; i < 6; ++i) {
    U.row(i) = d.U.row(models[size_t(i)]), W.row(i) = d.W.row(models[size_t(i)]);
    Um.row(i) = d.U.topRows(15000).colwise().mean(), Wm.row(i) = d.W.topRows(15000).colwise().mean();
  }
  engine::face_score_codes(d, models, U, W, 2, fit);
  engine::face_score_codes(d, models, Um, Wm, 2, mean);
  CHECK(fit.mean_mm < 3.0);
  CHECK(fit.mean_mm < 0.5 * mean.mean_mm);
  engine::FaceEvalResult neutral;
  engine::face_score_mean_face(d, models, 2, neutral);
  CHECK(neutral.mean_mm > fit.mean_mm);
  CHECK(neutral.ict_face_mm > 0);
}

TEST_CASE("a network trained on curve samples reads them, a missing curve as the training mean", "[face_train]") {
  const std::string dir = test_temp_dir("face_samples");
  engine::FaceTrainOptions o = small_shape_nn(200, dir + "/samples.s2fw");
  o.shape_samples = true;
  engine::FaceTrainReport rep;
  std::string error;
  if (!engine::face_train(o, rep, error)) FAIL(error);
  engine::FaceRegressor r;
  REQUIRE(engine::face_regressor_load(o.out, 1, r, error));
  const int total = 2 * shape_sample_total(face_data().handles);
  CHECK(r.shape_samples);
  CHECK_FALSE(r.snapped_labels);  // trained on the exact labels
  CHECK(r.net.config.shape_dim == total);
  REQUIRE(int(r.net.shape_fill.size()) == total);
  // The samples of a template sketch: every curve there, then one left out.
  const engine::FaceData& d = face_data();
  SketchLines lines;
  REQUIRE(sketch_handle_lines(d.handles, d.model.V_template, lines, error));
  std::vector<float> all, fewer;
  REQUIRE(engine::face_shape_input(r, d.shape, lines, all, nullptr, error));
  REQUIRE(int(all.size()) == total);
  for (float x : all) CHECK(std::isfinite(x));
  const int nose = d.handles.find("nose");
  REQUIRE(nose >= 0);
  lines.erase(std::remove_if(lines.begin(), lines.end(), [&](const SketchCurve& c) { return c.handle == nose; }), lines.end());
  REQUIRE(engine::face_shape_input(r, d.shape, lines, fewer, nullptr, error));
  long missing = 0;
  for (float x : fewer) missing += std::isnan(x);
  CHECK(missing == 2 * shape_sample_count(d.handles, nose));
  Eigen::VectorXf u1, v1, u2, v2, u3, v3;
  REQUIRE(engine::face_regress(r, nullptr, all.data(), u1, v1, error));
  REQUIRE(engine::face_regress(r, nullptr, fewer.data(), u2, v2, error));  // NaN read as the fill: finite
  CHECK((u1 - u2).norm() > 0);
  for (size_t i = 0; i < fewer.size(); ++i)
    if (std::isnan(fewer[i])) fewer[i] = r.net.shape_fill[i];
  REQUIRE(engine::face_regress(r, nullptr, fewer.data(), u3, v3, error));
  CHECK(u3 == u2);
  CHECK(v3 == v2);
  // The samples network's file is checked: without its fill values it is refused.
  nn::WeightsFile f;
  REQUIRE(nn::weights_open(o.out, f, error));
  nn::WeightsBuilder b;
  b.kv = f.kv;
  for (const nn::WeightsTensor& t : f.tensors)
    if (t.name != "shape.fill") {
      std::vector<float> vals(size_t(t.numel()));
      for (int64_t i = 0; i < t.numel(); ++i) vals[size_t(i)] = nn::weights_tensor_get(t, i);
      nn::weights_builder_add_f32(b, t.name, nn::DType::f32, t.dims, vals.data());
    }
  REQUIRE(nn::weights_write(b, dir + "/no_fill.s2fw", error));
  CHECK_FALSE(engine::face_regressor_load(dir + "/no_fill.s2fw", 1, r, error));
  CHECK(error.find("shape.fill") != std::string::npos);
}

TEST_CASE("training sketches can carry the shape input infer's first round makes of them", "[face_train]") {
  const engine::FaceData& d = face_data();
  std::vector<int> models(d.test.begin(), d.test.begin() + 16);
  engine::SketchSetOptions so;
  so.augment = false;
  engine::SketchSet labelled, snapped;
  std::string error;
  REQUIRE(engine::sketch_set_make(d, models, so, labelled, error));
  snapped = labelled;
  REQUIRE(engine::sketch_set_snap(d, engine::model_folder(""), committed("pixel_cnn.s2fw"), 2, snapped, error));
  REQUIRE(snapped.codes.size() == labelled.codes.size());
  CHECK(snapped.bits == labelled.bits);  // the pictures stay
  CHECK_FALSE(labelled.snapped);
  CHECK(snapped.snapped);
  Eigen::VectorXf mean(kShapeCodeSize);
  mean << d.shape.u_mean, d.shape.v_mean;
  double to_labels = 0, mean_to_labels = 0;
  for (int e = 0; e < labelled.count(); ++e) {
    const Eigen::Map<const Eigen::VectorXf> a(labelled.code(e), kShapeCodeSize), b(snapped.code(e), kShapeCodeSize);
    CHECK(b.allFinite());
    to_labels += (a - b).norm(), mean_to_labels += (a - mean).norm();
  }
  CHECK(to_labels > 0);                      // the snapped curves are not the renderer's labels ...
  CHECK(to_labels < 0.5 * mean_to_labels);   // ... but they find the drawn lines
  // Samples: every curve comes from the projected face, so none is missing.
  so.shape_samples = true;
  engine::SketchSet samples;
  REQUIRE(engine::sketch_set_make(d, models, so, samples, error));
  REQUIRE(engine::sketch_set_snap(d, engine::model_folder(""), committed("pixel_cnn.s2fw"), 1, samples, error));
  for (float x : samples.codes) CHECK(std::isfinite(x));
  CHECK_FALSE(engine::sketch_set_snap(d, engine::model_folder(""), committed("shape_nn.s2fw"), 1, samples, error));
  CHECK(error.find("first pass needs") != std::string::npos);
  // The jaw outline draws the ICT landmarks' jaw, which this data (no fresh faces) lacks.
  engine::SketchSetOptions jo;
  jo.conventions = true;
  jo.jaw_outline = 1.5;
  engine::SketchSet jawed;
  CHECK_FALSE(engine::sketch_set_make(d, models, jo, jawed, error));
  CHECK(error.find("0..1") != std::string::npos);
  REQUIRE(d.render.jaw.empty());
  jo.jaw_outline = 0.5;
  CHECK_FALSE(engine::sketch_set_make(d, models, jo, jawed, error));
  CHECK(error.find("ICT landmarks") != std::string::npos);
}
