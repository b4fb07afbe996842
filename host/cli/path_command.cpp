// evoik path --robot R --targets IN.csv --out OUT.csv [--start q] [--max-step-angle A]
//            [--max-step-length L] [--interpolate-length L] [--interpolate-angle A] [--search-solutions 8] [--redundancy mid-range|none]
//            [--redundancy-gain 0.1] [solver flags]
//
// A path (evoik/path.hpp): the rows of IN are waypoints, solved in order, each
// from the answer to the one before, so that the joints move continuously.
// IN: a header line of 6 columns, then x,y,z,a,b,c per row (robot units, ZYX;
// with --rotation, 7 columns: x,y,z and a unit quaternion).
// Every row is read and checked before the first solve (64 bytes a waypoint
// are kept): a malformed row is bad input (a path with a hole is not the path
// asked for): IN:LINE: expected ..., found ..., exit 2, and no OUT, on standard
// output either.
// With --interpolate-length L and/or --interpolate-angle A, targets are put
// between consecutive waypoints (the straight line, the shortest arc: pose.hpp's
// interpolate_pose) so that no two are further apart, each solved as a waypoint
// is; OUT then has a column `waypoint` after `index`: the target's place along
// the waypoints, counted from 0 (2.5: halfway from the third to the fourth).
// OUT: index,converged,continuous,searched,generations,q1..qn,position_error_mm,
// orientation_error_deg,step_joint,step (the joint that moved most from the
// previous answer, 1-based, and by how much in its unit)[,status with
// --status-column: how the waypoint's solve ended], written to a
// temporary file and renamed into place at the end (output_file.hpp).
// Exit: 0 every waypoint converged without a jump, 1 some did not, 2 bad
// input, 3 no usable OpenCL device.

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "cli_common.hpp"
#include "csv_rows.hpp"
#include "output_file.hpp"
#include "evoik/errors.hpp"
#include "evoik/path.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik::cli {

namespace {

class PathCommand : public Command {
 public:
  explicit PathCommand(CLI::App& app)
      : Command(app.add_subcommand("path", "A path of targets solved in order, each from the answer to the one before, so that the "
                                           "joints move continuously. Exit 0: every waypoint converged without a jump; 1: some did "
                                           "not; 2: bad input; 3: no usable OpenCL device")) {
    sub_->add_option("--robot", robot_, "Catalog name or robot file")->required();
    sub_->add_option("--targets", in_, "Input CSV ('-' for standard input): a header line of 6 columns, then x,y,z,a,b,c per waypoint "
                                       "(robot units, ZYX; 7 columns x,y,z and a quaternion with --rotation)")
        ->required()
        ->transform(stdin_dash);
    add_rotation_option(sub_, rotation_);
    sub_->add_option("--out", out_, "Output CSV (- for standard output): index,converged,continuous,searched,generations,q1..qn,"
                                    "position_error_mm,orientation_error_deg,step_joint,step (with --interpolate-length or "
                                    "--interpolate-angle: index,waypoint,converged,...)")
        ->required();
    sub_->add_option("--start", start_, "Joints q1,...,qn the path starts from, in the robot's units (default: home)");
    interp_length_opt_ = sub_->add_option("--interpolate-length", interp_length_,
                                          "put targets between consecutive waypoints, on the straight line, so that none is further than this "
                                          "from the one before, in the robot's length unit (OUT then has a column waypoint: each target's place "
                                          "along the waypoints, counted from 0 as index counts: 2.5 is halfway from the third to the fourth)")
                             ->transform(decimal_number());
    interp_angle_opt_ = sub_->add_option("--interpolate-angle", interp_angle_,
                                         "put targets between consecutive waypoints, on the shortest arc, so that none turns more than this "
                                         "from the one before, in the robot's angle unit (with --interpolate-length: both bounds hold)")
                            ->transform(decimal_number());
    path_flags_.add_to(sub_);
    sub_->add_flag("--status-column", status_column_,
                   "Append a status column: converged, generation-cap, out-of-reach, time-limit (--time-limit-ms) or stalled (--stall)");
    sub_->add_flag("--progress", progress_, "Report progress on stderr even when it is not a terminal");
    flags_.add_to(sub_);
    flags_.search_flags_alone = true;
    // A path has one answer per waypoint: --solutions, --order and --nearest never apply (run() says so
    // where they are given) and are not offered; the two search flags say what they do here.
    hide_options(sub_, {"--solutions", "--order", "--nearest"});
    sub_->get_option("--solution-generations")
        ->description("where a joint jumps, the search for the solutions nearest the previous answer: the generations it runs "
                      "after its first solution (default 50)");
    sub_->get_option("--solution-separation")
        ->description("where a joint jumps, the search for the solutions nearest the previous answer: joints closer than this, "
                      "in deg (revolute) or mm (prismatic), are one solution (default 1)");
  }

