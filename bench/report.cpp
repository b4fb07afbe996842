#include "report.hpp"

#include <algorithm>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include "kdl_peer.hpp"

namespace evoik::bench {

QuickSizes QuickSizes::tiny() {
  QuickSizes q;
  q.table2_targets = 1;
  q.table2_seeds = 1;
  q.printed_rows_seeds = 1;
  q.figures_targets = 1;
  q.figures_seeds = 1;
  q.figures_noise_step = 1.0;
  q.peers_targets = 1;
  q.peers_batch = 4;
  q.peers_opencl_latency = 1;
  q.throughput_batch = 16;
  q.throughput_repeat = 1;
  q.solutions_targets = 1;
  q.max_generations = 200;
  return q;
}

void save_table2(const std::vector<Table2Row>& rows, const std::string& dir) {
  if (dir.empty()) return;
  write_file(dir, "table2.csv", table2_csv(rows));
  write_file(dir, "table2.json", table2_json(rows).dump(2) + "\n");
  write_file(dir, "table2_trials.csv", table2_trials_csv(rows));
}

void save_printed_rows(const std::vector<PrintedRowResult>& rows, const std::string& dir) {
  if (dir.empty()) return;
  write_file(dir, "table2_rows.csv", printed_rows_csv(rows));
  write_file(dir, "table2_rows.json", printed_rows_json(rows).dump(2) + "\n");
}

void save_peers(const std::vector<PeerRow>& rows, const std::vector<std::string>& notes, const std::string& dir) {
  if (dir.empty()) return;
  write_file(dir, "peers.csv", peers_csv(rows));
  write_file(dir, "peers_trials.csv", peers_trials_csv(rows));
  write_file(dir, "peers.json", nlohmann::json{{"rows", peers_json(rows)}, {"notes", notes}}.dump(2) + "\n");
}

void save_throughput(const std::vector<ThroughputRow>& rows, const std::string& dir) {
  if (dir.empty()) return;
  write_file(dir, "throughput.csv", throughput_csv(rows));
  write_file(dir, "throughput.json", throughput_document(rows).dump(2) + "\n");
}

std::vector<std::string> save_figures(const std::vector<FigurePoint>& points, const std::string& dir, std::string* message) {
  if (dir.empty()) return {};
  write_file(dir, "figures.json", figures_json(points).dump(2) + "\n");
  return write_figures(points, dir, message);
}

std::optional<double> opencl_to_threads_ratio(const std::vector<ThroughputRow>& rows) {
  const ThroughputRow *t = nullptr, *o = nullptr;
  for (const auto& r : rows) {
    if (r.backend == "threads" && !t) t = &r;
    if (r.backend == "opencl" && !o) o = &r;
  }
  if (!t || !o || t->solves_per_s <= 0) return std::nullopt;
  return o->solves_per_s / t->solves_per_s;
}

nlohmann::json throughput_document(const std::vector<ThroughputRow>& rows) {
  const auto ratio = opencl_to_threads_ratio(rows);
  return {{"rows", throughput_json(rows)}, {"opencl_to_threads", ratio ? nlohmann::json(*ratio) : nlohmann::json(nullptr)}};
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) {
        std::string m = line.substr(c + 1);
        m.erase(0, m.find_first_not_of(" \t"));
        return m;
      }
    }
  }
  return "unknown";
}

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  if (!(f >> a >> b >> c)) return "unknown";
  return a + " " + b + " " + c;
}

int cpu_cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

namespace {

const Table2Row* find_t2(const std::vector<Table2Row>& rows, const std::string& robot, const std::string& method, int u,
                         const std::string& tol) {
  for (const auto& r : rows)
    if (r.robot == robot && r.method == method && r.parents == u && r.tolerance == tol) return &r;
  return nullptr;
}

const PeerRow* find_peer(const std::vector<PeerRow>& rows, const std::string& robot, const std::string& solver,
                         const std::string& tol) {
  for (const auto& r : rows)
    if (r.robot == robot && r.solver == solver && r.tolerance == tol) return &r;
  return nullptr;
}

std::string pct(const TrialStats& s) { return fmt(100.0 * s.success_rate(), 1) + " %"; }

std::string today() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&t));
  return buf;
}

}  // namespace

