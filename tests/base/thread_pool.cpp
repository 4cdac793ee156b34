// The fork-join pool: every index exactly once, job after job, any thread count.
#include <catch2/catch.hpp>
#include <atomic>
#include <vector>

#include "base/thread_pool.h"

using namespace s2f;

TEST_CASE("parallel_for covers every index exactly once", "[thread_pool]") {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    for (int n : {0, 1, 2, 7, 14, 62, 1000}) {
      std::vector<std::atomic<int>> hits(static_cast<size_t>(n));
      for (auto& h : hits) h = 0;
      std::atomic<int> empty_ranges{0};  // Catch assertions are not thread-safe
      for (int rep = 0; rep < 50; ++rep)  // back-to-back jobs, as in a forward pass
        parallel_for(&pool, n, [&](int b, int e) {
          if (b >= e) empty_ranges++;
          for (int i = b; i < e; ++i) hits[size_t(i)]++;
        });
      INFO("threads " << threads << " n " << n);
      CHECK(empty_ranges == 0);
      for (auto& h : hits) CHECK(h == 50);
    }
  }
}

TEST_CASE("parallel_for without a pool runs on the caller", "[thread_pool]") {
  int calls = 0;
  parallel_for(nullptr, 10, [&](int b, int e) {
    ++calls;
    CHECK(b == 0);
    CHECK(e == 10);
  });
  CHECK(calls == 1);
}
