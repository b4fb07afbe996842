#pragma once
// Paths: a sequence of tool targets solved in order, each from the answer to
// the one before, so that the joints move continuously along the path (what a
// planner asks when it turns a Cartesian path into a joint path).
//
// Each waypoint is solved from the previous answer; a revolute joint's value
// is then moved by whole turns (the same pose) to lie nearest the previous
// one (unwind_turns). Where a joint still moves more than the allowed step,
// the waypoint is solved again asking for several solutions nearest the
// previous answer (SolverOptions::solutions, SolutionOrder::Nearest), and the answer is
// the candidate that moves least: a continuous one (no joint beyond its step)
// before any other, then the smallest move over all joints (the sum of each
// joint's move over its allowed step: a wrist turned back beats the whole arm
// swung round). A waypoint whose answer
// still jumps is marked as a discontinuity: the path has no continuous joint
// motion there that the search found (a branch change forced by a limit or a
// singularity, or a redundant arm's drift along its self-motion into a limit).
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <vector>

#include "evoik/backend.hpp"
#include "evoik/robot_model.hpp"
#include "evoik/solver.hpp"

namespace evoik {

/// What a path does with a redundant task (more joints than the task's
/// dimensions: a 7-joint arm, or any arm where the orientation is partly or
/// wholly free), where the joints could follow the target many ways.
enum class Redundancy {
  /// Each waypoint's answer is the solver's nearest one: the least motion.
  /// Along a long or cyclic path it drifts along the self-motion, and may
  /// run into a limit, where the path must change branch.
  None,
  /// After each waypoint, the answer is moved along the self-motion (the
  /// task Jacobian's null space: the same pose) toward the middle of the
  /// limited joints' ranges (Liegeois' gradient projection), and the pose
  /// corrected back onto the target by Newton steps of the reference
  /// kinematics (toward_mid_range). Kept where it stays continuous (or makes
  /// a jump no larger); else the solver's answer stands. A local rule: it
  /// keeps cyclic paths repeatable and joints off their limits, but it can
  /// steer a path toward a jump later that the least motion would not meet.
  MidRange,
};

struct PathOptions {
  /// The most a joint may move between waypoints: radians (revolute) and
  /// metres (prismatic). Continuous revolute joints are measured modulo a turn.
  double max_step_rad = 0.52359877559829882;  ///< 30 degrees
  double max_step_m = 0.1;
  /// Solutions searched, nearest first, where the answer from the previous
  /// waypoint's joints jumps (2 to 64), and the generations the search runs
  /// after its first solution (SolverOptions::solution_generations).
  int search_solutions = 8;
  int search_generations = 50;
  Redundancy redundancy = Redundancy::MidRange;
  /// The fraction of the way to the middle of the limits (in the null space,
  /// each joint measured in half ranges) taken per waypoint, in (0, 1]; a
  /// joint moves at most half its allowed step for it.
  double redundancy_gain = 0.1;
  /// Throws InputError naming the offending field.
  void validate() const;
};

/// How far joints moved between two configurations, against the allowed step.
struct Step {
  int joint = -1;      ///< the joint that moved most for its allowed step, 0-based; -1: none moved (or not measured)
  double amount = 0;   ///< how far that joint moved: radians (revolute) or metres (prismatic)
  double ratio = 0;    ///< amount over its allowed step: 1 or less is continuous
  double norm = 0;     ///< the sum over the joints of each one's move over its allowed step (the search
                       ///< compares candidates by arm_sweep, not by this)
};

struct PathPoint {
  /// The answer (joints SI; generations of both solves where searched).
  /// Converged: `solutions` holds the candidates, the answer first (as moved
  /// by Redundancy::MidRange), then the plain solve's answer (where the
  /// search's won) and the search's others, each unwound by whole turns as
  /// the answer is.
  Result result;
  /// Converged, and no joint moved more than its allowed step from the
  /// previous converged answer (or the start given to restart()).
  bool continuous = true;
  bool searched = false;  ///< the nearest-solutions search ran
  /// From the previous converged answer, or the start given to restart();
  /// not measured (joint -1) for a waypoint that did not converge, or for the
  /// first waypoint where restart() was given no start.
  Step step;
};

/// Solves paths. The solver's options apply to every waypoint (their
/// `solutions` must be 1); the search runs on a second solver, built on first
/// use from `make_backend`. Waypoint i is problem id i of both. A time limit
/// (SolverOptions::time_limit_s) is each waypoint's: the search gets what the
/// first solve left of it, and does not run where nothing is left.
class PathSolver {
 public:
  PathSolver(RobotModel robot, SolverOptions options, std::function<std::unique_ptr<Backend>()> make_backend,
             PathOptions path = {});
  ~PathSolver();
  PathSolver(PathSolver&&) noexcept;
  PathSolver& operator=(PathSolver&&) noexcept;