  int run() override {
    for (const char* name : {"--order", "--nearest"})
      if (sub_->get_option(name)->count() > 0)
        throw InputError(std::string(name) + ": does not apply to path (where a joint jumps, the search takes the solutions nearest "
                                             "the previous answer)");
    const RobotModel robot = load_robot_noted(robot_);
    SolverOptions options = flags_.options();
    if (options.solutions > 1)
      throw InputError("--solutions: does not apply to path (--search-solutions is the search where a joint jumps)");
    const Units u = robot.declared_units();
    const PathOptions path = path_flags_.options(robot, options);
    // a step past a turn marks no revolute step as a jump: on a robot in rad more likely degrees typed than meant
    if (path.max_step_rad > 2 * M_PI)
      std::cerr << "evoik: note: --max-step-angle " << number_text(path.max_step_rad / u.radians_per_unit()) << " " << u.angle_name()
                << " is more than a turn, so no revolute joint's step counts as a jump"
                << (u.angle == AngleUnit::Radian ? " (" + robot.name() + "'s angles are in rad; " + number_text(path.max_step_rad) +
                                                       " deg would be " + number_text(path.max_step_rad * M_PI / 180) + " rad)"
                                                 : std::string())
                << "\n";
    const Eigen::VectorXd start = start_.empty() ? Eigen::VectorXd() : parse_joints(robot, "--start", start_, flags_.ignore_limits);

    const Interpolation interp = interpolation(robot, options.orientation);
    columns_ = PoseColumns{rotation_from_string(rotation_)};
    const std::vector<Row> rows = read_rows(robot, options.orientation);
    // every target counted before any is solved: a step too fine for the path is bad input, not hours of output
    double targets = static_cast<double>(rows.size());
    for (std::size_t r = 1; r < rows.size() && interp.on; ++r)
      targets += interpolation_steps(pose_of(robot, rows[r - 1]), pose_of(robot, rows[r]), interp.length_m, interp.angle_rad) - 1;
    // (a whole number: in digits, not to_chars' shortest "2e+07")
    const auto count_text = [](double n) {
      return n < 1e18 ? std::to_string(static_cast<long long>(n)) : std::isfinite(n) ? number_text(n) : "more than a double counts";
    };
    if (interp.on && targets > static_cast<double>(kMaxWaypoints))
      throw InputError(interp.flags + ": expected at most " + std::to_string(kMaxWaypoints) + " targets in a path, found " +
                       count_text(targets) + " for " + std::to_string(rows.size()) + " waypoints (give a coarser step)");

    std::string note;
    auto first = make_backend(flags_, &note, &options);
    if (!note.empty()) std::cerr << note << "\n";
    // the search's solver gets a backend of the same kind (and device) when it is first needed
    SolverFlags quiet = flags_;
    quiet.backend = first->name() == "opencl" ? "opencl" : "threads";
    if (quiet.backend == "opencl") quiet.threads = 0;
    PathSolver solver(robot, options, [&, made = false]() mutable -> std::unique_ptr<Backend> {
      if (!made) {
        made = true;
        return std::move(first);
      }
      return make_backend(quiet, nullptr);
    }, path);
    solver.restart(start);
    // a float backend's finest tolerance far out: bad input before any waypoint is solved or written
    for (const Row& row : rows)
      if (const std::string why = solver.target_tolerance_problem(pose_of(robot, row)); !why.empty())
        throw InputError(in_ + ":" + std::to_string(row.line) + ": " + why);

    OutputFile output(out_);
    std::ostream& out = output.stream();
    const int n = robot.dof();
    out << (interp.on ? "index,waypoint,converged,continuous,searched,generations" : "index,converged,continuous,searched,generations");
    for (int j = 1; j <= n; ++j) out << ",q" << j;
    out << ",position_error_mm,orientation_error_deg,step_joint,step" << (status_column_ ? ",status\n" : "\n")
        << std::setprecision(10);  // the step's amount (joints, places and errors print their own digits)
    Progress progress(progress_);
    std::size_t converged = 0, continuous = 0, searched = 0;
    double largest = 0, largest_amount = 0;  // the largest step's ratio to its allowed step, and its amount (SI)
    int largest_joint = -1;
    errno = 0;
    std::size_t i = 0;  // targets solved
    const auto solve_target = [&](const Eigen::Isometry3d& target, double place) {
      const PathPoint p = solver.next(target);
      converged += p.result.converged();
      continuous += p.continuous;
      searched += p.searched;
      const Eigen::VectorXd q = robot.joints_to_declared(p.result.joints);
      out << i;
      if (interp.on) out << ',' << Exact{place};  // (10 digits told 200,000 + k / 200 from 200,000: a review)
      out << ',' << (p.result.converged() ? "true" : "false") << ',' << (p.continuous ? "true" : "false") << ','
          << (p.searched ? "true" : "false") << ',' << p.result.generations;
      for (int j = 0; j < n; ++j) out << ',' << Exact{q[j]};
      // the errors as the solver carries them (in float)
      out << ',' << ErrorDigits{p.result.position_error_mm} << ',' << ErrorDigits{p.result.orientation_error_deg} << ',';
      if (p.step.joint >= 0) {
        out << p.step.joint + 1 << ',' << p.step.amount / robot.joint_unit_scale(p.step.joint);
        if (p.step.ratio > largest) largest = p.step.ratio, largest_joint = p.step.joint, largest_amount = p.step.amount;
      } else {
        out << ',';
      }
      if (status_column_) out << ',' << to_string(p.result.status);
      out << '\n';
      ++i;
      if (progress.due()) {
        output.check();
        progress.line("evoik path: " + std::to_string(i) + " of " + count_text(targets) + (interp.on ? " targets" : " waypoints"));
      }
    };
    Eigen::Isometry3d from = Eigen::Isometry3d::Identity();
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const Eigen::Isometry3d to = pose_of(robot, rows[r]);
      // (the first waypoint is solved from --start's joints as it is: no pose to interpolate from)
      const double steps = r > 0 && interp.on ? interpolation_steps(from, to, interp.length_m, interp.angle_rad) : 1.0;
      for (double j = 1; j < steps; ++j) solve_target(interpolate_pose(from, to, j / steps), static_cast<double>(r - 1) + j / steps);
      solve_target(to, static_cast<double>(r));
      from = to;
    }
    output.finish();  // every byte written (a write that failed: its error), so that the closing line claims a whole file
    const int code = continuous == i ? 0 : 1;
    // the closing line: with the progress, and where the path failed whether or not stderr is a terminal (a log
    // then has the counts, as batch's has; exit 1 was silent)
    if (progress.shown() || code != 0) {
      detail::TextStream m;
      m << "evoik path: ";
      if (interp.on) m << rows.size() << (rows.size() == 1 ? " waypoint" : " waypoints") << " interpolated to ";
      m << i << (interp.on ? (i == 1 ? " target (" : " targets (") : (i == 1 ? " waypoint (" : " waypoints (")) << converged
        << " converged, " << i - continuous << " not continuous, " << searched << " searched)";
      if (largest_joint >= 0)
        m << ", largest step q" << largest_joint + 1 << " " << largest_amount / robot.joint_unit_scale(largest_joint) << " "
          << (robot.joint(largest_joint).type == JointType::Revolute ? u.angle_name() : u.length_name());
      m << " in " << std::fixed << std::setprecision(2) << progress.seconds() << " s -> " << output_name(out_);
      progress.closing(m.str());
    }
    output.check();  // (the closing line lost: the counts of a failed path with it; as batch's)
    output.commit();
    return code;
  }

