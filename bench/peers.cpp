// evoik beside Orocos KDL on identical targets, and batch throughput.
#include <algorithm>
#include <sstream>

#include "evoik/robot_file.hpp"
#include "experiments.hpp"
#include "kdl_peer.hpp"

namespace evoik::bench {

namespace {

/// Times one solve_batch call over the problems, after a warm-up batch.
double timed_batch(Solver& solver, const std::vector<ProblemSetup>& problems, std::vector<Result>* results,
                   std::size_t warmup) {
  if (problems.empty()) return 0;
  const std::size_t w = std::min(warmup, problems.size());
  if (w > 0) (void)solver.solve_batch(std::vector<ProblemSetup>(problems.begin(), problems.begin() + static_cast<long>(w)));
  const double t0 = now_us();
  std::vector<Result> r = solver.solve_batch(problems);
  const double t1 = now_us();
  if (results) *results = std::move(r);
  return (t1 - t0) * 1e-6;
}

SolverOptions options_for(const RunConfig& run, const BackendChoice& b, Method method, const Tolerance& tol) {
  SolverOptions o = base_options(b, method, run.seed);
  o.tolerance_position_mm = tol.position_mm;
  o.tolerance_orientation_deg = tol.orientation_deg;
  o.max_generations = run.max_generations;
  return o;
}

}  // namespace

void peer_solves(PeerSolver& peer, const RobotModel& robot, const std::vector<ProblemSetup>& problems, const Tolerance& tol,
                 const std::function<bool(const Eigen::VectorXd&)>& limits_ok, TrialStats& stats, Progress& progress) {
  if (problems.empty()) return;
  Eigen::VectorXd q;
  (void)peer.solve(problems.front().target, problems.front().start, q);  // warm-up
  for (const ProblemSetup& p : problems) {
    const double t0 = now_us();
    (void)peer.solve(p.target, p.start, q);
    stats.time_us.push_back(now_us() - t0);
    ++stats.trials;
    const PoseError e = pose_error(robot, q, p.target);
    const bool reached = within(e, tol), ok = reached && limits_ok(q);
    // reached with a joint outside the limits (a solver that ignores them: modulo a turn), counted whether or not
    // `limits_ok` takes it as a success (peers takes LMA's: the CSV and JSON say how many)
    stats.outside_limits += reached && !answer_within_limits(robot, q, peer.respects_limits());
    stats.ids.push_back(p.id);
    stats.ok.push_back(ok);
    if (ok) {
      ++stats.successes;
      stats.position_error_mm.push_back(e.position_mm);
      stats.orientation_error_deg.push_back(e.orientation_deg);
    }
    progress.step();
  }
}

std::vector<PeerRow> run_peers(const PeersConfig& c, std::vector<std::string>* notes) {
  std::vector<PeerRow> rows;
  const std::vector<Method> methods = c.run.methods.empty() ? std::vector<Method>{Method::Evoik} : c.run.methods;
  std::vector<BackendChoice> evoik_backends;
  if (c.evoik_threads) {
    BackendChoice t = c.run.backend;
    t.kind = "threads";
    evoik_backends.push_back(t);
  }
  if (c.evoik_opencl) {
    BackendChoice o = c.run.backend;
    o.kind = "opencl";
    evoik_backends.push_back(o);
  }
  std::vector<std::pair<Method, BackendChoice>> evoik_configs;
  for (Method m : methods)
    for (const BackendChoice& b : evoik_backends) evoik_configs.emplace_back(m, b);
  if (notes && !kdl_built()) notes->push_back("KDL: not built (install liborocos-kdl-dev and reconfigure): no KDL rows");
  for (const std::string& name : c.robots) {
    const RobotModel robot = load_robot(name);
    const std::vector<Target> targets = make_targets(robot, c.targets, c.run.seed);
    const std::vector<ProblemSetup> problems = make_problems(targets, targets.size(), robot.home());
    for (const Tolerance& tol : c.tolerances) {
      for (const auto& [method, b] : evoik_configs) {
        const SolverOptions o = options_for(c.run, b, method, tol);
        PeerRow row;
        row.robot = name;
        row.tolerance = tol.label();
        row.tol_pos_mm = tol.position_mm;
        row.tol_ori_deg = tol.orientation_deg;
        row.solver = "evoik " + b.kind;
        row.method = to_string(method);
        std::vector<ProblemSetup> lat = problems;
        if (b.kind == "opencl" && c.opencl_latency_targets > 0 && lat.size() > static_cast<std::size_t>(c.opencl_latency_targets))
          lat.resize(static_cast<std::size_t>(c.opencl_latency_targets));
        {
          Solver single(robot, o, make_backend(b, 1));
          row.settings = single.backend().description() + "; m = " + std::to_string(single.options().population) + ", u = " +
                         std::to_string(o.parents) + ", cap " + std::to_string(o.max_generations) + " generations";
          Progress progress("[peers] " + name + " " + row.tolerance + " " + row.solver + " latency", lat.size());
          single_solves(single, lat, tol, row.stats, progress);
        }
        {
          Solver many(robot, o, make_backend(b, 0));
          const std::vector<ProblemSetup> batch = make_problems(targets, static_cast<std::size_t>(std::max(1, c.batch)), robot.home());
          const double s = timed_batch(many, batch, nullptr, std::min<std::size_t>(batch.size(), 256));
          row.throughput_per_s = s > 0 ? static_cast<double>(batch.size()) / s : 0;
          row.throughput_note = "solve_batch of " + std::to_string(batch.size()) + " (targets repeated), " + many.backend().description();
        }
        if (b.kind == "threads") {
          // the same single solves with every core on each generation (the
          // pool splits one problem's parent families over the workers)
          PeerRow all = row;
          all.solver = "evoik threads, all cores";
          all.stats = TrialStats{};
          Solver single(robot, o, make_backend(b, 0));
          all.settings = single.backend().description() + "; single solves, the families of each generation split over the workers";
          Progress progress("[peers] " + name + " " + row.tolerance + " " + all.solver + " latency", lat.size());
          single_solves(single, lat, tol, all.stats, progress);
          rows.push_back(std::move(row));
          rows.push_back(std::move(all));
        } else {
          rows.push_back(std::move(row));
        }
      }
      for (auto& peer : make_kdl_solvers(robot, tol, c.kdl_max_iterations)) {
        PeerRow row;
        row.robot = name;
        row.tolerance = tol.label();
        row.tol_pos_mm = tol.position_mm;
        row.tol_ori_deg = tol.orientation_deg;
        row.solver = peer->name();
        row.method = "-";
        row.settings = peer->settings() + "; start at home, one attempt, no restarts";
        Progress progress("[peers] " + name + " " + row.tolerance + " " + row.solver, problems.size());
        const bool strict = peer->respects_limits();  // LMA's answers are not held to the limits here
        peer_solves(*peer, robot, problems, tol, [&](const Eigen::VectorXd& q) { return !strict || robot.within_limits(q, 1e-9); },
                    row.stats, progress);
        double total_us = 0;
        for (double t : row.stats.time_us) total_us += t;
        row.throughput_per_s = total_us > 0 ? static_cast<double>(problems.size()) / (total_us * 1e-6) : 0;
        row.throughput_note = "single thread (solves/s x 1: KDL solvers are not batched)";
        rows.push_back(std::move(row));
      }
    }
  }
  return rows;
}

nlohmann::json peers_json(const std::vector<PeerRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const PeerRow& r : rows) {
    const TrialStats& s = r.stats;
    a.push_back({{"robot", r.robot},
                 {"tolerance", r.tolerance},
                 {"tolerance_position_mm", r.tol_pos_mm},
                 {"tolerance_orientation_deg", r.tol_ori_deg},
                 {"solver", r.solver},
                 {"method", r.method},
                 {"trials", s.trials},
                 {"successes", s.successes},
                 {"unverified", s.unverified},
                 {"reached_outside_limits", s.outside_limits},
                 {"success_rate", json_num(s.success_rate())},
                 {"mean_generations", s.generations.empty() ? nlohmann::json(nullptr) : json_num(mean(s.generations))},
                 {"mean_position_error_mm", json_num(mean(s.position_error_mm))},
                 {"mean_orientation_error_deg", json_num(mean(s.orientation_error_deg))},
                 {"median_time_us", json_num(median(s.time_us))},
                 {"p95_time_us", json_num(percentile(s.time_us, 95))},
                 {"throughput_per_s", json_num(r.throughput_per_s)},
                 {"throughput_note", r.throughput_note},
                 {"settings", r.settings}});
  }
  return a;
}

