#include "evoik/solver.hpp"

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <chrono>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <locale>
#include <numeric>
#include <sstream>
#include <tuple>

#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "task.hpp"
#include "evoik/pose.hpp"
#include "evoik/threads_backend.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik {

namespace kern {
#include "evk_common.h"  // EVK_SECANT_MAX_JOINTS
}  // namespace kern

std::string to_string(Method m) { return m == Method::Evoik ? "evoik" : "paper"; }
int default_population(Method m) { return m == Method::Paper ? kPaperPopulation : kEvoikPopulation; }

std::string to_string(Status s) {
  switch (s) {
    case Status::Converged: return "converged";
    case Status::GenerationCap: return "generation-cap";
    case Status::OutOfReach: return "out-of-reach";
    case Status::TimeLimit: return "time-limit";
    case Status::Stopped: return "stopped";
    case Status::Stalled: return "stalled";
  }
  return "?";
}

Method method_from_string(const std::string& s) {
  if (s == "evoik") return Method::Evoik;
  if (s == "paper") return Method::Paper;
  throw InputError("--method: expected 'evoik' or 'paper', found '" + s + "'");
}

void SolverOptions::validate() const {
  auto fail = [](const std::string& what) { throw InputError(what); };
  const auto& text = shortest_text;  // a refused value as typed (1000000.1 read "1e+06")
  if (method != Method::Evoik && method != Method::Paper)
    fail("method: expected Evoik or Paper, found " + std::to_string(static_cast<int>(method)));
  if (population < 0 || population > kMaxPopulation)
    fail("population: expected 0 (the method's default) or 1 to " + std::to_string(kMaxPopulation) + ", found " + std::to_string(population));
  const int m = resolved_population();
  if (parents < 1 || parents > m)
    fail("parents: expected 1 to population (" + std::to_string(m) + (population == 0 ? ", the method's default" : "") + "), found " +
         std::to_string(parents));
  if (!(noise >= 0) || !std::isfinite(noise)) fail("noise: expected a finite value >= 0, found " + text(noise));
  for (const auto& [value, name] : {std::pair<double, const char*>{alpha_floor, "alpha-floor"}, {alpha_decay, "alpha-decay"}})
    if (!(value > 0 && value <= 1)) fail(std::string(name) + ": expected a value in (0, 1], found " + text(value));
  // the paper method's alone: with the evoik method, only the default (which cannot be told from a value set to it)
  using PaperOnly = std::tuple<double, const char*, double, const char*, const char*>;
  for (const auto& [value, name, fallback, constant, lacks] :
       {PaperOnly{noise, "noise", kDefaultNoise, "kDefaultNoise", "adds no Jacobian noise"},
        PaperOnly{alpha_floor, "alpha-floor", kPaperAlphaFloor, "kPaperAlphaFloor", "has no step attenuation"},
        PaperOnly{alpha_decay, "alpha-decay", kPaperAlphaDecay, "kPaperAlphaDecay", "has no step attenuation"}})
    if (method == Method::Evoik && value != fallback)
      fail(std::string(name) + ": applies to Method::Paper (the evoik method " + lacks + "), found " + text(value) +
           " with Method::Evoik: leave it at " + constant + " (" + text(fallback) + ")");
  if (!(tolerance_position_mm > 0) || !std::isfinite(tolerance_position_mm))
    fail("tol-pos: expected a finite value > 0 (mm), found " + text(tolerance_position_mm));
  if (!(tolerance_orientation_deg > 0) || !std::isfinite(tolerance_orientation_deg))
    fail("tol-ori: expected a finite value > 0 (deg), found " + text(tolerance_orientation_deg));
  if (!(weight_position >= 0) || !(weight_orientation >= 0) || weight_position + weight_orientation <= 0 ||
      !(weight_position <= 1e6) || !(weight_orientation <= 1e6))
    fail("fitness weights: expected values from 0 to 1e6, not both 0, found weight-pos " + text(weight_position) + " and weight-ori " +
         text(weight_orientation));
  if (orientation != Orientation::Full && orientation != Orientation::ZAxis && orientation != Orientation::None)
    fail("orientation: expected Full, ZAxis or None, found " + std::to_string(static_cast<int>(orientation)));
  if (orientation == Orientation::None && !(weight_position > 0))
    fail("weight-pos: expected a value > 0 with orientation none (position only), found 0");
  if (max_generations < 1) fail("max-generations: expected >= 1, found " + std::to_string(max_generations));
  if (solutions < 1 || solutions > kMaxSolutions)
    fail("solutions: expected 1 to " + std::to_string(kMaxSolutions) + ", found " + std::to_string(solutions));
  if (solution_generations < 1) fail("solution-generations: expected >= 1, found " + std::to_string(solution_generations));
  if (!(solution_separation > 0) || !std::isfinite(solution_separation))
    fail("solution-separation: expected a finite value > 0 (deg or mm), found " + text(solution_separation));
  // (below a nanosecond a deadline rounds to now; the CLI's --time-limit-ms refused it, the library took it)
  if (!(time_limit_s == 0 || time_limit_s * 1e9 >= 1 - 1e-9) || !std::isfinite(time_limit_s))  // (1e-6 ms / 1000 is 1e-9 rounded)
    fail("time-limit: expected 0 (none) or a finite value of at least 1e-9 s (1 ns), found " + text(time_limit_s));
  if (stall_generations < 0) fail("stall: expected >= 0 generations (0: never), found " + std::to_string(stall_generations));
  if (order != SolutionOrder::Found && order != SolutionOrder::Nearest && order != SolutionOrder::Manipulability &&
      order != SolutionOrder::Isotropy)
    fail("order: expected Found, Nearest, Manipulability or Isotropy, found " + std::to_string(static_cast<int>(order)));
}

