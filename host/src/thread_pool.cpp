#include "thread_pool.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <new>
#include <string>

#include <pthread.h>

#include "evoik/errors.hpp"

namespace evoik::detail {

namespace {
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}
std::atomic<unsigned> forks{0};
void count_fork() { forks.fetch_add(1, std::memory_order_relaxed); }  // (async-signal-safe: lock-free)

/// Thread handles of a parent process, kept and never touched in a fork()'s
/// child: its threads do not exist there, and glibc may give their stacks, so
/// their handles' values, to threads started later. (Reachable, not a leak.)
std::vector<std::thread>& abandoned() {
  static auto* threads = new std::vector<std::thread>;
  return *threads;
}

// registered when the library loads, not at a first use that a fork on another thread could catch half way
// (fails only out of memory: then a child's pool is not restarted, and waits as before this)
[[maybe_unused]] const int registered_at_fork = pthread_atfork(nullptr, nullptr, count_fork);
}  // namespace

unsigned fork_count() { return forks.load(std::memory_order_relaxed); }

ThreadPool::ThreadPool(int threads, std::chrono::microseconds spin) : fork_count_(fork_count()), spin_(spin) {
  start_workers(threads);
}

void ThreadPool::start_workers(int threads) {
  workers_.reserve(static_cast<size_t>(std::max(1, threads) - 1));
  try {
    for (int i = 1; i < std::max(1, threads); ++i) workers_.emplace_back([this] { worker_loop(); });
  } catch (const std::exception& e) {
    // the system refused a thread (limits, memory): stop the ones started, or
    // their destruction would terminate (or hang on the condition variable)
    stop_workers();
    throw InputError(std::to_string(threads) + " worker threads: the system started only " + std::to_string(workers_.size() + 1) +
                     " (" + e.what() + "); ask for fewer");
  }
}

void ThreadPool::forget_parents_workers() {
  for (auto& t : workers_) abandoned().push_back(std::move(t));
  workers_.clear();
  // the parent's synchronisation state, copied mid-use maybe (a condition
  // variable counting waiters that are not here): made anew, the old objects
  // ended without their destructors (pthread_cond_destroy would wait for those
  // waiters forever)
  new (&mutex_) std::mutex;
  new (&wake_) std::condition_variable;
  new (&error_mutex_) std::mutex;
  job_ = nullptr;
  error_ = nullptr;
  epoch_.store(0);  // (a worker starts waiting for epoch 1)
  pending_.store(0);
  sleeping_.store(0);
  stop_.store(false);
  fork_count_ = fork_count();
}

void ThreadPool::restart_after_fork() {
  const int threads = size();
  forget_parents_workers();
  start_workers(threads);
}

void ThreadPool::stop_workers() {
  if (fork_count_ != fork_count()) forget_parents_workers();  // a fork()'s child that never used the pool
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

ThreadPool::~ThreadPool() { stop_workers(); }

void ThreadPool::run_parts() {
  // chunks are claimed, not assigned: a core slowed down by another process
  // takes fewer of them (which thread runs a chunk does not change its result)
  for (;;) {
    const int index = next_.fetch_add(1);
    if (index >= parts_) return;
    const int begin = static_cast<int>(static_cast<long>(count_) * index / parts_);
    const int end = static_cast<int>(static_cast<long>(count_) * (index + 1) / parts_);
    try {
      if (begin < end) (*job_)(begin, end);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void ThreadPool::worker_loop() {
  long seen = 0;
  for (;;) {
    // spin for a while, then sleep until the epoch moves
    const auto until = std::chrono::steady_clock::now() + spin_;
    int spins = 0;
    while (epoch_.load() == seen && !stop_.load()) {
      cpu_relax();
      if (++spins % 64 == 0 && std::chrono::steady_clock::now() > until) {
        std::unique_lock<std::mutex> lock(mutex_);
        ++sleeping_;
        wake_.wait(lock, [&] { return stop_.load() || epoch_.load() != seen; });
        --sleeping_;
        break;
      }
    }
    if (stop_.load()) return;
    seen = epoch_.load();
    run_parts();
    pending_.fetch_sub(1);
  }
}

void ThreadPool::parallel_for(int count, const std::function<void(int, int)>& fn) {
  if (count <= 0) return;
  if (fork_count_ != fork_count()) restart_after_fork();
  if (size() == 1 || count == 1) {
    fn(0, count);
    return;
  }
  job_ = &fn;
  count_ = count;
  // a few chunks per thread: small enough to balance, large enough that
  // claiming one costs nothing next to running it
  parts_ = std::min(count, 8 * size());
  next_.store(0);
  error_ = nullptr;
  pending_.store(static_cast<int>(workers_.size()));
  epoch_.fetch_add(1);  // publishes the job (sequentially consistent)
  if (sleeping_.load() > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    wake_.notify_all();
  }
  run_parts();
  int spins = 0;
  while (pending_.load() > 0) {
    cpu_relax();
    if (++spins > 4096) std::this_thread::yield();
  }
  job_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

}  // namespace evoik::detail
