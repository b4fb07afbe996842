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
  int lap = 0;  ///< loops: waypoints per lap; 0: a segment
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

/// Closed loops traced c.laps times from random starts within the middle half
/// of each joint's range (continuous joints: +-90 deg), each loop a circle in
/// the base's x-y plane through the start's tool point, rising and falling in
/// z as a figure eight, at the start's orientation. A start is kept where
/// evoik, solving from home, reaches every point of the lap (the loop is
/// reachable); at most 50 draws per loop.
std::vector<Segment> make_loops(const RobotModel& robot, const PathConfig& c) {
  std::mt19937_64 rng(c.seed ^ fnv1a(robot.name() + " loops"));
  SolverOptions o;
  o.seed = c.seed;
  o.tolerance_position_mm = c.tolerance.position_mm;
  o.tolerance_orientation_deg = c.tolerance.orientation_deg;
  Solver oracle(robot, o, make_threads_backend(1));
  std::vector<Segment> out;
  for (int k = 0, draws = 0; k < c.loops && draws < 50 * c.loops; ++draws) {
    Segment s;
    s.lap = c.lap_waypoints;
    s.start.resize(robot.dof());
    for (int j = 0; j < robot.dof(); ++j) {
      const Joint& jt = robot.joint(j);
      const double mid = jt.limited ? 0.5 * (jt.max + jt.min) : 0, half = jt.limited ? 0.5 * (jt.max - jt.min) : M_PI;
      s.start[j] = std::uniform_real_distribution<double>(mid - 0.5 * half, mid + 0.5 * half)(rng);
    }
    const Eigen::Isometry3d T0 = tool_pose(robot, s.start);
    const double r = c.loop_radius_m;
    for (int i = 1; i <= c.laps * c.lap_waypoints; ++i) {
      const double t = 2.0 * M_PI * i / c.lap_waypoints;
      Eigen::Isometry3d T = T0;
      T.translation() += Eigen::Vector3d(r * (std::cos(t) - 1.0), r * std::sin(t), 0.4 * r * std::sin(2.0 * t));
      s.waypoints.push_back(T);
    }
    bool reachable = true;
    for (int i = 0; i < c.lap_waypoints && reachable; ++i) reachable = oracle.solve(s.waypoints[static_cast<size_t>(i)]).converged();
    if (!reachable) continue;
    out.push_back(std::move(s));
    ++k;
  }
  return out;
}

/// The limited joints' least distance to a limit at q, in half ranges, whole turns taken out.
double limit_margin(const RobotModel& robot, const Eigen::VectorXd& q) {
  Eigen::VectorXd mid(robot.dof());
  for (int j = 0; j < robot.dof(); ++j) mid[j] = robot.joint(j).limited ? 0.5 * (robot.joint(j).max + robot.joint(j).min) : 0;
  const Eigen::VectorXd x = nearest_turns(robot, mid, q);
  double m = 1;
  for (int j = 0; j < robot.dof(); ++j)
    if (const Joint& jt = robot.joint(j); jt.limited && jt.max > jt.min)
      m = std::min(m, 1.0 - std::abs(x[j] - mid[j]) / (0.5 * (jt.max - jt.min)));
  return m;
}

/// How far apart two answers for one pose are: the largest joint's difference, deg (revolute, modulo a turn) or mm.
double joints_apart(const RobotModel& robot, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double d = 0;
  for (int j = 0; j < robot.dof(); ++j) {
    double x = a[j] - b[j];
    if (robot.joint(j).type == JointType::Revolute) x = std::remainder(x, 2.0 * M_PI) * 180.0 / M_PI;
    else x *= 1000.0;
    d = std::max(d, std::abs(x));
  }
  return d;
}

// one waypoint: from `previous` (the last solved answer), joints out; searched (evoik path only)
using StepFn = std::function<void(const Eigen::Isometry3d&, const Eigen::VectorXd& previous, Eigen::VectorXd& q, bool& searched)>;

