#pragma once
// A persistent pool of worker threads: created once, handed work per
// parallel_for. Workers spin briefly for the next job before they sleep, so
// that the generations of one solve (a few microseconds each) can be split
// over the cores without paying a wake-up each time.
//
// fork() copies the calling thread only: in a child process a pool made
// before the fork has no workers. Its first use there starts new ones (the
// parent's handles abandoned, never joined), so that a solver made at a
// Python module's top level also runs in multiprocessing's forked workers.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace evoik::detail {

/// How many times this process is a fork()'s child of a process that had
/// loaded evoik (0 in the first process; counted by a pthread_atfork handler).
unsigned fork_count();

class ThreadPool {
 public:
  /// threads: total, the caller included; spin: how long an idle worker waits
  /// for the next job before it sleeps.
  /// Throws InputError where the system starts fewer threads.
  explicit ThreadPool(int threads, std::chrono::microseconds spin = std::chrono::microseconds{200});
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  /// Calls fn(begin, end) on contiguous ranges covering [0, count), claimed
  /// by the threads (the caller among them) as they get free; returns when
  /// all are done. Exceptions are rethrown.
  /// Not reentrant: one parallel_for at a time per pool.
  void parallel_for(int count, const std::function<void(int, int)>& fn);

 private:
  void start_workers(int threads);
  void worker_loop();
  void run_parts();
  void stop_workers();
  /// In a fork()'s child: the parent's workers abandoned (not in this
  /// process), the synchronisation state made anew; then workers of its own.
  void forget_parents_workers();
  void restart_after_fork();
  std::vector<std::thread> workers_;
  unsigned fork_count_;  // fork_count() when the workers started
  std::mutex mutex_;
  std::condition_variable wake_;
  const std::function<void(int, int)>* job_ = nullptr;
  int count_ = 0;
  int parts_ = 0;
  std::atomic<long> epoch_{0};
  std::chrono::microseconds spin_;
  std::atomic<int> next_{0};  // the next chunk to claim
  std::atomic<int> pending_{0};
  std::atomic<int> sleeping_{0};
  std::atomic<bool> stop_{false};
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace evoik::detail
