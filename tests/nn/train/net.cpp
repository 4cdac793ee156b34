// nn/train/TrainNet: every backward pass against central finite differences,
// on small networks with odd sizes covering conv (strides, padding, groups),
// ReLU, max pool, FC, concat, softmax cross-entropy and the L2 loss.
//
// Measure: for each parameter tensor, over sampled entries,
//   |g - g_fd| / (|g| + |g_fd|) summed as  ||g - g_fd|| / (||g|| + ||g_fd||) < 2e-2
// (float forward, double loss, step 1e-2 relative to |w|+0.1: errors at ReLU /
// pool kinks are rare and averaged out by the norm ratio).
#include <catch2/catch.hpp>

#include <cmath>

#include "nn/train/loss.h"
#include "nn/train/train_net.h"
#include "nn/nn_test_util.h"

using namespace s2f;
using namespace s2f::nn;

namespace {

NetConfig small_gesture_like() {
  NetConfig c;
  c.kind = "gesture_cnn";
  c.input_size = 17;
  c.pool_size = 3, c.pool_stride = 2;
  // 17 -(k5 s2 p1)-> 8 -pool-> 3 ; -(k3 s1 p1, groups 2)-> 3 ; -(k2 s1 p0)-> 2
  c.convs = {{4, 5, 2, 1, 1, true, true}, {6, 3, 1, 1, 2, true, false}, {3, 2, 1, 0, 1, true, false}};
  c.fc = {7};
  c.branches = {{"class", {}, 0, 5, true}};
  return c;
}

NetConfig small_pixel_shape() {
  NetConfig c;
  c.kind = "pixel_shape_cnn";
  c.input_size = 15;
  c.shape_dim = 4;
  c.pool_size = 2, c.pool_stride = 2;
  // 15 -(k3 s2 p0)-> 7 -pool-> 3 ; -(k3 s1 p1)-> 3 -pool-> 1
  c.convs = {{5, 3, 2, 0, 1, true, true}, {4, 3, 1, 1, 1, true, true}};
  c.fc = {9};
  c.branches = {{"u", {6, 5}, 3, 4, false}, {"v", {3}, 2, 3, false}};
  return c;
}

struct problem {
  int batch = 5;
  std::vector<float> images, shapes;
  std::vector<std::vector<float>> targets;  // per branch
};

problem make_problem(const train::TrainNet& t, uint64_t seed) {
  problem p;
  const int S = t.config.input_size;
  p.images = test::random_vec(size_t(p.batch) * S * S, seed, 0, 1);
  p.shapes = test::random_vec(size_t(p.batch) * std::max(1, t.config.shape_dim), seed + 1);
  for (size_t b = 0; b < t.config.branches.size(); ++b) {
    const BranchConfig& br = t.config.branches[b];
    std::vector<float> q(size_t(p.batch) * br.out, 0.0f);
    if (br.softmax) {  // a soft target distribution per row
      auto r = test::random_vec(q.size(), seed + 10 + b, 0.1f, 1);
      for (int i = 0; i < p.batch; ++i) {
        float s = 0;
        for (int j = 0; j < br.out; ++j) s += r[i * br.out + j];
        for (int j = 0; j < br.out; ++j) q[i * br.out + j] = r[i * br.out + j] / s;
      }
    } else {
      q = test::random_vec(q.size(), seed + 10 + b);
    }
    p.targets.push_back(q);
  }
  return p;
}

// Loss of the whole batch; fills t.d_outputs.
double loss(train::TrainNet& t, const problem& p, ThreadPool* pool) {
  train::train_forward(t, p.batch, p.images.data(), t.config.shape_dim ? p.shapes.data() : nullptr, pool);
  double L = 0;
  for (size_t b = 0; b < t.config.branches.size(); ++b) {
    const BranchConfig& br = t.config.branches[b];
    if (br.softmax)
      L += train::softmax_xent(t.outputs[b].data(), p.targets[b].data(), p.batch, br.out, t.d_outputs[b].data());
    else
      L += train::l2_loss(t.outputs[b].data(), p.targets[b].data(), nullptr, p.batch, br.out, t.d_outputs[b].data());
  }
  return L;
}

void check_gradients(const NetConfig& c, int shards, bool frozen_convs) {
  train::TrainNet t;
  std::string error;
  train::TrainOptions opt;
  opt.shards = shards;
  REQUIRE(train::train_net_init(c, opt, 7, t, error));
  // Non-zero biases so ReLUs are not all balanced at 0.
  train::TrainRng rng(3);
  for (auto& q : t.params)
    if (q.dims.size() == 1)
      for (float& v : q.value) v = float(0.1 * rng.normal());
  if (frozen_convs) train::train_net_freeze(t, "conv", true);
  const problem p = make_problem(t, 11);
  ThreadPool pool(2);
  loss(t, p, &pool);
  train::train_backward(t, &pool);
  for (auto& q : t.params) {
    INFO("parameter " << q.name);
    const std::vector<float> g = q.grad;
    if (q.frozen) {
      for (float x : g) REQUIRE(x == 0.0f);
      continue;
    }
    double num = 0, den = 0;
    const size_t n = q.value.size(), step = std::max<size_t>(1, n / 40);
    for (size_t i = 0; i < n; i += step) {
      const float w = q.value[i];
      const float h = 1e-2f * (std::fabs(w) + 0.1f);
      q.value[i] = w + h;
      const double lp = loss(t, p, nullptr);
      q.value[i] = w - h;
      const double lm = loss(t, p, nullptr);
      q.value[i] = w;
      const double fd = (lp - lm) / (double(w + h) - double(w - h));
      num += (fd - g[i]) * (fd - g[i]);
      den += fd * fd + double(g[i]) * g[i];
    }
    const double rel = std::sqrt(num) / (std::sqrt(den) + 1e-12);
    CHECK(den > 0);  // the check must exercise a real gradient
    CHECK(rel < 2e-2);
  }
}

}  // namespace

