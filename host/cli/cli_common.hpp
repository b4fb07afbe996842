#pragma once
// Shared pieces of the evoik CLI: each subcommand is a Command that registers
// its flags on the app and runs when parsed.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <limits>
#include <chrono>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "csv_rows.hpp"
#include "evoik/backend.hpp"
#include "evoik/path.hpp"
#include "evoik/robot_model.hpp"
#include "evoik/solver.hpp"

namespace evoik::cli {

class Command {
 public:
  explicit Command(CLI::App* sub) : sub_(sub) {}
  virtual ~Command() = default;
  bool parsed() const { return sub_->parsed(); }
  virtual int run() = 0;  ///< returns the exit code; throws InputError/DeviceError

 protected:
  CLI::App* sub_;
};

std::unique_ptr<Command> make_robots_command(CLI::App& app);
std::unique_ptr<Command> make_fk_command(CLI::App& app);
std::unique_ptr<Command> make_solve_command(CLI::App& app);
std::unique_ptr<Command> make_reach_command(CLI::App& app);
std::unique_ptr<Command> make_path_command(CLI::App& app);
std::unique_ptr<Command> make_serve_command(CLI::App& app);
/// batch, devices, ... (cli/extra_commands.cpp)
std::vector<std::unique_ptr<Command>> make_extra_commands(CLI::App& app);

/// A value for a message: 'text' escaped as evoik::printable does, at most
/// about 40 bytes of it ('abc...' (N characters) beyond).
std::string quote_value(const std::string& text);
/// evoik::load_robot(spec), with a note on stderr where `spec` is a catalog
/// name (which it takes) and also a file in the working directory (which it
/// does not): "give ./kuka for the file".
RobotModel load_robot_noted(const std::string& spec);
/// For a robot of fewer than 6 joints asked for full poses: what a target
/// not reached may have asked beyond it ("; scara has 4 joints: a full pose
/// has 6 coordinates, ..."); empty otherwise.
std::string fewer_joints_hint(const RobotModel& robot, Orientation orientation);
/// Comma-separated numbers; throws InputError naming the flag.
std::vector<double> parse_list(const std::string& flag, const std::string& text, int expected, const std::string& what);
/// Joint values in the robot's declared units -> SI, checked against the limits
/// (revolute joints' not where ignore_revolute_limits, as --ignore-limits says).
Eigen::VectorXd parse_joints(const RobotModel& robot, const std::string& flag, const std::string& text,
                             bool ignore_revolute_limits);
/// "expected qJ within [min, max], found v" (declared units; `si`: SI, with
/// "rad" or "m") for the first joint of q (SI) outside its limits, revolute
/// joints' limits skipped where ignore_revolute_limits, or "expected qJ
/// finite, found nan"; empty when every joint is within.
std::string limits_violation(const RobotModel& robot, const Eigen::VectorXd& q, bool ignore_revolute_limits, bool si = false);
/// The deepest nesting of arrays and objects parse_json_object takes (the
/// object itself is 1).
inline constexpr int kMaxJsonDepth = 100;
/// `text` parsed into `out`: empty, or why it is no JSON object ("expected a
/// JSON object, found ..." with the parser's reason; a key given twice in one
/// object, which JSON parsers resolve differently; arrays and objects nested
/// deeper than kMaxJsonDepth, where `out` is null).
std::string parse_json_object(const std::string& text, nlohmann::json& out);
/// "an array", "a string", "null", ...: a JSON value's type for a message.
std::string a_json_type(const nlohmann::json& v);
/// A pose in the robot's declared units, its rotation as `columns` says
/// (x,y,z,a,b,c ZYX, or x,y,z and a unit quaternion) -> T_base_tool (SI);
/// position_only: x,y,z alone is also taken (no rotation).
Eigen::Isometry3d parse_target(const RobotModel& robot, const std::string& flag, const std::string& text,
                               bool position_only = false, const PoseColumns& columns = {});
/// --rotation zyx|quat-xyzw|quat-wxyz on a subcommand that reads targets.
void add_rotation_option(CLI::App* sub, std::string& value);
/// A library message as the CLI says it: one that starts with a solver
/// option's name ("tol-pos: ...", the C interface's option key, from
/// SolverOptions::validate or a float backend's tolerance check, also behind
/// the place it names: "voxel (...) at (...) m: tol-pos: ...") names the flag,
/// --tol-pos; any other comes back as it is ("options: tol-pos: ..." too: the
/// C interface's options object has that key).
std::string flag_message(const std::string& library_message);
/// Leaves the options named out of the subcommand's --help (a flag a command
/// refuses where it is given, so that the help offers only what it takes).
void hide_options(CLI::App* sub, std::initializer_list<const char*> names);
std::string joint_units(const RobotModel& robot);
/// The joint columns' names: "q1..qN" ("q1" for one joint).
std::string joint_columns(int n);
nlohmann::json units_json(const RobotModel& robot);
/// JSON text for stdout, indented; bytes that are not UTF-8 (a robot name in
/// Latin-1) become U+FFFD instead of an exception.
std::string json_text(const nlohmann::json& j);
nlohmann::json pose_json(const RobotModel& robot, const Eigen::Isometry3d& T);
/// A result's fields (robot units): converged, status, generations, joints,
/// position_error_mm, orientation_error_deg, and where `several` the
/// solutions (joints, errors, generation of each).
nlohmann::json result_json(const RobotModel& robot, const Result& result, bool several);
/// Decimals of text output for a quantity in `unit`: 4 in mm and deg, 6 in m
/// and rad (both to about a micrometre and 1e-4 deg).
int text_decimals(const std::string& unit);
/// Decimals of a robot's lengths in text output (its declared length unit):
/// text_decimals, or more on a robot smaller than its unit, so that its size
/// (the reach bound, else its fixed lengths) shows four significant digits:
/// a 2 um arm's positions printed as 0.000001 m, its slide as 0.000000.
int length_decimals(const RobotModel& robot);
/// Decimals of an error (mm or deg) in text output: 4, or two digits past
/// its tolerance's first where that is finer than 0.01 (at 1e-5 mm: 7).
int error_decimals(double tolerance);
/// Joints (declared units) as text: revolute to the angle unit's decimals,
/// prismatic to the robot's length_decimals.
std::string format_joints(const RobotModel& robot, const Eigen::VectorXd& q_declared);
/// x in fixed notation to `decimals` places, in the "C" locale; a value that rounds to zero is "0.000", not "-0.000"
/// (rounding below the printed digits is no sign: -1e-17 and a file's "d: -0" printed so).
std::string fixed_text(double x, int decimals);
/// A number as a message shows it (std::ostream's default: 1e+09, 0.25).
std::string number_text(double x);
/// `out << Exact{x}`: the shortest text that reads back as x (std::to_chars),
/// for the joints (and voxel centres) of output files, so that an answer read
/// back is the answer: a joint at its limit is not printed past it, and the
/// printed joints meet the tolerances the row says they meet.
struct Exact {
  double value;
};
std::ostream& operator<<(std::ostream& out, Exact x);
/// x to 15 significant digits: a length the CLI computed from the user's
/// numbers through metres (a voxel centre, a box corner), without the
/// conversion's rounding (150, not 150.00000000000014; 0.05, not
/// 0.04999999999999993), which 15 digits leave out and 17 would show.
double user_digits(double x);
/// An error as CSV and JSON write it: the float nearest it toward zero (the solver carries errors as floats), in
/// its shortest digits, or 9 significant digits toward zero where those would read above the error: at most 9
/// digits, never above the error, so a converged answer's never above its tolerances (7 digits rounded a converged
/// 0.0010984255932 up to 0.001098426, past a tolerance of 0.001098425758; JSON wrote the float widened to double,
/// 0.027757791802287102).
double error_digits(double x);
struct ErrorDigits {
  double value;
};
std::ostream& operator<<(std::ostream& out, ErrorDigits x);
/// "42s", "3m 07s", "2h 05m" (progress reports' ETA).
std::string duration_text(double seconds);
/// CLI11 transforms for numeric flags: plain decimal numbers only. CLI11 alone
/// reads integers in any base (0x10 as 16, 010 as 8, 0b1) and floating values
/// in hex (0x1p-1) or as inf/nan; these refuse all of that ("--flag: expected a
/// decimal integer, found '0x10'"), and read leading zeros as decimal (010 is ten).
/// The largest problem id (solve --problem-id, batch --first-id, serve's problem_id): ids are 32 bits.
inline constexpr long long kMaxProblemId = 4294967295LL;

/// An integer outside [lo, hi] is "--flag: expected an integer from LO to HI,
/// found 'S'" (`range`, where given, says what stands after "expected": "an
/// integer from 0 (all cores) to 1024"): give each flag its real range, so
/// that the first message a value gets is the one that holds.
CLI::Validator decimal_integer(long long lo = std::numeric_limits<int>::min(), long long hi = std::numeric_limits<int>::max(),
                               const std::string& range = "");
CLI::Validator decimal_number();
/// An input file flag's "-": standard input, read as /dev/stdin (which its
/// messages then name); any other value as it is.
std::string stdin_dash(std::string path);
/// "a, b or c" (one_of's messages, and CLI11's {a,b,c} in main's).
std::string spoken_list(const std::vector<std::string>& names);
/// A flag's value from a fixed list: "--flag: expected a, b or c, found 'd'"
/// (CLI::IsMember said "d not in {a,b,c}"); the help shows TEXT:{a,b,c}.
CLI::Validator one_of(const std::vector<std::string>& names);
/// Whether `path` (as --out takes it) writes to this process's standard output:
/// "-", or a path to the file or pipe standard output is (/dev/stdout).
bool writes_to_stdout(const std::string& path);
/// Progress of a long command on stderr: shown where stderr is a terminal or
/// where asked for (--progress); rewritten in place on a terminal, else a
/// line each.
class Progress {
 public:
  explicit Progress(bool asked = false);
  bool shown() const { return shown_; }
  bool terminal() const { return terminal_; }
  /// Seconds since it was made.
  double seconds() const;
  /// Shown, and a second gone since the last time this said so (or since it was made).
  bool due();
  /// A progress line (where shown).
  void line(const std::string& text) const;
  /// The run's closing line (where shown), after the progress line is cleared on a terminal.
  void last(const std::string& text) const;
  /// The closing line of a run that must report it (rows failed): last()'s where shown, else a line on
  /// stderr; made one line (one_line) either way.
  void closing(const std::string& text) const;
  /// Clears the progress line on a terminal.
  void clear() const;

