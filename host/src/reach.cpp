#include "evoik/reach.hpp"

#include <algorithm>
#include <chrono>
#include <cfloat>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "evoik/errors.hpp"
#include "evoik/solver.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik {

std::vector<Eigen::Matrix3d> reach_orientations(Orientation mode, int directions, int rolls) {
  if (mode == Orientation::None) return {Eigen::Matrix3d::Identity()};
  if (directions < 1 || directions > kMaxReachDirections)
    throw InputError("directions: expected 1 to " + std::to_string(kMaxReachDirections) + ", found " + std::to_string(directions));
  if (rolls < 1 || rolls > kMaxReachRolls)
    throw InputError("rolls: expected 1 to " + std::to_string(kMaxReachRolls) + ", found " + std::to_string(rolls));
  if (static_cast<std::int64_t>(directions) * rolls > kMaxReachOrientations)
    throw InputError("directions x rolls: expected at most " + std::to_string(kMaxReachOrientations) + " orientations per voxel, found " +
                     std::to_string(static_cast<std::int64_t>(directions) * rolls));
  if (rolls > 1 && mode != Orientation::Full)
    throw InputError("rolls: expected 1 with a free rotation about the tool's z axis, found " + std::to_string(rolls));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Matrix3d> out;
  out.reserve(static_cast<size_t>(directions) * static_cast<size_t>(rolls));
  for (int i = 0; i < directions; ++i) {
    // cos t from 1 (up) to -1 (down); one direction: down
    const double c = directions == 1 ? -1.0 : 1.0 - 2.0 * i / (directions - 1);
    const double t = std::acos(std::clamp(c, -1.0, 1.0));
    const double p = std::fmod(golden * i, 2.0 * M_PI);
    const Eigen::Matrix3d axis = (Eigen::AngleAxisd(p, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY())).toRotationMatrix();
    for (int r = 0; r < rolls; ++r)
      out.push_back(axis * Eigen::AngleAxisd(2.0 * M_PI * r / rolls, Eigen::Vector3d::UnitZ()).toRotationMatrix());
  }
  return out;
}

ReachGrid::ReachGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double voxel) : lo_(lo), hi_(hi), voxel_(voxel) {
  if (!(voxel > 0) || !(voxel <= kMaxLength)) {
    detail::TextStream s;
    s << "voxel: expected an edge above 0 and at most " << kMaxLength << " m, found " << voxel << " m";
    throw InputError(s.str());
  }
  static const char* axes = "xyz";
  double voxels = 1;
  for (int k = 0; k < 3; ++k) {
    const auto name = std::string("box ") + axes[k];
    if (!std::isfinite(lo[k]) || !std::isfinite(hi[k]) || std::abs(lo[k]) > kMaxTargetDistance || std::abs(hi[k]) > kMaxTargetDistance) {
      detail::TextStream s;
      s << name << ": expected finite bounds within " << kMaxTargetDistance << " m of the base, found [" << lo[k] << ", " << hi[k] << "] m";
      throw InputError(s.str());
    }
    if (lo[k] > hi[k]) {
      detail::TextStream s;
      s << name << ": expected min <= max, found [" << lo[k] << ", " << hi[k] << "] m";
      throw InputError(s.str());
    }
    // the tolerance keeps an extent that is a whole number of voxels (up to rounding) from gaining one: the
    // rounding of the bounds themselves too, converted from the robot's unit (a box 10 mm wide 1e8 mm out
    // was 0.0100000000093 m: 11 voxels of 1 mm)
    const double rounding = 8 * DBL_EPSILON * std::max(std::abs(lo[k]), std::abs(hi[k])) / voxel;
    const double n = std::max(1.0, std::ceil((hi[k] - lo[k]) / voxel - 1e-9 - rounding));
    voxels *= n;
    counts_[k] = voxels > static_cast<double>(kMaxReachVoxels) ? 0 : static_cast<int>(n);  // (an int: checked below)
  }
  if (voxels > static_cast<double>(kMaxReachVoxels)) {
    detail::TextStream s;
    s << "voxel: expected at most " << kMaxReachVoxels << " voxels in the box, found ";
    if (std::isfinite(voxels)) s << std::setprecision(3) << voxels;
    else s << "more than 1e+308";
    throw InputError(s.str());
  }
}

ReachGrid ReachGrid::around(const RobotModel& robot, double voxel) {
  const double b = robot.reach_bound();
  if (!std::isfinite(b))
    throw InputError("box: " + robot.name() + "'s reach is unbounded (a prismatic joint without limits): give the box");
  const Eigen::Vector3d c = robot.T_base_0().translation();  // frame 0's origin, which the reach bound is about
  if (c.norm() + std::sqrt(3.0) * b > kMaxTargetDistance) {  // the box's corners, from the base origin
    detail::TextStream s;
    s << "box: " << robot.name() << "'s reach bound is beyond the " << kMaxTargetDistance << " m from the base that targets may lie within: give the box";
    throw InputError(s.str());
  }
  return ReachGrid(c - Eigen::Vector3d::Constant(b), c + Eigen::Vector3d::Constant(b), voxel);
}

Eigen::Vector3i ReachGrid::cell(std::int64_t index) const {
  const std::int64_t nx = counts_[0], ny = counts_[1];
  return {static_cast<int>(index % nx), static_cast<int>((index / nx) % ny), static_cast<int>(index / (nx * ny))};
}

