#pragma once
// Shared pieces of evoik-bench: targets, backends, tolerances, timing,
// progress on stderr and output files.
#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "evoik/backend.hpp"
#include "evoik/robot_model.hpp"
#include "evoik/solver.hpp"

namespace evoik::bench {

/// The paper's four robots (Table I) and the peers' extra three.
const std::vector<std::string>& paper_robots();
const std::vector<std::string>& peer_robots();

/// A reachable target: random joints within the limits and their FK.
struct Target {
  Eigen::VectorXd joints;      ///< SI
  Eigen::Isometry3d pose;      ///< T_base_tool, metres
};

/// `count` targets from random joints, uniform within each joint's limits
/// (continuous revolute joints: uniform in (-pi, pi]). Deterministic: the
/// stream depends only on `seed` and the robot's name (FNV-1a), so every
/// experiment and every solver sees the same targets for the same seed.
std::vector<Target> make_targets(const RobotModel& robot, int count, std::uint64_t seed);
/// One configuration drawn as make_targets draws each (rng advanced by dof() draws).
Eigen::VectorXd random_joints(const RobotModel& robot, std::mt19937_64& rng);
std::uint64_t fnv1a(const std::string& s);

/// A pair of tolerances.
struct Tolerance {
  double position_mm = 1.0;
  double orientation_deg = 0.5;
  std::string label() const;  ///< e.g. "1mm/0.5deg", "1e-5m/1e-5rad"
};
Tolerance paper_tolerance();  ///< 1 mm / 0.5 deg
Tolerance tight_tolerance();  ///< TRAC-IK's 1e-5 m / 1e-5 rad

/// Position (mm) and orientation (deg) error of q's tool pose against target,
/// computed with the double-precision Eigen reference (evoik::tool_pose).
struct PoseError {
  double position_mm = 0;
  double orientation_deg = 0;
};
PoseError pose_error(const RobotModel& robot, const Eigen::VectorXd& q, const Eigen::Isometry3d& target);
/// Within both tolerances (with a 0.1 % slack for float-precision backends).
bool within(const PoseError& e, const Tolerance& tol);
/// Revolute joints may be off by whole turns (solvers that ignore limits):
/// shifts each one by multiples of 2 pi into its limits where possible, then
/// checks the limits.
bool within_limits_mod_2pi(const RobotModel& robot, const Eigen::VectorXd& q);
/// An answer's limits check: exact where its solver keeps to the limits,
/// else modulo whole turns (KDL's LMA ignores them, and an answer a turn off
/// is the same configuration).
bool answer_within_limits(const RobotModel& robot, const Eigen::VectorXd& q, bool solver_respects_limits);

/// Which backend an experiment runs on.
struct BackendChoice {
  std::string kind = "threads";   ///< threads | opencl
  std::string device;             ///< OpenCL device selector ("" = the backend's default)
  std::string precision;  ///< float | double; empty: each backend's default (OpenCL float, threads double)
};
/// True when evoik was built with the OpenCL backend and its header exists.
bool opencl_built();
/// A new backend. threads: worker count (0 = all cores; ignored by OpenCL).
/// Throws evoik::DeviceError when OpenCL is asked for and unusable.
std::unique_ptr<Backend> make_backend(const BackendChoice& choice, int threads);
/// Solver options for a choice (precision follows the backend).
/// "24 (paper) and 16 (evoik)": each method's default m, for titles.
std::string default_populations_text();
SolverOptions base_options(const BackendChoice& choice, Method method, std::uint64_t seed);
/// "opencl: <description>" or "none (<reason>)"; never throws.
std::string probe_opencl(const BackendChoice& choice);

/// Problems for solve_batch: targets[i % targets.size()] with id first_id + i.
/// targets x seeds problems, trial (t, s) with id t * seeds + s.
std::vector<ProblemSetup> trial_problems(const std::vector<Target>& targets, int seeds, const Eigen::VectorXd& home);
std::vector<ProblemSetup> make_problems(const std::vector<Target>& targets, std::size_t count,
                                        const Eigen::VectorXd& start, std::uint32_t first_id = 0);

/// Monotonic microseconds.
inline double now_us() {
  using namespace std::chrono;
  return static_cast<double>(duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count()) * 1e-3;
}

/// Progress lines on stderr: one line when a task starts and one when it ends;
/// on a terminal also a live counter. Silent with set_quiet(true).
class Progress {
 public:
  Progress(std::string task, std::size_t total);
  ~Progress();
  void step(std::size_t n = 1);
  void finish();
  static void set_quiet(bool q);
  static bool quiet();

 private:
  std::string task_;
  std::size_t total_, done_ = 0;
  double start_us_, last_print_us_ = 0;
  bool finished_ = false;
};
/// A free-form note on stderr (unless quiet).
void note(const std::string& text);

/// Output directory handling: creates DIR (and parents); writes a file there.
void ensure_dir(const std::string& dir);
void write_file(const std::string& dir, const std::string& name, const std::string& content);
std::string join_path(const std::string& dir, const std::string& name);

/// CSV cell for text: as it is, or in double quotes (inner quotes doubled,
/// RFC 4180) where it holds a comma, a quote or a line break.
std::string csv_text(const std::string& s);
/// CSV cell for a number: empty for NaN, else full precision.
std::string csv_num(double v);
/// JSON number or null for NaN/inf.
nlohmann::json json_num(double v);

}  // namespace evoik::bench
