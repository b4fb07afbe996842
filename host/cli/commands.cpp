// robots, fk and solve.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <limits>
#include <locale>
#include <sstream>

#include "cli_common.hpp"
#include "output_file.hpp"
#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/threads_backend.hpp"
#include "evoik/detail/decimal.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik::cli {
using json = nlohmann::json;

namespace {

const char* convention_name(DhConvention c) { return c == DhConvention::Standard ? "standard" : "modified"; }

class RobotsCommand : public Command {
 public:
  explicit RobotsCommand(CLI::App& app)
      : Command(app.add_subcommand("robots", "List the robot catalog, or print one robot's D-H table")) {
    // (--robot too, as every other command takes the robot: `robots --robot FILE` was refused)
    name_option_ = sub_->add_option("name,--robot", name_, "Catalog name or robot file (positional, or --robot)");
    sub_->add_flag("--json", json_, "Print JSON");
  }
  int run() override {
    if (name_option_->count() == 0) {  // (an empty name, as an empty "$ROBOT" gives, is refused as a name)
      if (json_) {
        json out = json::array();
        for (const auto& n : catalog_names()) {
          const RobotModel r = load_catalog_robot(n);
          out.push_back({{"name", n}, {"dof", r.dof()}, {"joints", r.joint_types_string()}, {"convention", convention_name(r.convention())},
                         {"units", units_json(r)}});
        }
        std::cout << json_text(out) << "\n";
        return 0;
      }
      std::cout << std::left << std::setw(10) << "name" << std::setw(5) << "dof" << std::setw(10) << "joints" << std::setw(12)
                << "convention" << "units\n";
      for (const auto& n : catalog_names()) {
        const RobotModel r = load_catalog_robot(n);
        const Units u = r.declared_units();
        std::cout << std::left << std::setw(10) << n << std::setw(5) << r.dof() << std::setw(10) << r.joint_types_string() << std::setw(12)
                  << convention_name(r.convention()) << u.length_name() << ", " << u.angle_name() << "\n";
      }
      return 0;
    }
    const RobotModel r = load_robot_noted(name_);
    const Units u = r.declared_units();
    const double L = u.metres_per_unit(), A = u.radians_per_unit();
    // tool and base as the robot file writes them: xyz in the length unit, ZYX angles in the angle unit (-0 as 0)
    const auto declared = [&](const Eigen::Isometry3d& T) {
      return std::pair<Eigen::Vector3d, Eigen::Vector3d>((T.translation() / L).array() + 0.0, (zyx_from_rotation(T.linear()) / A).array() + 0.0);
    };
    if (json_) {
      json joints = json::array();
      for (const auto& j : r.joints()) {
        const double k = j.type == JointType::Revolute ? A : L;
        // (x + 0.0: -0 written as 0)
        // (as the file gives them: the values that read back as the model's; x + 0.0: -0 written as 0)
        json o = {{"type", j.type == JointType::Revolute ? "revolute" : "prismatic"},
                  {"a", declared_value(j.a, L) + 0.0},
                  {"alpha", declared_value(j.alpha, A) + 0.0},
                  {"d", declared_value(j.d, L) + 0.0},
                  {"theta", declared_value(j.theta, A) + 0.0}};
        if (j.limited) {
          o["min"] = declared_limit(j, false, k) + 0.0;
          o["max"] = declared_limit(j, true, k) + 0.0;
        }
        joints.push_back(o);
      }
      const Eigen::VectorXd home = r.joints_to_declared(r.home()).array() + 0.0;
      const auto transform = [&](const Eigen::Isometry3d& T) {
        const auto [p, a] = declared(T);
        return json{{"xyz", {p.x(), p.y(), p.z()}}, {"zyx", {a.x(), a.y(), a.z()}}};
      };
      std::cout << json_text({{"name", r.name()}, {"convention", convention_name(r.convention())}, {"units", units_json(r)}, {"joints", joints},
                              {"home", std::vector<double>(home.data(), home.data() + home.size())}, {"tool", transform(r.T_flange_tool())},
                              {"base", transform(r.T_base_0())},
                              // in the length unit, as a and d; null without one (a prismatic joint without limits)
                              {"reach_bound", std::isfinite(r.reach_bound()) ? json(r.reach_bound() / L) : json(nullptr)}})
                << "\n";
      return 0;
    }
    std::cout << r.name() << ": " << r.dof() << (r.dof() == 1 ? " joint (" : " joints (") << r.joint_types_string() << "), " << convention_name(r.convention())
              << " D-H (" << (r.convention() == DhConvention::Standard ? "Rz(theta) Tz(d) Tx(a) Rx(alpha)" : "Rx(alpha) Tx(a) Rz(theta) Tz(d)")
              << "), lengths in " << u.length_name() << ", angles in " << u.angle_name() << "\n";
    // The table: each column as wide as its widest cell (at least 10), one space before it, so that a
    // value of any magnitude (d = -399999.7 m, which a URDF's nearly parallel axes give) stays apart
    // from its neighbours and the table reads back.
    const Eigen::VectorXd home = r.joints_to_declared(r.home());
    const int dl = length_decimals(r), da = text_decimals(u.angle_name());
    std::vector<std::vector<std::string>> cells = {{"#", "type", "a", "alpha", "d", "theta", "min", "max", "home"}};
    for (int i = 0; i < r.dof(); ++i) {
      const Joint& j = r.joint(i);
      const bool rev = j.type == JointType::Revolute;
      const double k = rev ? A : L;
      const int dj = rev ? da : dl;
      const auto& fixed = fixed_text;
      cells.push_back({std::to_string(i + 1), rev ? "revolute" : "prismatic", fixed(j.a / L, dl), fixed(j.alpha / A, da),
                       fixed(j.d / L, dl), fixed(j.theta / A, da), j.limited ? fixed(j.min / k, dj) : "-",
                       j.limited ? fixed(j.max / k, dj) : "-", fixed(home[i], dj)});
    }
    std::vector<std::size_t> width(cells[0].size(), 10);
    width[0] = 3;  // "#": no space before it
    for (const auto& row : cells)
      for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
    for (const auto& row : cells) {
      for (std::size_t c = 0; c < row.size(); ++c)
        std::cout << (c ? " " : "") << std::string(width[c] - row[c].size(), ' ') << row[c];
      std::cout << "\n";
    }
    std::cout << std::fixed;
    const auto print = [&](const char* what, const Eigen::Isometry3d& T, const char* note) {
      const auto [p, a] = declared(T);
      std::cout << what << ": xyz [" << fixed_text(p.x(), dl) << ", " << fixed_text(p.y(), dl) << ", " << fixed_text(p.z(), dl) << "] "
                << u.length_name() << ", zyx [" << fixed_text(a.x(), da) << ", " << fixed_text(a.y(), da) << ", " << fixed_text(a.z(), da)
                << "] " << u.angle_name() << note << "\n";
    };
    print("tool", r.T_flange_tool(), "");
    if (r.has_base()) print("base", r.T_base_0(), " (the D-H table's frame 0 in the base frame)");
    std::cout << "reach bound: ";
    if (std::isfinite(r.reach_bound()))
      std::cout << std::setprecision(dl) << r.reach_bound() / L << " " << u.length_name()
                << " from frame 0's origin (a target beyond it plus the tolerance ends out-of-reach, its best pose after at most 20 "
                   "generations without progress)\n";
    else
      std::cout << "none (a prismatic joint without limits)\n";
    return 0;
  }