namespace {

// evoik restarts an island whose best fitness has not fallen below
// kProgress times its value kWindow generations earlier: Newton steps do far
// better, so such an island is pressed against a joint limit or in a local
// minimum (of the distance, for a target out of reach). Unreachable targets stop after kOutOfReachStop generations without
// a relative improvement of kImprovement (or stall_generations', where fewer).
constexpr int kWindow = 2;
constexpr double kProgress = 0.7;
constexpr int kOutOfReachStop = 20;
constexpr double kImprovement = 1e-3;
// The host loop's per-problem work runs on the backend's threads where it has
// enough problems to pay for waking them (tens of microseconds where they
// sleep between jobs, as OpenCL's do): 256 for work of about a microsecond a
// problem (selection and termination, the reference FK), 4096 for
// bookkeeping of a few hundred nanoseconds (the checks and set-up, the
// answers read back, which problems stay active).
constexpr size_t kParallelHostLoop = 256;
constexpr size_t kParallelBookkeeping = 4096;
// SolutionOrder::Manipulability / Isotropy: measures within this fraction of
// each other tie (solutions within the tolerances differ by about that much).
constexpr double kMeasureTie = 1e-3;

/// The paper's attenuation: 1 at first, decreasing towards a floor, alpha_t =
/// max(floor, decay^t); by default max(0.6, 0.8^t), calibrated on Table II
/// (without joint limits: the paper gives none).
double paper_alpha(const SolverOptions& o, int t) { return std::max(o.alpha_floor, std::pow(o.alpha_decay, t)); }

int family_of(int k, int m, int u) { return k * u / m; }
int first_of_family(int l, int m, int u) { return (l * m + u - 1) / u; }

/// Per-child parameters of generation t.
std::vector<ChildParams> schedule(const SolverOptions& o, int t, int dof) {
  const int m = o.resolved_population(), u = o.parents;
  std::vector<ChildParams> c(static_cast<size_t>(m));
  if (o.method == Method::Paper) {
    for (auto& p : c) p = {paper_alpha(o, t), 0.0, o.noise};
    return c;
  }
  // evoik: each parent's children span a trust region: rank 0 copies the
  // parent (elitism); ranks 1 and 5 take damped Newton steps (Marquardt
  // damping 5e-2 and 1, each scaled down with the error, evk_damping_scale);
  // ranks 2-4 are chord steps, each continuing from the previous child, no
  // longer than the step before it. For chains of up to 6 joints a chord takes
  // the Jacobian of the previous child's step after Broyden's secant update
  // (damping 1e-4), for longer ones the parent's Jacobian with the previous
  // step's damping (see EVK_SECANT_MAX_JOINTS). One Jacobian buys up to four
  // Newton-like steps (three in a family of 4). The default m = 16 makes
  // families of 4, ranks 0-3 (a step of damping 1, 1e-5 or 5e-2 in rank 3's
  // place cost more instructions per solve; README "The two methods").
  // Measured in families of 6 with the bench's table2 (20 x 20 trials, seeds
  // 1-8) against plain chords after a fixed-damping 1e-4 step: mean generations
  // Kuka 5.25 -> 4.34, Puma 4.84 -> 3.93, PA10 4.20 -> 3.87, Scara 2.72 -> 2.30 at
  // 1 mm / 0.5 deg, and as much less at 1e-5 m / 1e-5 rad. No Jacobian noise:
  // measured, it only costs generations once the Jacobian is exact (the
  // bench's figure 3 shows the paper's method, where noise is the only
  // exploration).
  struct Rung {
    double gain, damping;
    bool chain;
  };
  static const Rung ladder[] = {{0.0, 0.0, false}, {1.0, 5e-2, false}, {1.0, 1e-4, true}, {1.0, 1e-4, true},
                                {1.0, 1e-4, true}, {1.0, 1.0, false},  {1.0, 1e-5, false}};
  for (int k = 0; k < m; ++k) {
    const int l = family_of(k, m, u);
    const int size = first_of_family(l + 1, m, u) - first_of_family(l, m, u);
    const int r = k - first_of_family(l, m, u);
    if (size == 1) {
      c[static_cast<size_t>(k)] = {1.0, 1e-4, 0.0, false};
    } else if (r < 7) {
      c[static_cast<size_t>(k)] = {ladder[r].gain, ladder[r].damping, 0.0, ladder[r].chain};
      // chains longer than EVK_SECANT_MAX_JOINTS: a chord takes the parent's
      // Jacobian, and with the damping of the step before it its factorisation
      if (ladder[r].chain && dof > EVK_SECANT_MAX_JOINTS) c[static_cast<size_t>(k)].damping = c[static_cast<size_t>(k - 1)].damping;
    } else {  // larger families: shorter steps
      c[static_cast<size_t>(k)] = {std::pow(0.8, r - 6), 1e-3, 0.0, false};
    }
  }
  return c;
}

struct Island {
  int parent = 0;  // child index in the last generation; -1: restart from random joints
  double fitness = std::numeric_limits<double>::infinity();
  double history[kWindow + 1] = {};
  int age = 0;     // generations since the island (re)started
};

struct ProblemState {
  // a child converges within these: the tolerances, less the backend's
  // margins (precision_margins), less a float rounding (ChildError holds floats:
  // a double error a hair past the tolerance must not round onto it)
  double converged_mm = 0, converged_deg = 0;
  bool done = false;
  bool out_of_reach = false;
  std::vector<Island> islands;
  /// Its islands' parents for the next generation: islands.size() ints at `out`.
  void parents(int* out) const {
    for (size_t l = 0; l < islands.size(); ++l) out[l] = islands[l].parent;
  }
  int best_child = -1;  // best child of the last generation
  double best_fitness = std::numeric_limits<double>::infinity();
  double best_pos = 0, best_ori = 0;
  Eigen::VectorXd saved_joints;  // best seen before it left the population
  double saved_fitness = std::numeric_limits<double>::infinity();
  double saved_pos = 0, saved_ori = 0;
  double reference = std::numeric_limits<double>::infinity();
  int stagnant = 0;
  // several solutions: the one this generation found (read back with the gather), when the first was found
  bool pending = false;
  Solution candidate;
  int first_solution = -1;
  std::vector<Eigen::VectorXd> keys;  // the solutions found, polished (what a candidate is compared with), once a second comes
};

/// a - b per joint in degrees (revolute; continuous joints the short way
/// round) or millimetres (prismatic).
Eigen::VectorXd joint_difference(const RobotModel& robot, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd d = robot.joint_difference(a, b);
  for (int j = 0; j < robot.dof(); ++j) d[j] *= robot.joint(j).type == JointType::Revolute ? 180.0 / M_PI : 1000.0;
  return d;
}

/// Whether two solutions are the same configuration (SolverOptions::solution_separation):
/// revolute joints modulo a turn, limited ones too (the answers take the turn
/// nearest the start, unwind_turns: two a turn apart would be one).
bool same_solution(const RobotModel& robot, const Eigen::VectorXd& a, const Eigen::VectorXd& b, double separation) {
  Eigen::VectorXd d = joint_difference(robot, a, b);
  for (int j = 0; j < robot.dof(); ++j)
    if (robot.joint(j).type == JointType::Revolute) d[j] = std::remainder(d[j], 360.0);
  return d.lpNorm<Eigen::Infinity>() < separation;
}

/// The distance from `start` to `q` at q's turns nearest it within the
/// limits (degrees and millimetres, Euclidean; continuous joints the short
/// way): what SolutionOrder::Nearest sorts by once the answers are unwound.
double turn_distance(const RobotModel& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& start) {
  return joint_difference(robot, nearest_turns(robot, start, q, 0, TurnJoints::Limited), robot.normalized(start)).norm();
}

}  // namespace