PathRow run_solver(const RobotModel& robot, const std::string& solver, const std::string& kind, const std::vector<Segment>& segments,
                   const PathConfig& c, const std::function<void(const Eigen::VectorXd& start)>& restart, const StepFn& step,
                   bool respects_limits) {
  PathRow row;
  row.robot = robot.name();
  row.solver = solver;
  row.kind = kind;
  row.dof = robot.dof();
  row.tolerance = c.tolerance.label();
  const PathOptions limits;  // the allowed step: 30 deg, 0.1 m
  Progress progress("[path] " + robot.name() + " " + kind + " " + solver, segments.size());
  for (const Segment& s : segments) {
    restart(s.start);
    Eigen::VectorXd previous = s.start, q;
    std::vector<Eigen::VectorXd> answers;  // per waypoint; empty where not solved
    for (const Eigen::Isometry3d& w : s.waypoints) {
      bool searched = false;
      const double t0 = now_us();
      step(w, previous, q, searched);
      row.time_us.push_back(now_us() - t0);
      ++row.waypoints;
      row.searched += searched;
      const bool inside = answer_within_limits(robot, q, respects_limits);
      answers.emplace_back();
      if (!within(pose_error(robot, q, w), c.tolerance) || !inside) continue;
      ++row.solved;
      answers.back() = q;
      const double ratio = largest_step(robot, previous, q, limits).ratio;
      row.largest_step = std::max(row.largest_step, ratio);
      row.closest_to_limit = std::min(row.closest_to_limit, limit_margin(robot, q));
      if (ratio <= 1.0) ++row.continuous;
      previous = q;
    }
    if (s.lap > 0 && answers.size() >= 2 * static_cast<size_t>(s.lap)) {
      const Eigen::VectorXd &last = answers.back(), &before = answers[answers.size() - 1 - static_cast<size_t>(s.lap)];
      if (last.size() > 0 && before.size() > 0) row.lap_drift.push_back(joints_apart(robot, last, before));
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
    SolverOptions o;
    o.seed = c.seed;
    o.tolerance_position_mm = c.tolerance.position_mm;
    o.tolerance_orientation_deg = c.tolerance.orientation_deg;
    for (const std::string kind : {"segments", "loops"}) {
      if (kind == std::string("loops") && c.loops == 0) continue;
      const std::vector<Segment> paths = kind == std::string("segments") ? make_segments(robot, c) : make_loops(robot, c);
      for (const Redundancy mode : {Redundancy::MidRange, Redundancy::None}) {
        PathOptions po;
        po.redundancy = mode;
        PathSolver path(robot, o, [] { return make_threads_backend(1); }, po);
        rows.push_back(run_solver(robot, mode == Redundancy::MidRange ? "evoik path" : "evoik path, least motion (--redundancy none)", kind,
                                  paths, c, [&](const Eigen::VectorXd& s) { path.restart(s); },
                                  [&](const Eigen::Isometry3d& w, const Eigen::VectorXd&, Eigen::VectorXd& q, bool& searched) {
                                    const PathPoint p = path.next(w);
                                    q = p.result.joints;
                                    searched = p.searched;
                                  },
                                  true));
      }
      if (kind == std::string("segments")) {
        Solver solver(robot, o, make_threads_backend(1));
        rows.push_back(run_solver(robot, "evoik from home (each waypoint alone, unwound)", kind, paths, c, [](const Eigen::VectorXd&) {},
                                  [&](const Eigen::Isometry3d& w, const Eigen::VectorXd& previous, Eigen::VectorXd& q, bool&) {
                                    // whole turns taken out, so that the jumps counted are other branches
                                    q = nearest_turns(robot, previous, solver.solve(w).joints);
                                  },
                                  true));
      }
      for (std::unique_ptr<PeerSolver>& kdl : make_kdl_solvers(robot, c.tolerance, c.kdl_max_iterations)) {
        rows.push_back(run_solver(robot, kdl->name() + " from the previous answer", kind, paths, c, [](const Eigen::VectorXd&) {},
                                  [&](const Eigen::Isometry3d& w, const Eigen::VectorXd& previous, Eigen::VectorXd& q, bool&) {
                                    kdl->solve(w, previous, q);
                                  },
                                  kdl->respects_limits()));
      }
    }
  }
  return rows;
}

namespace {
/// Loops whose last lap ended within 0.01 deg (or 0.01 mm) of the lap's before: the joint path repeats.
int repeating(const PathRow& r) {
  return static_cast<int>(std::count_if(r.lap_drift.begin(), r.lap_drift.end(), [](double d) { return d < 0.01; }));
}
}  // namespace

nlohmann::json path_json(const std::vector<PathRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const PathRow& r : rows) {
    const Summary t = summarize(r.time_us);
    nlohmann::json j = {{"robot", r.robot},
                        {"dof", r.dof},
                        {"solver", r.solver},
                        {"kind", r.kind},
                        {"tolerance", r.tolerance},
                        {"waypoints", r.waypoints},
                        {"solved", r.solved},
                        {"continuous", r.continuous},
                        {"searched", r.searched},
                        {"largest_step_of_allowed", json_num(r.largest_step)},
                        {"closest_to_limit_of_half_range", json_num(r.closest_to_limit)},
                        {"time_us", {{"mean", json_num(t.mean)}, {"p50", json_num(t.p50)}, {"p95", json_num(t.p95)}}}};
    if (r.kind == "loops") {
      const Summary d = summarize(r.lap_drift);
      j["last_lap_drift_deg_or_mm"] = {{"loops", r.lap_drift.size()}, {"repeating", repeating(r)}, {"p50", json_num(d.p50)}, {"max", json_num(d.max)}};
    }
    a.push_back(j);
  }
  return a;
}

