// Paths (evoik path, evoik::PathSolver): joint-space segments between random
// configurations, their FK as Cartesian waypoints, solved in order. evoik's
// path solver beside evoik solving each waypoint from home (as a batch does)
// and KDL's solvers started from the previous answer (the usual loop around a
// local solver). Every answer checked with the reference FK and the limits;
// a waypoint is continuous where no joint moved more than the allowed step
// (30 deg, 0.1 m) from the previous solved answer.
#include <algorithm>
#include <functional>
#include <random>
#include <sstream>

#include "bench/common.hpp"
#include "bench/experiments.hpp"
#include "bench/kdl_peer.hpp"
#include "bench/stats.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/path.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/threads_backend.hpp"

namespace evoik::bench {
namespace {

struct Segment {
  Eigen::VectorXd start;
  std::vector<Eigen::Isometry3d> waypoints;
};

/// Joints from random ones to random ones at most `reach` away per joint
/// (0.1 m per 60 deg for prismatic joints), clamped to the limits, in
/// `count` steps: every waypoint has a continuous solution.
std::vector<Segment> make_segments(const RobotModel& robot, const PathConfig& c) {
  std::mt19937_64 rng(c.seed ^ fnv1a(robot.name() + " path"));
  std::vector<Segment> out;
  const double reach = c.reach_deg * M_PI / 180.0;
  for (int k = 0; k < c.paths; ++k) {
    Eigen::VectorXd a(robot.dof()), b(robot.dof());
    for (int j = 0; j < robot.dof(); ++j) {
      const Joint& jt = robot.joint(j);
      const double lo = jt.limited ? jt.min : -M_PI, hi = jt.limited ? jt.max : M_PI;
      a[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
      const double span = jt.type == JointType::Revolute ? reach : 0.1 * reach / (M_PI / 3);
      b[j] = a[j] + std::uniform_real_distribution<double>(-span, span)(rng);
      if (jt.limited) b[j] = std::clamp(b[j], jt.min, jt.max);
    }
    Segment s;
    s.start = a;
    for (int i = 0; i < c.waypoints; ++i) s.waypoints.push_back(tool_pose(robot, a + (b - a) * (static_cast<double>(i) / (c.waypoints - 1))));
    out.push_back(std::move(s));
  }
  return out;
}

// one waypoint: from `previous` (the last solved answer), joints out; searched (evoik path only)
using StepFn = std::function<void(const Eigen::Isometry3d&, const Eigen::VectorXd& previous, Eigen::VectorXd& q, bool& searched)>;

PathRow run_solver(const RobotModel& robot, const std::string& solver, const std::vector<Segment>& segments, const PathConfig& c,
                   const std::function<void(const Eigen::VectorXd& start)>& restart, const StepFn& step, bool respects_limits) {
  PathRow row;
  row.robot = robot.name();
  row.solver = solver;
  row.dof = robot.dof();
  row.tolerance = c.tolerance.label();
  const PathOptions limits;  // the allowed step: 30 deg, 0.1 m
  Progress progress("[path] " + robot.name() + " " + solver, segments.size());
  for (const Segment& s : segments) {
    restart(s.start);
    Eigen::VectorXd previous = s.start, q;
    for (const Eigen::Isometry3d& w : s.waypoints) {
      bool searched = false;
      const double t0 = now_us();
      step(w, previous, q, searched);
      row.time_us.push_back(now_us() - t0);
      ++row.waypoints;
      row.searched += searched;
      const bool inside = answer_within_limits(robot, q, respects_limits);
      if (!within(pose_error(robot, q, w), c.tolerance) || !inside) continue;
      ++row.solved;
      const double ratio = largest_step(robot, previous, q, limits).ratio;
      row.largest_step = std::max(row.largest_step, ratio);
      if (ratio <= 1.0) ++row.continuous;
      previous = q;
    }
    progress.step();
  }
  progress.finish();
  return row;
}

}  // namespace

std::vector<PathRow> run_path(const PathConfig& c) {
  std::vector<PathRow> rows;
  for (const std::string& name : c.robots) {
    const RobotModel robot = load_robot(name);
    const std::vector<Segment> segments = make_segments(robot, c);
    SolverOptions o;
    o.seed = c.seed;
    o.tolerance_position_mm = c.tolerance.position_mm;
    o.tolerance_orientation_deg = c.tolerance.orientation_deg;
    {
      PathSolver path(robot, o, [] { return make_threads_backend(1); });
      rows.push_back(run_solver(robot, "evoik path", segments, c, [&](const Eigen::VectorXd& s) { path.restart(s); },
                                [&](const Eigen::Isometry3d& w, const Eigen::VectorXd&, Eigen::VectorXd& q, bool& searched) {
                                  const PathPoint p = path.next(w);
                                  q = p.result.joints;
                                  searched = p.searched;
                                },
                                true));
    }
    {
      Solver solver(robot, o, make_threads_backend(1));
      rows.push_back(run_solver(robot, "evoik from home (each waypoint alone, unwound)", segments, c, [](const Eigen::VectorXd&) {},
                                [&](const Eigen::Isometry3d& w, const Eigen::VectorXd& previous, Eigen::VectorXd& q, bool&) {
                                  // whole turns taken out, so that the jumps counted are other branches
                                  q = nearest_turns(robot, previous, solver.solve(w).joints);
                                },
                                true));
    }
    for (std::unique_ptr<PeerSolver>& kdl : make_kdl_solvers(robot, c.tolerance, c.kdl_max_iterations)) {
      rows.push_back(run_solver(robot, kdl->name() + " from the previous answer", segments, c, [](const Eigen::VectorXd&) {},
                                [&](const Eigen::Isometry3d& w, const Eigen::VectorXd& previous, Eigen::VectorXd& q, bool&) {
                                  kdl->solve(w, previous, q);
                                },
                                kdl->respects_limits()));
    }
  }
  return rows;
}

nlohmann::json path_json(const std::vector<PathRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const PathRow& r : rows) {
    const Summary t = summarize(r.time_us);
    a.push_back({{"robot", r.robot},
                 {"dof", r.dof},
                 {"solver", r.solver},
                 {"tolerance", r.tolerance},
                 {"waypoints", r.waypoints},
                 {"solved", r.solved},
                 {"continuous", r.continuous},
                 {"searched", r.searched},
                 {"largest_step_of_allowed", json_num(r.largest_step)},
                 {"time_us", {{"mean", json_num(t.mean)}, {"p50", json_num(t.p50)}, {"p95", json_num(t.p95)}}}});
  }
  return a;
}

std::string path_csv(const std::vector<PathRow>& rows) {
  std::ostringstream s;
  s << "robot,dof,solver,tolerance,waypoints,solved,continuous,searched,largest_step_of_allowed,mean_time_us,p50_time_us,p95_time_us\n";
  for (const PathRow& r : rows) {
    const Summary t = summarize(r.time_us);
    s << csv_text(r.robot) << ',' << r.dof << ',' << csv_text(r.solver) << ',' << csv_text(r.tolerance) << ',' << r.waypoints << ',' << r.solved << ','
      << r.continuous << ',' << r.searched << ',' << csv_num(r.largest_step) << ',' << csv_num(t.mean) << ',' << csv_num(t.p50) << ','
      << csv_num(t.p95) << "\n";
  }
  return s.str();
}

std::string path_markdown(const std::vector<PathRow>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const PathRow& r : rows) {
    const Summary t = summarize(r.time_us);
    body.push_back({r.robot, r.solver, std::to_string(r.solved) + "/" + std::to_string(r.waypoints),
                    std::to_string(r.continuous) + "/" + std::to_string(r.waypoints), std::to_string(r.searched),
                    fmt(r.largest_step * 30.0, 1), fmt(t.mean, 1), fmt(t.p50, 1), fmt(t.p95, 1)});
  }
  return markdown_table({"robot", "solver", "solved (reference FK, limits)", "continuous (step <= 30 deg / 0.1 m)", "searched",
                         "largest step (deg, or 1/300 m)", "mean us", "p50 us", "p95 us"},
                        body);
}

}  // namespace evoik::bench