 private:
  /// A waypoint's values as read (6 or 7), and its line in IN.
  struct Row {
    std::array<double, 7> values;
    std::uint64_t line;
  };

  /// A row's pose, T_base_tool (SI); checked when read.
  Eigen::Isometry3d pose_of(const RobotModel& robot, const Row& row) const {
    const std::vector<double> v(row.values.begin(), row.values.begin() + static_cast<std::ptrdiff_t>(columns_.count()));
    Eigen::Isometry3d T;
    (void)row_pose(robot, v, T, columns_);
    return T;
  }

  /// --interpolate-length and --interpolate-angle, SI (infinity: not bounded).
  struct Interpolation {
    bool on = false;
    double length_m = std::numeric_limits<double>::infinity(), angle_rad = std::numeric_limits<double>::infinity();
    std::string flags;  // the flags given, for a message
  };

  Interpolation interpolation(const RobotModel& robot, Orientation orientation) const {
    Interpolation in;
    const Units u = robot.declared_units();
    if (interp_length_opt_->count() > 0) {
      in.length_m = positive_length_m("--interpolate-length", interp_length_, u);
      in.flags = "--interpolate-length";
    }
    if (interp_angle_opt_->count() > 0) {
      if (orientation == Orientation::None)
        throw InputError("--interpolate-angle: does not apply with --orientation none (position only)");
      in.angle_rad = positive_angle_rad("--interpolate-angle", interp_angle_, u);
      in.flags += in.flags.empty() ? "--interpolate-angle" : " and --interpolate-angle";
    }
    in.on = !in.flags.empty();
    return in;
  }

