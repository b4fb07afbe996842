#pragma once
// The host loop of the parallel evolutionary IK (the paper's Algorithm 1):
// it keeps selection and termination on the CPU and asks a Backend to
// evaluate each generation for a batch of problems.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "evoik/backend.hpp"
#include "evoik/kinematics.hpp"  // TurnJoints
#include "evoik/robot_model.hpp"

namespace evoik {

enum class Method {
  Evoik,  ///< analytic Jacobian, a spread of damping and step length per child, elitism, restarts
  Paper   ///< eq. (4) numeric Jacobian, eq. (6) noise, decreasing alpha_t, Algorithm 1 selection
};

enum class Status {
  Converged,      ///< a child is within both tolerances
  GenerationCap,  ///< max_generations reached; the best pose found is returned
  OutOfReach,     ///< the target lies beyond the chain's reach; the best pose found is returned
  TimeLimit,      ///< SolverOptions::time_limit_s ran out first; the best pose found is returned
  Stopped,        ///< the solver's stop check (Solver::set_stop_check) said stop first; the best pose found is returned
  Stalled,        ///< SolverOptions::stall_generations passed without progress; the best pose found is returned
};

std::string to_string(Method m);
std::string to_string(Status s);
Method method_from_string(const std::string& s);  ///< throws InputError

/// The farthest target position a solver takes, metres from the base: the
/// float kernels square errors in mm, and (1e9 mm)^2 stays far inside float.
inline constexpr double kMaxTargetDistance = 1e6;
/// The largest SolverOptions::population (children per generation).
inline constexpr int kMaxPopulation = 4096;
/// The children per generation a method runs where SolverOptions::population
/// is 0 (its default): Method::Paper 24, the paper's; Method::Evoik 16. With
/// evoik's analytic steps and elitism, 16 children (4 per parent) take a few
/// more generations than 24 (the Puma's mean 4.5 against 3.9) but do about
/// a fifth fewer instructions per solve at the same success (README "The
/// default population", under Results).
inline constexpr int kEvoikPopulation = 16;
inline constexpr int kPaperPopulation = 24;
int default_population(Method m);
/// SolverOptions::noise unless set: the paper's sigma.
inline constexpr double kDefaultNoise = 0.5;
/// SolverOptions::alpha_floor and alpha_decay unless set: Method::Paper's
/// step attenuation alpha_t = max(floor, decay^t), which the paper leaves
/// unsaid ("1 at first, slowly decreasing"): fitted to its Table II.
inline constexpr double kPaperAlphaFloor = 0.6;
inline constexpr double kPaperAlphaDecay = 0.8;
/// The most SolverOptions::solutions (distinct solutions per target).
inline constexpr int kMaxSolutions = 64;
/// What is wrong with a target pose ("expected finite values ...", a bottom
/// row other than (0, 0, 0, 1) (bottom_row_problem), a matrix that is not a
/// rotation, or "expected a position within 1e+06 m of the base, found ...
/// m"); empty when nothing is.
std::string target_problem(const Eigen::Isometry3d& target);
/// What is wrong with start joints for a robot ("expected N joint values, got
/// M" or "expected q5 within [-2.96705973, 2.96705973] rad, found 3", SI); empty when nothing is.
std::string start_problem(const RobotModel& robot, const Eigen::VectorXd& start);

/// How several solutions of a target are listed; the first is the answer.
enum class SolutionOrder {
  Found,           ///< in the order found (the first found is the answer)
  Nearest,         ///< nearest the start first (Euclidean, in degrees and millimetres)
  Manipulability,  ///< most manipulable first: Yoshikawa's measure (evoik::manipulability), as TRAC-IK's Manip1
  Isotropy,        ///< best conditioned first: sigma_min / sigma_max (evoik::isotropy), as TRAC-IK's Manip2
};
/// "found", "nearest", "manipulability", "isotropy" (the CLI's --order).
std::string to_string(SolutionOrder o);
SolutionOrder solution_order_from_string(const std::string& s);  ///< throws InputError

/// "full", "z-axis", "none" (the CLI's --orientation).
std::string to_string(Orientation o);
Orientation orientation_from_string(const std::string& s);  ///< throws InputError

struct SolverOptions {
  Method method = Method::Evoik;
  /// m: children per generation, 1 to kMaxPopulation; 0 (the default): the
  /// method's, default_population(method). Solver::options() holds it
  /// resolved, so a copy of those switched to the other method keeps that m.
  int population = 0;
  int parents = 4;                   ///< u
  /// --method paper: sigma of the Jacobian noise (eq. 6), mm and deg per deg
  /// or mm. Method::Evoik adds none: validate() refuses another value than
  /// kDefaultNoise with it, as the CLI refuses --noise.
  double noise = kDefaultNoise;
  /// --method paper: its step attenuation alpha_t = max(alpha_floor,
  /// alpha_decay^t) at generation t, each in (0, 1] (a floor of 1: alpha 1
  /// throughout). Method::Evoik takes neither: validate() refuses other values
  /// than the defaults with it, as the CLI refuses --alpha-floor and
  /// --alpha-decay. Read by the host loop alone: set_options may change them.
  double alpha_floor = kPaperAlphaFloor;
  double alpha_decay = kPaperAlphaDecay;
  double tolerance_position_mm = 1.0;
  double tolerance_orientation_deg = 0.5;
  double weight_position = 1.0;      ///< fitness per mm
  double weight_orientation = 0.5;   ///< fitness per degree
  int max_generations = 1000;
  std::uint64_t seed = 0;
  Precision precision = Precision::Double;
  /// What of the target's orientation to reach: all of it, only the tool's z
  /// axis (the rotation about it free: the answer's orientation error is then
  /// the angle between the two z axes), or none (position only, orientation
  /// error 0). The tolerance and weight apply to that angle.
  Orientation orientation = Orientation::Full;
  /// false: revolute joint limits are ignored (joints become continuous), as
  /// in the paper's experiments, whose Table II needs no limits to reproduce.
  /// Prismatic limits always hold.
  bool joint_limits = true;
  /// Distinct solutions to look for per target (1 to 64). Beyond the first
  /// (the answer, as with 1), each island that converges is recorded where it
  /// differs from those found and restarts from random joints to look for
  /// another branch, until `solutions` are found or `solution_generations`
  /// generations after the first have passed (or max_generations).
  int solutions = 1;
  int solution_generations = 50;
  /// Two solutions are the same where every joint differs by less than this,
  /// in degrees (revolute; continuous joints modulo a turn) or millimetres
  /// (prismatic).
  double solution_separation = 1.0;
  /// With several solutions: the order they are listed in, the first being
  /// the answer (equal keys keep the order found; manipulability and
  /// isotropy within 0.1 % of the largest of a run tie, since solutions
  /// within the tolerances differ by about that much).
  SolutionOrder order = SolutionOrder::Found;
  /// A wall-clock budget for each solve or solve_batch call, in seconds (0:
  /// none), as a real-time loop needs. Checked after each generation, so at
  /// least one generation runs (unless every start already meets its target)
  /// and a call may overrun by up to one: the
  /// problems not converged by then end with Status::TimeLimit (OutOfReach
  /// beyond the reach bound) and their best pose; those searching for more
  /// solutions keep the ones found. A problem that converges in time gets the
  /// very answer it gets without a limit; which problems do depends on the
  /// machine's speed and load, so a limited solve is reproducible only for
  /// those. With several solutions the search after the first is cut short
  /// too, so the solutions listed, and the answer where they are ordered
  /// (SolutionOrder), may be fewer and other than without the limit. At
  /// least 1e-9 s (1 ns), or 0.
  double time_limit_s = 0;
  /// Give up on a target after this many generations in a row in which the
  /// best fitness found has not fallen by 0.1 % (0: never; the search runs to
  /// max_generations). The problem ends with Status::Stalled and its best
  /// pose (a target beyond the reach bound stops after 20 such generations,
  /// or these where fewer, with Status::OutOfReach). Most targets that cannot be reached within the joint limits (inside
  /// the chain's reach, so not OutOfReach) cost max_generations without it:
  /// a batch of such targets spends nearly all of its time on them. A target
  /// met only after a long search (islands restarting until one lands on a
  /// branch within the limits) may be given up on too, and a given-up target's
  /// best pose is no better than the whole search's (`evoik-bench stall`
  /// measures both; README, "Giving up early"). Below about 20 generations,
  /// evoik gives up on reachable targets too (restarts pause the fall), and
  /// Method::Paper, whose noisy search stalls for long stretches, loses
  /// reachable targets at any stall. Only the stop differs: an answer found
  /// before it is the very answer found without it (with time_limit_s, the
  /// time the stalled ones leave may let more converge). After a first
  /// solution, the search for more is bounded by solution_generations
  /// instead.
  int stall_generations = 0;
  /// Beyond the reach bound, whether islands restart as they do on reachable
  /// targets: the best pose found then leaves the local minima of the
  /// distance (Puma targets 1.3-3 times the reach away: a median 2.3 % above
  /// the closest approach sampled, where 10.9 % without), but may lie on
  /// another branch than the start's. Off, the best pose is that of the
  /// island that set out from the start (evoik's method; the others set out
  /// from random joints). PathSolver turns it off, so that a path led out of
  /// reach keeps to the branch it was on.
  bool out_of_reach_restarts = true;
  /// population, or the method's default where it is 0: the m a solver runs.
  int resolved_population() const { return population > 0 ? population : default_population(method); }
  /// Throws InputError naming the offending field.
  void validate() const;
};

/// One inverse-kinematics solution of a target.
struct Solution {
  Eigen::VectorXd joints;          ///< SI: rad for revolute, m for prismatic
  double position_error_mm = 0;
  double orientation_error_deg = 0;
  int generation = 0;              ///< the generation that found it (1 = the first; 0: the start, which met the target)
};

struct Result {
  Status status = Status::GenerationCap;
  Eigen::VectorXd joints;          ///< SI: rad for revolute, m for prismatic
  double position_error_mm = 0;
  double orientation_error_deg = 0;
  int generations = 0;             ///< generations evaluated (0: the start met the target and is the answer, its
                                   ///< continuous joints in (-pi, pi] as every answer's: nearest_turns keeps the turn)
  /// Converged: the distinct solutions found, in SolverOptions::order; the
  /// first is `joints`
  /// (one unless SolverOptions::solutions asks for more).
  std::vector<Solution> solutions;
  bool converged() const { return status == Status::Converged; }
};

/// Where the last solve or solve_batch spent its time (seconds, steady clock):
/// to tell a slow backend from a slow host loop (bench throughput prints it).
struct SolveProfile {
  int generations = 0;         ///< generations run (the longest problem's)
  long long evaluated = 0;     ///< problem-generations evaluated (active problems summed over generations)
  double load_s = 0;           ///< Backend::load: the problems to the backend
  double evaluate_s = 0;       ///< Backend::evaluate: the generation's dispatch (OpenCL: transfers and the wait included)
  double select_s = 0;         ///< the host loop: the problems checked (starts that meet their targets), termination, selection, restarts, the next request
  double gather_s = 0;         ///< Backend::gather_joints: the answers read back
  double total_s = 0;          ///< the whole call
};

/// One thread at a time: a Solver takes no lock, so give each thread its own
/// (the RobotModel, the kinematics functions and finished Results may be
/// shared). A solve on one thread may be stopped from another through
/// set_stop_check.
class Solver {
 public:
  /// The solver keeps a copy of the robot and owns the backend.
  Solver(RobotModel robot, SolverOptions options, std::unique_ptr<Backend> backend);
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;