FloatMargins precision_margins(const RobotModel& robot, const Eigen::Isometry3d& target, Precision precision) {
  const double epsilon = precision == Precision::Float ? FLT_EPSILON : DBL_EPSILON;
  double scale_m = robot.reach_bound();
  if (!std::isfinite(scale_m))  // an unlimited prismatic joint: as long as the target needs
    scale_m = 2 * (robot.in_frame0(target).translation().norm() + robot.fixed_lengths());
  // A base far from the origin: the kernels work in frame 0 (targets are moved there in double), but the reference
  // FK's poses, in the base frame, round at the base's distance, in double whatever the backend (a Puma 1e5 m out
  // took 1e-9 mm in double, and 85 of 300 answers came back converged 1.5e-8 mm off: a review)
  const double base_m = robot.T_base_0().translation().norm();
  // What the kernel holds beyond the chain's scale rounds as coarsely: a
  // length larger than the reach (a prismatic joint's offset and value,
  // 1e7 mm each against a reach of 1 m), and revolute values the limits let
  // run past a turn (+-1e7 deg: 1.7e5 rad resolve to 0.016 rad in float).
  // Catalog robots hold neither (their limits are within +-360 deg).
  double largest_m = 0, turns = 1;
  for (int j = 0; j < robot.dof(); ++j) {
    const Joint& J = robot.joint(j);
    const double range = J.limited ? std::max(std::abs(J.min), std::abs(J.max)) : 0.0;
    largest_m = std::max({largest_m, std::abs(J.a), std::abs(J.d) + (J.type == JointType::Prismatic ? range : 0.0)});
    if (J.type == JointType::Revolute) turns = std::max(turns, range / (2 * M_PI));
  }
  constexpr double kRoundings = 4;
  return {kRoundings * (epsilon * std::max(scale_m, largest_m) * turns + DBL_EPSILON * base_m) * 1000.0,
          kRoundings * epsilon * turns * 180.0 / M_PI, turns};
}

FloatMargins float_margins(const RobotModel& robot, const Eigen::Isometry3d& target) {
  return precision_margins(robot, target, Precision::Float);
}

namespace {
/// v rounded up to the 6 significant digits a message gives (a floor printed rounded down was itself refused).
double up_to_6_digits(double v) {
  if (!(v > 0) || !std::isfinite(v)) return v;
  const double step = std::pow(10.0, std::floor(std::log10(v)) - 5);
  double up = std::ceil(v / step) * step;
  // as printed (6 digits, a stream's default, which to_chars' general format writes alike) and read back, not below v
  // (to_chars and from_chars: locale-free; std::stod read with the C library's locale, a decimal comma's too)
  const auto printed = [](double x) {
    char buf[32];
    double y = x;
    std::from_chars(buf, std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 6).ptr, y);
    return y;
  };
  for (int k = 0; k < 3 && printed(up) < v; ++k) up += step;
  return up;
}
}  // namespace

std::string precision_tolerance_problem(const RobotModel& robot, const SolverOptions& o, const Eigen::Isometry3d& target,
                                        Precision precision) {
  const FloatMargins f = precision_margins(robot, target, precision);
  const bool position = o.tolerance_position_mm < 2 * f.position_mm;
  if (!position && (o.orientation == Orientation::None || o.tolerance_orientation_deg >= 2 * f.orientation_deg)) return "";
  const bool single = precision == Precision::Float;
  detail::TextStream s;  // (only for a message: batch checks every row of some robots)
  const char* what = single ? "a float backend" : "double precision";
  if (position)
    s << "tol-pos: " << o.tolerance_position_mm << " mm is finer than " << what << " resolves on " << robot.name()
      << " (its errors may be " << f.position_mm << " mm off; at least " << up_to_6_digits(2 * f.position_mm) << " mm";
  else
    s << "tol-ori: " << o.tolerance_orientation_deg << " deg is finer than " << what << " resolves"
      << " (its errors may be " << f.orientation_deg << " deg off; at least " << up_to_6_digits(2 * f.orientation_deg) << " deg";
  if (f.turns > 1)
    s << "; its joint limits let values run to " << std::setprecision(3) << f.turns
      << " turns, which " << (single ? "float" : "double") << " resolves as many times more coarsely, where a joint without limits stays within a turn";
  s << (single ? "): use double precision (--precision double: the threads backend's default, or an OpenCL device with fp64)"
               : "): give a coarser tolerance");
  return s.str();
}

std::string float_tolerance_problem(const RobotModel& robot, const SolverOptions& o, const Eigen::Isometry3d& target) {
  return precision_tolerance_problem(robot, o, target, Precision::Float);
}

struct Solver::Impl {
  RobotModel robot;
  SolverOptions options;
  std::unique_ptr<Backend> backend;
  SolveProfile profile;

  // per solver, not per call: the tool pose at home (most problems start
  // there) and evoik's ladder (the same every generation)
  Eigen::Isometry3d home_pose;
  std::vector<ChildParams> ladder;
  bool wide_limits = false;    // a limited revolute joint spans more than a turn: answers take the turn nearest the start
  std::function<bool()> stop;  // Solver::set_stop_check
  /// run_timed's per-generation buffers, kept between calls (a Solver runs one call at a time).
  struct Scratch {
    std::vector<int> active, gather_child, still, next_parents;
    std::vector<char> keep;
    std::vector<double> fitness_all;
    std::vector<std::pair<int, int>> to_gather;
    std::vector<ChildError> errors;
    GenerationRequest rq;
  } scratch;

  bool stop_asked() const { return stop && stop(); }

  /// f(begin, end) over [0, count): on the backend's threads from `parallel`
  /// problems on (the per-problem host work; each index is its own problem).
  /// (A template, and the backend given a reference to f: a std::function made of a lambda that captures more
  /// than two pointers is a heap allocation, which each call paid, on the threads or not: 9 a single solve.)
  template <class F>
  void on_host(size_t count, const F& f, size_t parallel = kParallelHostLoop) const {
    if (count >= parallel) backend->host_parallel_for(static_cast<int>(count), std::cref(f));
    else f(0, static_cast<int>(count));
  }

  /// Solver::target_tolerance_problem: robots with a reach bound are checked
  /// once, when the solver is made; without one, per target.
  std::string tolerance_problem(const Eigen::Isometry3d& target) const {
    if (std::isfinite(robot.reach_bound())) return "";
    return precision_tolerance_problem(robot, options, target, backend->precision());
  }

