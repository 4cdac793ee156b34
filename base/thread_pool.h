// A tiny fork-join pool: the caller plus n-1 workers share one job cut into
// chunks that each thread claims from an atomic counter. A worker that the OS
// has not scheduled (the 2 cores are shared) costs nothing: the caller claims
// the chunks itself and only waits for chunks a worker actually took.
// Workers spin briefly between jobs (a forward pass issues one job per layer,
// microseconds apart), then sleep on a condition variable.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace s2f {

class ThreadPool {
 public:
  explicit ThreadPool(int n_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return n_; }
  // Runs fn(chunk) for every chunk in [0, n_chunks) across the threads and
  // returns when all are done.
  void run(int n_chunks, const std::function<void(int chunk)>& fn);

 private:
  void worker();
  bool claim_and_run(uint32_t gen, const std::function<void(int)>& fn, int n_chunks);
  int n_;
  std::vector<std::thread> threads_;
  std::mutex mu_;
  std::condition_variable cv_;
  const std::function<void(int)>* job_ = nullptr;
  int job_chunks_ = 0;
  // (generation << 32) | next chunk: a claim is a CAS, so a late worker can
  // never take a chunk of a later job with an earlier job's function.
  std::atomic<uint64_t> next_{0};
  std::atomic<uint32_t> generation_{0};
  std::atomic<int> done_{0};
  bool stop_ = false;
};

// Splits [0, n) into non-empty contiguous ranges (a few per thread); fn(begin, end) per
// range. A null pool runs everything on the caller.
void parallel_for(ThreadPool* pool, int n, const std::function<void(int, int)>& fn);

// Runs body(t) for t in [0, threads) at once, t = 0 on the caller, and joins:
// for work split by thread (fixed shares, so results do not depend on timing).
void run_threads(int threads, const std::function<void(int t)>& body);

// Runs body(i) for every i in [0, n) on `threads` threads, indices handed out
// in turn (results must depend on i only, not on which thread ran it).
void parallel_for_each(int n, int threads, const std::function<void(int i)>& body);

}  // namespace s2f
