#pragma once
// Reachability maps: a grid of cubes (voxels) over a box in the base frame,
// and at each voxel's centre a fixed set of tool orientations, each solved as
// an inverse-kinematics target. A voxel's count of orientations reached is its
// reachability (Zacharias et al.'s "reachability index" is that count over the
// set's size).
//
// Every target is a problem of the Solver, so a map is as right as the solver
// is: a count is a lower bound (a target the solver did not reach within its
// generation cap may still be reachable), and every target counted reached has
// an answer within the solver's tolerances.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "evoik/backend.hpp"
#include "evoik/robot_model.hpp"

namespace evoik {

class Solver;

/// The most voxels a grid may hold, the most targets a map may solve
/// (voxels times orientations: a problem's id is voxel * orientations + k),
/// and the most orientations per voxel (directions times rolls).
inline constexpr std::int64_t kMaxReachVoxels = (std::int64_t{1} << 31) - 1;
inline constexpr std::int64_t kMaxReachTargets = std::int64_t{1} << 32;
inline constexpr int kMaxReachOrientations = 100000;
inline constexpr int kMaxReachDirections = kMaxReachOrientations;
inline constexpr int kMaxReachRolls = 3600;

/// The tool orientations tried at every voxel centre, base frame:
/// - Full: `directions` tool z axes spread over the sphere, each turned about
///   itself to `rolls` evenly spaced angles (directions * rolls rotations);
/// - ZAxis: the directions alone (a target's rotation about its z axis is free);
/// - None: one, the identity (position only); directions and rolls are not read.
/// Direction i of D is (sin t cos p, sin t sin p, cos t) with cos t = 1 - 2i/(D-1)
/// and p = i times the golden angle (a spherical Fibonacci spiral that holds
/// both poles: the tool straight up first, straight down last); one direction
/// is straight down. Its rotation is Rz(p) Ry(t) Rz(2 pi r / rolls), r = 0..rolls-1.
/// Throws InputError for directions outside 1..kMaxReachDirections, rolls
/// outside 1..kMaxReachRolls, more than kMaxReachOrientations in all, or
/// rolls > 1 without Full.
std::vector<Eigen::Matrix3d> reach_orientations(Orientation mode, int directions, int rolls);

/// Cubes of one edge covering a box, centred on it, x varying fastest, then y, then z.
class ReachGrid {
 public:
  /// The box [lo, hi] (metres, base frame; lo <= hi, each coordinate within
  /// kMaxTargetDistance) and the edge (metres, > 0): ceil(extent / voxel)
  /// cubes per axis (at least 1). Throws InputError naming what is wrong, or
  /// where the grid would exceed kMaxReachVoxels.
  ReachGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double voxel);
  /// The cube of half-edge B = robot.reach_bound() about the D-H table's
  /// frame 0 (the base origin, unless the robot has a base). Throws
  /// InputError where the reach is unbounded (a prismatic joint without
  /// limits) or B is beyond kMaxTargetDistance: give the box then.
  static ReachGrid around(const RobotModel& robot, double voxel);

  const Eigen::Vector3d& lo() const { return lo_; }
  const Eigen::Vector3d& hi() const { return hi_; }
  double voxel() const { return voxel_; }
  const Eigen::Vector3i& counts() const { return counts_; }
  std::int64_t size() const { return static_cast<std::int64_t>(counts_[0]) * counts_[1] * counts_[2]; }
  /// (ix, iy, iz) of voxel `index` (0 .. size()-1).
  Eigen::Vector3i cell(std::int64_t index) const;
  /// The centre of voxel `index`, metres.
  Eigen::Vector3d centre(std::int64_t index) const;

 private:
  Eigen::Vector3d lo_, hi_;
  double voxel_ = 0;
  Eigen::Vector3i counts_ = Eigen::Vector3i::Ones();
};

struct ReachOptions {
  int directions = 26;  ///< tool z axes per voxel (Full, ZAxis)
  int rolls = 1;        ///< turns about each axis (Full)
  /// Targets per Solver::solve_batch call (whole voxels; at least one voxel);
  /// 0: the backend's preferred batch. Memory is bounded by it, or by one
  /// voxel's orientations (at most kMaxReachOrientations) where they are more.
  int chunk = 0;
  Eigen::VectorXd start;  ///< SI joints every target starts from; empty: the robot's home
};

/// One voxel of a map.
struct ReachCell {
  std::int64_t index = 0;
  Eigen::Vector3i cell = Eigen::Vector3i::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< metres, base frame
  int tried = 0;    ///< orientations solved: all of them, or 0 where the centre is beyond the reach bound
  int reached = 0;  ///< orientations the solver converged on
};

struct ReachSummary {
  std::int64_t voxels = 0;          ///< in the grid
  std::int64_t voxels_tried = 0;    ///< within the reach bound, so solved
  std::int64_t voxels_reached = 0;  ///< with at least one orientation reached
  std::int64_t targets_tried = 0;
  std::int64_t targets_reached = 0;
  std::int64_t generations = 0;     ///< summed over the targets tried
  int orientations = 0;             ///< per voxel
  double seconds = 0;               ///< in Solver::solve_batch
};

/// "expected at most kMaxReachTargets targets (voxels x orientations), found
/// V x K" where the grid and its orientations are too many to number; empty
/// otherwise (map_reach refuses such a map).
std::string reach_size_problem(const ReachGrid& grid, std::size_t orientations);

/// Solves every orientation of reach_orientations(solver.options().orientation,
/// ...) at every voxel centre of `grid` and hands `sink` each voxel in index
/// order. A voxel whose centre is beyond the robot's reach bound (by more than
/// the position tolerance) is not solved: no answer could converge there. The
/// answers do not depend on the chunk or the thread count: target k of voxel v
/// is problem id v * orientations + k. Throws InputError beyond
/// kMaxReachTargets or for a bad start, before `sink` is called; what
/// solve_batch and `sink` throw.
ReachSummary map_reach(Solver& solver, const ReachGrid& grid, const ReachOptions& options,
                       const std::function<void(const ReachCell&)>& sink);

}  // namespace evoik