  Impl(RobotModel r, SolverOptions o, std::unique_ptr<Backend> b)
      : robot(std::move(r)), options(o), backend(std::move(b)), home_pose(tool_pose(robot, robot.home())),
        ladder(schedule(options, 0, robot.dof())) {
    for (int j = 0; j < robot.dof(); ++j)
      wide_limits |= robot.joint(j).type == JointType::Revolute && robot.joint(j).limited && robot.joint(j).max - robot.joint(j).min > 2.0 * M_PI;
  }

  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point& t) {
    const Clock::time_point now = Clock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
  }

  std::vector<Result> run(const std::vector<ProblemSetup>& input) {
    profile = SolveProfile{};
    const Clock::time_point start = Clock::now();
    Clock::time_point mark = start;
    // (limits beyond 1e9 s, about 31 years, as never: the clock's nanoseconds would overflow)
    const Clock::time_point deadline =
        options.time_limit_s > 1e9 ? Clock::time_point::max()
                                   : start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.time_limit_s));
    std::vector<Result> results = run_timed(input, mark, deadline);
    profile.total_s = std::chrono::duration<double>(Clock::now() - start).count();
    return results;
  }

  /// run(), with the profile's parts measured from `mark` on; generations
  /// stop at `deadline` where options.time_limit_s > 0.
  std::vector<Result> run_timed(const std::vector<ProblemSetup>& input, Clock::time_point& mark, Clock::time_point deadline) {
    const SolverOptions& o = options;
    const int m = o.population, u = o.parents;
    const bool evoik = o.method == Method::Evoik;
    const double exact_fitness =
        1e-3 * (o.weight_position * o.tolerance_position_mm +
                (o.orientation == Orientation::None ? 0.0 : o.weight_orientation * o.tolerance_orientation_deg));
    const bool single = backend->precision() == Precision::Float;
    // what a child of problem i converges within (ProblemState::converged_mm, _deg)
    const auto converged_within = [&](size_t i) {
      const FloatMargins f = precision_margins(robot, input[i].target, backend->precision());
      return std::pair<double, double>{
          (o.tolerance_position_mm - f.position_mm) * (1 - FLT_EPSILON),
          (o.tolerance_orientation_deg - (o.orientation == Orientation::None ? 0.0 : f.orientation_deg)) * (1 - FLT_EPSILON)};
    };
    // beyond the reach by more than what converges: a target at the bound plus the tolerance itself converged
    // only by rounding and otherwise ran to the cap (1,000 generations where 21 stop it)
    const auto out_of_reach = [&](size_t i, double converged_mm) {
      return robot.beyond_reach(input[i].target.translation(), converged_mm);
    };
    const size_t count = input.size();
    // slots, and slots times m or u in the backends, are ints (the OpenCL backend also bounds it by its memory)
    if (count > static_cast<size_t>(std::numeric_limits<int>::max() / std::max(m, u)))
      throw InputError("batch: expected at most " + std::to_string(std::numeric_limits<int>::max() / std::max(m, u)) +
                       " problems in one call (give a stream of smaller batches), found " + std::to_string(count));
    std::vector<ProblemSetup> problems(count);
    std::vector<std::string> faults(count);  // what is wrong with each problem, if anything
    on_host(count, [&](int begin, int end) {
      for (size_t i = static_cast<size_t>(begin); i < static_cast<size_t>(end); ++i) {
        ProblemSetup& p = problems[i] = input[i];
        if (p.start.size() == 0) p.start = robot.home();
        if (std::string why = start_problem(robot, p.start); !why.empty()) faults[i] = "start: " + why;
        else if (why = target_problem(p.target); !why.empty()) faults[i] = "target: " + why;
        else faults[i] = tolerance_problem(p.target);
        // the backends work in the D-H table's frame 0; errors (distances, angles) are the same in either frame
        if (robot.has_base()) p.target = robot.in_frame0(p.target);
      }
    }, kParallelBookkeeping);
    for (size_t i = 0; i < count; ++i)  // the first at fault; a batch names it
      if (!faults[i].empty())
        throw InputError((count > 1 ? "problem " + std::to_string(i) + " (id " + std::to_string(problems[i].id) + "): " : "") + faults[i]);
    std::vector<Result> results(count);
    if (count == 0) return results;
    // A start that already meets its target is the answer, found in generation
    // 0 (where one answer is asked for): measured with the reference FK on the
    // host, in double, so the same on every backend; those problems are not
    // evolved. Solving again where the robot is, a planner gets its joints back.
    // The start's errors (mm, deg), kept for a stop before the first generation.
    std::vector<std::pair<double, double>> start_errors(count, {std::nan(""), std::nan("")});
    const auto measure_start = [&](size_t i) {
      const Eigen::Isometry3d T = problems[i].start == robot.home() ? home_pose : tool_pose(robot, problems[i].start);
      return start_errors[i] = pose_errors(T, input[i].target, o.orientation);
    };
    if (o.solutions <= 1) {
      const auto check = [&](int begin, int end) {
        for (size_t i = static_cast<size_t>(begin); i < static_cast<size_t>(end); ++i) {
          const auto [mm, deg] = measure_start(i);
          if (!(mm <= o.tolerance_position_mm && deg <= o.tolerance_orientation_deg)) continue;
          Result& r = results[i];
          r.status = Status::Converged;
          r.generations = 0;
          r.solutions = {Solution{robot.normalized(problems[i].start), mm, deg, 0}};
        }
      };
      on_host(count, check);
    }
    if (stop_asked()) {  // before anything goes to the backend: each problem's start is its best pose
      on_host(count, [&](int begin, int end) {
        for (size_t i = static_cast<size_t>(begin); i < static_cast<size_t>(end); ++i) {
          Result& r = results[i];
          if (r.converged()) {
            answer_from_solutions(r, problems[i].start);
            continue;
          }
          const auto [mm, deg] = std::isnan(start_errors[i].first) ? measure_start(i) : start_errors[i];
          r.status = out_of_reach(i, converged_within(i).first) ? Status::OutOfReach : Status::Stopped;
          r.generations = 0;
          r.joints = robot.normalized(problems[i].start);
          r.position_error_mm = mm;
          r.orientation_error_deg = deg;
        }
      });
      profile.select_s += seconds_since(mark);
      return results;
    }
    profile.select_s += seconds_since(mark);  // the checks and the start check: host work, as selection
    backend->load(problems);
    profile.load_s = seconds_since(mark);

    std::vector<ProblemState> state(count);
    on_host(count, [&](int begin, int end) {
      for (size_t i = static_cast<size_t>(begin); i < static_cast<size_t>(end); ++i) {
        state[i].islands.assign(static_cast<size_t>(u), Island{});
        // evoik: island 0 starts at the start configuration, the others from
        // random joints, so that a target whose nearest solution violates a
        // limit is still reached in a few generations.
        if (evoik)
          for (int l = 1; l < u; ++l) state[i].islands[static_cast<size_t>(l)].parent = -1;
        std::tie(state[i].converged_mm, state[i].converged_deg) = converged_within(i);
        state[i].out_of_reach = out_of_reach(i, state[i].converged_mm);
      }
    }, kParallelBookkeeping);

    // the generations' buffers, the solver's own (kept from call to call, so that a single solve does not
    // allocate them anew: a dozen allocations a call); every one is set before it is read
    Scratch& w = scratch;
    std::vector<int>& active = w.active;
    active.clear();
    for (size_t i = 0; i < count; ++i)
      if (!results[i].converged()) active.push_back(static_cast<int>(i));  // converged: its start is the answer
    GenerationRequest& rq = w.rq;
    rq.generation = 0;
    // the first generation's parents; later ones are set where the generation before ends
    rq.parents.resize(active.size() * static_cast<size_t>(u));
    for (size_t i = 0; i < active.size(); ++i) state[static_cast<size_t>(active[i])].parents(&rq.parents[i * static_cast<size_t>(u)]);
    std::vector<ChildError>& errors = w.errors;
    std::vector<int>& gather_child = w.gather_child;  // per active problem: the child to read back, or -1
    std::vector<double>& fitness_all = w.fitness_all;  // per active problem, m children
    fitness_all.assign(count * static_cast<size_t>(m), 0.0);
    std::vector<std::pair<int, int>>& to_gather = w.to_gather;  // (slot, child) to read back, in the order of `active`
    std::vector<int>& still = w.still;  // the problems that stay active
    std::vector<char>& keep = w.keep;  // per active problem: whether it stays active
    std::vector<int>& next_parents = w.next_parents;  // per active problem, u: its islands' parents for the next generation

    const bool limited = o.time_limit_s > 0;
    bool timed_out = false, stopped = false;
    int t = 0;
    for (; t < o.max_generations && !active.empty(); ++t) {
      if (t > 0 && limited && Clock::now() >= deadline) {  // after the first generation, between two
        timed_out = true;
        break;
      }
      if (t > 0 && stop_asked()) {
        stopped = true;
        break;
      }
      rq.generation = t;
      if (!evoik) rq.children = schedule(o, t, robot.dof());
      else if (t == 0) rq.children = ladder;  // evoik's does not change with t
      rq.active = active;
      profile.select_s += seconds_since(mark);
      backend->evaluate(rq, errors);
      profile.evaluate_s += seconds_since(mark);
      profile.evaluated += static_cast<long long>(active.size());
      profile.generations = t + 1;

      // Per problem: termination, selection, restarts; independent across
      // problems, so run on the backend's threads for large batches. What
      // each needs read back is noted per problem and gathered in order.
      gather_child.assign(active.size(), -1);
      const auto decide = [&](int begin, int end) {
        for (size_t i = static_cast<size_t>(begin); i < static_cast<size_t>(end); ++i) {
          const int slot = active[i];
          ProblemState& s = state[static_cast<size_t>(slot)];
          Result& r = results[static_cast<size_t>(slot)];
          const ChildError* e = errors.data() + i * static_cast<size_t>(m);
          double* fitness = fitness_all.data() + i * static_cast<size_t>(m);
          // The answer: the fittest converged child of the first island (family)
          // that has one. Islands hold different solution branches, so the
          // island order, not a near tie in fitness between branches, decides
          // which branch is returned; island 0 is the one that set out from
          // the start configuration. Fitness below a thousandth of the
          // tolerance's counts as exact (rounding noise, in float): among such
          // children the first in index order wins, so that float and double,
          // or two devices, return the same child where they can.
          int winner = -1;
          double winner_key = 0.0;
          for (int k = 0; k < m; ++k) {
            const double f = o.weight_position * e[k].position_mm + o.weight_orientation * e[k].orientation_deg;
            fitness[k] = std::isfinite(f) ? f : std::numeric_limits<double>::infinity();
            if (e[k].position_mm <= s.converged_mm && e[k].orientation_deg <= s.converged_deg) {
              const double key = f <= exact_fitness ? 0.0 : f;
              if (winner < 0 || (family_of(k, m, u) == family_of(winner, m, u) && key < winner_key)) {
                winner = k;
                winner_key = key;
              }
            }
          }
          if (winner >= 0) {  // termination: a child within both tolerances
            if (r.status != Status::Converged) {  // the first (the answer, in the order found)
              r.status = Status::Converged;
              r.generations = t + 1;
              s.first_solution = t;
            }
            gather_child[i] = winner;
            s.pending = true;
            s.candidate.position_error_mm = e[winner].position_mm;
            s.candidate.orientation_error_deg = e[winner].orientation_deg;
            s.candidate.generation = t + 1;
            if (o.solutions <= 1) {
              s.done = true;
              continue;
            }
          }
          if (r.status == Status::Converged && t + 1 - s.first_solution >= o.solution_generations) {
            s.done = true;  // several solutions: the search after the first is over
            continue;
          }
          // selection (Algorithm 1): each parent's best child becomes that parent
          int best = -1;
          bool best_leaves = false;
          // out of reach without restarts (a path's): the best pose is the start's island's, the branch the path
          // is on (the others set out from random joints: J4 and J6 turned by 60 deg from the answer before)
          const bool start_branch = evoik && !o.out_of_reach_restarts && s.out_of_reach;
          for (int l = 0; l < u; ++l) {
            Island& isl = s.islands[static_cast<size_t>(l)];
            int b = first_of_family(l, m, u);
            for (int k = b + 1; k < first_of_family(l + 1, m, u); ++k)
              if (fitness[k] < fitness[b]) b = k;
            isl.parent = b;
            isl.fitness = fitness[b];
            isl.history[isl.age % (kWindow + 1)] = isl.fitness;
            ++isl.age;
            bool restart = false;
            // (out of reach too, unless the options say not: restarts leave
            // the local minima of the distance, and the best pose found is
            // kept; without them the best poses of 200 far targets lay a
            // median 8 % farther than the best of 8 seeds, with them 1 %
            // nearer, in 1.7 times the generations)
            if (evoik && (o.out_of_reach_restarts || !s.out_of_reach) && isl.age > kWindow &&
                isl.fitness > kProgress * isl.history[(isl.age - 1 - kWindow) % (kWindow + 1)]) {
              restart = true;
            }
            if (l == 0 || (!start_branch && fitness[b] < fitness[best])) {
              best = b;
              best_leaves = restart;
            }
            if (restart) {
              isl.parent = -1;
              isl.age = 0;
            }
          }
          if (r.status == Status::Converged) {  // several solutions: looking for more
            if (winner >= 0) {  // the island that found one looks for another branch
              Island& found = s.islands[static_cast<size_t>(family_of(winner, m, u))];
              found.parent = -1;
              found.age = 0;
            }
            continue;  // a converged problem needs no best pose
          }
          s.best_child = best;
          s.best_fitness = fitness[best];
          s.best_pos = e[best].position_mm;
          s.best_ori = e[best].orientation_deg;
          if (s.best_fitness < s.reference * (1.0 - kImprovement)) {
            s.reference = s.best_fitness;
            s.stagnant = 0;
          } else {
            ++s.stagnant;
          }
          // Keep the best pose found when it may leave the population: always
          // in paper mode (no elitism), in evoik when its island restarts.
          // (or where nothing is saved yet: every child's fitness may be infinite).
          // A stop takes the best child on a tie, as the generation cap does.
          const bool stop = (s.out_of_reach && s.stagnant >= kOutOfReachStop) ||
                            (o.stall_generations > 0 && s.stagnant >= o.stall_generations);
          const bool improves_saved =
              (stop ? s.best_fitness <= s.saved_fitness : s.best_fitness < s.saved_fitness) || s.saved_joints.size() == 0;
          if (improves_saved && (!evoik || best_leaves || stop)) gather_child[i] = best;
          if (stop) {
            r.status = s.out_of_reach ? Status::OutOfReach : Status::Stalled;
            r.generations = t + 1;
            s.done = true;
          }
        }
      };
      on_host(active.size(), decide);
      to_gather.clear();
      for (size_t i = 0; i < active.size(); ++i)
        if (gather_child[i] >= 0) to_gather.push_back({active[i], gather_child[i]});
      if (!to_gather.empty()) {
        profile.select_s += seconds_since(mark);
        const std::vector<Eigen::VectorXd> q = backend->gather_joints(to_gather);
        profile.gather_s += seconds_since(mark);
        const auto take = [&](int begin, int end) {  // (each entry its own problem)
          for (size_t g = static_cast<size_t>(begin); g < static_cast<size_t>(end); ++g) {
            const int slot = to_gather[g].first;
            ProblemState& s = state[static_cast<size_t>(slot)];
            Result& r = results[static_cast<size_t>(slot)];
            if (s.pending) {  // a solution
              s.pending = false;
              s.candidate.joints = robot.normalized(q[g]);
              // compared polished (task.hpp): near a singularity answers within the tolerances spread over
              // degrees along one configuration (a Puma wrist at q5 = 3.5 deg: q4 over 44-57 deg, eleven
              // "solutions"), and onto it polishing brings them all
              // (polished only once there is one to compare with: a single solve's answer never is)
              std::size_t same = 0;
              bool known = false;
              if (!r.solutions.empty()) {
                const Eigen::Isometry3d& target = input[static_cast<size_t>(slot)].target;
                while (s.keys.size() < r.solutions.size())
                  s.keys.push_back(polished(robot, r.solutions[s.keys.size()].joints, target, o.orientation));
                Eigen::VectorXd key = polished(robot, s.candidate.joints, target, o.orientation);
                while (same < s.keys.size() && !(known = same_solution(robot, s.keys[same], key, o.solution_separation))) ++same;
                if (!known) s.keys.push_back(std::move(key));
              }
              if (!known) {
                r.solutions.push_back(std::move(s.candidate));  // (its fields are all set again before the next)
              } else if (o.order == SolutionOrder::Nearest) {
                // of the answers along one configuration, one nearer the start by more than the separation (a
                // path's search takes the least motion: in the spread near a singularity the first found moved the
                // Puma's wrist more); nearer by less is the tolerances' noise, and would trade accuracy for nothing
                // (a review: Scara answers 0.12-0.93 mm off for 0.1 deg less motion, where 0.000)
                const Eigen::VectorXd& from = problems[static_cast<size_t>(slot)].start;
                if (turn_distance(robot, s.candidate.joints, from) + o.solution_separation < turn_distance(robot, r.solutions[same].joints, from))
                  r.solutions[same] = std::move(s.candidate);
              }
              if (static_cast<int>(r.solutions.size()) >= o.solutions) s.done = true;
            } else {
              s.saved_joints = q[g];
              s.saved_fitness = s.best_fitness;
              s.saved_pos = s.best_pos;
              s.saved_ori = s.best_ori;
            }
          }
        };
        on_host(q.size(), take, kParallelBookkeeping);
      }
      // What stays active, with its parents for the next generation (per
      // problem, on the host threads), then gathered in order: the loop's
      // serial part reads two arrays, not each problem's state.
      keep.assign(active.size(), 0);
      next_parents.resize(active.size() * static_cast<size_t>(u));
      on_host(active.size(), [&](int begin, int end) {
        for (size_t i = static_cast<size_t>(begin); i < static_cast<size_t>(end); ++i) {
          const int slot = active[i];
          const ProblemState& s = state[static_cast<size_t>(slot)];
          Result& r = results[static_cast<size_t>(slot)];
          if (!s.done) {
            keep[i] = 1;
            s.parents(&next_parents[i * static_cast<size_t>(u)]);
          } else if (r.status != Status::Converged) {
            fill_best(r, s);
          } else if (o.solutions > 1) {  // the search after the first solution ended
            r.generations = t + 1;
          }
        }
      }, kParallelBookkeeping);
      still.clear();
      rq.parents.clear();
      for (size_t i = 0; i < active.size(); ++i) {
        if (!keep[i]) continue;
        still.push_back(active[i]);
        const auto from = next_parents.begin() + static_cast<std::ptrdiff_t>(i) * u;
        rq.parents.insert(rq.parents.end(), from, from + u);
      }
      active.swap(still);
    }
    // Generation cap or time limit. Several solutions: those found. Else the
    // best of the last generation, or a better saved one.
    std::vector<int>& capped = still;  // (a kept buffer: a local one swapped in would leave `active` one to free)
    capped.clear();
    for (int slot : active) {
      Result& r = results[static_cast<size_t>(slot)];
      if (r.status != Status::Converged) capped.push_back(slot);
      else r.generations = t;
    }
    active.swap(capped);
    if (!active.empty()) {
      std::vector<std::pair<int, int>> which;
      for (int slot : active) which.push_back({slot, state[static_cast<size_t>(slot)].best_child});
      profile.select_s += seconds_since(mark);
      const std::vector<Eigen::VectorXd> q = backend->gather_joints(which);
      profile.gather_s += seconds_since(mark);
      for (size_t g = 0; g < q.size(); ++g) {
        const int slot = active[g];
        ProblemState& s = state[static_cast<size_t>(slot)];
        if (s.best_fitness <= s.saved_fitness) {
          s.saved_joints = q[g];
          s.saved_fitness = s.best_fitness;
          s.saved_pos = s.best_pos;
          s.saved_ori = s.best_ori;
        }
        Result& r = results[static_cast<size_t>(slot)];
        r.status = s.out_of_reach ? Status::OutOfReach
                   : stopped      ? Status::Stopped
                   : timed_out    ? Status::TimeLimit
                                  : Status::GenerationCap;
        r.generations = t;
        fill_best(r, s);
      }
    }
    const auto finish = [&](int begin, int end) {
      for (size_t i = static_cast<size_t>(begin); i < static_cast<size_t>(end); ++i) {
        if (single) measure(results[i], input[i].target);
        // A limited revolute joint whose range spans more than a turn (the
        // UR5's +-360 deg) takes the turn nearest the start: an island that
        // started at random joints reaches, say, 289.8 deg where -70.2 deg
        // lies nearer home, and a controller would turn the joint round for
        // nothing. The best pose of a target not reached too (it kept
        // -184.5 deg and 242.7 deg where 175.5 and -117.3 lie nearer home).
        const bool unwind = results[i].generations > 0 && wide_limits;
        if (!results[i].converged()) {
          if (unwind) unwind_best_pose(results[i], input[i].target, problems[i].start);
          continue;
        }
        if (unwind)
          for (Solution& x : results[i].solutions)
            unwind_turns(robot, options, input[i].target, problems[i].start, x, TurnJoints::Limited);
        answer_from_solutions(results[i], problems[i].start);
      }
    };
    // (the reference FK: measure, unwind_turns)
    on_host(count, finish, single || wide_limits ? kParallelHostLoop : kParallelBookkeeping);
    profile.select_s += seconds_since(mark);
    return results;
  }

  /// A converged result's answer: its first solution, after ordering them as
  /// options.order says (stable: equal keys in the order found).
  void answer_from_solutions(Result& r, const Eigen::VectorXd& start_joints) const {
    if (options.solutions > 1 && options.order != SolutionOrder::Found) {
      const Eigen::VectorXd start = robot.normalized(start_joints);
      std::vector<double> key;  // ascending
      for (const Solution& x : r.solutions) {
        switch (options.order) {
          case SolutionOrder::Nearest: key.push_back(joint_difference(robot, x.joints, start).norm()); break;
          case SolutionOrder::Manipulability: key.push_back(-manipulability(robot, x.joints)); break;
          case SolutionOrder::Isotropy: key.push_back(-isotropy(robot, x.joints)); break;
          case SolutionOrder::Found: key.push_back(0); break;
        }
      }
      std::vector<size_t> order(r.solutions.size());
      std::iota(order.begin(), order.end(), size_t{0});
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return key[a] < key[b]; });
      if (options.order == SolutionOrder::Manipulability || options.order == SolutionOrder::Isotropy) {
        // Solutions within the tolerances differ in their measures by up to
        // about 0.1 %: a run of measures within 0.1 % of the run's largest
        // ties, and keeps the order found (configurations a turn apart, the
        // Scara's mirrored elbows), instead of being ranked by leftover error.
        for (size_t first = 0; first < order.size();) {
          size_t end = first + 1;
          while (end < order.size() && -key[order[end]] >= -key[order[first]] * (1.0 - kMeasureTie)) ++end;
          std::sort(order.begin() + static_cast<std::ptrdiff_t>(first), order.begin() + static_cast<std::ptrdiff_t>(end));
          first = end;
        }
      }
      std::vector<Solution> sorted;
      for (size_t k : order) sorted.push_back(std::move(r.solutions[k]));
      r.solutions = std::move(sorted);
    }
    const Solution& answer = r.solutions.front();
    r.joints = answer.joints;
    r.position_error_mm = answer.position_error_mm;
    r.orientation_error_deg = answer.orientation_error_deg;
  }

  /// A float backend's results: the errors they report measured again with
  /// the reference FK in double, the answers' own errors (the kernel's differ
  /// from them by up to float_margins). A double backend's are its double
  /// errors rounded to float (ChildError), 7 significant digits: measuring
  /// them again would cost a single solve about 4 % (0.4 us of 11 on a Puma).
  /// The start check's and a stop's are measured with the reference FK.
  /// (Per result: run_timed's finish calls it, before the answer is chosen.)
  void measure(Result& r, const Eigen::Isometry3d& target) const {
    const Orientation o = options.orientation;
    if (r.generations == 0) return;  // the start: measured
    for (Solution& x : r.solutions)
      std::tie(x.position_error_mm, x.orientation_error_deg) = pose_errors(tool_pose(robot, x.joints), target, o);
    if (!r.converged() && r.joints.size())
      std::tie(r.position_error_mm, r.orientation_error_deg) = pose_errors(tool_pose(robot, r.joints), target, o);
  }

  /// A best pose (not converged) at its limited joints' turns nearest the
  /// start, measured again with the reference FK (turns change it only by
  /// rounding); as it was where that lies past a limit.
  void unwind_best_pose(Result& r, const Eigen::Isometry3d& target, const Eigen::VectorXd& start) const {
    const Eigen::VectorXd near = nearest_turns(robot, start, r.joints, 0, TurnJoints::Limited);
    if (near == r.joints || !robot.within_limits(near)) return;
    r.joints = near;
    std::tie(r.position_error_mm, r.orientation_error_deg) = pose_errors(tool_pose(robot, near), target, options.orientation);
  }

  void fill_best(Result& r, const ProblemState& s) const {
    r.joints = robot.normalized(s.saved_joints);
    r.position_error_mm = s.saved_pos;
    r.orientation_error_deg = s.saved_ori;
  }
};