nlohmann::json run_report(const ReportConfig& rc) {
  const double t_start = now_us();
  const std::string load_at_start = load_average();
  const std::string dir = rc.out_dir;
  ensure_dir(dir);
  BackendChoice threads = rc.backend;
  threads.kind = "threads";
  const std::string opencl_device = probe_opencl(rc.backend);
  const bool have_opencl = rc.opencl && opencl_built() && opencl_device.rfind("none", 0) != 0;
  std::string gnuplot_version;
  const bool have_gnuplot = gnuplot_available(&gnuplot_version);
  std::vector<double> phase_s;

  // Table II, both methods, plus the tight rows.
  double t0 = now_us();
  Table2Config t2;
  t2.run.backend = threads;
  t2.run.seed = rc.seed;
  t2.run.max_generations = rc.sizes.max_generations;
  t2.targets = rc.sizes.table2_targets;
  t2.seeds = rc.sizes.table2_seeds;
  const std::vector<Table2Row> table2 = run_table2(t2);
  save_table2(table2, dir);
  // Table II's printed rows (cheap: four targets per robot)
  PrintedRowsConfig pr;
  pr.run = t2.run;
  pr.seeds = rc.sizes.printed_rows_seeds;
  const std::vector<PrintedRowResult> printed = run_printed_rows(pr);
  save_printed_rows(printed, dir);
  phase_s.push_back((now_us() - t0) * 1e-6);

  // Figures 1-3, the paper's method.
  t0 = now_us();
  FiguresConfig fc;
  fc.run.backend = threads;
  fc.run.seed = rc.seed;
  fc.run.max_generations = rc.sizes.max_generations;
  fc.targets = rc.sizes.figures_targets;
  fc.seeds = rc.sizes.figures_seeds;
  fc.noises = FiguresConfig::default_noises(rc.sizes.figures_noise_step);
  const std::vector<FigurePoint> figs = run_figures(fc);
  std::string fig_message;
  const std::vector<std::string> pngs = save_figures(figs, dir, &fig_message);
  phase_s.push_back((now_us() - t0) * 1e-6);

  // Peers.
  t0 = now_us();
  PeersConfig pc;
  pc.run.backend = rc.backend;
  pc.run.seed = rc.seed;
  pc.run.max_generations = rc.sizes.max_generations;
  pc.targets = rc.sizes.peers_targets;
  pc.batch = rc.sizes.peers_batch;
  pc.evoik_opencl = have_opencl;
  pc.opencl_latency_targets = rc.sizes.peers_opencl_latency;
  std::vector<std::string> peer_notes;
  const std::vector<PeerRow> peers = run_peers(pc, &peer_notes);
  save_peers(peers, peer_notes, dir);
  phase_s.push_back((now_us() - t0) * 1e-6);

  // Throughput.
  t0 = now_us();
  ThroughputConfig tc;
  tc.seed = rc.seed;
  tc.max_generations = rc.sizes.max_generations;
  tc.repeat = rc.sizes.throughput_repeat;
  tc.batch = rc.sizes.throughput_batch;
  tc.backends = {threads};
  if (have_opencl) {
    BackendChoice o = rc.backend;
    o.kind = "opencl";
    tc.backends.push_back(o);
  }
  const std::vector<ThroughputRow> tput = run_throughput(tc);
  save_throughput(tput, dir);
  phase_s.push_back((now_us() - t0) * 1e-6);

  // Several solutions per target.
  t0 = now_us();
  SolutionsConfig sc;
  sc.robots = peer_robots();
  sc.targets = rc.sizes.solutions_targets;
  sc.solutions = rc.sizes.solutions_asked;
  sc.seed = rc.seed;
  const std::vector<SolutionsRow> sols = run_solutions(sc);
  write_file(dir, "solutions.csv", solutions_csv(sols));
  write_file(dir, "solutions.json", solutions_json(sols).dump(2) + "\n");
  phase_s.push_back((now_us() - t0) * 1e-6);
  const double total_s = (now_us() - t_start) * 1e-6;

  // ---- report.md ----
  const std::string tol1 = paper_tolerance().label(), tol5 = tight_tolerance().label();
  std::ostringstream md;
  md << "# evoik-bench report\n\n"
     << "Generated " << today() << " by `" << rc.command_line << "` in " << fmt(total_s, 1) << " s (Table II "
     << fmt(phase_s[0], 1) << " s, figures " << fmt(phase_s[1], 1) << " s, peers " << fmt(phase_s[2], 1)
     << " s, throughput " << fmt(phase_s[3], 1) << " s, solutions " << fmt(phase_s[4], 1) << " s). "
     << (rc.sizes.table2_targets < 5 ? "**Smoke-test sizes (--tiny): these numbers mean nothing.**"
                                       : "This is the *quick* version of every experiment: smaller samples than the paper's "
                                         "20 x 20, so means carry sampling noise of several percent.")
     << "\n\n";

  md << "## Machine\n\n"
     << "- CPU: " << cpu_model() << ", " << cpu_cores() << " logical cores\n"
     << "- OpenCL: " << (rc.opencl ? opencl_device : "not used (--no-opencl); " + opencl_device) << "\n"
     << "- Peer: " << kdl_description() << "\n"
     << "- Plots: " << (have_gnuplot ? gnuplot_version : std::string("gnuplot not found")) << "\n"
     << "- Load average (1, 5, 15 min) at the start: " << load_at_start << ", at the end: " << load_average()
     << " (where these approach the core count, other work shared the CPUs and inflated the timings)\n"
     << "- Timings are wall-clock on a shared machine; compare rows of the same run (ratios), not across runs.\n\n";

  md << "## Headline (" << tol1 << ", start at home)\n\n";
  {
    std::vector<std::vector<std::string>> body;
    for (const std::string& r : paper_robots()) {
      const Table2Row* pp = find_t2(table2, r, "paper", 4, tol1);
      const Table2Row* ev = find_t2(table2, r, "evoik", 4, tol1);
      const Table2Row* evt = find_t2(table2, r, "evoik", 4, tol5);
      const PeerRow* lma = find_peer(peers, r, "KDL LMA", tol1);
      const PeerRow* nr = find_peer(peers, r, "KDL NR_JL", tol1);
      const PeerRow* et = find_peer(peers, r, "evoik threads", tol1);
      const PeerRow* eta = find_peer(peers, r, "evoik threads, all cores", tol1);
      auto gen = [](const Table2Row* x) { return x ? fmt(x->mean_generations(), 2) : std::string("-"); };
      auto kdl = [](const PeerRow* x) {
        return x ? pct(x->stats) + ", " + fmt(median(x->stats.time_us), 1) + " us" : std::string("not built");
      };
      body.push_back({r, fmt(paper_mean_generations(r, 4), 2), gen(pp), gen(ev), gen(evt),
                      ev ? pct(ev->stats) : "-", ev ? fmt(median(ev->stats.time_us), 1) : "-",
                      eta ? fmt(median(eta->stats.time_us), 1) : "-",
                      et ? fmt(et->throughput_per_s, 0) : "-", kdl(lma), kdl(nr)});
    }
    md << markdown_table({"robot", "paper Table II gen", "evoik --method paper gen", "evoik default gen",
                          "default gen at " + tol5, "default success", "default median us", "default median us (all cores)",
                          "default solves/s (all cores)",
                          "KDL LMA success, median", "KDL NR_JL success, median"},
                         body)
       << "\nGenerations: mean over all trials of Table II below; latency: single solves on one thread (Table II), "
       << "and on all cores (peers: a generation's parent families split over the workers); solves/s: "
       << "`solve_batch` on all cores (peers experiment). KDL: one attempt from home, single thread.\n\n";
  }

  md << "## Table II (" << t2.targets << " targets x " << t2.seeds << " seeds per robot, m = "
     << default_populations_text() << ")\n\n"
     << table2_markdown(table2)
     << "\n- *proposed* is u = 4, *parallel* the predecessor's parallel method, u = 1; *paper gen* is the paper's Table II "
        "average for that method (at its m = 24; the evoik rows run evoik's default m) and *ratio* = mean gen / paper gen. "
        "Rows at "
     << tol5 << " are the default method at TRAC-IK's tolerance (the paper has no such column).\n"
     << "- success: converged and checked independently with `evoik::tool_pose` (both tolerances, joint limits).\n"
     << "- errors: mean over successful solves; times: one `solve_batch` of a single problem on `ThreadsBackend(1)` "
        "(what `Solver::solve` does), median and p95 over all trials.\n"
     << "- Files: [table2.csv](table2.csv), [table2.json](table2.json), every trial (target joints, seed, generations, "
        "time): [table2_trials.csv](table2_trials.csv).\n\n";

  md << "## Table II's printed rows (" << pr.seeds << " seeds per row, u = 4, m = "
     << default_populations_text() << ", " << tol1 << ")\n\n"
     << "The paper prints four test cases per robot with their iteration counts (one run each). Here the targets are "
        "the FK of the joints it printed for them (the pose its solution reached), each solved from home with both "
        "methods, the paper's without joint limits as above.\n\n"
     << printed_rows_markdown(printed)
     << "\n- Files: [table2_rows.csv](table2_rows.csv), [table2_rows.json](table2_rows.json).\n\n";

  md << "## Figures (" << fc.targets << " targets x " << fc.seeds << " seeds per point, --method paper)\n\n";
  if (!fig_message.empty()) md << "**No images:** " << fig_message << ".\n\n";
  const char* captions[] = {"", "Figure 1: mean generations vs population m for u in {1, 2, 3, 4, 6, 8, 12}, Puma 560",
                            "Figure 2: mean generations vs tolerance, 10 mm / 5 deg down to 0.01 mm / 0.005 deg",
                            "Figure 3: mean generations vs Jacobian noise sigma, 0 to 2"};
  for (int f = 1; f <= 3; ++f) {
    const std::string base = "fig" + std::to_string(f);
    md << "### " << captions[f] << "\n\n";
    if (std::find(pngs.begin(), pngs.end(), base + ".png") != pngs.end()) md << "![" << captions[f] << "](" << base << ".png)\n\n";
    else md << "(image not generated)\n\n";
    md << "Data: [" << base << ".csv](" << base << ".csv), script: [" << base << ".gp](" << base << ".gp).\n\n";
  }
  md << "Trials that reach the generation cap (" << fc.run.max_generations
     << ") count with the cap in the means; each CSV row has the success rate.\n\n";

  md << "## Peers (" << pc.targets << " targets per robot, each solved once from home)\n\n" << peers_markdown(peers) << "\n";
  for (const auto& n : peer_notes) md << "- " << n << "\n";
  {
    std::vector<std::string> seen;
    for (const auto& r : peers) {
      const std::string key = r.solver + " (" + r.tolerance + ")";
      if (std::find(seen.begin(), seen.end(), key) != seen.end() || r.robot != peers.front().robot) continue;
      seen.push_back(key);
      md << "- " << key << ": " << r.settings << "; throughput: " << r.throughput_note << "\n";
    }
  }
  md << "- KDL's answers are checked like evoik's, with `evoik::tool_pose` against both tolerances (and the joint limits "
        "for NR_JL; LMA ignores limits and is checked without them). KDL's chain is built from the same robot file "
        "(KDL::Frame::DH / DH_Craig1989 per joint, tool as the last segment's tip).\n\n";

  md << "## Throughput (" << tc.robot << ", batch " << tc.batch << ", random reachable targets from home, " << tol1 << ")\n\n"
     << throughput_markdown(tput) << "\n";
  if (const auto r = opencl_to_threads_ratio(tput)) md << "OpenCL / threads: " << fmt(*r, 2) << "\n\n";
  md << "Only `Solver::solve_batch` is timed: *solves/s* after a first call of the same batch, whose rate is *first call "
        "solves/s* (it also pays for the solver's buffers: page faults). *in backend*: the share of that time spent in the "
        "backend (load, evaluate, gather; `Solver::last_profile`), the rest in the host loop.\n\n";

  md << "## Several solutions per target (" << sc.solutions << " asked, " << sc.targets << " targets per robot, " << tol1
     << ")\n\n"
     << solutions_markdown(sols)
     << "\n`solve --solutions " << sc.solutions << "`: single solves from home on one thread; every solution is checked "
        "with `evoik::tool_pose` against both tolerances and the limits. Files: [solutions.csv](solutions.csv), "
        "[solutions.json](solutions.json).\n\n";

  md << "## Regenerate\n\n```sh\n"
     << "cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j\n"
     << rc.command_line << "\n"
     << "# the same experiments one at a time (quick sizes):\n"
     << "build/bench/evoik-bench table2 --quick --seed " << rc.seed << " --out " << dir << "\n"
     << "build/bench/evoik-bench figures --quick --seed " << rc.seed << " --out " << dir << "\n"
     << "build/bench/evoik-bench peers --quick --seed " << rc.seed << (have_opencl ? " --backend auto" : " --backend threads")
     << " --out " << dir << "\n"
     << "build/bench/evoik-bench throughput --robot " << tc.robot << " --batch " << tc.batch
     << (have_opencl ? " --backend both" : " --backend threads") << " --seed " << rc.seed << " --out " << dir << "\n"
     << "build/bench/evoik-bench solutions --targets " << sc.targets << " --solutions " << sc.solutions << " --seed " << rc.seed
     << " --out " << dir << "\n"
     << "# full sizes (20 x 20 as in the paper): drop --quick\n```\n\n";

  md << "## Definitions\n\n"
     << "- Targets: FK of joints drawn uniformly within the limits (std::mt19937_64 seeded with the seed XOR FNV-1a(robot "
        "name)); every experiment and every solver sees the same targets for the same seed.\n"
     << "- Trial (target t, seed s) is problem id t * seeds + s: its random stream is the same in a single solve and in a "
        "batch, so Table II and the figures agree where their settings coincide.\n"
     << "- Percentiles: linear interpolation between closest ranks (Hyndman & Fan type 7, numpy's default); p50 = median.\n";
  write_file(dir, "report.md", md.str());

  nlohmann::json summary = {{"report", join_path(dir, "report.md")},
                            {"seconds", total_s},
                            {"phases_s", phase_s},
                            {"cpu", cpu_model()},
                            {"cores", cpu_cores()},
                            {"load_average_start", load_at_start},
                            {"opencl", opencl_device},
                            {"kdl", kdl_description()},
                            {"figures", pngs},
                            {"figures_message", fig_message},
                            {"table2", table2_json(table2)},
                            {"peers", peers_json(peers)},
                            {"throughput", throughput_json(tput)},
                            {"solutions", solutions_json(sols)}};
  return summary;
}

}  // namespace evoik::bench
