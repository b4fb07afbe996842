// evoik-bench: the paper's experiments (Table II, Figures 1-3), evoik beside
// Orocos KDL, batch throughput, and a report of all of them.
// Exit codes: 0 done, 1 failure, 2 bad input, 3 no usable compute device.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <iostream>
#include <limits>
#include <sstream>

#include "common.hpp"
#include "evoik/detail/decimal.hpp"
#include "evoik/errors.hpp"
#include "experiments.hpp"
#include "kdl_peer.hpp"
#include "report.hpp"

using namespace evoik;
using namespace evoik::bench;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) v.push_back(item);
  return v;
}

/// A comma-separated list of numbers above 0 (`integers`: whole ones), at least one; throws InputError naming the flag.
std::vector<double> positive_list(const std::string& flag, const std::string& text, bool integers) {
  std::vector<double> out;
  for (std::string item : split(text)) {
    // blanks around an item allowed ("10, 20"), as the CLI's lists allow them
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    const evoik::detail::DecimalRead r = evoik::detail::read_decimal(item);
    const double v = r.value;
    // integers are written in digits: 1e1 and 2.0 are not counts
    const bool digits = item.find_first_not_of("0123456789") == std::string::npos;
    if (r.status != evoik::detail::DecimalStatus::Number || !(v > 0) || (integers && (!digits || v > 2147483647)))
      throw InputError(flag + ": expected " + (integers ? "positive integers" : "numbers above 0") + ", found '" + item + "'" +
                       evoik::detail::decimal_range_note(r.status));
    out.push_back(v);
  }
  if (out.empty()) throw InputError(flag + ": expected at least one value, found '" + text + "'");
  return out;
}

std::vector<Method> methods_from(const std::string& s) {
  if (s == "both") return {Method::Paper, Method::Evoik};
  return {method_from_string(s)};
}

/// Flags every experiment takes.
struct Common {
  std::string backend = "threads", method, device, precision, out;
  std::uint64_t seed = 1;
  bool json = false, quick = false, quiet = false;
  int max_generations = 1000;

  void add(CLI::App* s, const std::string& default_method, const std::string& backend_choices,
           const std::string& method_choices = "evoik | paper | both") {
    method = default_method;
    s->add_option("--backend", backend, "evoik backend: " + backend_choices)->capture_default_str();
    s->add_option("--method", method, method_choices)->capture_default_str();
    s->add_option("--seed", seed, "seed of the targets and of the solver's random streams")->capture_default_str();
    s->add_option("--out", out, "directory for the CSV/JSON (and PNG) files");
    s->add_flag("--json", json, "print JSON on stdout instead of tables");
    s->add_flag("--quick", quick, "the quick version (smaller samples)");
    s->add_flag("--quiet", quiet, "no progress on stderr");
    s->add_option("--device", device, "OpenCL device: index or name substring");
    s->add_option("--precision", precision, "kernel precision: float | double (default: float on OpenCL, double on threads)")
        ->check(CLI::IsMember({"float", "double"}));
    s->add_option("--max-generations", max_generations, "generation cap per solve")->capture_default_str();
  }
  /// --alpha-floor and --alpha-decay: the paper method's step attenuation (the experiments that run it).
  void add_alpha(CLI::App* s) {
    s->add_option("--alpha-floor", alpha_floor, "--method paper: alpha_t = max(floor, decay^t), floor in (0, 1] (1: alpha 1 "
                                                "throughout)")->capture_default_str();
    s->add_option("--alpha-decay", alpha_decay, "--method paper: the decay per generation, in (0, 1]")->capture_default_str();
  }
  double alpha_floor = kPaperAlphaFloor, alpha_decay = kPaperAlphaDecay;
  /// --backend threads|opencl|both as the backends to run, with --device and --precision.
  std::vector<BackendChoice> backends() const {
    std::vector<BackendChoice> out;
    for (const char* k : {"threads", "opencl"})
      if (backend == k || backend == "both") {
        BackendChoice b;
        b.kind = k;
        b.device = device;
        b.precision = precision;
        out.push_back(b);
      }
    return out;
  }
  RunConfig run() const {
    RunConfig r;
    r.backend.kind = backend;
    r.backend.device = device;
    r.backend.precision = precision;
    r.methods = methods_from(method);
    r.seed = seed;
    r.max_generations = max_generations;
    r.alpha_floor = alpha_floor;
    r.alpha_decay = alpha_decay;
    return r;
  }
};

void check_backend(const std::string& b, std::initializer_list<const char*> allowed) {
  for (const char* a : allowed)
    if (b == a) return;
  std::string list;
  for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
  throw InputError("--backend: expected one of " + list + ", found '" + b + "'");
}