std::string path_csv(const std::vector<PathRow>& rows) {
  std::ostringstream s;
  s << "robot,dof,solver,kind,tolerance,waypoints,solved,continuous,searched,largest_step_of_allowed,closest_to_limit_of_half_range,"
       "loops_measured,loops_repeating,last_lap_drift_p50_deg_or_mm,last_lap_drift_max_deg_or_mm,mean_time_us,p50_time_us,p95_time_us\n";
  for (const PathRow& r : rows) {
    const Summary t = summarize(r.time_us), d = summarize(r.lap_drift);
    const bool loops = r.kind == "loops";
    s << csv_text(r.robot) << ',' << r.dof << ',' << csv_text(r.solver) << ',' << r.kind << ',' << csv_text(r.tolerance) << ',' << r.waypoints << ','
      << r.solved << ',' << r.continuous << ',' << r.searched << ',' << csv_num(r.largest_step) << ',' << csv_num(r.closest_to_limit) << ','
      << (loops ? std::to_string(r.lap_drift.size()) : "") << ',' << (loops ? std::to_string(repeating(r)) : "") << ','
      << (loops ? csv_num(d.p50) : "") << ',' << (loops ? csv_num(d.max) : "") << ',' << csv_num(t.mean) << ',' << csv_num(t.p50) << ','
      << csv_num(t.p95) << "\n";
  }
  return s.str();
}

std::string path_markdown(const std::vector<PathRow>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const PathRow& r : rows) {
    const Summary t = summarize(r.time_us), d = summarize(r.lap_drift);
    const bool loops = r.kind == "loops";
    body.push_back({r.robot, r.kind, r.solver, std::to_string(r.solved) + "/" + std::to_string(r.waypoints),
                    std::to_string(r.continuous) + "/" + std::to_string(r.waypoints), std::to_string(r.searched),
                    fmt(r.largest_step * 30.0, 1), loops ? fmt(r.closest_to_limit, 3) : "",
                    loops ? std::to_string(repeating(r)) + "/" + std::to_string(r.lap_drift.size()) : "",
                    loops && !r.lap_drift.empty() ? fmt(d.p50, 3) + " / " + fmt(d.max, 1) : "", fmt(t.mean, 1), fmt(t.p50, 1),
                    fmt(t.p95, 1)});
  }
  return markdown_table({"robot", "paths", "solver", "solved (reference FK, limits)", "continuous (step <= 30 deg / 0.1 m)", "searched",
                         "largest step (deg, or 1/300 m)", "loops: closest to a limit (of half range)", "loops repeating (last lap within 0.01)",
                         "last lap's drift p50 / max (deg or mm)", "mean us", "p50 us", "p95 us"},
                        body);
}

}  // namespace evoik::bench
