#include "base/thread_pool.h"

#include <algorithm>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
static inline void cpu_relax() { _mm_pause(); }
#elif defined(__aarch64__)
static inline void cpu_relax() { asm volatile("yield"); }
#else
static inline void cpu_relax() {}
#endif

namespace s2f {

ThreadPool::ThreadPool(int n_threads) : n_(n_threads < 1 ? 1 : n_threads) {
  for (int i = 1; i < n_; ++i) threads_.emplace_back(&ThreadPool::worker, this);
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
    generation_.fetch_add(1);
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
}

bool ThreadPool::claim_and_run(uint32_t gen, const std::function<void(int)>& fn, int n_chunks) {
  bool any = false;
  for (;;) {
    uint64_t cur = next_.load(std::memory_order_acquire);
    if (uint32_t(cur >> 32) != gen || int(uint32_t(cur)) >= n_chunks) return any;
    if (!next_.compare_exchange_weak(cur, cur + 1, std::memory_order_acq_rel)) continue;
    fn(int(uint32_t(cur)));
    done_.fetch_add(1, std::memory_order_acq_rel);
    any = true;
  }
}

void ThreadPool::run(int n_chunks, const std::function<void(int)>& fn) {
  if (n_ == 1 || n_chunks <= 1) {
    for (int i = 0; i < n_chunks; ++i) fn(i);
    return;
  }
  uint32_t gen;
  {
    std::lock_guard<std::mutex> lock(mu_);
    gen = generation_.load() + 1;
    job_ = &fn;
    job_chunks_ = n_chunks;
    done_.store(0);
    next_.store(uint64_t(gen) << 32, std::memory_order_release);
    generation_.store(gen, std::memory_order_release);
  }
  cv_.notify_all();
  claim_and_run(gen, fn, n_chunks);
  while (done_.load(std::memory_order_acquire) != n_chunks) cpu_relax();
}

void ThreadPool::worker() {
  uint32_t seen = 0;
  for (;;) {
    // Spin a little (~50 us) for the next layer's job before sleeping.
    for (int i = 0; i < 20000 && generation_.load(std::memory_order_acquire) == seen; ++i) cpu_relax();
    const std::function<void(int)>* job;
    int chunks;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || generation_.load() != seen; });
      if (stop_) return;
      seen = generation_.load();
      job = job_;
      chunks = job_chunks_;
    }
    claim_and_run(seen, *job, chunks);
  }
}

void parallel_for(ThreadPool* pool, int n, const std::function<void(int, int)>& fn) {
  if (n <= 0) return;
  const int threads = pool ? pool->size() : 1;
  if (threads == 1 || n < 2) {
    fn(0, n);
    return;
  }
  const int chunks = n < 8 * threads ? n : 8 * threads;
  pool->run(chunks, [&](int c) {
    const int b = int(long(n) * c / chunks), e = int(long(n) * (c + 1) / chunks);
    if (b < e) fn(b, e);
  });
}

void run_threads(int threads, const std::function<void(int)>& body) {
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(body, t);
  body(0);
  for (auto& th : pool) th.join();
}

void parallel_for_each(int n, int threads, const std::function<void(int)>& body) {
  std::atomic<int> next{0};
  run_threads(std::max(1, threads), [&](int) {
    for (int i; (i = next.fetch_add(1)) < n;) body(i);
  });
}

}  // namespace s2f