void unwind_turns(const RobotModel& robot, const SolverOptions& o, const Eigen::Isometry3d& target, const Eigen::VectorXd& reference,
                  Solution& s, TurnJoints which) {
  const auto take = [&](const Eigen::VectorXd& q) {
    if (!robot.within_limits(q)) return false;  // a continuous joint wound past 1e6 rad: the solver's joints stand
    const auto [mm, deg] = pose_errors(tool_pose(robot, q), target, o.orientation);
    if (!(mm <= o.tolerance_position_mm && deg <= o.tolerance_orientation_deg)) return false;
    s.joints = q;
    s.position_error_mm = mm;
    s.orientation_error_deg = deg;
    return true;
  };
  // a path's answers with the slack first; where nothing moves with it, nothing moves without (the
  // common case: one call). The Solver's without: an answer keeps the accuracy it was found with.
  const double slack = which == TurnJoints::All ? o.tolerance_orientation_deg * M_PI / 180.0 : 0.0;
  const Eigen::VectorXd near = nearest_turns(robot, reference, s.joints, slack, which);
  if (near == s.joints || take(near)) return;
  const Eigen::VectorXd exact = nearest_turns(robot, reference, s.joints, 0, which);
  if (exact != near && exact != s.joints) take(exact);
}

std::string target_problem(const Eigen::Isometry3d& target) {
  if (!target.matrix().allFinite()) return "expected finite values";
  if (std::string why = bottom_row_problem(target.matrix()); !why.empty()) return why;
  if (std::string why = rotation_problem(target.linear()); !why.empty()) return why;
  const double d = target.translation().stableNorm();  // 1e300 m is 1e300 m, not inf
  if (d > kMaxTargetDistance) {
    detail::TextStream s;
    // (to as many digits as tell d from the bound: 1e9 mm read "within 1e+06 m ..., found 1e+06 m")
    s << "expected a position within " << kMaxTargetDistance << " m of the base, found " << std::setprecision(digits_apart(kMaxTargetDistance, d))
      << d << " m";
    return s.str();
  }
  return "";
}

