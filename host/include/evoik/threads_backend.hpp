#pragma once
#include <memory>
#include <string>

#include "evoik/backend.hpp"

namespace evoik {

/// The C++ reference backend: the kernels' per-child math compiled as C++,
/// run by a persistent pool of worker threads, in double precision (packs of
/// 4 lanes) unless KernelConfig::precision is Float (packs of 8 floats, the
/// float kernels' arithmetic). Results do not depend on the thread count.
class ThreadsBackend : public Backend {
 public:
  /// The most workers a backend takes (far more than any machine's cores:
  /// more threads than cores only add switching).
  static constexpr int kMaxThreads = 1024;
  /// threads = 0: std::thread::hardware_concurrency(). Outside 0 to
  /// kMaxThreads: an InputError.
  explicit ThreadsBackend(int threads = 0);
  /// The InputError "WHAT: expected 0 (all cores) to 1024 worker threads,
  /// found N" where `threads` is outside 0 to kMaxThreads.
  static void check_thread_count(int threads, const std::string& what);
  ~ThreadsBackend() override;
  ThreadsBackend(const ThreadsBackend&) = delete;
  ThreadsBackend& operator=(const ThreadsBackend&) = delete;

  std::string name() const override { return "threads"; }
  std::string description() const override;
  void configure(const RobotModel& robot, const KernelConfig& config) override;
  void load(const std::vector<ProblemSetup>& problems) override;
  void evaluate(const GenerationRequest& request, std::vector<ChildError>& errors) override;
  std::vector<Eigen::VectorXd> gather_joints(
      const std::vector<std::pair<int, int>>& slot_child) override;
  /// On the backend's workers (the caller among them).
  void host_parallel_for(int count, const std::function<void(int, int)>& fn) override;
  int threads() const;
  /// KernelConfig::precision (after configure()).
  Precision precision() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace evoik