void print_saved(const std::string& dir, const std::string& what) {
  if (!dir.empty()) note(what + " written to " + dir);
}

/// An experiment's rows: NAME.csv and NAME.json in --out (if given), then JSON
/// ({"rows": ...} and `extra`) or the Markdown table on stdout.
void emit_rows(const Common& c, const std::string& name, const std::string& csv, const nlohmann::json& rows,
               const std::string& markdown, nlohmann::json extra = nlohmann::json::object()) {
  if (!c.out.empty()) {
    ensure_dir(c.out);
    write_file(c.out, name + ".csv", csv);
    write_file(c.out, name + ".json", rows.dump(2) + "\n");
  }
  if (c.json) {
    extra["rows"] = rows;
    std::cout << extra.dump(2) << std::endl;
  } else {
    std::cout << markdown;
  }
  print_saved(c.out, name + ".csv, " + name + ".json");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"evoik-bench: reproduce the paper's experiments and compare evoik with its peers"};
  app.require_subcommand(1);
  std::string command_line = "build/bench/evoik-bench";
  for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];

  // table2
  Common t2c;
  int t2_targets = 20, t2_seeds = 20, t2_population = 0;
  std::string t2_robots;
  bool t2_no_tight = false;
  CLI::App* t2 = app.add_subcommand("table2", "Table II: per paper robot, u = 4 (proposed) and u = 1 (parallel method)");
  t2c.add(t2, "both", "threads | opencl");
  t2c.add_alpha(t2);
  t2->add_option("--targets", t2_targets, "targets per robot")->capture_default_str();
  t2->add_option("--seeds", t2_seeds, "runs (seeds) per target")->capture_default_str();
  t2->add_option("--robots", t2_robots, "comma-separated robots (default: puma560,kuka,pa10-7c,scara)");
  t2->add_flag("--no-tight", t2_no_tight, "skip the rows at 1e-5 m / 1e-5 rad");
  t2->add_option("--population", t2_population,
                 "m of every row; 0: each method's default (paper 24, evoik 16); the paper's averages are shown beside these and m = 24")
      ->capture_default_str();

  // rows
  Common rwc;
  int rw_seeds = 20;
  std::string rw_robots;
  CLI::App* rw = app.add_subcommand(
      "rows", "Table II's printed rows: the paper's own targets (FK of its printed joints), solved from home, beside its counts");
  rwc.add(rw, "both", "threads | opencl");
  rwc.add_alpha(rw);
  rw->add_option("--seeds", rw_seeds, "runs (seeds) per row")->capture_default_str();
  rw->add_option("--robots", rw_robots, "comma-separated robots (default: puma560,kuka,pa10-7c,scara)");

  // figures
  Common fgc;
  int fg_targets = 20, fg_seeds = 20;
  std::string fg_which = "1,2,3", fg_robots;
  double fg_noise_step = 0.1;
  CLI::App* fg = app.add_subcommand("figures", "Figures 1-3: generations vs population, tolerance and noise");
  fgc.add(fg, "paper", "threads | opencl");
  fgc.add_alpha(fg);
  fg->add_option("--targets", fg_targets, "targets per robot")->capture_default_str();
  fg->add_option("--seeds", fg_seeds, "runs (seeds) per target")->capture_default_str();
  fg->add_option("--figure", fg_which, "which figures, e.g. 1,3")->capture_default_str();
  fg->add_option("--robots", fg_robots, "comma-separated robots for figures 2 and 3");
  fg->add_option("--noise-step", fg_noise_step, "sigma step of figure 3 (0 to 2)")->capture_default_str();

  // peers
  Common pec;
  int pe_targets = 100, pe_batch = 2000, pe_kdl_iter = 500, pe_ocl_lat = 0;
  std::string pe_robots;
  CLI::App* pe = app.add_subcommand("peers", "evoik vs KDL LMA and NR_JL on the same targets");
  pec.backend = "auto";  // (before add(): the help shows the default it captures)
  pec.add(pe, "evoik", "threads | opencl | both | auto (threads, plus OpenCL when a device works)");
  pe->add_option("--targets", pe_targets, "targets per robot")->capture_default_str();
  pe->add_option("--batch", pe_batch, "evoik throughput batch (targets repeated)")->capture_default_str();
  pe->add_option("--robots", pe_robots, "comma-separated robots (default: the paper's four, ur5, iiwa14, panda)");
  pe->add_option("--kdl-max-iterations", pe_kdl_iter, "KDL iteration budget per solve")->capture_default_str();
  pe->add_option("--opencl-latency-targets", pe_ocl_lat, "single OpenCL solves to time (0: all)")->capture_default_str();

  // throughput
  Common tpc;
  std::string tp_robot = "puma560";
  int tp_batch = 10000, tp_threads = 0, tp_warmup = -1, tp_repeat = 1, tp_population = 0, tp_parents = 4;
  double tp_tol_pos = 1.0, tp_tol_ori = 0.5;
  CLI::App* tp = app.add_subcommand("throughput", "solves/s of Solver::solve_batch on random reachable targets");
  tpc.add(tp, "evoik", "threads | opencl | both", "evoik | paper");
  tp->add_option("--robot", tp_robot, "robot")->capture_default_str();
  tp->add_option("--batch", tp_batch, "problems in the batch")->capture_default_str();
  tp->add_option("--threads", tp_threads, "threads backend workers (0: all cores)")->capture_default_str();
  tp->add_option("--tol-pos", tp_tol_pos, "position tolerance, mm")->capture_default_str();
  tp->add_option("--tol-ori", tp_tol_ori, "orientation tolerance, deg")->capture_default_str();
  tp->add_option("--population", tp_population, "m: children per generation (as solve --population), or 0: the method's default (evoik 16, paper 24)")
      ->capture_default_str();
  tp->add_option("--parents", tp_parents, "u: parents per generation (as solve --parents)")->capture_default_str();
  tp->add_option("--warmup", tp_warmup,
                 "problems in the warm-up solve_batch before the timed ones; -1: the whole batch, timed and printed as "
                 "the first call (a process's first call also pays for its memory's page faults)")
      ->check(CLI::Range(-1, std::numeric_limits<int>::max()))
      ->capture_default_str();
  tp->add_option("--repeat", tp_repeat, "timed solve_batch calls (the median is reported)")->capture_default_str();

  // solutions
  Common slc;
  int sl_targets = 50, sl_solutions = 8, sl_population = 0, sl_generations = 50;
  std::string sl_robots;
  CLI::App* sl = app.add_subcommand("solutions", "distinct solutions found per target (solve --solutions), checked, timed");
  sl->add_option("--targets", sl_targets, "targets per robot")->capture_default_str();
  sl->add_option("--solutions", sl_solutions, "solutions asked per target (1 to 64)")->capture_default_str();
  sl->add_option("--population", sl_population, "m (as solve --population); 0: evoik's default")->capture_default_str();
  sl->add_option("--solution-generations", sl_generations, "generations searched after the first solution (as solve)")
      ->capture_default_str();
  sl->add_option("--robots", sl_robots, "comma-separated robots (default: the whole catalog)");
  sl->add_option("--seed", slc.seed, "seed of the targets and of the solver's random streams")->capture_default_str();
  sl->add_option("--out", slc.out, "directory for solutions.csv and solutions.json");
  sl->add_flag("--json", slc.json, "print JSON on stdout instead of a table");
  sl->add_flag("--quiet", slc.quiet, "no progress on stderr");

  // orientation
  Common orc;
  int or_targets = 100, or_kdl_iter = 500;
  std::string or_robots;
  CLI::App* orr = app.add_subcommand("orientation", "z-axis-only and position-only targets (solve --orientation), checked, timed, beside KDL");
  orr->add_option("--targets", or_targets, "targets per robot and task")->capture_default_str();
  orr->add_option("--robots", or_robots, "comma-separated robots (default: the whole catalog)");
  orr->add_option("--kdl-max-iterations", or_kdl_iter, "KDL iteration budget per solve")->capture_default_str();
  bool or_no_derived = false;
  orr->add_flag("--no-derived", or_no_derived, "leave out the Puma without J6 and the UR5 with its tool at 60 deg");
  orr->add_option("--seed", orc.seed, "seed of the targets and of the solver's random streams")->capture_default_str();
  orr->add_option("--out", orc.out, "directory for orientation.csv and orientation.json");
  orr->add_flag("--json", orc.json, "print JSON on stdout instead of a table");
  orr->add_flag("--quiet", orc.quiet, "no progress on stderr");

  // reach
  Common rcc;
  std::string rc_robots, rc_caps = "30,100,1000", rc_orientation = "full";
  int rc_cells = 6, rc_directions = 26, rc_threads = 0;
  CLI::App* rc = app.add_subcommand("reach", "reachability maps (evoik reach) of each robot's cube at several generation caps, timed");
  rcc.add(rc, "evoik", "threads | opencl | both", "evoik");
  rc->get_option("--max-generations")->group("");  // out of --help (it listed it): refused with a message naming --caps
  rc->add_option("--robots", rc_robots, "comma-separated robots (default: puma560,ur5)");
  rc->add_option("--cells", rc_cells, "voxels per half side of the robot's cube (voxel = reach bound / cells)")->capture_default_str();
  rc->add_option("--directions", rc_directions, "tool z axes per voxel")->capture_default_str();
  rc->add_option("--orientation", rc_orientation, "full | z-axis | none")->capture_default_str();
  rc->add_option("--caps", rc_caps, "comma-separated generation caps, a map each")->capture_default_str();
  rc->add_option("--threads", rc_threads, "threads backend workers (0: all cores)")->capture_default_str();

  // path
  Common pac;
  PathConfig pa_c;
  std::string pa_robots;
  CLI::App* pa = app.add_subcommand("path", "paths (evoik path) along joint-space segments and around closed loops: continuity, repeatability, distance to the limits and time per waypoint, beside evoik from home and KDL from the previous answer");
  pa->add_option("--robots", pa_robots, "comma-separated robots (default: the whole catalog)");
  pa->add_option("--paths", pa_c.paths, "segments per robot")->capture_default_str();
  pa->add_option("--waypoints", pa_c.waypoints, "waypoints per segment")->capture_default_str();
  pa->add_option("--reach", pa_c.reach_deg, "how far each joint moves along a segment at most, deg")->capture_default_str();
  pa->add_option("--loops", pa_c.loops, "closed loops per robot (0: none), each traced --laps times")->capture_default_str();
  pa->add_option("--laps", pa_c.laps, "laps per loop")->capture_default_str();
  pa->add_option("--lap-waypoints", pa_c.lap_waypoints, "waypoints per lap")->capture_default_str();
  pa->add_option("--loop-radius", pa_c.loop_radius_m, "the loop's radius, m (a circle in x-y, rising and falling in z by 0.4 of it)")->capture_default_str();
  pa->add_option("--kdl-max-iterations", pa_c.kdl_max_iterations, "KDL iteration budget per solve")->capture_default_str();
  pa->add_option("--seed", pac.seed, "seed of the segments and of the solver's random streams")->capture_default_str();
  pa->add_option("--out", pac.out, "directory for path.csv and path.json");
  pa->add_flag("--json", pac.json, "print JSON on stdout instead of a table");
  pa->add_flag("--quiet", pac.quiet, "no progress on stderr");

  // budget
  Common buc;
  BudgetConfig bu_c;
  std::string bu_robots, bu_budgets;
  CLI::App* bu = app.add_subcommand("budget", "time budgets: targets solved within a wall-clock budget per solve (evoik --time-limit-ms, one worker) beside KDL restarted from random joints until the budget is spent");
  bu->add_option("--robots", bu_robots, "comma-separated robots (default: the whole catalog)");
  bu->add_option("--targets", bu_c.targets, "targets per robot (the FK of random joints, solved from home)")->capture_default_str();
  bu->add_option("--budgets", bu_budgets, "comma-separated budgets per solve in microseconds (default 20,50,100,200,500,1000)");
  bu->add_option("--lma-iterations", bu_c.lma_iterations, "KDL LMA's iteration cap per attempt, before a restart")->capture_default_str();
  bu->add_option("--nr-jl-iterations", bu_c.nr_jl_iterations, "KDL NR_JL's iteration cap per attempt, before a restart")->capture_default_str();
  bu->add_option("--seed", buc.seed, "seed of the targets and of the solver's random streams")->capture_default_str();
  bu->add_option("--out", buc.out, "directory for budget.csv and budget.json");
  bu->add_flag("--json", buc.json, "print JSON on stdout instead of a table");
  bu->add_flag("--quiet", buc.quiet, "no progress on stderr");

  // chains
  Common chc;
  ChainsConfig ch_c;
  std::string ch_sizes;
  CLI::App* ch = app.add_subcommand("chains", "random serial chains of 1 to 32 joints, revolute and prismatic in any mix (bench/random_chains.hpp): evoik beside KDL on the same targets");
  ch->add_option("--sizes", ch_sizes, "comma-separated joint counts, 1 to 32 (default 1-10,12,16,32)");
  ch->add_option("--chains", ch_c.chains, "chains per size")->capture_default_str();
  ch->add_option("--targets", ch_c.targets, "targets per chain (the FK of random joints, solved from home)")->capture_default_str();
  ch->add_option("--kdl-max-iterations", ch_c.kdl_max_iterations, "KDL iteration budget per solve")->capture_default_str();
  ch->add_option("--seed", chc.seed, "seed of the chains, the targets and the solver's random streams")->capture_default_str();
  ch->add_option("--out", chc.out, "directory for chains.csv and chains.json");
  ch->add_flag("--json", chc.json, "print JSON on stdout instead of a table");
  ch->add_flag("--quiet", chc.quiet, "no progress on stderr");

  // stall
  Common stc;
  StallConfig st_c;
  std::string st_robots, st_stalls = "25,50,100,200";
  CLI::App* st = app.add_subcommand("stall", "giving up early (solve --stall): targets drawn past the joint limits, solved without a stall and with each, timed; targets lost, answers changed, best poses of the unreached");
  stc.add(st, "evoik", "threads | opencl", "evoik");
  st->add_option("--robots", st_robots, "comma-separated robots (default: the whole catalog)");
  st->add_option("--targets", st_c.targets, "targets per robot (one solve_batch each)")->capture_default_str();
  st->add_option("--stalls", st_stalls, "comma-separated stalls, generations (a batch each, beside one without)")->capture_default_str();
  st->add_option("--threads", st_c.threads, "threads backend workers (0: all cores)")->capture_default_str();

  // report
  Common rpc;
  bool rp_no_opencl = false, rp_tiny = false;
  CLI::App* rp = app.add_subcommand("report", "quick version of table2, rows, figures, peers, throughput and solutions, written to DIR/report.md");
  rp->add_option("--out", rpc.out, "output directory")->required();
  rp->add_option("--seed", rpc.seed, "seed")->capture_default_str();
  rp->add_option("--device", rpc.device, "OpenCL device: index or name substring");
  rp->add_option("--precision", rpc.precision, "kernel precision: float | double (default: float on OpenCL, double on threads)")
      ->check(CLI::IsMember({"float", "double"}));
  rp->add_flag("--no-opencl", rp_no_opencl, "leave out the OpenCL rows");
  rp->add_flag("--tiny", rp_tiny, "smoke-test sizes (seconds; the numbers mean nothing)");
  rp->add_flag("--json", rpc.json, "print the report's JSON summary on stdout");
  rp->add_flag("--quiet", rpc.quiet, "no progress on stderr");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  const QuickSizes quick;
  try {
    if (t2->parsed()) {
      Progress::set_quiet(t2c.quiet);
      check_backend(t2c.backend, {"threads", "opencl"});
      Table2Config c;
      c.run = t2c.run();
      c.targets = t2c.quick && t2->count("--targets") == 0 ? quick.table2_targets : t2_targets;
      c.seeds = t2c.quick && t2->count("--seeds") == 0 ? quick.table2_seeds : t2_seeds;
      if (!t2_robots.empty()) c.robots = split(t2_robots);
      c.tight = !t2_no_tight;
      c.population = t2_population;
      if (c.targets < 1 || c.seeds < 1) throw InputError("--targets and --seeds: expected >= 1");
      const auto rows = run_table2(c);
      save_table2(rows, t2c.out);
      if (t2c.json) {
        std::cout << table2_json(rows).dump(2) << std::endl;
      } else {
        std::cout << "Table II: " << c.targets << " targets x " << c.seeds << " seeds per robot, m = "
                  << (c.population > 0 ? std::to_string(c.population) : default_populations_text())
                  << ", start at home; "
                  << "time = single solves, one at a time (threads: one worker)\n\n"
                  << table2_markdown(rows);
      }
      print_saved(t2c.out, "table2.csv, table2.json, table2_trials.csv");
      return 0;
    }
    if (rw->parsed()) {
      Progress::set_quiet(rwc.quiet);
      check_backend(rwc.backend, {"threads", "opencl"});
      PrintedRowsConfig c;
      c.run = rwc.run();
      c.seeds = rw_seeds;
      if (!rw_robots.empty()) c.robots = split(rw_robots);
      if (c.seeds < 1) throw InputError("--seeds: expected >= 1");
      const auto rows = run_printed_rows(c);
      save_printed_rows(rows, rwc.out);
      if (rwc.json) {
        std::cout << printed_rows_json(rows).dump(2) << std::endl;
      } else {
        std::cout << "Table II's printed rows: the FK of the paper's printed joints as targets, " << c.seeds
                  << " seeds each, from home, m = " << default_populations_text()
                  << ", u = 4, 1 mm / 0.5 deg (the paper's count is one run)\n\n"
                  << printed_rows_markdown(rows);
      }
      print_saved(rwc.out, "table2_rows.csv, table2_rows.json");
      return 0;
    }
    if (fg->parsed()) {
      Progress::set_quiet(fgc.quiet);
      check_backend(fgc.backend, {"threads", "opencl"});
      FiguresConfig c;
      c.run = fgc.run();
      c.targets = fgc.quick && fg->count("--targets") == 0 ? quick.figures_targets : fg_targets;
      c.seeds = fgc.quick && fg->count("--seeds") == 0 ? quick.figures_seeds : fg_seeds;
      const double step = fgc.quick && fg->count("--noise-step") == 0 ? quick.figures_noise_step : fg_noise_step;
      if (!(step > 0)) throw InputError("--noise-step: expected > 0");
      c.noises = FiguresConfig::default_noises(step);
      if (!fg_robots.empty()) c.robots = split(fg_robots);
      const auto which = split(fg_which);
      auto has = [&](const char* f) { return std::find(which.begin(), which.end(), f) != which.end(); };
      c.fig1 = has("1");
      c.fig2 = has("2");
      c.fig3 = has("3");
      if (c.targets < 1 || c.seeds < 1) throw InputError("--targets and --seeds: expected >= 1");
      const auto points = run_figures(c);
      std::string message;
      std::vector<std::string> pngs;
      if (!fgc.out.empty()) pngs = save_figures(points, fgc.out, &message);
      if (fgc.json) {
        nlohmann::json j = figures_json(points);
        j["png"] = pngs;
        if (!message.empty()) j["message"] = message;
        std::cout << j.dump(2) << std::endl;
      } else {
        for (int f = 1; f <= 3; ++f) {
          const std::string csv = figure_csv(points, f);
          if (csv.find('\n') + 1 < csv.size()) std::cout << "Figure " << f << " (CSV)\n" << csv << "\n";
        }
      }
      if (!message.empty()) note(message);
      print_saved(fgc.out, "figN.csv, figN.gp" + std::string(pngs.empty() ? "" : ", figN.png"));
      return 0;
    }
    if (pe->parsed()) {
      Progress::set_quiet(pec.quiet);
      check_backend(pec.backend, {"threads", "opencl", "both", "auto"});
      PeersConfig c;
      c.run = pec.run();
      c.run.backend.kind = "threads";
      c.targets = pec.quick && pe->count("--targets") == 0 ? quick.peers_targets : pe_targets;
      c.batch = pec.quick && pe->count("--batch") == 0 ? quick.peers_batch : pe_batch;
      c.kdl_max_iterations = pe_kdl_iter;
      c.opencl_latency_targets = pec.quick && pe->count("--opencl-latency-targets") == 0 ? quick.peers_opencl_latency : pe_ocl_lat;
      if (!pe_robots.empty()) c.robots = split(pe_robots);
      std::vector<std::string> notes;
      c.evoik_threads = pec.backend != "opencl";
      c.evoik_opencl = pec.backend == "opencl" || pec.backend == "both";
      if (pec.backend == "auto") {
        const std::string probe = probe_opencl(c.run.backend);
        c.evoik_opencl = probe.rfind("none", 0) != 0;
        notes.push_back("evoik OpenCL: " + probe);
      }
      if (c.targets < 1) throw InputError("--targets: expected >= 1");
      const auto rows = run_peers(c, &notes);
      save_peers(rows, notes, pec.out);
      if (pec.json) {
        std::cout << nlohmann::json{{"rows", peers_json(rows)}, {"notes", notes}}.dump(2) << std::endl;
      } else {
        std::cout << "Peers: " << c.targets << " targets per robot, start at home; latency = single solve, one thread\n\n"
                  << peers_markdown(rows) << "\n";
        for (const auto& n : notes) std::cout << "- " << n << "\n";
      }
      print_saved(pec.out, "peers.csv, peers.json, peers_trials.csv");
      return 0;
    }
    if (tp->parsed()) {
      Progress::set_quiet(tpc.quiet);
      check_backend(tpc.backend, {"threads", "opencl", "both"});
      ThroughputConfig c;
      c.robot = tp_robot;
      c.batch = tpc.quick && tp->count("--batch") == 0 ? 2000 : tp_batch;
      c.threads = tp_threads;
      c.method = method_from_string(tpc.method);
      c.tolerance = {tp_tol_pos, tp_tol_ori};
      c.seed = tpc.seed;
      c.max_generations = tpc.max_generations;
      c.warmup = tp_warmup;
      c.repeat = std::max(1, tp_repeat);
      c.population = tp_population;
      c.parents = tp_parents;
      c.backends = tpc.backends();
      if (c.batch < 1) throw InputError("--batch: expected >= 1");
      const auto rows = run_throughput(c);
      save_throughput(rows, tpc.out);
      const auto ratio = opencl_to_threads_ratio(rows);
      if (tpc.json) {
        std::cout << throughput_document(rows).dump(2) << std::endl;
      } else {
        std::cout << throughput_markdown(rows);
        for (const auto& r : rows) {
          std::cout << r.robot << " " << r.backend << ": " << fmt(r.solves_per_s, 0) << " solves/s (batch " << r.batch
                    << ", " << fmt(r.seconds, 3) << " s";
          if (r.first_call_seconds > 0)
            std::cout << "; the solver's first call " << fmt(static_cast<double>(r.batch) / r.first_call_seconds, 0) << " solves/s";
          std::cout << ")\n";
          const SolveProfile& p = r.profile;
          const auto share = [&](double x) { return fmt(p.total_s > 0 ? 100.0 * x / p.total_s : 0.0, 1) + " %"; };
          std::cout << "  time: backend evaluate " << share(p.evaluate_s) << ", host loop " << share(p.select_s) << ", gather "
                    << share(p.gather_s) << ", load " << share(p.load_s) << "; " << p.generations << " generations, "
                    << fmt(p.generations > 0 ? static_cast<double>(p.evaluated) / p.generations : 0.0, 0)
                    << " problems per generation on average\n";
        }
        if (ratio) std::cout << "opencl / threads = " << fmt(*ratio, 3) << "\n";
      }
      print_saved(tpc.out, "throughput.csv, throughput.json");
      return 0;
    }
    if (sl->parsed()) {
      Progress::set_quiet(slc.quiet);
      SolutionsConfig c;
      c.robots = sl_robots.empty() ? peer_robots() : split(sl_robots);
      c.targets = sl_targets;
      c.solutions = sl_solutions;
      c.population = sl_population;
      c.solution_generations = sl_generations;
      c.seed = slc.seed;
      if (c.targets < 1) throw InputError("--targets: expected >= 1");
      const auto rows = run_solutions(c);
      emit_rows(slc, "solutions", solutions_csv(rows), solutions_json(rows), solutions_markdown(rows));
      return 0;
    }
    if (orr->parsed()) {
      Progress::set_quiet(orc.quiet);
      OrientationConfig c;
      c.robots = or_robots.empty() ? peer_robots() : split(or_robots);
      c.targets = or_targets;
      c.kdl_max_iterations = or_kdl_iter;
      c.derived = !or_no_derived;
      c.seed = orc.seed;
      if (c.targets < 1) throw InputError("--targets: expected >= 1");
      if (c.kdl_max_iterations < 1) throw InputError("--kdl-max-iterations: expected >= 1");
      const auto rows = run_orientation(c);
      emit_rows(orc, "orientation", orientation_csv(rows), orientation_json(rows), orientation_markdown(rows),
                {{"kdl", kdl_description()}});
      return 0;
    }
    if (rc->parsed()) {
      Progress::set_quiet(rcc.quiet);
      check_backend(rcc.backend, {"threads", "opencl", "both"});
      if (rcc.method != "evoik") throw InputError("--method: reach maps run the evoik method");
      if (rc->count("--max-generations") > 0) throw InputError("--max-generations: reach takes --caps");
      ReachConfig c;
      c.robots = rc_robots.empty() ? std::vector<std::string>{"puma560", "ur5"} : split(rc_robots);
      // --quick: a map of 3 voxels per half side and 6 directions (the full one is 12^3 x 26 targets a cap)
      c.cells = rcc.quick && rc->count("--cells") == 0 ? 3 : rc_cells;
      c.directions = rcc.quick && rc->count("--directions") == 0 ? 6 : rc_directions;
      c.threads = rc_threads;
      c.seed = rcc.seed;
      c.orientation = orientation_from_string(rc_orientation);
      c.caps.clear();
      for (double cap : positive_list("--caps", rc_caps, true)) c.caps.push_back(static_cast<int>(cap));
      if (c.cells < 1 || c.cells > 200) throw InputError("--cells: expected 1 to 200");
      c.backends = rcc.backends();
      const auto rows = run_reach(c);
      nlohmann::json backends = nlohmann::json::object();
      for (const ReachRow& r : rows) backends[r.backend] = r.description;
      emit_rows(rcc, "reach", reach_csv(rows), reach_json(rows), reach_markdown(rows), {{"backends", backends}});
      return 0;
    }
    if (pa->parsed()) {
      Progress::set_quiet(pac.quiet);
      PathConfig c = pa_c;
      c.robots = pa_robots.empty() ? peer_robots() : split(pa_robots);
      c.seed = pac.seed;
      if (c.paths < 1) throw InputError("--paths: expected >= 1");
      if (c.waypoints < 2) throw InputError("--waypoints: expected >= 2");
      if (!(c.reach_deg > 0)) throw InputError("--reach: expected > 0 deg");
      if (c.kdl_max_iterations < 1) throw InputError("--kdl-max-iterations: expected >= 1");
      if (c.loops < 0) throw InputError("--loops: expected >= 0");
      if (c.laps < 2) throw InputError("--laps: expected >= 2 (the drift is measured between the last two)");
      if (c.lap_waypoints < 3) throw InputError("--lap-waypoints: expected >= 3");
      if (!(c.loop_radius_m > 0 && c.loop_radius_m < 10)) throw InputError("--loop-radius: expected a radius above 0 and below 10 m");
      const auto rows = run_path(c);
      emit_rows(pac, "path", path_csv(rows), path_json(rows), path_markdown(rows), {{"kdl", kdl_description()}});
      return 0;
    }
    if (bu->parsed()) {
      Progress::set_quiet(buc.quiet);
      BudgetConfig c = bu_c;
      c.robots = bu_robots.empty() ? peer_robots() : split(bu_robots);
      c.seed = buc.seed;
      if (bu->count("--budgets") > 0) c.budgets_us = positive_list("--budgets", bu_budgets, false);
      if (c.targets < 1) throw InputError("--targets: expected >= 1");
      if (c.lma_iterations < 1 || c.nr_jl_iterations < 1) throw InputError("--lma-iterations, --nr-jl-iterations: expected >= 1");
      const auto rows = run_budget(c);
      emit_rows(buc, "budget", budget_csv(rows), budget_json(rows), budget_markdown(rows), {{"kdl", kdl_description()}});
      return 0;
    }
    if (ch->parsed()) {
      Progress::set_quiet(chc.quiet);
      ChainsConfig c = ch_c;
      c.seed = chc.seed;
      if (ch->count("--sizes") > 0) {
        c.sizes.clear();
        for (double n : positive_list("--sizes", ch_sizes, true)) {
          if (n > kMaxJoints) throw InputError("--sizes: expected joint counts from 1 to " + std::to_string(kMaxJoints) + ", found " + fmt(n, 0));
          c.sizes.push_back(static_cast<int>(n));
        }
      }
      if (c.chains < 1 || c.targets < 1) throw InputError("--chains, --targets: expected >= 1");
      if (c.kdl_max_iterations < 1) throw InputError("--kdl-max-iterations: expected >= 1");
      const auto rows = run_chains(c);
      emit_rows(chc, "chains", chains_csv(rows), chains_json(rows), chains_markdown(rows), {{"kdl", kdl_description()}});
      return 0;
    }
    if (st->parsed()) {
      Progress::set_quiet(stc.quiet);
      check_backend(stc.backend, {"threads", "opencl"});
      if (stc.method != "evoik") throw InputError("--method: the stall experiment runs the evoik method only");
      StallConfig c = st_c;
      if (stc.quick && st->count("--targets") == 0) c.targets = 300;  // (--quick: a tenth of the targets)
      if (!st_robots.empty()) c.robots = split(st_robots);
      c.seed = stc.seed;
      c.max_generations = stc.max_generations;
      c.backend = stc.backends().front();
      c.stalls.clear();
      for (double n : positive_list("--stalls", st_stalls, true)) c.stalls.push_back(static_cast<int>(n));
      if (c.targets < 1) throw InputError("--targets: expected >= 1");
      if (c.max_generations < 1) throw InputError("--max-generations: expected >= 1");
      const auto rows = run_stall(c);
      emit_rows(stc, "stall", stall_csv(rows), stall_json(rows), stall_markdown(rows));
      return 0;
    }
    if (rp->parsed()) {
      Progress::set_quiet(rpc.quiet);
      ReportConfig c;
      c.out_dir = rpc.out;
      c.seed = rpc.seed;
      c.backend.device = rpc.device;
      c.backend.precision = rpc.precision;
      c.opencl = !rp_no_opencl;
      c.command_line = command_line;
      if (rp_tiny) c.sizes = QuickSizes::tiny();
      const nlohmann::json summary = run_report(c);
      if (rpc.json) std::cout << summary.dump(2) << std::endl;
      else std::cout << "report written to " << join_path(rpc.out, "report.md") << " in " << fmt(summary["seconds"].get<double>(), 1) << " s\n";
      return 0;
    }
  } catch (const DeviceError& e) {
    std::cerr << "evoik-bench: " << e.what() << std::endl;
    return 3;
  } catch (const InputError& e) {
    std::cerr << "evoik-bench: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "evoik-bench: " << e.what() << std::endl;
    return 1;
  }
  return 2;
}