std::string start_problem(const RobotModel& robot, const Eigen::VectorXd& start) {
  if (start.size() != robot.dof())
    return "expected " + std::to_string(robot.dof()) + " joint values, got " + std::to_string(start.size());
  // the first joint at fault, in SI (it said "expected joint values within the limits" of them all)
  const int j = robot.first_outside_limits(start);
  if (j < 0) return "";
  const Joint& J = robot.joint(j);
  const double x = start[j];
  const char* unit = J.type == JointType::Revolute ? " rad" : " m";
  detail::TextStream s;
  s << std::setprecision(9);
  if (!std::isfinite(x)) s << "expected a finite q" << j + 1 << ", found " << x;
  else if (J.limited)  // (to the digits that tell x from the limit: at 9, 3e-9 rad past pi/2 read as the limit)
    s << std::setprecision(std::max(9, digits_past(J.min, J.max, x))) << "expected q" << j + 1 << " within ["
      << J.min << ", " << J.max << "]" << unit << ", found " << x;
  else s << "expected q" << j + 1 << " within 1e6" << unit << " of 0 (a joint without limits), found " << x;
  return s.str();
}

std::string to_string(SolutionOrder o) {
  switch (o) {
    case SolutionOrder::Found: return "found";
    case SolutionOrder::Nearest: return "nearest";
    case SolutionOrder::Manipulability: return "manipulability";
    case SolutionOrder::Isotropy: return "isotropy";
  }
  return "?";
}

