// Orientation targets (SolverOptions::orientation): the tool's z axis only,
// the position only, against the whole pose; each answer checked with the
// reference FK for what its task asks, KDL's LMA as the position-only peer.
#include <cmath>
#include <functional>
#include <random>
#include <sstream>

#include "bench/common.hpp"
#include "bench/experiments.hpp"
#include "bench/kdl_peer.hpp"
#include "bench/stats.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/threads_backend.hpp"

namespace evoik::bench {
namespace {

struct Task {
  std::string name;
  Orientation orientation;  // what the task asks
};

/// The task's targets from the reachable ones: turned about their own z axis,
/// or with a random orientation, at random (a stream of its own per robot).
std::vector<Eigen::Isometry3d> task_targets(const std::vector<Target>& reachable, Orientation o, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> turn(-M_PI, M_PI);
  std::normal_distribution<double> g;
  std::vector<Eigen::Isometry3d> out;
  for (const Target& t : reachable) {
    Eigen::Isometry3d T = t.pose;
    if (o == Orientation::ZAxis) T.linear() = T.linear() * Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (o == Orientation::None) T.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    out.push_back(T);
  }
  return out;
}

/// Reached as the task asks, by the reference FK: position, and the angle
/// between the z axes (z-axis) or the geodesic angle (full).
bool reached(const RobotModel& robot, const Eigen::VectorXd& q, const Eigen::Isometry3d& target, Orientation o, const Tolerance& tol) {
  const auto [mm, deg] = pose_errors(tool_pose(robot, q), target, o);
  return within(PoseError{mm, deg}, tol);
}

// one solve: joints out, generations (or NaN), whether the solver claims success
using SolveFn = std::function<void(const Eigen::Isometry3d&, Eigen::VectorXd&, double&)>;

OrientationRow time_solver(const RobotModel& robot, const std::string& task, Orientation asked, const std::string& solver,
                           const std::vector<Eigen::Isometry3d>& targets, const OrientationConfig& c, const SolveFn& solve,
                           bool respects_limits) {
  OrientationRow row;
  row.robot = robot.name();
  row.task = task;
  row.solver = solver;
  row.dof = robot.dof();
  row.tolerance = c.tolerance.label();
  row.targets = static_cast<int>(targets.size());
  Progress progress("[orientation] " + robot.name() + " " + task + " " + solver, targets.size());
  Eigen::VectorXd q;
  double gens = 0;
  solve(targets.front(), q, gens);  // warm-up
  for (const Eigen::Isometry3d& t : targets) {
    const double t0 = now_us();
    solve(t, q, gens);
    row.time_us.push_back(now_us() - t0);
    if (!std::isnan(gens)) row.generations.push_back(gens);
    const bool limits = answer_within_limits(robot, q, respects_limits);
    if (reached(robot, q, t, asked, c.tolerance)) ++(limits ? row.solved : row.outside_limits);
    progress.step();
  }
  progress.finish();
  return row;
}

/// Two arms where the rest of the rotation matters: the Puma without its last
/// joint (five joints reach a position and a tool axis, not a whole pose), and
/// the UR5 with its tool set at 60 deg to the last joint's axis.
std::vector<RobotModel> derived_robots() {
  const RobotModel puma = load_catalog_robot("puma560");
  std::vector<Joint> five(puma.joints().begin(), puma.joints().end() - 1);
  Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();
  flange.translation() = Eigen::Vector3d(0, 0, puma.joints().back().d);  // J6's d: the flange
  const RobotModel ur5 = load_catalog_robot("ur5");
  Eigen::Isometry3d tilted = ur5.T_flange_tool();
  tilted.linear() = tilted.linear() * Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return {RobotModel("puma560 J1-J5", puma.convention(), puma.declared_units(), five, puma.home().head(5), flange),
          RobotModel("ur5 tool at 60 deg", ur5.convention(), ur5.declared_units(), ur5.joints(), ur5.home(), tilted)};
}

}  // namespace

std::vector<OrientationRow> run_orientation(const OrientationConfig& c) {
  std::vector<OrientationRow> rows;
  const std::vector<Task> tasks = {{"full", Orientation::Full}, {"z-axis", Orientation::ZAxis}, {"position", Orientation::None}};
  std::vector<RobotModel> robots;
  for (const std::string& name : c.robots) robots.push_back(load_robot(name));
  if (c.derived)
    for (RobotModel& r : derived_robots()) robots.push_back(std::move(r));
  for (const RobotModel& robot : robots) {
    const std::string name = robot.name();
    const std::vector<Target> reachable = make_targets(robot, c.targets, c.seed);
    for (const Task& task : tasks) {
      const std::vector<Eigen::Isometry3d> targets = task_targets(reachable, task.orientation, c.seed ^ fnv1a(name + task.name));
      // evoik as the task asks; on the z-axis task also as a whole pose (what the free rotation buys)
      std::vector<Orientation> modes = {task.orientation};
      if (task.orientation == Orientation::ZAxis) modes.push_back(Orientation::Full);
      for (const Orientation o : modes) {
        SolverOptions opt;
        opt.seed = c.seed;
        opt.orientation = o;
        opt.tolerance_position_mm = c.tolerance.position_mm;
        opt.tolerance_orientation_deg = c.tolerance.orientation_deg;
        Solver solver(robot, opt, make_threads_backend(1));
        const std::string label = "evoik --orientation " + to_string(o);
        rows.push_back(time_solver(robot, task.name, task.orientation, label, targets, c,
                                   [&](const Eigen::Isometry3d& t, Eigen::VectorXd& q, double& gens) {
                                     const Result r = solver.solve(t);
                                     q = r.joints;
                                     gens = r.generations;
                                   },
                                   true));
      }
      if (task.orientation == Orientation::None) {
        if (std::unique_ptr<PeerSolver> kdl = make_kdl_position_solver(robot, c.tolerance, c.kdl_max_iterations)) {
          const bool limits = kdl->respects_limits();
          rows.push_back(time_solver(robot, task.name, task.orientation, kdl->name() + " (rotation weights 0)", targets, c,
                                     [&](const Eigen::Isometry3d& t, Eigen::VectorXd& q, double& gens) {
                                       kdl->solve(t, robot.home(), q);
                                       gens = std::nan("");
                                     },
                                     limits));
        }
      }
    }
  }
  return rows;
}

nlohmann::json orientation_json(const std::vector<OrientationRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const OrientationRow& r : rows) {
    const Summary t = summarize(r.time_us), g = summarize(r.generations);
    a.push_back({{"robot", r.robot},
                 {"dof", r.dof},
                 {"task", r.task},
                 {"solver", r.solver},
                 {"tolerance", r.tolerance},
                 {"targets", r.targets},
                 {"solved", r.solved},
                 {"outside_limits", r.outside_limits},
                 {"time_us", {{"p50", json_num(t.p50)}, {"p95", json_num(t.p95)}}},
                 {"generations", {{"mean", json_num(g.mean)}, {"p95", json_num(g.p95)}, {"max", json_num(g.max)}}}});
  }
  return a;
}

