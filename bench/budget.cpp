// Time budgets (SolverOptions::time_limit_s, evoik solve --time-limit-ms):
// the share of targets solved within a wall-clock budget per solve, the way
// TRAC-IK is used (a timeout, not an iteration cap). evoik with the limit, one
// worker, beside KDL's solvers restarted from random joints until the budget
// runs out (what TRAC-IK's KDL thread does; TRAC-IK runs an SQP solver beside
// it on a second thread, which is not emulated here; KDL's solvers take no
// time limit, so the time is checked between whole attempts). Every answer checked
// with the reference FK and the limits; times are of the whole call.
#include <random>
#include <sstream>

#include "evoik/robot_file.hpp"
#include "experiments.hpp"
#include "kdl_peer.hpp"

namespace evoik::bench {

namespace {

/// A solve that succeeded within its row's budget counts as solved; one that
/// succeeded after it (the attempt or generation that crossed it ended late)
/// as late.
void count(BudgetRow& row, bool ok, double took_us) {
  if (!ok) return;
  if (took_us <= row.budget_us) ++row.stats.successes;
  else ++row.late;
}

}  // namespace

std::vector<BudgetRow> run_budget(const BudgetConfig& c) {
  std::vector<BudgetRow> rows;
  for (const std::string& name : c.robots) {
    const RobotModel robot = load_robot(name);
    const std::vector<Target> targets = make_targets(robot, c.targets, c.seed);
    const std::vector<ProblemSetup> problems = make_problems(targets, targets.size(), robot.home());
    for (const Tolerance& tol : c.tolerances) {
      for (double budget : c.budgets_us) {
        const auto new_row = [&](const std::string& solver) {
          BudgetRow r;
          r.robot = name;
          r.tolerance = tol.label();
          r.budget_us = budget;
          r.solver = solver;
          return r;
        };
        BudgetRow row = new_row("evoik");
        SolverOptions o;
        o.seed = c.seed;
        o.tolerance_position_mm = tol.position_mm;
        o.tolerance_orientation_deg = tol.orientation_deg;
        o.max_generations = 100000000;  // the budget ends every solve
        o.time_limit_s = budget * 1e-6;
        Solver solver(robot, o, make_threads_backend(1));
        row.settings = solver.backend().description() + ", --time-limit-ms " + fmt(budget * 1e-3, 3);
        Progress progress("[budget] " + name + " " + row.tolerance + " evoik " + fmt(budget, 0) + " us", problems.size());
        single_solves(solver, problems, tol, row.stats, progress);
        progress.finish();
        // a solve counts where it succeeded within the budget (single_solves counted every success)
        row.stats.successes = 0;
        for (std::size_t i = 0; i < row.stats.trials; ++i) count(row, row.stats.ok[i] != 0, row.stats.time_us[i]);
        rows.push_back(std::move(row));
        // whole attempts (KDL's solvers take no time limit), the time checked
        // between them; each solver with the iteration cap it does best with
        // in this bench (NR_JL: short attempts, more restarts)
        std::vector<std::unique_ptr<PeerSolver>> peers;
        if (kdl_built()) {
          peers.push_back(make_kdl_lma(robot, tol, c.lma_iterations));
          peers.push_back(make_kdl_nr_jl(robot, tol, c.nr_jl_iterations));
        }
        for (std::unique_ptr<PeerSolver>& kdl : peers) {
          BudgetRow k = new_row(kdl->name() + ", random restarts");
          k.settings = kdl->settings() + "; from home, then from random joints until the budget is spent";
          std::mt19937_64 rng(c.seed ^ fnv1a(name + " budget"));
          Eigen::VectorXd q;
          (void)kdl->solve(problems.front().target, robot.home(), q);  // warm-up
          Progress kp("[budget] " + name + " " + k.tolerance + " " + k.solver + " " + fmt(budget, 0) + " us", problems.size());
          for (const ProblemSetup& p : problems) {
            const double t0 = now_us();
            Eigen::VectorXd start = robot.home();
            bool ok = false;
            int attempts = 1;
            for (;;) {
              (void)kdl->solve(p.target, start, q);
              ok = within(pose_error(robot, q, p.target), tol) && answer_within_limits(robot, q, kdl->respects_limits());
              if (ok || now_us() - t0 >= budget) break;
              start = random_joints(robot, rng);
              ++attempts;
            }
            const double took = now_us() - t0;
            k.stats.time_us.push_back(took);
            k.stats.generations.push_back(attempts);
            ++k.stats.trials;
            count(k, ok, took);
            kp.step();
          }
          kp.finish();
          rows.push_back(std::move(k));
        }
      }
    }
  }
  return rows;
}

nlohmann::json budget_json(const std::vector<BudgetRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const BudgetRow& r : rows) {
    const std::vector<double>& t = r.stats.time_us;
    a.push_back({{"robot", r.robot},
                 {"tolerance", r.tolerance},
                 {"solver", r.solver},
                 {"settings", r.settings},
                 {"budget_us", r.budget_us},
                 {"targets", r.stats.trials},
                 {"solved", r.stats.successes},
                 {"solved_late", r.late},
                 {"success_rate", json_num(r.stats.success_rate())},
                 {"time_us", {{"p50", json_num(percentile(t, 50))}, {"p99", json_num(percentile(t, 99))}, {"max", json_num(percentile(t, 100))}}},
                 {"mean_generations_or_attempts", json_num(mean(r.stats.generations))}});
  }
  return a;
}

std::string budget_csv(const std::vector<BudgetRow>& rows) {
  std::ostringstream s;
  s << "robot,tolerance,solver,budget_us,targets,solved,solved_late,success_rate,p50_time_us,p99_time_us,max_time_us,mean_generations_or_attempts\n";
  for (const BudgetRow& r : rows) {
    const std::vector<double>& t = r.stats.time_us;
    s << csv_text(r.robot) << ',' << csv_text(r.tolerance) << ',' << csv_text(r.solver) << ',' << csv_num(r.budget_us) << ',' << r.stats.trials << ','
      << r.stats.successes << ',' << r.late << ',' << csv_num(r.stats.success_rate()) << ',' << csv_num(percentile(t, 50)) << ','
      << csv_num(percentile(t, 99)) << ',' << csv_num(percentile(t, 100)) << ',' << csv_num(mean(r.stats.generations)) << "\n";
  }
  return s.str();
}

std::string budget_markdown(const std::vector<BudgetRow>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const BudgetRow& r : rows) {
    const std::vector<double>& t = r.stats.time_us;
    body.push_back({r.robot, r.tolerance, r.solver, fmt(r.budget_us, 0),
                    std::to_string(r.stats.successes) + "/" + std::to_string(r.stats.trials) + " (" + fmt(100 * r.stats.success_rate(), 1) + " %)",
                    std::to_string(r.late),
                    fmt(percentile(t, 50), 1), fmt(percentile(t, 99), 1), fmt(percentile(t, 100), 1), fmt(mean(r.stats.generations), 2)});
  }
  return markdown_table({"robot", "tolerance", "solver", "budget us", "solved within the budget", "solved late", "p50 us", "p99 us", "max us",
                         "generations (evoik) or attempts (KDL)"},
                        body);
}

}  // namespace evoik::bench