SolutionOrder solution_order_from_string(const std::string& s) {
  for (SolutionOrder o : {SolutionOrder::Found, SolutionOrder::Nearest, SolutionOrder::Manipulability, SolutionOrder::Isotropy})
    if (s == to_string(o)) return o;
  throw InputError("--order: expected 'found', 'nearest', 'manipulability' or 'isotropy', found '" + s + "'");
}

std::string to_string(Orientation o) { return o == Orientation::Full ? "full" : o == Orientation::ZAxis ? "z-axis" : "none"; }

Orientation orientation_from_string(const std::string& s) {
  if (s == "full") return Orientation::Full;
  if (s == "z-axis") return Orientation::ZAxis;
  if (s == "none") return Orientation::None;
  throw InputError("--orientation: expected 'full', 'z-axis' or 'none', found '" + s + "'");
}

std::vector<ChildParams> child_schedule(const SolverOptions& options, int generation, int dof) {
  options.validate();
  return schedule(options, generation, dof);
}

namespace {
/// The backend's finest tolerance on a robot with a reach bound, checked
/// once for all targets (when a Solver is made, and by set_options); "" where
/// fine. (Robots without one are checked per target: tolerance_problem.)
std::string bounded_precision_problem(const RobotModel& robot, const SolverOptions& o, const Backend& backend) {
  if (!std::isfinite(robot.reach_bound())) return "";
  return precision_tolerance_problem(robot, o, Eigen::Isometry3d::Identity(), backend.precision());
}

RobotModel without_revolute_limits(const RobotModel& r) {
  std::vector<Joint> joints = r.joints();
  for (Joint& j : joints)
    if (j.type == JointType::Revolute) j.limited = false;
  return RobotModel(r.name(), r.convention(), r.declared_units(), joints, r.normalized(r.home()), r.T_flange_tool(), r.T_base_0());
}
}  // namespace

