// nn/train/checkpoint: a run interrupted and resumed from its checkpoint
// continues bit for bit as the uninterrupted run; bad checkpoints are refused.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>

#include "nn/train/adam.h"
#include "nn/train/checkpoint.h"
#include "nn/train/loss.h"
#include "nn/train/sgd.h"
#include "nn/train/train_net.h"
#include "base/source_dirs.h"

using namespace s2f;
using namespace s2f::nn;

namespace {

NetConfig tiny() {
  NetConfig c;
  c.kind = "gesture_cnn";
  c.input_size = 11;
  c.convs = {{3, 3, 2, 1, 1, true, true}, {5, 3, 1, 1, 1, true, false}};
  c.fc = {6};
  c.branches = {{"class", {}, 0, 4, true}};
  return c;
}

// One training step whose data comes from the state's RNG (as a real run's shuffle does).
void step(train::TrainNet& t, train::TrainState& s, ThreadPool* pool, bool adam = false) {
  const int batch = 7, S = 11;
  std::vector<float> img(size_t(batch) * S * S), q(size_t(batch) * 4, 0.0f);
  for (float& x : img) x = s.rng.uniform() < 0.2 ? 1.0f : 0.0f;
  for (int b = 0; b < batch; ++b) q[size_t(b) * 4 + (s.rng.next() % 4)] = 1;
  train::train_forward(t, batch, img.data(), nullptr, pool);
  train::softmax_xent(t.outputs[0].data(), q.data(), batch, 4, t.d_outputs[0].data());
  train::train_backward(t, pool);
  if (adam)
    train::adam_step(t, {}, 0.01f, s.step + 1, pool);
  else
    train::sgd_step(t, {}, 0.05f, pool);
  ++s.step;
}

}  // namespace

TEST_CASE("checkpoint resume continues bit-identically, under SGD and Adam", "[train]") {
  for (const bool adam : {false, true}) {
    INFO((adam ? "adam" : "sgd"));
    std::string error;
    ThreadPool pool(2);
    train::TrainNet a;
    REQUIRE(train::train_net_init(tiny(), {}, 9, a, error));
    train::TrainState sa;
    sa.rng = train::TrainRng(42);
    for (int i = 0; i < 5; ++i) step(a, sa, &pool, adam);
    const std::string path = s2f::binary_dir() + "/train_ckpt_test.s2fw";
    sa.counters["epoch"] = 3;
    REQUIRE(train::checkpoint_save(a, sa, path, error));
    for (int i = 0; i < 5; ++i) step(a, sa, &pool, adam);

    // A fresh process: a net initialised from another seed, resumed from the file.
    train::TrainNet b;
    REQUIRE(train::train_net_init(tiny(), {}, 1234, b, error));
    train::TrainState sb;
    REQUIRE(train::checkpoint_load(path, b, sb, error));
    CHECK(sb.step == 5);
    CHECK(sb.counters.at("epoch") == 3);
    for (int i = 0; i < 5; ++i) step(b, sb, nullptr, adam);  // other thread count, same bits
    REQUIRE(sb.step == sa.step);
    for (size_t p = 0; p < a.params.size(); ++p) {
      INFO(a.params[p].name);
      CHECK(std::memcmp(a.params[p].value.data(), b.params[p].value.data(), a.params[p].value.size() * 4) == 0);
      CHECK(std::memcmp(a.params[p].momentum.data(), b.params[p].momentum.data(), a.params[p].value.size() * 4) == 0);
      REQUIRE(a.params[p].second.size() == (adam ? a.params[p].value.size() : 0));
      REQUIRE(b.params[p].second.size() == a.params[p].second.size());
      CHECK(a.params[p].second == b.params[p].second);
    }
    std::remove(path.c_str());
  }
}

TEST_CASE("checkpoint_load refuses a truncated file, another network and plain weights", "[train]") {
  std::string error;
  train::TrainNet a;
  REQUIRE(train::train_net_init(tiny(), {}, 9, a, error));
  train::TrainState s;
  const std::string path = s2f::binary_dir() + "/train_ckpt_bad.s2fw";
  REQUIRE(train::checkpoint_save(a, s, path, error));
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(path + ".cut", std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size() / 2));
  }
  const std::vector<float> before = a.params[0].value;
  CHECK_FALSE(train::checkpoint_load(path + ".cut", a, s, error));
  CHECK(!error.empty());
  NetConfig other = tiny();
  other.fc = {7};
  train::TrainNet b;
  REQUIRE(train::train_net_init(other, {}, 9, b, error));
  CHECK_FALSE(train::checkpoint_load(path, b, s, error));
  CHECK(error.find("does not match") != std::string::npos);
  REQUIRE(train::train_net_save_weights(a, path + ".w", error));
  CHECK_FALSE(train::checkpoint_load(path + ".w", a, s, error));
  CHECK(error.find("not a training checkpoint") != std::string::npos);
  CHECK(a.params[0].value == before);
  for (const char* suffix : {"", ".cut", ".w"}) std::remove((path + suffix).c_str());
}