 private:
  std::string name_;
  CLI::Option* name_option_ = nullptr;
  bool json_ = false;
};

class FkCommand : public Command {
 public:
  explicit FkCommand(CLI::App& app)
      : Command(app.add_subcommand("fk", "Forward kinematics: the tool pose at the given joints, or at each row of a CSV file of joints")) {
    sub_->add_option("--robot", robot_, "Catalog name or robot file")->required();
    one_ = sub_->add_option("--joints", joints_, "q1,...,qn in the robot's units (deg or rad; mm or m for prismatic), within the limits")
               ->allow_extra_args(false);
    file_ = sub_->add_option("--joints-file", joints_file_,
                             "CSV file ('-' for standard input): a header line of n columns, then q1,...,qn per row (robot units); writes --out")
                ->transform(stdin_dash);
    one_->excludes(file_);
    CLI::Option* out = sub_->add_option("--out", out_, "with --joints-file: the poses, a row per input row (x,y,z and the --rotation's "
                                                       "columns, robot units), a file batch and path read as targets; '-' for "
                                                       "standard output, which a bad row cuts short");
    out->needs(file_);
    file_->needs(out);
    sub_->add_option("--rotation", rotation_,
                     "with --joints-file: the rotation columns written: zyx (default: a,b,c, ZYX angles in the robot's angle unit), "
                     "quat-xyzw (qx,qy,qz,qw, w >= 0) or quat-wxyz (qw,qx,qy,qz)")
        ->check(one_of({"zyx", "quat-xyzw", "quat-wxyz"}))
        ->needs(file_);
    sub_->add_flag("--ignore-limits", ignore_limits_, "accept revolute joints outside their limits (default: an error, exit 2)");
    sub_->add_flag("--progress", progress_asked_, "with --joints-file: progress on stderr (default: only when it is a terminal)")->needs(file_);
    sub_->add_flag("--json", json_, "Print JSON (--joints)")->excludes(file_);
  }
  int run() override {
    const RobotModel r = load_robot_noted(robot_);
    if (file_->count() > 0) return run_file(r);
    if (one_->count() == 0) throw InputError("fk: expected --joints q1,...,qn or --joints-file IN.csv --out OUT.csv");
    const Eigen::VectorXd q = parse_joints(r, "--joints", joints_, ignore_limits_);
    const Eigen::Isometry3d T = tool_pose(r, q);
    if (json_) {
      json out = {{"robot", r.name()}, {"units", units_json(r)}};
      out.update(pose_json(r, T));
      std::cout << json_text(out) << "\n";
      return 0;
    }
    const json p = pose_json(r, T);
    const auto u = r.declared_units();
    const auto listed = [&p](const char* key, int decimals) {
      std::string s;
      for (const json& x : p[key]) s += (s.empty() ? "" : ", ") + fixed_text(x.get<double>(), decimals);
      return s;
    };
    std::cout << "robot      " << r.name() << "\n";
    std::cout << "position   " << listed("position", length_decimals(r)) << "  (" << u.length_name() << ")\n";
    std::cout << "zyx        " << listed("zyx", text_decimals(u.angle_name())) << "  (" << u.angle_name() << ", R = Rz(a) Ry(b) Rx(c))\n";
    std::cout << "quaternion " << listed("quaternion_xyzw", 6) << "  (x, y, z, w)\n";
    return 0;
  }