TEST_CASE("TrainNet gradients match finite differences: conv stride/pad/groups, pool, fc, softmax",
          "[train]") {
  check_gradients(small_gesture_like(), 2, false);
}

TEST_CASE("TrainNet gradients match finite differences: branches, shape FC, concat, L2", "[train]") {
  check_gradients(small_pixel_shape(), 3, false);
}

TEST_CASE("TrainNet frozen convolutions get no gradient, the rest still checks", "[train]") {
  check_gradients(small_pixel_shape(), 2, true);
}

TEST_CASE("TrainNet gradients do not depend on the shard count beyond rounding", "[train]") {
  std::string error;
  train::TrainNet a, b;
  train::TrainOptions o1, o4;
  o1.shards = 1, o4.shards = 4;
  REQUIRE(train::train_net_init(small_gesture_like(), o1, 5, a, error));
  REQUIRE(train::train_net_init(small_gesture_like(), o4, 5, b, error));
  const problem p = make_problem(a, 21);
  loss(a, p, nullptr);
  loss(b, p, nullptr);
  train::train_backward(a, nullptr);
  train::train_backward(b, nullptr);
  for (size_t i = 0; i < a.params.size(); ++i)
    CHECK(test::nmse(b.params[i].grad.data(), a.params[i].grad.data(), a.params[i].grad.size()) < 1e-10);
}

TEST_CASE("losses: softmax cross-entropy and L2 values and gradients", "[train]") {
  const float z[6] = {1, 2, 3, 0, 0, 0};
  const float q[6] = {0, 0, 1, 1.f / 3, 1.f / 3, 1.f / 3};
  float dz[6];
  const double L = train::softmax_xent(z, q, 2, 3, dz);
  const double l0 = -std::log(std::exp(3.0) / (std::exp(1.0) + std::exp(2.0) + std::exp(3.0)));
  CHECK(L == Approx((l0 + std::log(3.0)) / 2).epsilon(1e-6));
  CHECK(dz[3] == Approx(0).margin(1e-7));  // uniform target at uniform output: no gradient
  CHECK(dz[2] < 0);
  const float y[2] = {1, 3}, t[2] = {0, 1}, w[2] = {1, 0.5f};
  float dy[2];
  CHECK(train::l2_loss(y, t, w, 1, 2, dy) == Approx(1 + 0.5 * 4));
  CHECK(dy[0] == Approx(2));
  CHECK(dy[1] == Approx(2));
}

TEST_CASE("TrainNet from cached conv features gives the same outputs and gradients as from images", "[train]") {
  std::string error;
  train::TrainNet a, b;
  REQUIRE(train::train_net_init(small_pixel_shape(), {}, 9, a, error));
  REQUIRE(train::train_net_init(small_pixel_shape(), {}, 9, b, error));
  train::train_net_freeze(a, "conv", true);
  train::train_net_freeze(b, "conv", true);
  const problem p = make_problem(a, 31);
  ThreadPool pool(2);
  const int f = train::train_net_feature_layer(a);
  REQUIRE(f >= 0);
  REQUIRE(a.layers[size_t(f)].op == train::LayerOp::maxpool);
  std::vector<float> feat(size_t(p.batch) * size_t(a.layers[size_t(f)].size()), -1.0f);
  train::train_features(b, p.batch, p.images.data(), feat.data(), &pool);
  loss(a, p, &pool);
  train::train_backward(a, &pool);
  train::train_forward_features(b, p.batch, feat.data(), p.shapes.data(), &pool);
  for (size_t br = 0; br < b.outputs.size(); ++br) {
    REQUIRE(b.outputs[br] == a.outputs[br]);  // the same arithmetic, bit for bit
    train::l2_loss(b.outputs[br].data(), p.targets[br].data(), nullptr, p.batch, b.config.branches[br].out,
                   b.d_outputs[br].data());
  }
  train::train_backward(b, &pool);
  double g = 0;
  for (size_t i = 0; i < a.params.size(); ++i) {
    INFO("parameter " << a.params[i].name);
    REQUIRE(b.params[i].grad == a.params[i].grad);
    for (float x : b.params[i].grad) g += std::fabs(x);
  }
  CHECK(g > 0);
}