 private:
  bool shown_ = false, terminal_ = false;
  std::chrono::steady_clock::time_point t0_, last_;
};

/// Solver flags shared by solve and batch.
struct SolverFlags {
  std::string method = "evoik";
  int population = 0, parents = 4, max_generations = 1000;  // population 0: the method's
  double noise = 0.5, tol_pos = 1.0, tol_ori = 0.5;
  double alpha_floor = kPaperAlphaFloor, alpha_decay = kPaperAlphaDecay;  ///< --method paper's step attenuation
  double weight_pos = 1.0, weight_ori = 0.5;
  std::string seed = "0";  // parsed by options(): 0 to 2^64 - 1, nothing else
  std::string backend = "threads";
  int threads = 0;
  std::string device;
  std::string precision;  ///< float | double; empty: the backend's default (OpenCL float, threads double)
  bool ignore_limits = false;
  int solutions = 1, solution_generations = 50;
  int stall = 0;  ///< --stall: generations without progress before a target is given up (0: never)
  double solution_separation = 1.0;
  bool nearest = false;
  std::string order = "found";
  std::string orientation = "full";
  double time_limit_ms = 0;  ///< per solve call (solve: the target; path: each waypoint's solve); 0: none
  /// Whether --solution-generations and --solution-separation apply without
  /// --solutions (path: they set the search where a joint jumps); elsewhere
  /// they are refused without it, as --order is.
  bool search_flags_alone = false;
  void add_to(CLI::App* sub);
  /// The options; throws InputError for a flag that does not apply (--noise
  /// without --method paper) or is out of range.
  SolverOptions options() const;
  /// --precision, or where it was not given the backend's default
  /// (evoik::default_precision: float on OpenCL, double on threads). Pass the
  /// made backend's name(): --backend auto's choice is known only then.
  Precision precision_on(const std::string& backend_name) const;
  /// Flags given on the command line that only one backend reads: an
  /// InputError where the backend asked for by name ("threads" or "opencl")
  /// ignores them (--backend auto takes both kinds).
  void check_backend_flags(const std::string& chosen) const;

