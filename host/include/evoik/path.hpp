#pragma once
// Paths: a sequence of tool targets solved in order, each from the answer to
// the one before, so that the joints move continuously along the path (what a
// planner asks when it turns a Cartesian path into a joint path).
//
// Each waypoint is solved from the previous answer; a revolute joint's value
// is then moved by whole turns (the same pose) to lie nearest the previous
// one: any number of turns for a continuous joint, so that its value passes
// +-180 deg without a jump, within the limits where a joint's range exceeds a
// turn (the Puma's J6, the UR5's joints; a joint a hair past a limit after
// the turn is clamped to it where the pose stays within the tolerances, by the
// reference FK). Where the answer still jumps
// (a joint moves more than the allowed step), the waypoint is solved again
// asking for several solutions nearest the previous answer (SolverOptions::
// solutions, nearest_first), and the nearest is taken. A waypoint whose answer
// still jumps is marked as a discontinuity: the path has no continuous joint
// motion there within the search (a branch change, a limit, a singularity).
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <vector>

#include "evoik/backend.hpp"
#include "evoik/robot_model.hpp"
#include "evoik/solver.hpp"

namespace evoik {

struct PathOptions {
  /// The most a joint may move between waypoints: radians (revolute) and
  /// metres (prismatic). Continuous revolute joints are measured modulo a turn.
  double max_step_rad = 30.0 * M_PI / 180.0;
  double max_step_m = 0.1;
  /// Solutions searched, nearest first, where the answer from the previous
  /// waypoint's joints jumps (2 to 64); their generations as
  /// SolverOptions::solution_generations.
  int search_solutions = 8;
  int search_generations = 50;
  /// Throws InputError naming the offending field.
  void validate() const;
};

struct PathPoint {
  /// The answer (joints SI). Where searched: the search's solution that moves
  /// least, the search's solutions, and the generations of both solves.
  Result result;
  /// Converged, and no joint moved more than the allowed step from the
  /// previous converged answer (or the start).
  bool continuous = true;
  bool searched = false;  ///< the nearest-solutions search ran
  int step_joint = -1;    ///< the joint that moved most, 0-based (-1: none moved)
  double step = 0;        ///< how far it moved: radians (revolute) or metres (prismatic)
};

/// Solves paths. The solver's options apply to every waypoint (their
/// `solutions` must be 1); the search runs on a second solver, built on first
/// use from `make_backend`. Waypoint i is problem id i of both.
class PathSolver {
 public:
  PathSolver(RobotModel robot, SolverOptions options, std::function<std::unique_ptr<Backend>()> make_backend,
             PathOptions path = {});
  ~PathSolver();
  PathSolver(PathSolver&&) noexcept;
  PathSolver& operator=(PathSolver&&) noexcept;

  /// The waypoints in order, from `start` (SI; empty: the robot's home):
  /// restart(start), then next() for each.
  std::vector<PathPoint> solve(const std::vector<Eigen::Isometry3d>& waypoints, const Eigen::VectorXd& start = {});
  /// A new path from `start` (SI; empty: the robot's home). Throws InputError
  /// for a start of the wrong size or outside the limits.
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
  /// The backend's description (of the first solver).
  std::string backend_description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The joint of `to` that moved most from `from`, and how far in units of its
/// allowed step (radians over max_step_rad, metres over max_step_m; continuous
/// revolute joints modulo a turn): {-1, 0} where none moved.
std::pair<int, double> largest_step(const RobotModel& robot, const Eigen::VectorXd& from, const Eigen::VectorXd& to,
                                    const PathOptions& options);

/// `q` with its revolute joints moved by whole turns (the same pose) to lie
/// nearest `previous`: by any number of turns for a continuous joint; within
/// the limits for a joint whose range exceeds a turn, where a value past a
/// limit by at most slack_rad counts as at the limit (and is clamped to it:
/// an answer found a hair beyond the other side of a turn). Other joints are
/// left as they are.
Eigen::VectorXd nearest_turns(const RobotModel& robot, const Eigen::VectorXd& previous, Eigen::VectorXd q, double slack_rad = 0);

}  // namespace evoik
