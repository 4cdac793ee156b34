// Small helpers the long-running engine jobs (training, data, evaluation) share.
#pragma once
#include <algorithm>
#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace s2f::engine {

// Runs body(i) for every i in [0, n) on `threads` threads, indices handed out
// in turn (results must depend on i only, not on which thread ran it).
template <class F>
void parallel_for(int n, int threads, F&& body) {
  std::atomic<int> next{0};
  auto work = [&]() {
    for (int i; (i = next.fetch_add(1)) < n;) body(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

bool file_exists(const std::string& path);
// Seconds as h:mm:ss for progress lines ("?" when unknown or absurd).
std::string format_hms(double seconds);

}  // namespace s2f::engine