 private:
  CLI::Option *alpha_floor_opt_ = nullptr, *alpha_decay_opt_ = nullptr;
  CLI::Option *noise_opt_ = nullptr, *parents_opt_ = nullptr, *threads_opt_ = nullptr, *device_opt_ = nullptr, *tol_ori_opt_ = nullptr,
              *weight_ori_opt_ = nullptr, *order_opt_ = nullptr, *generations_opt_ = nullptr, *separation_opt_ = nullptr;
};

/// The path flags of `evoik path` (and the C interface's evoik_path):
/// --max-step-angle and --max-step-length in the robot's units,
/// --search-solutions, --redundancy and --redundancy-gain.
/// A flag's length or angle (in the robot's declared unit `u`) in metres or radians, where it is finite and above 0
/// in them; else InputError "FLAG: expected a finite length above 0 (mm), found ..." (a value that underflows on
/// the way, 4e-324 mm, too).
double positive_length_m(const std::string& flag, double declared, const Units& u);
double positive_angle_rad(const std::string& flag, double declared, const Units& u);

struct PathFlags {
  double max_step_angle = 0, max_step_length = 0, redundancy_gain = 0;
  int search_solutions = 8;
  std::string redundancy = "mid-range";
  void add_to(CLI::App* sub);
  /// The path options for `robot`'s units, the search's generations from
  /// `solver` (its --solution-generations); throws InputError for a value out
  /// of range, or --redundancy-gain with --redundancy none.
  PathOptions options(const RobotModel& robot, const SolverOptions& solver) const;

 private:
  CLI::Option *angle_opt_ = nullptr, *length_opt_ = nullptr, *gain_opt_ = nullptr;
};

/// The backend the flags ask for: threads, opencl or auto (auto reports its
/// choice on stderr). Throws DeviceError when OpenCL is asked for and unusable.
/// With `options`, sets its precision for the backend made
/// (SolverFlags::precision_on: --backend auto's choice is known only here).
std::unique_ptr<Backend> make_backend(const SolverFlags& flags, std::string* chosen_note, SolverOptions* options = nullptr);

}  // namespace evoik::cli
