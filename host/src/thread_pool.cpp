#include "thread_pool.hpp"

#include <algorithm>

namespace evoik::detail {

ThreadPool::ThreadPool(int threads) {
  for (int i = 1; i < std::max(1, threads); ++i) workers_.emplace_back([this, i] { worker_loop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void ThreadPool::worker_loop(int index) {
  long seen = 0;
  for (;;) {
    const std::function<void(int, int)>* job;
    int count, parts;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || epoch_ != seen; });
      if (stop_) return;
      seen = epoch_;
      job = job_;
      count = count_;
      parts = parts_;
    }
    if (index < parts) {
      const int begin = static_cast<int>(static_cast<long>(count) * index / parts);
      const int end = static_cast<int>(static_cast<long>(count) * (index + 1) / parts);
      try {
        if (begin < end) (*job)(begin, end);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

void ThreadPool::parallel_for(int count, const std::function<void(int, int)>& fn) {
  if (count <= 0) return;
  const int parts = std::min(size(), count);
  if (parts == 1) {
    fn(0, count);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    count_ = count;
    parts_ = parts;
    pending_ = static_cast<int>(workers_.size());
    error_ = nullptr;
    ++epoch_;
  }
  wake_.notify_all();
  std::exception_ptr mine;
  try {
    const int end = static_cast<int>(static_cast<long>(count) / parts);
    fn(0, end);
  } catch (...) {
    mine = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  job_ = nullptr;
  if (mine) std::rethrow_exception(mine);
  if (error_) std::rethrow_exception(error_);
}

}  // namespace evoik::detail
