// Random serial chains (bench/random_chains.hpp): "any serial manipulator"
// measured, chain sizes 1 to 32 with revolute and prismatic joints in any mix,
// evoik beside KDL's LMA and NR_JL on the same chains and targets. Every
// answer checked with the reference FK and the limits (LMA, which ignores
// them, modulo whole turns).
#include <sstream>

#include "bench/random_chains.hpp"
#include "experiments.hpp"
#include "kdl_peer.hpp"

namespace evoik::bench {

std::vector<ChainsRow> run_chains(const ChainsConfig& c) {
  std::vector<ChainsRow> rows;
  for (int n : c.sizes) {
    for (const Tolerance& tol : c.tolerances) {
      ChainsRow evoik_row;
      std::vector<ChainsRow> kdl_rows;
      Progress progress("[chains] " + std::to_string(n) + " joints " + tol.label(),
                        static_cast<std::size_t>(c.chains) * static_cast<std::size_t>(c.targets) * (kdl_built() ? 3 : 1));
      for (int k = 0; k < c.chains; ++k) {
        const RobotModel robot = random_chain(c.seed, n, k);
        const std::vector<ProblemSetup> problems = make_problems(make_targets(robot, c.targets, c.seed), static_cast<std::size_t>(c.targets), robot.home());
        int prismatic = 0;
        for (const Joint& j : robot.joints()) prismatic += j.type == JointType::Prismatic;
        SolverOptions o;
        o.seed = c.seed;
        o.tolerance_position_mm = tol.position_mm;
        o.tolerance_orientation_deg = tol.orientation_deg;
        Solver solver(robot, o, make_threads_backend(1));
        evoik_row.solver = "evoik";
        evoik_row.settings = solver.backend().description() + "; m = " + std::to_string(solver.options().population) + ", u = " +
                             std::to_string(o.parents) + ", cap " + std::to_string(o.max_generations) + " generations";
        single_solves(solver, problems, tol, evoik_row.stats, progress);
        evoik_row.prismatic += prismatic;
        std::vector<std::unique_ptr<PeerSolver>> peers = make_kdl_solvers(robot, tol, c.kdl_max_iterations);
        kdl_rows.resize(peers.size());
        for (std::size_t p = 0; p < peers.size(); ++p) {
          PeerSolver& peer = *peers[p];
          kdl_rows[p].solver = peer.name();
          kdl_rows[p].settings = peer.settings() + "; from home, one attempt";
          kdl_rows[p].prismatic += prismatic;
          peer_solves(peer, robot, problems, tol,
                      [&](const Eigen::VectorXd& q) { return answer_within_limits(robot, q, peer.respects_limits()); },
                      kdl_rows[p].stats, progress);
        }
      }
      progress.finish();
      kdl_rows.insert(kdl_rows.begin(), std::move(evoik_row));
      for (ChainsRow& r : kdl_rows) {
        r.dof = n;
        r.chains = c.chains;
        r.tolerance = tol.label();
        rows.push_back(std::move(r));
      }
    }
  }
  return rows;
}

nlohmann::json chains_json(const std::vector<ChainsRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const ChainsRow& r : rows) {
    const TrialStats& s = r.stats;
    const Summary g = summarize(s.generations), t = summarize(s.time_us);
    a.push_back({{"dof", r.dof},
                 {"chains", r.chains},
                 {"prismatic_joints", r.prismatic},
                 {"tolerance", r.tolerance},
                 {"solver", r.solver},
                 {"settings", r.settings},
                 {"targets", s.trials},
                 {"solved", s.successes},
                 {"unverified", s.unverified},
                 {"reached_outside_limits", s.outside_limits},
                 {"success_rate", json_num(s.success_rate())},
                 {"generations", s.generations.empty() ? nlohmann::json(nullptr)
                                                       : nlohmann::json{{"mean", json_num(g.mean)}, {"p95", json_num(g.p95)}, {"max", json_num(g.max)}}},
                 {"time_us", {{"p50", json_num(t.p50)}, {"p95", json_num(t.p95)}}}});
  }
  return a;
}

std::string chains_csv(const std::vector<ChainsRow>& rows) {
  std::ostringstream s;
  s << "dof,chains,prismatic_joints,tolerance,solver,targets,solved,unverified,reached_outside_limits,success_rate,mean_generations,p95_generations,"
       "max_generations,p50_time_us,p95_time_us\n";
  for (const ChainsRow& r : rows) {
    const TrialStats& t = r.stats;
    const bool gens = !t.generations.empty();
    const Summary g = summarize(t.generations), tm = summarize(t.time_us);
    s << r.dof << ',' << r.chains << ',' << r.prismatic << ',' << csv_text(r.tolerance) << ',' << csv_text(r.solver) << ',' << t.trials
      << ',' << t.successes << ',' << t.unverified << ',' << t.outside_limits << ',' << csv_num(t.success_rate()) << ',' << (gens ? csv_num(g.mean) : "") << ','
      << (gens ? csv_num(g.p95) : "") << ',' << (gens ? csv_num(g.max) : "") << ',' << csv_num(tm.p50) << ',' << csv_num(tm.p95) << "\n";
  }
  return s.str();
}

std::string chains_markdown(const std::vector<ChainsRow>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const ChainsRow& r : rows) {
    const TrialStats& t = r.stats;
    const bool gens = !t.generations.empty();
    const Summary g = summarize(t.generations), tm = summarize(t.time_us);
    body.push_back({std::to_string(r.dof), std::to_string(r.chains), std::to_string(r.prismatic), r.tolerance, r.solver,
                    std::to_string(t.successes) + "/" + std::to_string(t.trials) + " (" + fmt(100 * t.success_rate(), 1) + " %)",
                    std::to_string(t.outside_limits),
                    gens ? fmt(g.mean, 2) : "-", gens ? fmt(g.p95, 0) + " / " + fmt(g.max, 0) : "-", fmt(tm.p50, 1), fmt(tm.p95, 1)});
  }
  return markdown_table({"DoF", "chains", "prismatic joints", "tolerance", "solver", "solved (reference FK, limits)",
                         "reached outside the limits", "mean gen",
                         "p95 / max gen", "p50 us", "p95 us"},
                        body);
}

}  // namespace evoik::bench