std::string orientation_csv(const std::vector<OrientationRow>& rows) {
  std::ostringstream s;
  s << "robot,dof,task,solver,tolerance,targets,solved,outside_limits,p50_time_us,p95_time_us,mean_generations,p95_generations,max_generations\n";
  for (const OrientationRow& r : rows) {
    const Summary t = summarize(r.time_us), g = summarize(r.generations);
    s << csv_text(r.robot) << ',' << r.dof << ',' << csv_text(r.task) << ',' << csv_text(r.solver) << ',' << csv_text(r.tolerance) << ',' << r.targets << ',' << r.solved
      << ',' << r.outside_limits << ',' << csv_num(t.p50) << ',' << csv_num(t.p95) << ',' << csv_num(g.mean) << ',' << csv_num(g.p95) << ','
      << csv_num(g.max) << "\n";
  }
  return s.str();
}

std::string orientation_markdown(const std::vector<OrientationRow>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const OrientationRow& r : rows) {
    const Summary t = summarize(r.time_us), g = summarize(r.generations);
    body.push_back({r.robot, r.task, r.solver, std::to_string(r.solved) + "/" + std::to_string(r.targets),
                    std::to_string(r.outside_limits),
                    r.generations.empty() ? "" : fmt(g.mean, 2), fmt(t.p50, 1), fmt(t.p95, 1)});
  }
  return markdown_table({"robot", "task", "solver", "solved (reference FK)", "reached outside the limits", "mean gen", "p50 us", "p95 us"}, body);
}

}  // namespace evoik::bench