Solver::Solver(RobotModel robot_in, SolverOptions options, std::unique_ptr<Backend> backend) {
  options.validate();
  options.population = options.resolved_population();  // options() says the m it runs
  RobotModel robot = options.joint_limits ? std::move(robot_in) : without_revolute_limits(robot_in);
  if (!backend) throw Error("Solver: no backend");
  KernelConfig config;
  config.population = options.population;
  config.parents = options.parents;
  config.numeric_jacobian = options.method == Method::Paper;
  config.precision = options.precision;
  config.seed = options.seed;
  config.orientation = options.orientation;
  backend->configure(robot, config);
  if (const std::string why = bounded_precision_problem(robot, options, *backend); !why.empty()) throw InputError(why);
  impl_ = std::make_unique<Impl>(std::move(robot), options, std::move(backend));
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

Solver::Impl& Solver::impl() const {
  if (!impl_) throw Error("Solver: used after it was moved from");
  return *impl_;
}

Result Solver::solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& start, std::uint32_t id) {
  ProblemSetup p;
  p.id = id;
  p.target = target;
  p.start = start;
  return impl().run({p})[0];
}

std::vector<Result> Solver::solve_batch(const std::vector<ProblemSetup>& problems) { return impl().run(problems); }

const RobotModel& Solver::robot() const { return impl().robot; }
const SolverOptions& Solver::options() const { return impl().options; }
void Solver::set_options(SolverOptions o) {
  Impl& s = impl();
  o.validate();
  o.population = o.resolved_population();
  const SolverOptions& now = s.options;
  const char* fixed = o.method != now.method             ? "method"
                      : o.population != now.population   ? "population"
                      : o.parents != now.parents         ? "parents"
                      : o.noise != now.noise             ? "noise"
                      : o.precision != now.precision     ? "precision"
                      : o.seed != now.seed               ? "seed"
                      : o.orientation != now.orientation ? "orientation"
                      : o.joint_limits != now.joint_limits ? "joint_limits"
                                                           : nullptr;
  if (fixed)
    throw InputError(std::string(fixed) + ": expected the value this Solver was made with (its backend is configured for it; "
                     "make another Solver to change it)");
  if (const std::string why = bounded_precision_problem(s.robot, o, *s.backend); !why.empty()) throw InputError(why);
  s.options = o;
}
void Solver::set_time_limit(double seconds) {
  SolverOptions o = impl().options;
  o.time_limit_s = seconds;
  set_options(o);
}
void Solver::set_solutions(int count, SolutionOrder order) {
  SolverOptions o = impl().options;
  o.solutions = count;
  o.order = order;
  set_options(o);
}
void Solver::set_stop_check(std::function<bool()> stop) { impl().stop = std::move(stop); }
std::string Solver::target_tolerance_problem(const Eigen::Isometry3d& target) const { return impl().tolerance_problem(target); }
const Backend& Solver::backend() const { return *impl().backend; }
const SolveProfile& Solver::last_profile() const { return impl().profile; }

}  // namespace evoik
