// nn/train/sgd and adam: each step against its formula, a toy problem's loss
// falls under both; a trained-and-saved network loads in nn::net_build and
// gives the trainer's outputs.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "nn/net.h"
#include "nn/train/adam.h"
#include "nn/train/loss.h"
#include "nn/train/sgd.h"
#include "nn/train/train_net.h"
#include "nn/nn_test_util.h"
#include "base/source_dirs.h"

using namespace s2f;
using namespace s2f::nn;

namespace {

// Two 9x9 patterns (a bar and a cross) with noise, to classify.
void toy_batch(int batch, uint64_t seed, std::vector<float>& img, std::vector<float>& q) {
  train::TrainRng r(seed);
  img.assign(size_t(batch) * 81, 0.0f);
  q.assign(size_t(batch) * 2, 0.0f);
  for (int b = 0; b < batch; ++b) {
    const int cls = int(r.next() & 1);
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 9; ++x) {
        const bool on = cls ? (x == y || x == 8 - y) : (y == 4);
        img[size_t(b) * 81 + y * 9 + x] = (on ? 1.0f : 0.0f) + float(0.2 * r.normal());
      }
    q[size_t(b) * 2 + cls] = 1;
  }
}

NetConfig toy_config() {
  NetConfig c;
  c.kind = "gesture_cnn";
  c.input_size = 9;
  c.convs = {{4, 3, 1, 1, 1, true, true}};  // 9 -> 9 -> pool 3/2 -> 4
  c.fc = {8};
  c.branches = {{"class", {}, 0, 2, true}};
  return c;
}

}  // namespace

TEST_CASE("sgd with momentum and adam lower the loss of a toy classifier", "[train]") {
  for (const bool adam : {false, true}) {
    INFO((adam ? "adam" : "sgd"));
    train::TrainNet t;
    std::string error;
    REQUIRE(train::train_net_init(toy_config(), {}, 1, t, error));
    ThreadPool pool(2);
    std::vector<float> img, q;
    auto mean_loss = [&](uint64_t seed) {
      toy_batch(50, seed, img, q);
      train::train_forward(t, 50, img.data(), nullptr, &pool);
      return train::softmax_xent(t.outputs[0].data(), q.data(), 50, 2, t.d_outputs[0].data());
    };
    const double before = mean_loss(999);
    for (int step = 0; step < 60; ++step) {
      mean_loss(uint64_t(step));
      train::train_backward(t, &pool);
      if (adam)
        train::adam_step(t, {}, 0.01f, step + 1, &pool);
      else
        train::sgd_step(t, {}, 0.05f, &pool);
    }
    const double after = mean_loss(999);
    CHECK(after < 0.5 * before);
    CHECK(after < 0.2);
  }
}

TEST_CASE("sgd step applies momentum and weight decay to weights, not to biases or frozen", "[train]") {
  train::TrainNet t;
  std::string error;
  REQUIRE(train::train_net_init(toy_config(), {}, 1, t, error));
  for (auto& p : t.params) std::fill(p.grad.begin(), p.grad.end(), 1.0f);
  train::train_net_freeze(t, "fc1", true);
  const auto w0 = t.params[0].value[0], b0 = t.params[1].value[0], f0 = train::train_net_find(t, "fc1.weight")->value[0];
  train::sgd_step(t, {}, 0.1f, nullptr);
  CHECK(t.params[0].value[0] == Approx(w0 - 0.1f * (1 + 0.0005f * w0)));
  CHECK(t.params[1].value[0] == Approx(b0 - 0.1f));
  train::sgd_step(t, {}, 0.1f, nullptr);  // momentum: second step 0.9x the first plus a new one
  CHECK(t.params[1].value[0] == Approx(b0 - 0.1f - (0.9f * 0.1f + 0.1f)));
  CHECK(train::train_net_find(t, "fc1.weight")->value[0] == f0);
}