Eigen::Vector3d ReachGrid::centre(std::int64_t index) const {
  const Eigen::Vector3i c = cell(index);
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) {
    // from the grid's low face, half its overhang of the box below lo (none where the voxels fit the box, but
    // for rounding): lo + (i + 1/2) voxel, within a rounding or two (from the box's middle, the difference of
    // two larger numbers, 0.05 m came out as 0.04999999999999993)
    const double over = counts_[k] * voxel_ - (hi_[k] - lo_[k]);
    const double low = lo_[k] - (std::abs(over) <= 1e-9 * voxel_ ? 0.0 : 0.5 * over);
    p[k] = low + (c[k] + 0.5) * voxel_;
  }
  return p;
}

std::string reach_size_problem(const ReachGrid& grid, std::size_t orientations) {
  if (orientations == 0 || grid.size() <= kMaxReachTargets / static_cast<std::int64_t>(orientations)) return "";
  return "expected at most " + std::to_string(kMaxReachTargets) + " targets (voxels x orientations), found " +
         std::to_string(grid.size()) + " x " + std::to_string(orientations);
}

ReachSummary map_reach(Solver& solver, const ReachGrid& grid, const ReachOptions& options,
                       const std::function<void(const ReachCell&)>& sink) {
  const RobotModel& robot = solver.robot();
  const SolverOptions& so = solver.options();
  const std::vector<Eigen::Matrix3d> orientations = reach_orientations(so.orientation, options.directions, options.rolls);
  const auto k_count = static_cast<std::int64_t>(orientations.size());
  if (const std::string why = reach_size_problem(grid, orientations.size()); !why.empty()) throw InputError(why);
  if (options.chunk < 0) throw InputError("chunk: expected 0 (the backend's batch) or more targets, found " + std::to_string(options.chunk));
  if (options.start.size() > 0)  // as solve_batch checks it, before the sink has any voxel
    if (const std::string why = start_problem(robot, options.start); !why.empty()) throw InputError("start: " + why);
  {
    // a float backend's finest tolerance grows with the distance (a robot without a reach bound): checked at the
    // corners of the grid, the farthest centres, before any voxel is solved (it once failed a chunk part-way)
    const Eigen::Vector3i n = grid.counts();
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3i c((corner & 1) ? n[0] - 1 : 0, (corner & 2) ? n[1] - 1 : 0, (corner & 4) ? n[2] - 1 : 0);
      const std::int64_t v = c[0] + static_cast<std::int64_t>(n[0]) * (c[1] + static_cast<std::int64_t>(n[1]) * c[2]);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = grid.centre(v);
      if (const std::string why = solver.target_tolerance_problem(T); !why.empty()) {
        const Units& u = robot.declared_units();  // the centre as the CSV writes it, in the robot's length unit
        const Eigen::Vector3d at = T.translation() / u.metres_per_unit();
        detail::TextStream s;
        s << std::setprecision(15) << "voxel (" << c[0] << ", " << c[1] << ", " << c[2] << ") at (" << at[0] << ", " << at[1] << ", " << at[2] << ") "
          << u.length_name() << ": " << why;
        throw InputError(s.str());
      }
    }
  }
  const std::int64_t chunk = options.chunk > 0 ? options.chunk : static_cast<std::int64_t>(solver.backend().preferred_batch());
  const std::int64_t per_batch = std::max<std::int64_t>(1, chunk / k_count);  // whole voxels

  ReachSummary sum;
  sum.voxels = grid.size();
  sum.orientations = static_cast<int>(k_count);
  std::vector<ProblemSetup> problems;
  std::vector<ReachCell> cells;
  for (std::int64_t first = 0; first < grid.size(); first += per_batch) {
    const std::int64_t last = std::min(grid.size(), first + per_batch);
    problems.clear();
    cells.clear();
    for (std::int64_t v = first; v < last; ++v) {
      ReachCell c;
      c.index = v;
      c.cell = grid.cell(v);
      c.centre = grid.centre(v);
      if (!robot.beyond_reach(c.centre, so.tolerance_position_mm)) {
        c.tried = static_cast<int>(k_count);
        for (std::int64_t k = 0; k < k_count; ++k) {
          ProblemSetup p;
          p.id = static_cast<std::uint32_t>(v * k_count + k);
          p.target.linear() = orientations[static_cast<size_t>(k)];
          p.target.translation() = c.centre;
          p.start = options.start;
          problems.push_back(std::move(p));
        }
      }
      cells.push_back(c);
    }
    std::vector<Result> results;
    if (!problems.empty()) {
      const auto t0 = std::chrono::steady_clock::now();
      results = solver.solve_batch(problems);
      sum.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    size_t next = 0;
    for (ReachCell& c : cells) {
      for (int k = 0; k < c.tried; ++k) {
        const Result& r = results[next++];
        if (r.converged()) ++c.reached;
        sum.generations += r.generations;
      }
      if (c.tried > 0) ++sum.voxels_tried;
      if (c.reached > 0) ++sum.voxels_reached;
      sum.targets_tried += c.tried;
      sum.targets_reached += c.reached;
      sink(c);
    }
  }
  return sum;
}

}  // namespace evoik
