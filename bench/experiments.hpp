#pragma once
// The experiments of evoik-bench: Table II, Figures 1-3, the peers and the
// batch throughput. Each returns rows; the writers turn rows into JSON, CSV
// and Markdown tables.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"
#include "evoik/reach.hpp"
#include "evoik/solver.hpp"
#include "stats.hpp"

namespace evoik::bench {

class PeerSolver;

/// Settings shared by every experiment.
struct RunConfig {
  BackendChoice backend;
  std::vector<Method> methods{Method::Paper, Method::Evoik};
  std::uint64_t seed = 1;        ///< targets and the solver's random streams
  int max_generations = 1000;
  /// --method paper's step attenuation (SolverOptions::alpha_floor, alpha_decay)
  double alpha_floor = kPaperAlphaFloor, alpha_decay = kPaperAlphaDecay;
};

/// base_options for run's backend and seed, with its attenuation where the method is the paper's.
inline SolverOptions run_options(const RunConfig& run, Method method) {
  SolverOptions o = base_options(run.backend, method, run.seed);
  if (method == Method::Paper) {
    o.alpha_floor = run.alpha_floor;
    o.alpha_decay = run.alpha_decay;
  }
  return o;
}

/// The outcome of a set of trials (one solver configuration).
struct TrialStats {
  std::size_t trials = 0;
  std::size_t successes = 0;     ///< converged and verified with evoik::tool_pose, within limits
  std::size_t unverified = 0;    ///< reported converged but failed the independent check
  std::size_t outside_limits = 0;  ///< peer_solves: answers within both tolerances with a joint outside the limits (answer_within_limits)
  std::vector<double> generations;             ///< every trial
  std::vector<double> position_error_mm;       ///< successful trials, reference FK
  std::vector<double> orientation_error_deg;   ///< successful trials, reference FK
  std::vector<double> time_us;                 ///< per single solve (latency runs only)
  std::vector<std::uint32_t> ids;              ///< problem id of every trial
  std::vector<std::uint8_t> ok;                ///< 1 where the trial succeeded
  double success_rate() const { return bench::success_rate(successes, trials); }
};

// ---- Table II -------------------------------------------------------------------

struct Table2Config {
  RunConfig run;
  std::vector<std::string> robots = paper_robots();
  int targets = 20, seeds = 20;
  int population = 0;              ///< m; 0: each method's default (kPaperPopulation, kEvoikPopulation)
  std::vector<int> parents{4, 1};  ///< 4: proposed method, 1: the predecessor's parallel method
  bool tight = true;               ///< extra rows at 1e-5 m / 1e-5 rad, evoik method, u = 4
};

struct Table2Row {
  std::string robot, method, variant, backend, tolerance;
  int population = 0, parents = 4;  ///< as run (the solver's resolved m)
  int seeds = 1;                               ///< trial id = target * seeds + seed
  double tol_pos_mm = 1, tol_ori_deg = 0.5;
  TrialStats stats;
  std::vector<Eigen::VectorXd> target_joints;  ///< SI, per target
  std::optional<double> paper_mean;  ///< Table II average (1 mm / 0.5 deg rows only)
  double mean_generations() const { return mean(stats.generations); }
  std::optional<double> ratio() const;
};

/// Runs every robot x method x u (and the tight rows): single solves on one
/// thread, one solver per configuration, problem id = target * seeds + seed.
std::vector<Table2Row> run_table2(const Table2Config& config);
nlohmann::json table2_json(const std::vector<Table2Row>& rows);
std::string table2_csv(const std::vector<Table2Row>& rows);
std::string table2_markdown(const std::vector<Table2Row>& rows);
/// One line per trial (robot, method, u, tolerance, target, seed, success,
/// generations, time) and the target joints in the robot's declared units.
std::string table2_trials_csv(const std::vector<Table2Row>& rows);

// ---- Table II's printed rows -------------------------------------------------------

/// The paper's own targets: the FK of the joint solutions printed in Table II
/// (four rows per robot), each solved from home with `seeds` seeds per method
/// (u = 4, each method's default m, 1 mm / 0.5 deg; the paper method without joint limits, as
/// in run_table2), problem id = row index * seeds + seed.
struct PrintedRowsConfig {
  RunConfig run;
  std::vector<std::string> robots = paper_robots();
  int seeds = 20;
};

struct PrintedRowResult {
  std::string robot, method;
  int row = 0;               ///< 1-based, as in the paper
  int paper_iterations = 0;  ///< the count the paper printed for this row (one run)
  TrialStats stats;
};

std::vector<PrintedRowResult> run_printed_rows(const PrintedRowsConfig& config);
nlohmann::json printed_rows_json(const std::vector<PrintedRowResult>& rows);
std::string printed_rows_csv(const std::vector<PrintedRowResult>& rows);
/// One line per printed row and a mean per robot.
std::string printed_rows_markdown(const std::vector<PrintedRowResult>& rows);

// ---- Figures 1-3 ----------------------------------------------------------------

struct FiguresConfig {
  RunConfig run{BackendChoice{}, {Method::Paper}, 1, 1000};
  std::vector<std::string> robots = paper_robots();
  int targets = 20, seeds = 20;
  bool fig1 = true, fig2 = true, fig3 = true;
  std::string fig1_robot = "puma560";
  std::vector<int> populations{1, 2, 4, 8, 12, 24, 48, 96};
  std::vector<int> parents{1, 2, 3, 4, 6, 8, 12};
  std::vector<Tolerance> tolerances;  ///< empty: default_tolerances()
  std::vector<double> noises;         ///< empty: 0, 0.1, ..., 2
  static std::vector<Tolerance> default_tolerances();  ///< 10 mm / 5 deg ... 0.01 mm / 0.005 deg
  static std::vector<double> default_noises(double step);
};

struct FigurePoint {
  int figure = 1;
  std::string robot, method;
  int population = 24, parents = 4;
  double tol_pos_mm = 1, tol_ori_deg = 0.5, noise = 0.5;
  TrialStats stats;
};

/// Generation counts only (no timing): each configuration is one solve_batch
/// of targets x seeds problems on all cores.
std::vector<FigurePoint> run_figures(const FiguresConfig& config);
nlohmann::json figures_json(const std::vector<FigurePoint>& points);
std::string figure_csv(const std::vector<FigurePoint>& points, int figure);

/// Writes figN.csv, figN.gp and (with gnuplot) figN.png into dir. Returns the
/// PNG names written; `message` says why some are missing.
std::vector<std::string> write_figures(const std::vector<FigurePoint>& points, const std::string& dir,
                                       std::string* message);
/// gnuplot on PATH and able to write PNG?
bool gnuplot_available(std::string* version = nullptr);

// ---- peers ----------------------------------------------------------------------

struct PeersConfig {
  RunConfig run{BackendChoice{}, {Method::Evoik}, 1, 1000};
  std::vector<std::string> robots = peer_robots();
  int targets = 100;
  int batch = 2000;                ///< evoik throughput batch (the targets repeated)
  int kdl_max_iterations = 500;
  std::vector<Tolerance> tolerances{paper_tolerance(), tight_tolerance()};
  bool evoik_threads = true;
  bool evoik_opencl = false;
  int opencl_latency_targets = 0;  ///< 0: all targets (single solves on OpenCL are slow)
};

struct PeerRow {
  std::string robot, tolerance, solver, method, settings;
  double tol_pos_mm = 1, tol_ori_deg = 0.5;
  TrialStats stats;
  double throughput_per_s = 0;
  std::string throughput_note;
};

std::vector<PeerRow> run_peers(const PeersConfig& config, std::vector<std::string>* notes);
nlohmann::json peers_json(const std::vector<PeerRow>& rows);
std::string peers_csv(const std::vector<PeerRow>& rows);
/// One line per single solve of every row: its problem id, whether it succeeded
/// (the reference FK's check), its time and generation count (empty for KDL).
std::string peers_trials_csv(const std::vector<PeerRow>& rows);
std::string peers_markdown(const std::vector<PeerRow>& rows);

// ---- throughput -----------------------------------------------------------------

struct ThroughputConfig {
  std::string robot = "puma560";
  std::vector<BackendChoice> backends{BackendChoice{}};
  int batch = 10000;
  int threads = 0;  ///< threads backend workers (0 = all cores)
  Method method = Method::Evoik;
  Tolerance tolerance = paper_tolerance();
  std::uint64_t seed = 1;
  int max_generations = 1000;
  int population = 0, parents = 4;  ///< SolverOptions::population (0: the method's default) and parents (m, u)
  /// the warm-up solve_batch before the timed ones: -1, the whole batch, timed
  /// as the solver's first call (which also pays for its memory's page
  /// faults), so that the timed calls reuse the solver's buffers as a stream
  /// of batches does; N > 0: N problems, untimed; 0: none
  int warmup = -1;
  int repeat = 1;   ///< timed solve_batch calls; the median time is reported
};

struct ThroughputRow {
  std::string robot, backend, description, method, tolerance;
  int batch = 0, threads = 0;
  int population = 0, parents = 4;  ///< as run (the solver's resolved m)
  double seconds = 0, solves_per_s = 0;  ///< median over the repeats
  std::vector<double> all_seconds;
  double first_call_seconds = 0;  ///< the warm-up where it was the whole batch: the solver's first call (else 0)
  TrialStats stats;
  SolveProfile profile;  ///< of the last timed solve_batch: backend against host loop
};

/// Times only Solver::solve_batch on `batch` random reachable targets from
/// home, `repeat` times after the warm-up (ThroughputConfig::warmup).
std::vector<ThroughputRow> run_throughput(const ThroughputConfig& config);
nlohmann::json throughput_json(const std::vector<ThroughputRow>& rows);
std::string throughput_csv(const std::vector<ThroughputRow>& rows);
std::string throughput_markdown(const std::vector<ThroughputRow>& rows);

// ---- several solutions per target -----------------------------------------------

struct SolutionsConfig {
  std::vector<std::string> robots;
  int targets = 50;
  int solutions = 8;  ///< SolverOptions::solutions
  int population = 0;             ///< SolverOptions::population (0: evoik's default)
  int solution_generations = 50;  ///< SolverOptions::solution_generations
  Tolerance tolerance = paper_tolerance();
  std::uint64_t seed = 1;
};

struct SolutionsRow {
  std::string robot, tolerance;
  int dof = 0, asked = 0;
  std::vector<double> found, time_us, generations;  ///< per target
  int solutions = 0, valid = 0;  ///< all solutions, and those the reference FK and the limits confirm
  /// per target: the best manipulability (isotropy) among the solutions over the
  /// first found's, what SolutionOrder::Manipulability (Isotropy) gains over Found
  std::vector<double> manipulability_gain, isotropy_gain;
};

/// Single solves from home on one thread, `solutions` asked per target.
std::vector<SolutionsRow> run_solutions(const SolutionsConfig& config);
nlohmann::json solutions_json(const std::vector<SolutionsRow>& rows);
std::string solutions_csv(const std::vector<SolutionsRow>& rows);
std::string solutions_markdown(const std::vector<SolutionsRow>& rows);

// ---- orientation targets (SolverOptions::orientation) -----------------------------

struct OrientationConfig {
  std::vector<std::string> robots;
  int targets = 100;
  Tolerance tolerance = paper_tolerance();
  std::uint64_t seed = 1;
  int kdl_max_iterations = 500;
  bool derived = true;  ///< also the Puma without J6 and the UR5 with a tilted tool
};

/// One solver on one task: "z-axis" targets are reachable poses turned about
/// their own z axis at random, "position" targets reachable positions with a
/// random orientation; "full" the reachable poses themselves (the baseline).
struct OrientationRow {
  std::string robot, task, solver, tolerance;
  int dof = 0, targets = 0, solved = 0;  ///< solved: confirmed by the reference FK (and the limits)
  int outside_limits = 0;                ///< reached the target, but outside the joint limits
  std::vector<double> time_us, generations;  ///< per target (generations: evoik only)
};

/// Single solves from home on one thread; every answer checked with the
/// reference FK for what its task asks (the angle between the z axes, the
/// position), KDL's LMA with rotation weights 0 as the position-only peer.
std::vector<OrientationRow> run_orientation(const OrientationConfig& config);
nlohmann::json orientation_json(const std::vector<OrientationRow>& rows);
std::string orientation_csv(const std::vector<OrientationRow>& rows);
std::string orientation_markdown(const std::vector<OrientationRow>& rows);

// ---- reachability maps (evoik/reach.hpp) -----------------------------------------

struct ReachConfig {
  std::vector<std::string> robots;
  std::vector<BackendChoice> backends{BackendChoice{}};
  int threads = 0;         ///< threads backend workers (0 = all cores)
  int cells = 6;           ///< voxels per half side of the robot's cube: voxel = reach bound / cells
  int directions = 26;     ///< tool z axes per voxel
  Orientation orientation = Orientation::Full;
  std::vector<int> caps{30, 100, 1000};  ///< generation caps, one map each
  std::uint64_t seed = 1;
};

struct ReachRow {
  std::string robot, backend, description, orientation;
  double voxel_mm = 0;
  int grid = 0;  ///< voxels per axis
  int cap = 0;   ///< max_generations
  ReachSummary summary;
};

/// A map of each robot's cube (ReachGrid::around) per backend and cap, from home.
std::vector<ReachRow> run_reach(const ReachConfig& config);
nlohmann::json reach_json(const std::vector<ReachRow>& rows);
std::string reach_csv(const std::vector<ReachRow>& rows);
std::string reach_markdown(const std::vector<ReachRow>& rows);

// ---- paths (evoik/path.hpp) -------------------------------------------------------

struct PathConfig {
  std::vector<std::string> robots;
  int paths = 20;           ///< joint-space segments per robot
  int waypoints = 50;       ///< per segment
  double reach_deg = 60;    ///< how far each joint moves along a segment, at most (0.1 m per 60 deg for prismatic)
  Tolerance tolerance = paper_tolerance();
  std::uint64_t seed = 1;
  int kdl_max_iterations = 500;
  /// Closed loops: the tool traces a loop (a circle of `loop_radius_m` in the
  /// base's x-y plane with a figure-eight's rise in z) `laps` times, from a start
  /// within the middle half of each joint's range; `lap_waypoints` per lap.
  int loops = 10;
  int laps = 8;
  int lap_waypoints = 60;
  double loop_radius_m = 0.05;
};

struct PathRow {
  std::string robot, solver, tolerance;
  std::string kind;    ///< "segments" (joint-space segments) or "loops" (closed Cartesian loops, traced lap after lap)
  int dof = 0, waypoints = 0;
  int solved = 0;      ///< reference FK within both tolerances, and the limits
  int continuous = 0;  ///< solved, no joint more than 30 deg / 0.1 m from the previous solved answer
  int searched = 0;    ///< evoik path: waypoints where the nearest-solutions search ran
  double largest_step = 0;  ///< over solved waypoints, in units of the allowed step
  /// Over solved waypoints, the limited joints' least distance to a limit in
  /// half ranges (1: every joint in the middle of its range; 0: one at a limit),
  /// whole turns taken out for solvers that ignore the limits.
  double closest_to_limit = 1;
  /// Loops: per loop, how far the joints at the last lap's end lie from the
  /// lap's before (the same pose; the largest joint's, deg or mm), where both were solved.
  std::vector<double> lap_drift;
  std::vector<double> time_us;  ///< per waypoint
};

/// One thread, every waypoint timed: evoik's PathSolver (mid-range and least
/// motion), evoik from home per waypoint (segments), and KDL's LMA and NR_JL
/// from the previous answer; on joint-space segments and on closed loops.
std::vector<PathRow> run_path(const PathConfig& config);
nlohmann::json path_json(const std::vector<PathRow>& rows);
std::string path_csv(const std::vector<PathRow>& rows);
std::string path_markdown(const std::vector<PathRow>& rows);

// ---- time budgets ---------------------------------------------------------------

struct BudgetConfig {
  std::vector<std::string> robots;
  int targets = 200;
  std::vector<double> budgets_us{20, 50, 100, 200, 500, 1000};
  std::vector<Tolerance> tolerances{paper_tolerance(), tight_tolerance()};
  std::uint64_t seed = 1;
  /// KDL's iteration caps per attempt, before a restart from random joints
  /// (measured, counting only successes within the budget: LMA does best with about 30, NR_JL with about 10)
  int lma_iterations = 30, nr_jl_iterations = 10;
};

struct BudgetRow {
  std::string robot, tolerance, solver, settings;
  double budget_us = 0;
  /// successes: verified answers within the budget; time_us: per solve;
  /// generations: evoik's generations, or KDL's attempts (restarts + 1)
  TrialStats stats;
  int late = 0;  ///< verified answers that came after the budget (the generation or attempt that crossed it)
};

std::vector<BudgetRow> run_budget(const BudgetConfig& config);
nlohmann::json budget_json(const std::vector<BudgetRow>& rows);
std::string budget_csv(const std::vector<BudgetRow>& rows);
std::string budget_markdown(const std::vector<BudgetRow>& rows);

// ---- random chains -----------------------------------------------------------------

/// Random serial chains (bench/random_chains.hpp), `chains` of each size with
/// `targets` targets each (the FK of random joints, solved from home): evoik
/// on one worker beside KDL's LMA and NR_JL, one attempt from home each.
struct ChainsConfig {
  std::vector<int> sizes{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 16, 32};
  int chains = 20, targets = 10;
  std::vector<Tolerance> tolerances{paper_tolerance(), tight_tolerance()};
  int kdl_max_iterations = 500;
  std::uint64_t seed = 1;  ///< the chains, the targets and the solver's random streams
};

struct ChainsRow {
  int dof = 0, chains = 0;
  int prismatic = 0;  ///< prismatic joints over the chains
  std::string solver, tolerance, settings;
  TrialStats stats;   ///< generations: evoik's only
};

std::vector<ChainsRow> run_chains(const ChainsConfig& config);
nlohmann::json chains_json(const std::vector<ChainsRow>& rows);
std::string chains_csv(const std::vector<ChainsRow>& rows);
std::string chains_markdown(const std::vector<ChainsRow>& rows);

// ---- giving up early (SolverOptions::stall_generations) ----------------------------

/// Targets that may lie out of reach of the joint limits, as a dataset or a
/// planner's samples do: the FK of joints drawn over whole turns (revolute:
/// uniform in [-pi, pi), past their limits; prismatic: within them), solved
/// within the limits from home in one solve_batch per robot and stall, first
/// without a stall (the reference) and then with each.
struct StallConfig {
  std::vector<std::string> robots;  ///< empty: the whole catalog
  int targets = 3000;
  std::vector<int> stalls{25, 50, 100, 200};
  BackendChoice backend;
  int threads = 0;          ///< threads backend workers (0: all cores)
  int max_generations = 1000;
  std::uint64_t seed = 1;   ///< the targets and the solver's random streams
};

struct StallRow {
  std::string robot, description;
  int dof = 0, stall = 0;        ///< 0: none, the reference row
  int targets = 0, converged = 0;
  int verified = 0;              ///< converged answers the reference FK and the limits confirm
  int lost = 0;                  ///< converged without a stall, given up with it
  int changed = 0;               ///< converged both ways with other joints (the stall must steer nothing: 0)
  std::int64_t generations = 0;  ///< summed over the targets
  double seconds = 0;            ///< the solve_batch call
  double reference_seconds = 0;  ///< the same robot's call without a stall
  /// targets converged in neither: their best pose's fitness (the solver's
  /// weights, reference FK errors) over the one found without a stall
  std::vector<double> fitness_ratio;
};

std::vector<StallRow> run_stall(const StallConfig& config);
nlohmann::json stall_json(const std::vector<StallRow>& rows);
std::string stall_csv(const std::vector<StallRow>& rows);
std::string stall_markdown(const std::vector<StallRow>& rows);

// ---- helpers --------------------------------------------------------------------

/// A Markdown table with padded columns.
std::string markdown_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
/// Checks each result against its target (reference FK, both tolerances, limits).
void add_results(TrialStats& stats, const RobotModel& robot, const std::vector<Result>& results,
                 const std::vector<ProblemSetup>& problems, const Tolerance& tol);
/// Times one solve of each problem by a peer from the problem's start, after
/// one untimed warm-up solve; a success is an answer that the reference FK
/// finds within both tolerances and `limits_ok` accepts. Answers that reach
/// the target with a joint outside the limits (answer_within_limits: modulo a
/// turn for a solver that ignores them) are counted in stats.outside_limits,
/// successes or not.
void peer_solves(PeerSolver& peer, const RobotModel& robot, const std::vector<ProblemSetup>& problems, const Tolerance& tol,
                 const std::function<bool(const Eigen::VectorXd&)>& limits_ok, TrialStats& stats, Progress& progress);
/// Times each problem as its own solve (a batch of one, keeping the problem's
/// id), after one untimed warm-up solve.
void single_solves(Solver& solver, const std::vector<ProblemSetup>& problems, const Tolerance& tol,
                   TrialStats& stats, Progress& progress);

}  // namespace evoik::bench