  /// One target (T_base_tool, metres). Empty start: the robot's home. `id`
  /// keys its random stream, as ProblemSetup::id does in a batch: a batch's
  /// problem of that id, solved alone, gets its answer in the batch.
  Result solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& start = {}, std::uint32_t id = 0);
  /// A batch; problem.id keys each problem's random stream.
  std::vector<Result> solve_batch(const std::vector<ProblemSetup>& problems);

  const RobotModel& robot() const;
  const SolverOptions& options() const;
  /// The options for the calls that follow, where they differ from options()
  /// only in what the host loop reads: the tolerances, the fitness weights,
  /// max_generations, time_limit_s, stall_generations, the several-solutions
  /// fields and out_of_reach_restarts (a server answering each request with
  /// its own tolerances or budget). What the backend was configured with
  /// (method, population, parents, noise, precision, seed, orientation,
  /// joint_limits) is fixed: a change there throws InputError naming the
  /// field (make another Solver). Throws InputError as validate(), and as the
  /// constructor for a tolerance finer than the backend's precision resolves.
  void set_options(SolverOptions options);
  /// options().time_limit_s for the calls that follow (a real-time loop may
  /// change its budget from call to call). Throws InputError as validate().
  void set_time_limit(double seconds);
  /// options().solutions and options().order for the calls that follow (the
  /// C interface's evoik_solutions asks for several solutions per call).
  /// Throws InputError as validate().
  void set_solutions(int count, SolutionOrder order = SolutionOrder::Found);
  /// A cancel button for the calls that follow: `stop` (empty, the default:
  /// none) is asked, in the calling thread, before the problems go to the
  /// backend and after each generation; once it says true the call ends
  /// there. Its problems not converged by then end with Status::Stopped
  /// (OutOfReach beyond the reach bound) and their best pose, or their start
  /// where no generation ran (generations 0, its errors by the reference
  /// FK); those searching for more solutions keep the ones found. A problem
  /// that converged first keeps the very answer it gets without a stop. The
  /// check is the caller's to reset: the solver only reads it. Typically it
  /// reads a std::atomic<bool> another thread (or a signal handler) sets:
  ///   std::atomic<bool> cancel{false};
  ///   solver.set_stop_check([&cancel] { return cancel.load(std::memory_order_relaxed); });
  void set_stop_check(std::function<bool()> stop);
  const Backend& backend() const;
  /// What this solver would refuse in `target` (T_base_tool, m) alone: for a
  /// robot without a reach bound, a tolerance finer than its backend's
  /// precision resolves that far out (precision_tolerance_problem); "" otherwise. For
  /// callers that check a batch before solving any of it.
  std::string target_tolerance_problem(const Eigen::Isometry3d& target) const;
  /// Of the last solve or solve_batch.
  const SolveProfile& last_profile() const;