TEST_CASE("adam step follows the bias-corrected formula, decays weights only, skips frozen", "[train]") {
  train::TrainNet t;
  std::string error;
  REQUIRE(train::train_net_init(toy_config(), {}, 1, t, error));
  train::train_net_freeze(t, "fc1", true);
  const float w0 = t.params[0].value[0], b0 = t.params[1].value[0];
  const float f0 = train::train_net_find(t, "fc1.weight")->value[0];
  const train::AdamOptions o;
  const float lr = 0.01f, g1 = 0.3f, g2 = -0.1f;
  for (auto& p : t.params) std::fill(p.grad.begin(), p.grad.end(), g1);
  train::adam_step(t, o, lr, 1, nullptr);
  // Step 1: the corrected moments are g and g^2, so the step is lr * sign(g).
  CHECK(t.params[0].value[0] == Approx(w0 - lr * (g1 / (std::fabs(g1) + o.eps) + o.weight_decay * w0)));
  CHECK(t.params[1].value[0] == Approx(b0 - lr));
  CHECK(train::train_net_find(t, "fc1.weight")->value[0] == f0);
  CHECK(train::train_net_find(t, "fc1.weight")->second.empty());
  // Step 2 with another gradient, computed by hand for the bias.
  for (auto& p : t.params) std::fill(p.grad.begin(), p.grad.end(), g2);
  train::adam_step(t, o, lr, 2, nullptr);
  const double m = o.beta1 * (1 - o.beta1) * g1 + (1 - o.beta1) * g2;
  const double v = o.beta2 * (1 - o.beta2) * g1 * g1 + (1 - o.beta2) * g2 * g2;
  const double mh = m / (1 - std::pow(o.beta1, 2)), vh = v / (1 - std::pow(o.beta2, 2));
  CHECK(t.params[1].value[0] == Approx(b0 - lr - lr * mh / (std::sqrt(vh) + o.eps)).epsilon(1e-5));
  CHECK(t.params[1].momentum[0] == Approx(m));
  CHECK(t.params[1].second[0] == Approx(v));
}

TEST_CASE("a trained and saved network loads in net_build and matches the trainer", "[train]") {
  for (NetConfig c : {net_config_gesture_cnn(), net_config_pixel_shape_cnn(false)}) {
    INFO(c.kind);
    train::TrainNet t;
    std::string error;
    REQUIRE(train::train_net_init(c, {}, 3, t, error));
    ThreadPool pool(2);
    const int S = c.input_size, batch = 2;
    // Sparse line-like images.
    std::vector<float> img(size_t(batch) * S * S, 0.0f);
    for (size_t i = 0; i < img.size(); ++i) img[i] = (i * 2654435761u >> 7) % 13 == 0 ? 1.0f : 0.0f;
    std::vector<float> shape = test::random_vec(size_t(batch) * std::max(1, c.shape_dim), 4);
    // One SGD step so the file is not the initialisation.
    train::train_forward(t, batch, img.data(), c.shape_dim ? shape.data() : nullptr, &pool);
    for (auto& d : t.d_outputs)
      for (size_t i = 0; i < d.size(); ++i) d[i] = 0.01f * float(i % 3) - 0.01f;
    train::train_backward(t, &pool);
    train::sgd_step(t, {}, 0.01f, &pool);
    train::train_forward(t, batch, img.data(), c.shape_dim ? shape.data() : nullptr, &pool);

    const std::string path = s2f::binary_dir() + "/train_roundtrip_" + c.kind + ".s2fw";
    REQUIRE(train::train_net_save_weights(t, path, error));
    WeightsFile f;
    REQUIRE(weights_open(path, f, error));
    for (Isa i : {Isa::scalar, Isa::avx2, Isa::avx512, Isa::neon}) {
      const Kernels* k = kernels_for(i);
      if (!k) continue;
      Net n;
      REQUIRE(net_build(f, *k, {}, n, error));
      for (int s = 0; s < batch; ++s) {
        net_forward(n, img.data() + size_t(s) * S * S, c.shape_dim ? shape.data() + size_t(s) * c.shape_dim : nullptr,
                    &pool);
        for (size_t b = 0; b < c.branches.size(); ++b) {
          int count = 0;
          const float* got = net_output(n, c.branches[b].name, &count);
          REQUIRE(count == c.branches[b].out);
          std::vector<float> want(static_cast<size_t>(count), 0.0f);
          train::train_net_output(t, int(b), s, want.data());
          INFO(isa_name(i) << " branch " << c.branches[b].name << " sample " << s);
          CHECK(test::nmse(got, want.data(), want.size()) < 1e-8);
        }
      }
    }
    std::remove(path.c_str());
  }
}
