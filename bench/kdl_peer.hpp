#pragma once
// Orocos KDL as a peer: ChainIkSolverPos_LMA and ChainIkSolverPos_NR_JL on a
// KDL::Chain built from the same evoik::RobotModel (optional: without KDL the
// functions report that the peer is not built).
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"
#include "evoik/robot_model.hpp"

namespace evoik::bench {

/// An IK solver that is not evoik, solving one target at a time from a start.
class PeerSolver {
 public:
  virtual ~PeerSolver() = default;
  virtual std::string name() const = 0;
  /// Writes its answer to q_out (SI) and returns the solver's own status
  /// (true = it reports success). Callers verify q_out with evoik::tool_pose.
  virtual bool solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& start, Eigen::VectorXd& q_out) = 0;
  /// Whether the solver keeps joints inside the limits (success then also
  /// requires the answer to be within them).
  virtual bool respects_limits() const = 0;
  /// How eps and the iteration budget were set, for the report.
  virtual std::string settings() const = 0;
};

/// True when evoik-bench was built with Orocos KDL.
bool kdl_built();
/// KDL's version string, or "KDL: not built".
std::string kdl_description();
/// LMA and NR_JL for the robot at a tolerance; empty when KDL is not built.
/// max_iterations: the iteration budget of each solve.
std::vector<std::unique_ptr<PeerSolver>> make_kdl_solvers(const RobotModel& robot, const Tolerance& tol,
                                                          int max_iterations);
/// Each of them alone; null when KDL is not built.
std::unique_ptr<PeerSolver> make_kdl_lma(const RobotModel& robot, const Tolerance& tol, int max_iterations);
std::unique_ptr<PeerSolver> make_kdl_nr_jl(const RobotModel& robot, const Tolerance& tol, int max_iterations);

/// KDL's LMA for the position alone (rotation weights 0, eps = tol_pos); null
/// when KDL is not built.
std::unique_ptr<PeerSolver> make_kdl_position_solver(const RobotModel& robot, const Tolerance& tol, int max_iterations);
/// KDL's forward kinematics of the chain built from the robot (tests); throws
/// evoik::Error when KDL is not built.
Eigen::Isometry3d kdl_tool_pose(const RobotModel& robot, const Eigen::VectorXd& q);

}  // namespace evoik::bench
