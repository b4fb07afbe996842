// Giving up early (SolverOptions::stall_generations, evoik --stall): on
// targets drawn past the joint limits, as a dataset's or a planner's samples
// are, what each stall buys in time and costs in targets lost and in the
// quality of the best pose of those not reached.
#include <algorithm>
#include <sstream>

#include "bench/common.hpp"
#include "bench/experiments.hpp"
#include "bench/stats.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/robot_file.hpp"

namespace evoik::bench {

namespace {

/// FK of joints drawn over whole turns (revolute) or within the limits (prismatic).
std::vector<ProblemSetup> targets_past_limits(const RobotModel& robot, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ fnv1a(robot.name() + "/past-limits"));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ProblemSetup> out;
  for (int t = 0; t < count; ++t) {
    Eigen::VectorXd q = random_joints(robot, rng);
    for (int j = 0; j < robot.dof(); ++j)
      if (robot.joint(j).type == JointType::Revolute) q[j] = -M_PI + 2 * M_PI * unit(rng);
    out.push_back({static_cast<std::uint32_t>(t), tool_pose(robot, q), robot.home()});
  }
  return out;
}

double fitness(const SolverOptions& o, const PoseError& e) {
  return o.weight_position * e.position_mm + o.weight_orientation * e.orientation_deg;
}

}  // namespace

std::vector<StallRow> run_stall(const StallConfig& c) {
  std::vector<StallRow> rows;
  const Tolerance tol = paper_tolerance();
  for (const std::string& name : c.robots.empty() ? peer_robots() : c.robots) {
    const RobotModel robot = load_robot(name);
    const std::vector<ProblemSetup> problems = targets_past_limits(robot, c.targets, c.seed);
    std::vector<Result> reference;  // the answers without a stall, and that batch's time
    double reference_seconds = 0;
    std::vector<int> stalls{0};
    stalls.insert(stalls.end(), c.stalls.begin(), c.stalls.end());
    for (int stall : stalls) {
      SolverOptions o = base_options(c.backend, Method::Evoik, c.seed);
      o.max_generations = c.max_generations;
      o.tolerance_position_mm = tol.position_mm;
      o.tolerance_orientation_deg = tol.orientation_deg;
      o.stall_generations = stall;
      Solver solver(robot, o, make_backend(c.backend, c.threads));
      (void)solver.solve_batch(std::vector<ProblemSetup>(problems.begin(), problems.begin() + std::min<std::size_t>(problems.size(), 64)));  // warm-up
      note("[stall] " + name + " stall " + std::to_string(stall) + ": " + std::to_string(problems.size()) + " targets");
      const double t0 = now_us();
      const std::vector<Result> res = solver.solve_batch(problems);
      StallRow row;
      row.robot = name;
      row.description = solver.backend().description();
      row.dof = robot.dof();
      row.stall = stall;
      row.targets = static_cast<int>(problems.size());
      row.seconds = (now_us() - t0) * 1e-6;
      if (stall == 0) {
        reference = res;
        reference_seconds = row.seconds;
      }
      row.reference_seconds = reference_seconds;
      TrialStats checked;  // the reference FK, both tolerances, the limits
      add_results(checked, robot, res, problems, tol);
      row.verified = static_cast<int>(checked.successes);
      for (std::size_t i = 0; i < res.size(); ++i) {
        const Result& r = res[i];
        const Result& ref = reference[i];
        row.generations += r.generations;
        if (r.converged()) {
          ++row.converged;
          if (ref.converged() && r.joints != ref.joints) ++row.changed;
        } else if (ref.converged()) {
          ++row.lost;
        } else if (stall > 0) {
          const double before = fitness(o, pose_error(robot, ref.joints, problems[i].target));
          if (before > 0) row.fitness_ratio.push_back(fitness(o, pose_error(robot, r.joints, problems[i].target)) / before);
        }
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

namespace {
double speedup(const StallRow& r) { return r.seconds > 0 ? r.reference_seconds / r.seconds : 0.0; }
double solves_per_s(const StallRow& r) { return r.seconds > 0 ? r.targets / r.seconds : 0.0; }
double p90(const std::vector<double>& v) { return percentile(v, 90.0); }
}  // namespace

nlohmann::json stall_json(const std::vector<StallRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const StallRow& r : rows)
    a.push_back({{"robot", r.robot},
                 {"dof", r.dof},
                 {"backend", r.description},
                 {"stall_generations", r.stall},
                 {"targets", r.targets},
                 {"converged", r.converged},
                 {"verified", r.verified},
                 {"lost", r.lost},
                 {"changed", r.changed},
                 {"generations", r.generations},
                 {"time_s", json_num(r.seconds)},
                 {"solves_per_s", json_num(solves_per_s(r))},
                 {"speedup_over_no_stall", json_num(speedup(r))},
                 {"unreached_fitness_over_no_stall", {{"median", json_num(median(r.fitness_ratio))}, {"p90", json_num(p90(r.fitness_ratio))}}}});
  return a;
}

std::string stall_csv(const std::vector<StallRow>& rows) {
  std::ostringstream s;
  s << "robot,dof,backend,stall_generations,targets,converged,verified,lost,changed,generations,time_s,solves_per_s,"
       "speedup_over_no_stall,unreached_fitness_ratio_median,unreached_fitness_ratio_p90\n";
  for (const StallRow& r : rows)
    s << csv_text(r.robot) << ',' << r.dof << ',' << csv_text(r.description) << ',' << r.stall << ',' << r.targets << ',' << r.converged
      << ',' << r.verified << ',' << r.lost << ',' << r.changed << ',' << r.generations << ',' << csv_num(r.seconds) << ','
      << csv_num(solves_per_s(r)) << ',' << csv_num(speedup(r)) << ',' << csv_num(median(r.fitness_ratio)) << ','
      << csv_num(p90(r.fitness_ratio)) << "\n";
  return s.str();
}

std::string stall_markdown(const std::vector<StallRow>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const StallRow& r : rows)
    body.push_back({r.robot, r.stall == 0 ? "none" : std::to_string(r.stall), std::to_string(r.targets),
                    std::to_string(r.verified) + "/" + std::to_string(r.converged), std::to_string(r.lost), std::to_string(r.changed),
                    std::to_string(r.generations), fmt(r.seconds, 2), fmt(solves_per_s(r), 0), fmt(speedup(r), 2),
                    r.stall == 0 ? "" : fmt(median(r.fitness_ratio), 3) + " / " + fmt(p90(r.fitness_ratio), 2)});
  return markdown_table({"robot", "stall", "targets", "converged (verified/all)", "lost", "changed", "generations", "s", "solves/s",
                         "speed-up", "unreached fitness / without (median / p90)"},
                        body);
}

}  // namespace evoik::bench
