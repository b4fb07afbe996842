#pragma once
// A persistent pool of worker threads: created once, woken per parallel_for.
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace evoik::detail {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);  ///< total threads including the caller
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  /// Calls fn(begin, end) on contiguous ranges covering [0, count), the caller
  /// taking one of them; returns when all are done. Exceptions are rethrown.
  void parallel_for(int count, const std::function<void(int, int)>& fn);

 private:
  void worker_loop(int index);
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int, int)>* job_ = nullptr;
  int count_ = 0;
  int parts_ = 0;
  long epoch_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace evoik::detail