 private:
  struct Impl;
  Impl& impl() const;  ///< throws Error on a moved-from solver
  std::unique_ptr<Impl> impl_;
};

/// A float backend's errors lie within these of the double truth (the
/// reference FK of the joints it returns): 4 float roundings (FLT_EPSILON) of
/// the chain's scale in mm (its reach bound; without one, twice the target's
/// distance from frame 0 plus the chain's fixed lengths; a length the kernel
/// holds past it, such as a prismatic joint's offset or limit, where larger;
/// plus 4 double roundings of a base's distance from the origin, where the
/// reference FK's poses round: the kernels work in frame 0)
/// and of a radian in degrees, both times the turns revolute limits past a
/// turn let a joint run to. On the catalog robots (limits within +-360 deg,
/// lengths within the reach) the largest differences measured were 1.3 and
/// 1.4 roundings. With such a backend the Solver counts a child as
/// converged only within the tolerances less these margins, so that every
/// converged answer is within the tolerances by the reference FK, and refuses
/// (InputError) a tolerance below twice its margin as finer than float
/// resolves. `target` is T_base_tool (m).
struct FloatMargins {
  double position_mm = 0;
  double orientation_deg = 0;
  double turns = 1;  ///< the turns the limits let a revolute joint run to, where more than 1 (both margins' factor)
};
FloatMargins float_margins(const RobotModel& robot, const Eigen::Isometry3d& target);
/// float_margins for `precision`: Float's are float_margins; Double's the same
/// 4 roundings of DBL_EPSILON (8.6e-13 mm on a Puma 560: the kernels' double
/// FK and the reference's differ by about 1e-13 mm there). The Solver
/// allows for either kind alike, so that a double answer too is within
/// the tolerances by the reference FK, and refuses a tolerance below twice
/// its backend's margins.
FloatMargins precision_margins(const RobotModel& robot, const Eigen::Isometry3d& target, Precision precision);
/// "" where o's tolerances are at least twice float_margins at `target`;
/// else why not (the InputError's message), naming --precision double.
std::string float_tolerance_problem(const RobotModel& robot, const SolverOptions& o, const Eigen::Isometry3d& target);
/// float_tolerance_problem for `precision`'s margins (precision_margins);
/// Double's message asks for a coarser tolerance.
std::string precision_tolerance_problem(const RobotModel& robot, const SolverOptions& o, const Eigen::Isometry3d& target,
                                        Precision precision);