 private:
  /// The pose of every row of --joints-file, streamed: a bad row is bad input
  /// (exit 2, IN:LINE named, no output file left), since the output is to be
  /// a file of targets row for row.
  int run_file(const RobotModel& r) {
    const int n = r.dof();
    const std::string names = joint_columns(n);
    const PoseColumns columns{rotation_from_string(rotation_)};
    std::vector<std::string> fields;
    const std::unique_ptr<std::istream> input = open_targets(joints_file_, {static_cast<std::size_t>(n)},
                                    "a header line of " + std::to_string(n) + " columns (" + names + ")", nullptr, &fields);
    std::istream& in = *input;
    // a file of poses with as many columns as joints (x,y,z,a,b,c for a 6-joint arm) is no file of joints
    if (Rotation named = Rotation::Zyx; names_pose_columns(fields, &named))
      throw InputError(joints_file_ + ":1: expected a header line of joints (" + names + "), found the pose columns of --rotation " +
                       to_string(named) + " (a file of targets)");
    OutputFile output(out_);
    std::ostream& out = output.stream();
    const std::vector<std::string>& header = columns.names();
    for (std::size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << header[i];
    out << "\n" << std::setprecision(12);
    Progress progress(progress_asked_);
    StrictRows rows(in, joints_file_, static_cast<std::size_t>(n), names);
    std::vector<double> v;
    Eigen::VectorXd q;
    std::uint64_t count = 0;
    errno = 0;  // OutputFile::check names errno's cause
    while (rows.next(fields)) {
      std::string why = row_numbers(fields, v, std::vector<std::string>{});
      if (why.empty()) why = joints_from_values(r, v, ignore_limits_, q);
      if (!why.empty()) throw InputError(rows.at() + why);
      const std::vector<double> pose = pose_values(r, tool_pose(r, q), columns);
      for (std::size_t i = 0; i < pose.size(); ++i) out << (i ? "," : "") << pose[i];
      out << '\n';
      ++count;
      if (progress.due()) progress.line("evoik fk: " + std::to_string(count) + " rows");
      if (!out) output.check();
    }
    output.commit();
    progress.last("evoik fk: " + std::to_string(count) + " rows in " + number_text(progress.seconds()) + " s -> " + output_name(out_));
    return 0;
  }

  std::string robot_, joints_, joints_file_, out_, rotation_ = "zyx";
  bool json_ = false, ignore_limits_ = false, progress_asked_ = false;
  CLI::Option *one_ = nullptr, *file_ = nullptr;
};

class SolveCommand : public Command {
 public:
  explicit SolveCommand(CLI::App& app) : Command(app.add_subcommand("solve", "Inverse kinematics of one target pose")) {
    sub_->add_option("--robot", robot_, "Catalog name or robot file")->required();
    sub_->add_option("--target", target_,
                     "x,y,z,a,b,c: position in the robot's length unit, ZYX angles in its angle unit (x,y,z,qx,qy,qz,qw or "
                     "x,y,z,qw,qx,qy,qz with --rotation; x,y,z alone with --orientation none)")
        ->required();
    add_rotation_option(sub_, rotation_);
    sub_->add_option("--start", start_, "Start joints q1,...,qn in the robot's units (default: home)");
    sub_->add_flag("--json", json_, "Print JSON");
    sub_->add_option("--problem-id", problem_id_,
                     "the problem id that keys the target's random numbers, 0 to 2^32 - 1 (default 0); a batch's row i is "
                     "problem --first-id + i, so this reproduces its answer")
        ->transform(decimal_integer(0, kMaxProblemId));
    flags_.add_to(sub_);
  }
  int run() override {
    const RobotModel r = load_robot_noted(robot_);
    SolverOptions options = flags_.options();
    const PoseColumns columns{rotation_from_string(rotation_)};
    const Eigen::Isometry3d target = parse_target(r, "--target", target_, options.orientation == Orientation::None, columns);
    // an angle past a turn on a robot in rad is more likely degrees typed than meant: say so, and solve what was given
    if (r.declared_units().angle == AngleUnit::Radian && columns.rotation == Rotation::Zyx && options.orientation != Orientation::None) {
      const std::vector<double> v = parse_list("--target", target_, 6, "");
      for (int k = 3; k < 6; ++k)
        if (std::abs(v[static_cast<size_t>(k)]) > 2 * M_PI) {
          std::cerr << "evoik: note: --target's " << "abc"[k - 3] << " = " << number_text(v[static_cast<size_t>(k)])
                    << " rad is past a turn (" << r.name() << "'s angles are in rad; 180 deg is 3.14159 rad)\n";
          break;
        }
    }
    const int solutions = options.solutions;
    const Eigen::VectorXd start = start_.empty() ? r.home() : parse_joints(r, "--start", start_, flags_.ignore_limits);
    std::string note;
    auto backend = make_backend(flags_, &note, &options);
    if (!note.empty()) std::cerr << note << "\n";
    const std::string backend_name = backend->name();
    Solver solver(r, options, std::move(backend));
    const auto t0 = std::chrono::steady_clock::now();
    const Result res = solver.solve(target, start, problem_id_);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const Eigen::VectorXd q = r.joints_to_declared(res.joints);
    if (json_) {
      json out = {{"robot", r.name()},
                  {"backend", backend_name},
                  {"precision", solver.backend().precision() == Precision::Float ? "float" : "double"},
                  {"method", to_string(solver.options().method)},
                  {"population", solver.options().population},
                  {"parents", solver.options().parents},
                  {"orientation", flags_.orientation},
                  {"joint_units", joint_units(r)},
                  {"time_ms", ms}};
      out.update(result_json(r, res, solutions > 1));
      std::cout << json_text(out) << "\n";
    } else {
      std::cout << std::fixed << std::setprecision(4);
      std::cout << "robot        " << r.name() << "  (backend " << solver.backend().description() << ", method "
                << to_string(solver.options().method) << ")\n";
      std::cout << "status       " << to_string(res.status) << " after " << res.generations << " generation"
                << (res.generations == 1 ? "" : "s");
      if (res.status == Status::Stalled)
        std::cout << " (the best fitness fell by less than 0.1 % in the last " << solver.options().stall_generations << ")";
      std::cout << "\n";
      std::cout << "joints       " << format_joints(r, q) << "  (" << joint_units(r) << ")\n";
      // the errors as asked: position only, or with the angle between the z axes
      const auto errors = [&](double mm, double deg) {
        detail::TextStream e;
        e << std::fixed << std::setprecision(error_decimals(options.tolerance_position_mm)) << mm << " mm";
        if (options.orientation == Orientation::None) e << " (position only)";
        else e << ", " << std::setprecision(error_decimals(options.tolerance_orientation_deg)) << deg << " deg"
               << (options.orientation == Orientation::ZAxis ? " (z axis)" : "");
        return e.str();
      };
      std::cout << "error        " << errors(res.position_error_mm, res.orientation_error_deg) << "\n";
      if (solutions > 1) {
        std::cout << "solutions    " << res.solutions.size() << " distinct (of " << solutions << " asked)\n";
        for (size_t i = 0; i < res.solutions.size(); ++i) {
          const Solution& x = res.solutions[i];
          std::cout << "  " << std::setw(2) << i + 1 << "  " << format_joints(r, r.joints_to_declared(x.joints)) << "  ("
                    << errors(x.position_error_mm, x.orientation_error_deg) << ", generation " << x.generation << ")\n";
        }
      }
      std::cout << std::setprecision(3) << "time         " << ms << " ms\n";
    }
    if (!res.converged() && res.status != Status::OutOfReach)  // (beyond the reach no orientation helps)
      if (const std::string hint = fewer_joints_hint(r, options.orientation); !hint.empty()) std::cerr << "evoik: note: " << hint << "\n";
    return res.converged() ? 0 : 1;
  }