  /// The waypoints in order, from `start` (SI; empty: the robot's home):
  /// restart(start), then next() for each. Every waypoint is checked with
  /// target_tolerance_problem before any is solved (InputError "waypoint K: ...").
  std::vector<PathPoint> solve(const std::vector<Eigen::Isometry3d>& waypoints, const Eigen::VectorXd& start = {});
  /// A new path from `start` (SI). Empty: the first waypoint is solved from
  /// the robot's home and has no step to measure (nothing is known of where
  /// the robot is). Throws InputError for a start of the wrong size or
  /// outside the limits.
  void restart(const Eigen::VectorXd& start = {});
  /// The path's next waypoint (T_base_tool, metres), solved from the last
  /// converged answer (or the start): a waypoint that does not converge keeps
  /// its best pose in the result, and the next one starts from the last
  /// converged answer, its step measured from there too. The k-th waypoint
  /// since restart() is problem id k.
  PathPoint next(const Eigen::Isometry3d& waypoint);

  const RobotModel& robot() const;
  const SolverOptions& options() const;
  const PathOptions& path_options() const;
  /// Solver::target_tolerance_problem of the waypoints' solver: for a robot
  /// without a reach bound, a tolerance finer than its backend's precision
  /// resolves that far out; "" otherwise. For callers that check a whole path
  /// before solving any of it (next() throws InputError for such a waypoint).
  std::string target_tolerance_problem(const Eigen::Isometry3d& waypoint) const;
  /// Solver::set_stop_check for both solvers: once `stop` says true, the
  /// waypoint in progress ends (Status::Stopped, its best pose; a search in
  /// progress keeps the solutions found, and the plain answer stands where it
  /// found none), and each next() after it is its start (the last converged
  /// answer), Status::Stopped, with no generation run.
  void set_stop_check(std::function<bool()> stop);
  /// The backend's description (of the first solver).
  std::string backend_description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// How far the joints moved from `from` to `to`, for the allowed steps of
/// `options` (continuous revolute joints modulo a turn).
Step largest_step(const RobotModel& robot, const Eigen::VectorXd& from, const Eigen::VectorXd& to, const PathOptions& options);

/// How far the arm sweeps from `from` to `to` (m), to first order: each
/// joint's move times the distance of the tool point from its axis at `from`
/// (the length of its column of the geometric Jacobian's position rows), a
/// revolute joint's plus a tenth of the chain's fixed lengths per radian, so
/// that turning a joint whose axis runs through the tool point is not free.
/// A path's search takes a continuous candidate before any other, and among
/// those it prefers (the continuous ones, or where every candidate jumps, all)
/// the one that sweeps least: a wrist turned back by a whole turn before the
/// shoulder and elbow swung round.
double arm_sweep(const RobotModel& robot, const Eigen::VectorXd& from, const Eigen::VectorXd& to);

/// What PathSolver does with Redundancy::MidRange to each waypoint's answer:
/// `solution` moved along the self-motion of the task (`options.orientation`)
/// toward the middle of its limited joints' ranges (the limits the solver
/// keeps: revolute ones only with `options.joint_limits`) by
/// `path.redundancy_gain` of the way, then corrected onto `target` by up to
/// four Newton steps of the reference kinematics (each step at most a quarter
/// of a joint's allowed step; a joint a step would take past a limit is held
/// and the step taken without it). Returns whether it moved: the moved joints
/// are kept, with the reference FK's errors, only where they are within both
/// tolerances and the limits, as close to the target as the solution was (or
/// within 1e-6 mm and deg), nearer the middle of the limits (the sum of
/// squares in half ranges), and no joint more than half its allowed step from
/// the solution. A task without redundancy (6 joints, the whole pose) or a
/// robot without limited joints does not move. It takes five evaluations of
/// the reference kinematics at most (a few microseconds), outside the solver's
/// time limit.
bool toward_mid_range(const RobotModel& robot, const SolverOptions& options, const PathOptions& path, const Eigen::Isometry3d& target,
                      Solution& solution);

}  // namespace evoik