std::string peers_csv(const std::vector<PeerRow>& rows) {
  std::ostringstream s;
  s << "robot,tolerance,solver,method,trials,successes,reached_outside_limits,success_rate,mean_generations,mean_position_error_mm,"
       "mean_orientation_error_deg,median_time_us,p95_time_us,throughput_per_s,throughput_note\n";
  for (const PeerRow& r : rows) {
    const TrialStats& t = r.stats;
    s << csv_text(r.robot) << ',' << csv_text(r.tolerance) << ',' << csv_text(r.solver) << ',' << csv_text(r.method) << ',' << t.trials << ',' << t.successes << ','
      << t.outside_limits << ',' << csv_num(t.success_rate()) << ',' << (t.generations.empty() ? "" : csv_num(mean(t.generations))) << ','
      << csv_num(mean(t.position_error_mm)) << ',' << csv_num(mean(t.orientation_error_deg)) << ','
      << csv_num(median(t.time_us)) << ',' << csv_num(percentile(t.time_us, 95)) << ',' << csv_num(r.throughput_per_s)
      << ',' << csv_text(r.throughput_note) << "\n";
  }
  return s.str();
}

std::string peers_trials_csv(const std::vector<PeerRow>& rows) {
  std::ostringstream s;
  s << "robot,tolerance,solver,method,problem_id,succeeded,time_us,generations\n";
  for (const PeerRow& r : rows) {
    const TrialStats& t = r.stats;
    const bool gens = t.generations.size() == t.trials;  // evoik's; KDL's attempts are not generations
    for (std::size_t i = 0; i < t.trials; ++i) {
      s << csv_text(r.robot) << ',' << csv_text(r.tolerance) << ',' << csv_text(r.solver) << ',' << csv_text(r.method) << ','
        << t.ids[i] << ',' << static_cast<int>(t.ok[i]) << ',' << (i < t.time_us.size() ? csv_num(t.time_us[i]) : "") << ','
        << (gens ? csv_num(t.generations[i]) : "") << "\n";
    }
  }
  return s.str();
}