 private:
  std::string robot_, target_, start_, rotation_ = "zyx";
  bool json_ = false;
  std::uint32_t problem_id_ = 0;
  SolverFlags flags_;
};

}  // namespace

void SolverFlags::add_to(CLI::App* sub) {
  sub->add_option("--method", method, "evoik (default) or paper")->check(one_of({"evoik", "paper"}));
  constexpr long long most = std::numeric_limits<int>::max();
  sub->add_option("--population", population, "m: children per generation, 1 to " + std::to_string(kMaxPopulation) + " (default " +
                                                   std::to_string(kEvoikPopulation) + " with --method evoik, " +
                                                   std::to_string(kPaperPopulation) + ", the paper's, with paper)")
      ->transform(decimal_integer(1, kMaxPopulation));
  parents_opt_ = sub->add_option("--parents", parents, "u: parents kept per generation, 1 to --population (default 4)")
      ->transform(decimal_integer(1, kMaxPopulation, "an integer from 1 to " + std::to_string(kMaxPopulation) + " (and at most --population)"));
  noise_opt_ = sub->add_option("--noise", noise, "--method paper: sigma of the Jacobian noise (eq. 6), mm and deg per joint unit (default 0.5)")->transform(decimal_number());
  alpha_floor_opt_ = sub->add_option("--alpha-floor", alpha_floor, "--method paper: the step attenuation's floor, alpha_t = "
                                     "max(floor, decay^t), in (0, 1] (default 0.6; 1: alpha 1 throughout)")->transform(decimal_number());
  alpha_decay_opt_ = sub->add_option("--alpha-decay", alpha_decay, "--method paper: the step attenuation's decay per generation, "
                                     "in (0, 1] (default 0.8)")->transform(decimal_number());
  sub->add_option("--tol-pos", tol_pos, "position tolerance in mm (default 1)")->transform(decimal_number());
  tol_ori_opt_ = sub->add_option("--tol-ori", tol_ori, "orientation tolerance in degrees (default 0.5)")->transform(decimal_number());
  sub->add_option("--weight-pos", weight_pos, "fitness weight per mm of position error (default 1)")->transform(decimal_number());
  weight_ori_opt_ = sub->add_option("--weight-ori", weight_ori, "fitness weight per degree of orientation error (default 0.5)")->transform(decimal_number());
  sub->add_option("--orientation", orientation,
                  "what of the target's orientation to reach: full (default), z-axis (the tool's z axis along the target's, "
                  "the rotation about it free; the orientation error is the angle between the axes) or none (position only)")
      ->check(one_of({"full", "z-axis", "none"}));
  sub->add_option("--max-generations", max_generations, "generation cap (default " + std::to_string(max_generations) + ")")
      ->transform(decimal_integer(1, most));
  sub->add_option("--stall", stall,
                  "give up on a target after this many generations in a row without a 0.1 % fall of the best fitness, "
                  "ending as stalled with its best pose (default 0: never, the search runs to --max-generations); most "
                  "targets out of reach of the joint limits otherwise cost --max-generations")
      ->transform(decimal_integer(0, most));
  sub->add_option("--seed", seed, "random seed, 0 to 2^64 - 1 (default 0)");
  sub->add_option("--solutions", solutions,
                  "distinct solutions to look for, 1 to " + std::to_string(kMaxSolutions) + " (default 1); more than one: listed, the first is the answer")
      ->transform(decimal_integer(1, kMaxSolutions));
  generations_opt_ = sub->add_option("--solution-generations", solution_generations,
                  "with --solutions: generations to search after the first solution (default 50)")->transform(decimal_integer(1, most));
  separation_opt_ = sub->add_option("--solution-separation", solution_separation,
                  "with --solutions: joints closer than this, in deg (revolute) or mm (prismatic), are one solution (default 1)")->transform(decimal_number());
  sub->add_option("--time-limit-ms", time_limit_ms,
                  "wall-clock budget in milliseconds of each solve (solve and serve: the target; path: each waypoint's; not batch "
                  "or reach, which solve chunks at once), checked after each generation; a target not reached in time ends as "
                  "time-limit with its best pose (default 0: none)")
      ->transform(decimal_number());
  order_opt_ = sub->add_option("--order", order,
                               "with --solutions: how the solutions are listed, the first being the answer: found (default: in the "
                               "order found), nearest (the start), manipulability (largest Yoshikawa measure first), isotropy "
                               "(best conditioned Jacobian first)")
                   ->check(one_of({"found", "nearest", "manipulability", "isotropy"}));
  sub->add_flag("--nearest", nearest, "with --solutions: the same as --order nearest");
  sub->add_flag("--ignore-limits", ignore_limits, "ignore revolute joint limits (in the solve and in --start; prismatic limits hold), as the paper's experiments did");
  sub->add_option("--backend", backend, "threads (default), opencl, or auto: OpenCL where a GPU is found (or --device is given), else threads")->check(one_of({"threads", "opencl", "auto"}));
  threads_opt_ = sub->add_option("--threads", threads, "worker threads for the threads backend, 0 (all cores, the default) to " +
                                                           std::to_string(ThreadsBackend::kMaxThreads))
                     ->transform(decimal_integer(0, ThreadsBackend::kMaxThreads,
                                                 "an integer from 0 (all cores) to " + std::to_string(ThreadsBackend::kMaxThreads)));
  device_opt_ = sub->add_option("--device", device, "OpenCL device (--backend opencl or auto): index or name substring (default: $EVOIK_DEVICE, else the first GPU, else the first device)")
                    ->check(CLI::Validator(
                        [](std::string& s) -> std::string {  // ('' once picked the first device; ' ' the first name with a space)
                          if (s.find_first_not_of(" \t") != std::string::npos) return {};
                          return "expected a device index or a name substring (evoik devices lists them), found " + quote_value(s);
                        },
                        ""));
  sub->add_option("--precision", precision,
                  "kernel precision: float (OpenCL's default; on threads, packs of 8 floats: 1.3-1.5 times the solves per "
                  "second of double in batches) or double (the threads backend's default, its reference arithmetic)")
      ->check(one_of({"float", "double"}));
}

SolverOptions SolverFlags::options() const {
  SolverOptions o;
  o.method = method_from_string(method);
  o.population = population;
  o.parents = parents;
  o.noise = noise;
  o.alpha_floor = alpha_floor;
  o.alpha_decay = alpha_decay;
  o.tolerance_position_mm = tol_pos;
  o.tolerance_orientation_deg = tol_ori;
  o.weight_position = weight_pos;
  o.weight_orientation = weight_ori;
  o.max_generations = max_generations;
  o.stall_generations = stall;
  // digits, a sign and surrounding blanks allowed, as every integer flag; no wrap, no saturation (a string: CLI11's
  // integers are 64-bit signed)
  if (detail::read_integer(trim(seed), &o.seed) != detail::IntegerStatus::Number)
    throw InputError("--seed: expected an integer from 0 to 18446744073709551615, found " + quote_value(seed));
  if (parents_opt_ && parents_opt_->count() == 0 && population > 0 && o.parents > population)  // (the library cannot tell)
    throw InputError("--parents: expected 1 to population (" + std::to_string(population) + "), found " + std::to_string(o.parents) +
                     ", its default (give --parents too)");
  for (const auto& [opt, lacks] : {std::pair<const CLI::Option*, const char*>{noise_opt_, "adds no Jacobian noise"},
                                    {alpha_floor_opt_, "has no step attenuation"}, {alpha_decay_opt_, "has no step attenuation"}})
    if (opt && opt->count() > 0 && o.method != Method::Paper)
      throw InputError(opt->get_name() + ": applies to --method paper (the evoik method " + lacks + ")");
  o.precision = precision_on(backend);  // (auto: double until the backend is made)
  o.joint_limits = !ignore_limits;
  o.solutions = solutions;
  o.solution_generations = solution_generations;
  o.solution_separation = solution_separation;
  o.order = solution_order_from_string(order);
  if (nearest) {
    if (order_opt_ && order_opt_->count() > 0 && o.order != SolutionOrder::Nearest)
      throw InputError("--nearest: is --order nearest, and --order " + order + " was given");
    o.order = SolutionOrder::Nearest;
  }
  // (below a nanosecond a limit would round to 0, no limit)
  if (!(time_limit_ms == 0 || time_limit_ms >= 1e-6))
    throw InputError("--time-limit-ms: expected 0 (no limit) or at least 0.000001 milliseconds (1 ns), found " + shortest_text(time_limit_ms));
  o.time_limit_s = time_limit_ms / 1000.0;
  o.orientation = orientation_from_string(orientation);
  if (o.orientation == Orientation::None) {
    for (const CLI::Option* opt : {tol_ori_opt_, weight_ori_opt_})
      if (opt && opt->count() > 0)
        throw InputError(opt->get_name() + ": does not apply with --orientation none (position only)");
  }
  if (nearest && solutions < 2) throw InputError("--nearest: applies to --solutions 2 or more");
  if (order_opt_ && order_opt_->count() > 0 && solutions < 2) throw InputError("--order: applies to --solutions 2 or more");
  if (!search_flags_alone && solutions < 2)
    for (const CLI::Option* opt : {generations_opt_, separation_opt_})
      if (opt && opt->count() > 0) throw InputError(opt->get_name() + ": applies to --solutions 2 or more");
  try {
    o.validate();
  } catch (const InputError& e) {
    throw InputError(flag_message(e.what()));
  }
  return o;
}

void PathFlags::add_to(CLI::App* sub) {
  angle_opt_ = sub->add_option("--max-step-angle", max_step_angle,
                               "the most a revolute joint may turn between waypoints, in the robot's angle unit (default 30 deg)")
                   ->transform(decimal_number());
  length_opt_ = sub->add_option("--max-step-length", max_step_length,
                                "the most a prismatic joint may slide between waypoints, in the robot's length unit (default 100 mm)")
                    ->transform(decimal_number());
  sub->add_option("--search-solutions", search_solutions,
                  "solutions searched, nearest the previous answer, where a joint jumps (2 to " + std::to_string(kMaxSolutions) + ", default 8)")
      ->transform(decimal_integer(2, kMaxSolutions));
  sub->add_option("--redundancy", redundancy,
                  "where the task leaves joints free (more joints than it constrains: 7 for the whole pose, 6 with --orientation "
                  "z-axis, 4 with none): mid-range (default) moves each answer along the self-motion toward the middle of the "
                  "joints' limits, so that cyclic paths repeat and joints keep off their limits; none keeps the solver's nearest "
                  "answer (the least motion)")
      ->check(one_of({"mid-range", "none"}));
  gain_opt_ = sub->add_option("--redundancy-gain", redundancy_gain,
                              "the fraction of the way to the middle of the limits taken per waypoint with --redundancy mid-range, "
                              "in (0, 1] (default 0.1)")
                  ->transform(decimal_number());
}

namespace {

/// `declared` (in `unit`) times `si_per_unit`, where that is finite and above 0; else InputError naming `flag`.
double positive_si(const std::string& flag, double declared, double si_per_unit, const char* what, const std::string& unit) {
  const double si = declared * si_per_unit;
  if (!(si > 0) || !std::isfinite(si))
    throw InputError(flag + ": expected a finite " + what + " above 0 (" + unit + "), found " + shortest_text(declared));
  return si;
}

}  // namespace

double positive_length_m(const std::string& flag, double declared, const Units& u) {
  return positive_si(flag, declared, u.metres_per_unit(), "length", u.length_name());
}

double positive_angle_rad(const std::string& flag, double declared, const Units& u) {
  return positive_si(flag, declared, u.radians_per_unit(), "angle", u.angle_name());
}

PathOptions PathFlags::options(const RobotModel& robot, const SolverOptions& solver) const {
  PathOptions p;
  const Units u = robot.declared_units();
  if (angle_opt_ && angle_opt_->count() > 0) p.max_step_rad = positive_angle_rad("--max-step-angle", max_step_angle, u);
  if (length_opt_ && length_opt_->count() > 0) p.max_step_m = positive_length_m("--max-step-length", max_step_length, u);
  p.search_solutions = search_solutions;
  p.search_generations = solver.solution_generations;
  p.redundancy = redundancy == "none" ? Redundancy::None : Redundancy::MidRange;
  if (gain_opt_ && gain_opt_->count() > 0) {
    if (redundancy == "none") throw InputError("--redundancy-gain: applies to --redundancy mid-range only");
    if (!(redundancy_gain > 0 && redundancy_gain <= 1))
      throw InputError("--redundancy-gain: expected a fraction above 0 and at most 1, found " + shortest_text(redundancy_gain));
    p.redundancy_gain = redundancy_gain;
  }
  p.validate();  // what the flags cannot give: the search's generations (SolverFlags checks them)
  return p;
}

Precision SolverFlags::precision_on(const std::string& backend_name) const {
  if (!precision.empty()) return precision == "float" ? Precision::Float : Precision::Double;
  return default_precision(backend_name);
}

void SolverFlags::check_backend_flags(const std::string& chosen) const {
  const auto given = [](const CLI::Option* o) { return o && o->count() > 0; };
  if (chosen == "threads" && given(device_opt_))
    throw InputError("--device: applies to the OpenCL backend, and the threads backend was chosen (add --backend opencl)");
  if (chosen == "opencl" && given(threads_opt_) && threads != 0)
    throw InputError("--threads: applies to the threads backend, and the OpenCL backend was chosen");
}

std::string number_text(double x) {
  detail::TextStream s;
  s << x;
  return s.str();
}

std::string duration_text(double seconds) {
  detail::TextStream s;
  const long t = std::lround(std::max(0.0, seconds));
  if (t >= 3600) s << t / 3600 << "h " << std::setw(2) << std::setfill('0') << (t % 3600) / 60 << "m";
  else if (t >= 60) s << t / 60 << "m " << std::setw(2) << std::setfill('0') << t % 60 << "s";
  else s << t << "s";
  return s.str();
}

CLI::Validator decimal_integer(long long lo, long long hi, const std::string& range_text) {
  return CLI::Validator(
      [lo, hi, range_text](std::string& s) -> std::string {
        const std::string range = !range_text.empty() ? range_text : "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
        long long v = 0;
        const detail::IntegerStatus read = detail::read_integer(trim(s), &v);  // (blanks around it allowed)
        if (read == detail::IntegerStatus::NotInteger) return "expected a decimal integer, found " + quote_value(s);
        if (read == detail::IntegerStatus::OutOfRange || v < lo || v > hi) return "expected " + range + ", found " + quote_value(s);
        s = std::to_string(v);  // no leading zeros: CLI11 would read them as octal
        return {};
      },
      "");  // (no description: the help shows the option's type alone)
}

CLI::Validator decimal_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const detail::DecimalRead r = detail::read_decimal(trim(s));  // (blanks around it allowed)
        if (r.status == detail::DecimalStatus::Overflow || r.status == detail::DecimalStatus::Underflow)
          return "expected a number a double holds, found " + quote_value(s) + detail::decimal_range_note(r.status);
        if (r.status != detail::DecimalStatus::Number) return "expected a decimal number, found " + quote_value(s);
        // CLI11 reads the text again, with strtold and a cast (two roundings): 17 digits are read back to this double
        char buf[32];
        s.assign(buf, std::to_chars(buf, buf + sizeof buf, r.value, std::chars_format::general, 17).ptr);
        return {};
      },
      "");
}

