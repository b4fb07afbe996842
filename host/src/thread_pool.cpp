#include "thread_pool.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <string>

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
}  // namespace

ThreadPool::ThreadPool(int threads, std::chrono::microseconds spin) : spin_(spin) {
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

void ThreadPool::stop_workers() {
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