/// A converged solution of `target` moved by whole turns nearest `reference`
/// (nearest_turns, <evoik/kinematics.hpp>), taken only where the reference FK
/// keeps it within o's tolerances (the solution then takes its errors; a turn
/// added is rounded). What PathSolver does with TurnJoints::All (nearest the
/// previous waypoint's answer): first with a slack of the orientation
/// tolerance at the limits, then without. What the Solver does to each answer
/// with TurnJoints::Limited (the turn nearest the start; continuous joints
/// stay in (-pi, pi]): without a slack, so no answer is clamped to a limit.
void unwind_turns(const RobotModel& robot, const SolverOptions& o, const Eigen::Isometry3d& target, const Eigen::VectorXd& reference,
                  Solution& solution, TurnJoints which = TurnJoints::All);

/// The per-child parameters the solver sends with generation `generation` for a
/// chain of `dof` joints: the paper's attenuation and noise, or evoik's ladder
/// (host/src/solver.cpp). For writers and testers of backends.
std::vector<ChildParams> child_schedule(const SolverOptions& options, int generation, int dof);

/// The threads backend (threads: worker count, 0 = all cores). The OpenCL
/// one is make_opencl_backend in opencl_backend.hpp (built with OpenCL); the
/// CLI's and the C interface's "auto" choice between them is theirs.
std::unique_ptr<Backend> make_threads_backend(int threads = 0);

}  // namespace evoik