std::string stdin_dash(std::string path) { return path == "-" ? std::string("/dev/stdin") : path; }

std::string spoken_list(const std::vector<std::string>& names) {
  std::string listed;
  for (size_t i = 0; i < names.size(); ++i) listed += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return listed;
}

CLI::Validator one_of(const std::vector<std::string>& names) {
  std::string braces;
  for (size_t i = 0; i < names.size(); ++i) braces += (i == 0 ? "" : ",") + names[i];
  const std::string listed = spoken_list(names);
  return CLI::Validator(
      [names, listed](const std::string& s) -> std::string {
        if (std::find(names.begin(), names.end(), s) != names.end()) return {};
        return "expected " + listed + ", found " + quote_value(s);
      },
      "{" + braces + "}");  // (the help's TEXT:{a,b,c}, as CLI::IsMember shows it)
}

bool writes_to_stdout(const std::string& path) {
  if (path == "-") return true;
  struct stat a {}, b {};
  return ::stat(path.c_str(), &a) == 0 && ::fstat(STDOUT_FILENO, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

Progress::Progress(bool asked)
    : shown_(asked || ::isatty(STDERR_FILENO)), terminal_(::isatty(STDERR_FILENO)), t0_(std::chrono::steady_clock::now()), last_(t0_) {}

double Progress::seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

bool Progress::due() {
  if (!shown_) return false;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::seconds(1)) return false;
  last_ = now;
  return true;
}

void Progress::line(const std::string& text) const {
  if (!shown_) return;
  if (terminal_)
    std::cerr << "\r\033[K" << text << std::flush;
  else
    std::cerr << text << "\n";
}

void Progress::clear() const {
  if (shown_ && terminal_) std::cerr << "\r\033[K";
}

void Progress::last(const std::string& text) const {
  if (!shown_) return;
  clear();
  std::cerr << text << "\n";
}

void Progress::closing(const std::string& text) const {
  if (shown_) last(one_line(text));
  else std::cerr << one_line(text) << "\n";
}

std::unique_ptr<Command> make_robots_command(CLI::App& app) { return std::make_unique<RobotsCommand>(app); }
std::unique_ptr<Command> make_fk_command(CLI::App& app) { return std::make_unique<FkCommand>(app); }
std::unique_ptr<Command> make_solve_command(CLI::App& app) { return std::make_unique<SolveCommand>(app); }

}  // namespace evoik::cli
