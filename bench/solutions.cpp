// How many distinct solutions evoik finds per target (SolverOptions::solutions),
// each checked against the target with the reference FK, and how long it takes.
#include <algorithm>
#include <sstream>

#include "bench/common.hpp"
#include "bench/experiments.hpp"
#include "bench/stats.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/threads_backend.hpp"

namespace evoik::bench {

std::vector<SolutionsRow> run_solutions(const SolutionsConfig& c) {
  std::vector<SolutionsRow> rows;
  for (const std::string& name : c.robots) {
    const RobotModel robot = load_robot(name);
    const std::vector<Target> targets = make_targets(robot, c.targets, c.seed);
    SolverOptions o;
    o.seed = c.seed;
    o.solutions = c.solutions;
    o.population = c.population;
    o.solution_generations = c.solution_generations;
    o.tolerance_position_mm = c.tolerance.position_mm;
    o.tolerance_orientation_deg = c.tolerance.orientation_deg;
    Solver solver(robot, o, make_threads_backend(1));
    SolutionsRow row;
    row.robot = name;
    row.dof = robot.dof();
    row.asked = c.solutions;
    row.tolerance = c.tolerance.label();
    Progress progress("[solutions] " + name, targets.size());
    (void)solver.solve(targets.front().pose);  // warm-up
    for (const Target& t : targets) {
      const double t0 = now_us();
      const Result r = solver.solve(t.pose);
      row.time_us.push_back(now_us() - t0);
      row.generations.push_back(r.generations);
      row.found.push_back(static_cast<double>(r.solutions.size()));
      double best_m = 0, best_i = 0, m0 = 0, i0 = 0;  // the best, and the first found's
      for (const Solution& s : r.solutions) {
        ++row.solutions;
        if (within(pose_error(robot, s.joints, t.pose), c.tolerance) && robot.within_limits(s.joints, 1e-9)) ++row.valid;
        const double m = manipulability(robot, s.joints), i = isotropy(robot, s.joints);
        if (&s == &r.solutions.front()) m0 = m, i0 = i;
        best_m = std::max(best_m, m);
        best_i = std::max(best_i, i);
      }
      if (m0 > 0) row.manipulability_gain.push_back(best_m / m0);
      if (i0 > 0) row.isotropy_gain.push_back(best_i / i0);
      progress.step();
    }
    progress.finish();
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json solutions_json(const std::vector<SolutionsRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const SolutionsRow& r : rows) {
    const Summary f = summarize(r.found), t = summarize(r.time_us), g = summarize(r.generations);
    a.push_back({{"robot", r.robot},
                 {"dof", r.dof},
                 {"targets", r.found.size()},
                 {"asked", r.asked},
                 {"tolerance", r.tolerance},
                 {"found", {{"mean", json_num(f.mean)}, {"min", json_num(f.min)}, {"max", json_num(f.max)}}},
                 {"solutions", r.solutions},
                 {"valid", r.valid},
                 {"time_us", {{"p50", json_num(t.p50)}, {"p95", json_num(t.p95)}}},
                 {"generations", {{"p50", json_num(g.p50)}, {"max", json_num(g.max)}}},
                 {"best_over_first_found", {{"manipulability_median", json_num(median(r.manipulability_gain))},
                                            {"isotropy_median", json_num(median(r.isotropy_gain))}}}});
  }
  return a;
}

std::string solutions_csv(const std::vector<SolutionsRow>& rows) {
  std::ostringstream s;
  s << "robot,dof,targets,asked,tolerance,mean_found,min_found,max_found,solutions,valid,p50_time_us,p95_time_us,"
       "p50_generations,max_generations,best_over_first_manipulability_median,best_over_first_isotropy_median\n";
  for (const SolutionsRow& r : rows) {
    const Summary f = summarize(r.found), t = summarize(r.time_us), g = summarize(r.generations);
    s << csv_text(r.robot) << ',' << r.dof << ',' << r.found.size() << ',' << r.asked << ',' << csv_text(r.tolerance) << ',' << csv_num(f.mean) << ','
      << csv_num(f.min) << ',' << csv_num(f.max) << ',' << r.solutions << ',' << r.valid << ',' << csv_num(t.p50) << ','
      << csv_num(t.p95) << ',' << csv_num(g.p50) << ',' << csv_num(g.max) << ',' << csv_num(median(r.manipulability_gain)) << ','
      << csv_num(median(r.isotropy_gain)) << "\n";
  }
  return s.str();
}

std::string solutions_markdown(const std::vector<SolutionsRow>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const SolutionsRow& r : rows) {
    const Summary f = summarize(r.found), t = summarize(r.time_us), g = summarize(r.generations);
    body.push_back({r.robot, std::to_string(r.dof), std::to_string(r.found.size()), std::to_string(r.asked), fmt(f.mean, 2),
                    fmt(f.min, 0) + "-" + fmt(f.max, 0), std::to_string(r.valid) + "/" + std::to_string(r.solutions),
                    fmt(t.p50, 0), fmt(t.p95, 0), fmt(g.p50, 0), fmt(median(r.manipulability_gain), 2),
                    fmt(median(r.isotropy_gain), 2)});
  }
  return markdown_table({"robot", "DoF", "targets", "asked", "mean found", "range", "valid (reference FK)", "p50 us",
                         "p95 us", "p50 gen", "best / first manipulability (median)", "best / first isotropy (median)"},
                        body);
}

}  // namespace evoik::bench