std::string peers_markdown(const std::vector<PeerRow>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const PeerRow& r : rows) {
    const TrialStats& t = r.stats;
    std::string tp = fmt(r.throughput_per_s, 0);
    if (r.solver.rfind("KDL", 0) == 0) tp += " (1 thread)";
    body.push_back({r.robot, r.tolerance, r.solver, std::to_string(t.successes) + "/" + std::to_string(t.trials),
                    fmt(100.0 * t.success_rate(), 1), t.generations.empty() ? "-" : fmt(mean(t.generations), 2),
                    fmt(median(t.time_us), 1), fmt(percentile(t.time_us, 95), 1), tp});
  }
  return markdown_table({"robot", "tolerance", "solver", "success", "success %", "mean gen", "median us", "p95 us", "solves/s"},
                        body);
}

// ---- throughput -----------------------------------------------------------------

std::vector<ThroughputRow> run_throughput(const ThroughputConfig& c) {
  std::vector<ThroughputRow> rows;
  const RobotModel robot = load_robot(c.robot);
  const std::vector<Target> targets = make_targets(robot, c.batch, c.seed);
  const std::vector<ProblemSetup> problems = make_problems(targets, targets.size(), robot.home());
  for (const BackendChoice& b : c.backends) {
    SolverOptions o = base_options(b, c.method, c.seed);
    o.tolerance_position_mm = c.tolerance.position_mm;
    o.tolerance_orientation_deg = c.tolerance.orientation_deg;
    o.max_generations = c.max_generations;
    o.population = c.population;
    o.parents = c.parents;
    Solver solver(robot, o, make_backend(b, c.threads));
    ThroughputRow row;
    row.population = solver.options().population;
    row.parents = c.parents;
    row.robot = c.robot;
    row.backend = b.kind;
    row.description = solver.backend().description();
    row.method = to_string(c.method);
    row.tolerance = c.tolerance.label();
    row.batch = c.batch;
    row.threads = b.kind == "threads" ? c.threads : 0;
    Progress progress("[throughput] " + c.robot + " " + b.kind + " batch " + std::to_string(c.batch),
                      static_cast<std::size_t>(std::max(1, c.repeat)));
    std::vector<Result> results;
    // the warm-up: the batch itself, timed too (the solver's first call), or c.warmup problems before the first timed call
    if (c.warmup < 0) row.first_call_seconds = timed_batch(solver, problems, nullptr, 0);
    for (int k = 0; k < std::max(1, c.repeat); ++k) {
      row.all_seconds.push_back(timed_batch(solver, problems, &results, k == 0 && c.warmup > 0 ? static_cast<std::size_t>(c.warmup) : 0));
      row.profile = solver.last_profile();
      progress.step();
    }
    progress.finish();
    row.seconds = median(row.all_seconds);
    row.solves_per_s = row.seconds > 0 ? static_cast<double>(problems.size()) / row.seconds : 0;
    add_results(row.stats, solver.robot(), results, problems, c.tolerance);
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json throughput_json(const std::vector<ThroughputRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const ThroughputRow& r : rows) {
    const Summary g = summarize(r.stats.generations);
    a.push_back({{"robot", r.robot},
                 {"backend", r.backend},
                 {"description", r.description},
                 {"method", r.method},
                 {"tolerance", r.tolerance},
                 {"batch", r.batch},
                 {"threads", r.threads},
                 {"population", r.population},
                 {"parents", r.parents},
                 {"seconds", r.seconds},
                 {"all_seconds", r.all_seconds},
                 {"solves_per_s", r.solves_per_s},
                 {"first_call_seconds", json_num(r.first_call_seconds > 0 ? r.first_call_seconds : std::nan(""))},
                 {"success_rate", json_num(r.stats.success_rate())},
                 {"successes", r.stats.successes},
                 {"generations", {{"mean", json_num(g.mean)}, {"p50", json_num(g.p50)}, {"p95", json_num(g.p95)}, {"max", json_num(g.max)}}},
                 {"profile_s", {{"load", r.profile.load_s}, {"evaluate", r.profile.evaluate_s}, {"select", r.profile.select_s},
                                {"gather", r.profile.gather_s}, {"total", r.profile.total_s},
                                {"generations", r.profile.generations}, {"problem_generations", r.profile.evaluated}}}});
  }
  return a;
}

std::string throughput_csv(const std::vector<ThroughputRow>& rows) {
  std::ostringstream s;
  s << "robot,backend,method,tolerance,batch,threads,seconds,solves_per_s,success_rate,mean_generations,p50_generations,"
       "p95_generations,max_generations,description,load_s,evaluate_s,select_s,gather_s,first_call_seconds,population,parents\n";
  for (const ThroughputRow& r : rows) {
    const Summary g = summarize(r.stats.generations);
    s << csv_text(r.robot) << ',' << csv_text(r.backend) << ',' << csv_text(r.method) << ',' << csv_text(r.tolerance) << ',' << r.batch << ',' << r.threads << ','
      << csv_num(r.seconds) << ',' << csv_num(r.solves_per_s) << ',' << csv_num(r.stats.success_rate()) << ','
      << csv_num(g.mean) << ',' << csv_num(g.p50) << ',' << csv_num(g.p95) << ',' << csv_num(g.max) << ',' << csv_text(r.description)
      << ',' << csv_num(r.profile.load_s) << ',' << csv_num(r.profile.evaluate_s) << ',' << csv_num(r.profile.select_s) << ','
      << csv_num(r.profile.gather_s) << ',' << csv_num(r.first_call_seconds > 0 ? r.first_call_seconds : std::nan("")) << ','
      << r.population << ',' << r.parents << "\n";
  }
  return s.str();
}

std::string throughput_markdown(const std::vector<ThroughputRow>& rows) {
  std::vector<std::vector<std::string>> body;
  for (const ThroughputRow& r : rows) {
    const Summary g = summarize(r.stats.generations);
    const SolveProfile& p = r.profile;
    const double in_backend = p.total_s > 0 ? 100.0 * (p.load_s + p.evaluate_s + p.gather_s) / p.total_s : 0.0;
    body.push_back({r.robot, r.description, r.method, r.tolerance, std::to_string(r.batch), fmt(r.seconds, 3),
                    fmt(r.solves_per_s, 0),
                    r.first_call_seconds > 0 ? fmt(static_cast<double>(r.batch) / r.first_call_seconds, 0) : "-",
                    std::to_string(r.stats.successes) + "/" + std::to_string(r.stats.trials), fmt(g.mean, 2), fmt(g.p50, 1),
                    fmt(g.p95, 1), fmt(g.max, 0), fmt(in_backend, 0) + " %"});
  }
  return markdown_table({"robot", "backend", "method", "tolerance", "batch", "seconds", "solves/s", "first call solves/s",
                         "success", "mean gen", "p50 gen", "p95 gen", "max gen", "in backend"},
                        body);
}

}  // namespace evoik::bench
