// Table II: the paper's four robots, 20 targets x 20 seeds, u = 4 and 1, each
// method's default m (the paper's 24; evoik's 16).
#include <cmath>
#include <sstream>

#include "evoik/robot_file.hpp"
#include "experiments.hpp"

namespace evoik::bench {

void add_results(TrialStats& stats, const RobotModel& robot, const std::vector<Result>& results,
                 const std::vector<ProblemSetup>& problems, const Tolerance& tol) {
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Result& r = results[i];
    ++stats.trials;
    stats.generations.push_back(r.generations);
    stats.ids.push_back(problems[i].id);
    stats.ok.push_back(0);
    if (!r.converged()) continue;
    const PoseError e = pose_error(robot, r.joints, problems[i].target);
    if (within(e, tol) && robot.within_limits(r.joints, 1e-9)) {
      ++stats.successes;
      stats.ok.back() = 1;
      stats.position_error_mm.push_back(e.position_mm);
      stats.orientation_error_deg.push_back(e.orientation_deg);
    } else {
      ++stats.unverified;
    }
  }
}

/// Single solves, one at a time: a batch of one problem (what Solver::solve
/// does, but with the problem's own id so each trial has its own random
/// stream), timed around the call. One untimed warm-up solve first.
void single_solves(Solver& solver, const std::vector<ProblemSetup>& problems, const Tolerance& tol,
                   TrialStats& stats, Progress& progress) {
  if (problems.empty()) return;
  std::vector<ProblemSetup> one{problems.front()};
  (void)solver.solve_batch(one);
  stats.time_us.reserve(problems.size());
  for (const ProblemSetup& p : problems) {
    one[0] = p;
    const double t0 = now_us();
    const std::vector<Result> r = solver.solve_batch(one);
    const double t1 = now_us();
    stats.time_us.push_back(t1 - t0);
    add_results(stats, solver.robot(), r, one, tol);
    progress.step();
  }
}

std::optional<double> Table2Row::ratio() const {
  if (!paper_mean || *paper_mean == 0) return std::nullopt;
  return mean_generations() / *paper_mean;
}