  /// Every row of IN (robot units), checked: IN:LINE: expected ..., found ...
  std::vector<Row> read_rows(const RobotModel& robot, Orientation orientation) const {
    const std::size_t k = columns_.count();
    const std::unique_ptr<std::istream> input = open_targets(in_, {k}, "a header line of " + std::to_string(k) + " columns (" + columns_.list() + ")" +
                                                  rotation_read_anyway(orientation), &columns_);
    std::istream& in = *input;
    StrictRows lines(in, in_, k, columns_.list());
    std::vector<std::string> fields;
    std::vector<Row> rows;
    std::vector<double> v;
    while (lines.next(fields)) {
      const std::string& at = lines.at();
      if (const std::string why = row_numbers(fields, v, columns_); !why.empty()) throw InputError(at + why);
      Eigen::Isometry3d T;
      if (const std::string why = row_pose(robot, v, T, columns_); !why.empty()) throw InputError(at + why);
      if (rows.size() == kMaxWaypoints)
        throw InputError(at + "expected at most " + std::to_string(kMaxWaypoints) + " waypoints in a path, found more");
      Row row{{}, lines.line()};
      std::copy(v.begin(), v.end(), row.values.begin());
      rows.push_back(row);
    }
    return rows;
  }

  /// The most waypoints a path may have (64 bytes each are kept: 640 MB).
  static constexpr std::size_t kMaxWaypoints = 10'000'000;

  std::string robot_, in_, out_, start_, rotation_ = "zyx";
  double interp_length_ = 0, interp_angle_ = 0;
  CLI::Option *interp_length_opt_ = nullptr, *interp_angle_opt_ = nullptr;
  PoseColumns columns_;  // set by run() from rotation_
  PathFlags path_flags_;
  bool progress_ = false;
  bool status_column_ = false;  // --status-column
  SolverFlags flags_;
};

}  // namespace

std::unique_ptr<Command> make_path_command(CLI::App& app) { return std::make_unique<PathCommand>(app); }

}  // namespace evoik::cli