std::vector<Table2Row> run_table2(const Table2Config& c) {
  std::vector<Table2Row> rows;
  for (const std::string& name : c.robots) {
    const RobotModel robot = load_robot(name);
    const std::vector<Target> targets = make_targets(robot, c.targets, c.run.seed);
    const std::vector<ProblemSetup> problems = trial_problems(targets, c.seeds, robot.home());
    struct Job {
      Method method;
      int parents;
      Tolerance tol;
    };
    std::vector<Job> jobs;
    for (Method m : c.run.methods)
      for (int u : c.parents) jobs.push_back({m, u, paper_tolerance()});
    if (c.tight)
      for (Method m : c.run.methods)
        if (m == Method::Evoik) jobs.push_back({m, 4, tight_tolerance()});
    for (const Job& job : jobs) {
      SolverOptions o = run_options(c.run, job.method);
      o.population = c.population;
      o.parents = std::min(job.parents, o.resolved_population());
      o.tolerance_position_mm = job.tol.position_mm;
      o.tolerance_orientation_deg = job.tol.orientation_deg;
      o.max_generations = c.run.max_generations;
      Solver solver(robot, o, make_backend(c.run.backend, 1));
      Table2Row row;
      row.robot = name;
      row.method = to_string(job.method);
      row.variant = o.parents == 4 ? "proposed" : o.parents == 1 ? "parallel" : "u=" + std::to_string(o.parents);
      row.backend = solver.backend().description();
      row.tolerance = job.tol.label();
      row.population = solver.options().population;
      row.parents = o.parents;
      row.seeds = c.seeds;
      for (const Target& t : targets) row.target_joints.push_back(t.joints);
      row.tol_pos_mm = job.tol.position_mm;
      row.tol_ori_deg = job.tol.orientation_deg;
      // The paper's counts (m = 24) beside each method's default m, or beside m = 24.
      if (job.tol.label() == paper_tolerance().label() && (c.population == 0 || c.population == kPaperPopulation))
        row.paper_mean = paper_mean_generations(name, o.parents);
      Progress progress("[table2] " + name + " " + row.method + " u=" + std::to_string(o.parents) + " " + row.tolerance,
                        problems.size());
      single_solves(solver, problems, job.tol, row.stats, progress);
      progress.finish();
      if (row.stats.unverified > 0)
        note("[table2] warning: " + std::to_string(row.stats.unverified) + " solves reported converged but failed the tool_pose check");
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

nlohmann::json table2_json(const std::vector<Table2Row>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const Table2Row& r : rows) {
    const TrialStats& s = r.stats;
    nlohmann::json o;
    o["robot"] = r.robot;
    o["method"] = r.method;
    o["variant"] = r.variant;
    o["population"] = r.population;
    o["parents"] = r.parents;
    o["tolerance"] = r.tolerance;
    o["tolerance_position_mm"] = r.tol_pos_mm;
    o["tolerance_orientation_deg"] = r.tol_ori_deg;
    o["trials"] = s.trials;
    o["successes"] = s.successes;
    o["unverified"] = s.unverified;
    o["success_rate"] = json_num(s.success_rate());
    o["mean_generations"] = json_num(r.mean_generations());
    o["paper_mean_generations"] = r.paper_mean ? nlohmann::json(*r.paper_mean) : nlohmann::json(nullptr);
    o["ratio_to_paper"] = r.ratio() ? nlohmann::json(*r.ratio()) : nlohmann::json(nullptr);
    o["median_generations"] = json_num(median(s.generations));
    o["p95_generations"] = json_num(percentile(s.generations, 95));
    o["max_generations"] = json_num(percentile(s.generations, 100));
    o["mean_position_error_mm"] = json_num(mean(s.position_error_mm));
    o["mean_orientation_error_deg"] = json_num(mean(s.orientation_error_deg));
    o["median_time_us"] = json_num(median(s.time_us));
    o["p95_time_us"] = json_num(percentile(s.time_us, 95));
    o["mean_time_us"] = json_num(mean(s.time_us));
    o["backend"] = r.backend;
    a.push_back(o);
  }
  return a;
}

std::string table2_csv(const std::vector<Table2Row>& rows) {
  std::ostringstream s;
  s << "robot,method,variant,population,parents,tolerance,tolerance_position_mm,tolerance_orientation_deg,trials,successes,"
       "success_rate,mean_generations,paper_mean_generations,ratio_to_paper,median_generations,p95_generations,"
       "max_generations,mean_position_error_mm,mean_orientation_error_deg,median_time_us,p95_time_us,mean_time_us\n";
  for (const Table2Row& r : rows) {
    const TrialStats& t = r.stats;
    s << csv_text(r.robot) << ',' << csv_text(r.method) << ',' << csv_text(r.variant) << ',' << r.population << ',' << r.parents << ',' << csv_text(r.tolerance) << ','
      << csv_num(r.tol_pos_mm) << ',' << csv_num(r.tol_ori_deg) << ',' << t.trials << ',' << t.successes << ','
      << csv_num(t.success_rate()) << ',' << csv_num(r.mean_generations()) << ',' << (r.paper_mean ? csv_num(*r.paper_mean) : "")
      << ',' << (r.ratio() ? csv_num(*r.ratio()) : "") << ',' << csv_num(median(t.generations)) << ','
      << csv_num(percentile(t.generations, 95)) << ',' << csv_num(percentile(t.generations, 100)) << ','
      << csv_num(mean(t.position_error_mm)) << ',' << csv_num(mean(t.orientation_error_deg)) << ','
      << csv_num(median(t.time_us)) << ',' << csv_num(percentile(t.time_us, 95)) << ',' << csv_num(mean(t.time_us)) << '\n';
  }
  return s.str();
}

std::string table2_trials_csv(const std::vector<Table2Row>& rows) {
  std::ostringstream s;
  s << "robot,method,parents,tolerance,target,seed,problem_id,success,generations,time_us,target_joints_declared_units\n";
  for (const Table2Row& r : rows) {
    const RobotModel robot = load_robot(r.robot);
    const TrialStats& t = r.stats;
    for (std::size_t i = 0; i < t.ids.size(); ++i) {
      const std::uint32_t id = t.ids[i];
      const std::size_t target = id / static_cast<std::uint32_t>(std::max(1, r.seeds));
      s << csv_text(r.robot) << ',' << csv_text(r.method) << ',' << r.parents << ',' << csv_text(r.tolerance) << ',' << target << ','
        << id % static_cast<std::uint32_t>(std::max(1, r.seeds)) << ',' << id << ',' << int(t.ok[i]) << ','
        << t.generations[i] << ',' << (i < t.time_us.size() ? csv_num(t.time_us[i]) : "") << ',';
      if (target < r.target_joints.size()) {
        const Eigen::VectorXd q = robot.joints_to_declared(r.target_joints[target]);
        for (Eigen::Index k = 0; k < q.size(); ++k) s << (k ? " " : "") << csv_num(q[k]);
      }
      s << '\n';
    }
  }
  return s.str();
}

std::string table2_markdown(const std::vector<Table2Row>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const Table2Row& r : rows) {
    const TrialStats& t = r.stats;
    body.push_back({r.robot, r.method, r.variant + " (u=" + std::to_string(r.parents) + ")", r.tolerance,
                    std::to_string(t.successes) + "/" + std::to_string(t.trials), fmt(r.mean_generations(), 2),
                    fmt(r.paper_mean, 2), fmt(r.ratio(), 2), fmt(percentile(t.generations, 95), 0),
                    fmt(mean(t.position_error_mm), 3), fmt(mean(t.orientation_error_deg), 4), fmt(median(t.time_us), 1),
                    fmt(percentile(t.time_us, 95), 1)});
  }
  return markdown_table({"robot", "method", "variant", "tolerance", "success", "mean gen", "paper gen", "ratio", "p95 gen",
                         "pos err mm", "ori err deg", "median us", "p95 us"},
                        body);
}

std::string markdown_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> w(header.size(), 3);
  for (std::size_t i = 0; i < header.size(); ++i) w[i] = std::max(w[i], header[i].size());
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], r[i].size());
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (std::size_t i = 0; i < w.size(); ++i) {
      const std::string c = i < cells.size() ? cells[i] : "";
      s += " " + c + std::string(w[i] - c.size(), ' ') + " |";
    }
    return s + "\n";
  };
  std::string out = line(header);
  out += "|";
  for (std::size_t i = 0; i < w.size(); ++i) out += std::string(w[i] + 2, '-') + "|";
  out += "\n";
  for (const auto& r : rows) out += line(r);
  return out;
}

}  // namespace evoik::bench
