// evoik reach --robot R --voxel V --out MAP.csv [--box x0,y0,z0,x1,y1,z1]
//             [--directions 26] [--rolls 1] [--reached-only] [solver flags]
//
// A reachability map (evoik/reach.hpp): the voxels of a box, and per voxel how
// many of a fixed set of tool orientations at its centre the solver reaches.
// MAP: ix,iy,iz,x,y,z,reached,reachability, one line per voxel (x fastest), or
// per reached voxel with --reached-only; centres in the robot's length unit.
// Written to a temporary file and renamed into place at the end (output_file.hpp).
// A summary goes to stdout (stderr with --out -), or JSON with --json.
// Exit: 0 the map is written (unreachable voxels are a result), 2 bad input,
// 3 no usable OpenCL device.

#include <cerrno>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "output_file.hpp"
#include "evoik/errors.hpp"
#include "evoik/reach.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik::cli {

namespace {

using json = nlohmann::json;

/// A generation cap that keeps unreachable targets, most of a map, cheap: the
/// reachable targets of `evoik-bench throughput` took at most 47 generations
/// from home in 5,000 per robot, 80 in the Puma's 10,000 (README, "Reachability maps").
constexpr int kReachMaxGenerations = 100;

class ReachCommand : public Command {
 public:
  explicit ReachCommand(CLI::App& app)
      : Command(app.add_subcommand("reach", "Reachability map: per voxel of a box, how many of a set of tool orientations at its "
                                            "centre are reached. Exit 0: the map is written; 2: bad input; 3: no usable OpenCL device")) {
    sub_->add_option("--robot", robot_, "Catalog name or robot file")->required();
    sub_->add_option("--voxel", voxel_, "Voxel edge in the robot's length unit")->required()->transform(decimal_number());
    sub_->add_option("--out", out_, "Output CSV (- for standard output): ix,iy,iz,x,y,z,reached,reachability per voxel, x fastest "
                                    "(centres in the robot's length unit; reachability = reached / orientations per voxel)")
        ->required();
    box_opt_ = sub_->add_option("--box", box_, "x0,y0,z0,x1,y1,z1: the box the voxels cover, in the robot's length unit "
                                               "(default: the cube of half-side the robot's reach bound about its D-H frame 0, the base origin unless the robot file has a base)");
    directions_opt_ = sub_->add_option("--directions", options_.directions,
                                       "tool z axes per voxel, spread over the sphere with straight up and straight down among them (default 26)")
                          ->transform(decimal_integer(1, kMaxReachDirections));
    rolls_opt_ = sub_->add_option("--rolls", options_.rolls, "with --orientation full: turns about each tool z axis, evenly spaced (default 1)")
                     ->transform(decimal_integer(1, kMaxReachRolls));
    sub_->add_option("--start", start_, "Start joints q1,...,qn in the robot's units (default: home)");
    sub_->add_option("--chunk", options_.chunk, "Targets solved together, whole voxels (default 4096; on an OpenCL GPU 131072, or what fits its memory)")
        ->transform(decimal_integer(1, 1 << 24));
    sub_->add_flag("--reached-only", reached_only_, "Write only the voxels with at least one orientation reached");
    sub_->add_flag("--progress", progress_asked_, "Report progress on stderr even when it is not a terminal");
    sub_->add_flag("--json", json_, "Print the summary as JSON");
    flags_.max_generations = kReachMaxGenerations;
    flags_.add_to(sub_);
    // one answer per target: the several-solutions flags never apply (refused where given) and are not offered
    // (nor --time-limit-ms: the limit is per solve call, and a chunk is one)
    hide_options(sub_, {"--solutions", "--solution-generations", "--solution-separation", "--order", "--nearest", "--time-limit-ms"});
  }

  int run() override {
    const RobotModel robot = load_robot_noted(robot_);
    SolverOptions options = flags_.options();
    if (options.solutions > 1) throw InputError("--solutions: does not apply to reach (a voxel counts the orientations reached)");
    if (options.time_limit_s > 0)
      throw InputError("--time-limit-ms: does not apply to reach (the limit is per solve, and reach solves a chunk of targets at once)");
    if (options.orientation == Orientation::None && directions_opt_->count() > 0)
      throw InputError("--directions: does not apply with --orientation none (position only: one target per voxel)");
    if (options.orientation != Orientation::Full && rolls_opt_->count() > 0)
      throw InputError("--rolls: applies to --orientation full (the rotation about the tool's z axis is free otherwise)");
    const bool map_on_stdout = writes_to_stdout(out_);
    if (json_ && map_on_stdout) throw InputError("--json: prints to standard output, where --out " + out_ + " writes the map");
    if (!start_.empty()) options_.start = parse_joints(robot, "--start", start_, flags_.ignore_limits);
    // the library's messages name "voxel", "box", "directions" and "rolls": the flags here
    const auto flag_error = [](const InputError& e) { return InputError("--" + std::string(e.what())); };
    const std::vector<Eigen::Matrix3d> orientations = [&] {
      try {
        return reach_orientations(options.orientation, options_.directions, options_.rolls);
      } catch (const InputError& e) {
        throw flag_error(e);
      }
    }();

    // lengths in the robot's unit, checked in it (the library's bounds are in metres)
    const Units u = robot.declared_units();
    const double m = u.metres_per_unit();
    const std::string lu = u.length_name();
    const auto text = number_text;
    if (!(voxel_ > 0) || !(voxel_ * m <= kMaxLength))
      throw InputError("--voxel: expected a length above 0 and at most " + text(kMaxLength / m) + " " + lu + ", found " + text(voxel_));
    const double voxel = voxel_ * m;
    const auto grid = [&] {
      if (box_opt_->count() == 0) {
        try {
          return ReachGrid::around(robot, voxel);
        } catch (const InputError& e) {
          throw flag_error(e);
        }
      }
      const std::vector<double> b = parse_list("--box", box_, 6, "x0,y0,z0,x1,y1,z1 in " + lu);
      for (double x : b)
        if (!(std::abs(x) * m <= kMaxTargetDistance))
          throw InputError("--box: expected coordinates within " + text(kMaxTargetDistance / m) + " " + lu + " of the base, found " + text(x));
      for (int k = 0; k < 3; ++k)
        if (b[static_cast<size_t>(k)] > b[static_cast<size_t>(k + 3)])
          throw InputError(std::string("--box: expected ") + "xyz"[k] + "0 <= " + "xyz"[k] + "1, found " + text(b[static_cast<size_t>(k)]) +
                           " " + lu + " > " + text(b[static_cast<size_t>(k + 3)]) + " " + lu);
      try {
        return ReachGrid(Eigen::Vector3d(b[0], b[1], b[2]) * m, Eigen::Vector3d(b[3], b[4], b[5]) * m, voxel);
      } catch (const InputError& e) {
        throw flag_error(e);
      }
    }();
    const auto k_count = static_cast<std::int64_t>(orientations.size());
    if (const std::string why = reach_size_problem(grid, orientations.size()); !why.empty())
      throw InputError("--voxel: " + why + " (a larger --voxel or a smaller --box)");  // before a backend is built

    // what a user may not expect of the grid, said before the work: a voxel past the box's extent (one voxel
    // covers it, reaching past it), and a map of many millions of targets
    for (int k = 0; k < 3 && box_opt_->count() > 0; ++k)
      if (const double extent = grid.hi()[k] - grid.lo()[k]; voxel > extent * (1 + 1e-12) && extent > 0)
        std::cerr << "evoik: note: --voxel " << text(voxel_) << " " << lu << " is larger than the box along " << "xyz"[k] << " ("
                  << text(extent / m) << " " << lu << "): one voxel covers it, its centre the box's middle\n";
    if (const std::int64_t targets = grid.size() * k_count; targets > 10'000'000)  // (both bounded: reach_size_problem)
      std::cerr << "evoik: note: " << targets << " targets (" << grid.size() << " voxels x " << k_count
                << " orientations): a larger --voxel, fewer --directions or a smaller --box for a quicker map\n";
    std::string note;
    auto backend = make_backend(flags_, &note, &options);
    if (!note.empty()) std::cerr << note << "\n";
    const std::string backend_name = backend->name();
    Solver solver(robot, options, std::move(backend));

    // A centre to 15 significant digits of the grid's scale, not of itself: a centre near 0 is a difference of
    // larger numbers, and its own 15 digits showed their rounding (-3.09999999999999 for -3.1 in a box of 53.4 mm)
    const double scale = std::max({grid.lo().cwiseAbs().maxCoeff(), grid.hi().cwiseAbs().maxCoeff(), voxel}) / m;
    const double quantum = std::pow(10.0, std::floor(std::log10(scale)) - 14);
    const auto box_digits = [quantum](double x) { return user_digits(std::round(x / quantum) * quantum); };

    OutputFile output(out_);
    std::ostream& out = output.stream();
    out << "ix,iy,iz,x,y,z,reached,reachability\n" << std::setprecision(10);  // centres Exact
    progress_ = Progress(progress_asked_);
    errno = 0;
    const ReachSummary sum = map_reach(solver, grid, options_, [&](const ReachCell& c) {
      if (!reached_only_ || c.reached > 0) {
        out << c.cell[0] << ',' << c.cell[1] << ',' << c.cell[2];
        for (int k = 0; k < 3; ++k) out << ',' << Exact{box_digits(c.centre[k] / m)};
        out << ',' << c.reached << ',' << static_cast<double>(c.reached) / static_cast<double>(k_count) << '\n';
      }
      if (progress_.due()) {
        output.check();
        report(c.index + 1, grid.size());
      }
    });
    output.check();
    // the map whole before the summary says where it went (renamed only after it: exit 2 leaves none)
    if (map_on_stdout) output.commit();  // (the map is what stdout carries; the summary goes to stderr)
    else output.finish();
    const double seconds = progress_.seconds();
    if (progress_.terminal()) progress_.clear();
    else report(grid.size(), grid.size());

    const double voxel_m = grid.voxel();
    const double volume = static_cast<double>(sum.voxels_reached) * voxel_m * voxel_m * voxel_m;
    const double mean_generations = sum.targets_tried > 0 ? static_cast<double>(sum.generations) / static_cast<double>(sum.targets_tried) : 0.0;
    const double rate = seconds > 0 ? static_cast<double>(sum.targets_tried) / seconds : 0.0;
    const auto box_units = [&](const Eigen::Vector3d& p) {
      return std::vector<double>{user_digits(p[0] / m), user_digits(p[1] / m), user_digits(p[2] / m)};
    };
    if (json_) {
      json j = {{"robot", robot.name()},
                {"backend", backend_name},
                {"method", to_string(options.method)},
                {"population", solver.options().population},
                {"parents", solver.options().parents},
                {"orientation", flags_.orientation},
                {"length_unit", u.length_name()},
                {"voxel", user_digits(voxel_m / m)},
                {"box_min", box_units(grid.lo())},
                {"box_max", box_units(grid.hi())},
                {"grid", {grid.counts()[0], grid.counts()[1], grid.counts()[2]}},
                {"orientations_per_voxel", k_count},
                {"directions", options.orientation == Orientation::None ? 1 : options_.directions},
                {"rolls", options_.rolls},
                {"max_generations", options.max_generations},
                {"stall_generations", options.stall_generations},
                {"voxels", sum.voxels},
                {"voxels_within_reach_bound", sum.voxels_tried},
                // which voxels were solved: those whose centre lies within reach_bound (+ tol-pos) of its centre
                {"reach_bound", std::isfinite(robot.reach_bound()) ? json(user_digits(robot.reach_bound() / m)) : json(nullptr)},
                {"reach_bound_centre", box_units(robot.T_base_0().translation())},
                {"tolerance_position_mm", options.tolerance_position_mm},
                {"tolerance_orientation_deg", options.tolerance_orientation_deg},
                {"voxels_reached", sum.voxels_reached},
                {"volume_reached_m3", volume},
                {"targets_solved", sum.targets_tried},
                {"targets_reached", sum.targets_reached},
                {"mean_generations", mean_generations},
                {"time_s", seconds},
                {"targets_per_s", rate},
                {"out", out_}};
      std::cout << json_text(j) << "\n";
      return commit_after(std::cout, "standard output", map_on_stdout ? nullptr : &output);
    }
    std::ostream& s = map_on_stdout ? std::cerr : std::cout;
    s << "robot         " << robot.name() << "  (backend " << solver.backend().description() << ", method "
      << to_string(options.method) << ", orientation " << flags_.orientation << ")\n";
    s << "grid          " << grid.counts()[0] << " x " << grid.counts()[1] << " x " << grid.counts()[2] << " voxels of "
      << voxel_m / m << " " << lu << " over [" << grid.lo()[0] / m << ", " << grid.hi()[0] / m << "] x [" << grid.lo()[1] / m
      << ", " << grid.hi()[1] / m << "] x [" << grid.lo()[2] / m << ", " << grid.hi()[2] / m << "] " << lu << "\n";
    s << "orientations  " << k_count << " per voxel";
    if (options.orientation == Orientation::Full) s << " (" << options_.directions << " tool z axes x " << options_.rolls << " roll" << (options_.rolls == 1 ? "" : "s") << ")";
    else if (options.orientation == Orientation::ZAxis) s << " (tool z axes, the rotation about them free)";
    else s << " (position only)";
    s << "\n";
    s << "voxels        " << sum.voxels << ": " << sum.voxels_tried << " within the reach bound, " << sum.voxels_reached
      << " reached (" << std::setprecision(4) << volume << " m^3)\n";
    s << "targets       " << sum.targets_tried << " solved, " << sum.targets_reached << " reached, " << std::fixed
      << std::setprecision(1) << mean_generations << " generations on average (cap " << options.max_generations
      << (options.stall_generations > 0 ? ", stall " + std::to_string(options.stall_generations) : std::string()) << ")\n";
    s << "time          " << std::setprecision(2) << seconds << " s (" << std::setprecision(0) << rate << " targets/s) -> " << output_name(out_) << "\n";
    return commit_after(s, map_on_stdout ? "standard error" : "standard output", map_on_stdout ? nullptr : &output);
  }

 private:
  /// The map file (`output`, where not committed already) renamed into place
  /// once the summary on `summary` got out: where it did not (a full disk),
  /// bad input, and no map left behind (as batch leaves no OUT).
  static int commit_after(std::ostream& summary, const char* name, OutputFile* output) {
    errno = 0;
    summary.flush();
    if (!summary) throw InputError(write_failed(name));
    if (output) output->commit();
    return 0;
  }

  void report(std::int64_t done, std::int64_t total) const {
    const double seconds = progress_.seconds();
    detail::TextStream m;
    const double fraction = static_cast<double>(done) / static_cast<double>(total);
    m << "evoik reach: " << done << " of " << total << " voxels (" << std::fixed << std::setprecision(1) << 100.0 * fraction << " %)";
    if (fraction > 0 && fraction < 1) m << ", ETA " << duration_text(seconds / fraction - seconds);
    progress_.line(m.str());
  }

  std::string robot_, out_, box_, start_;
  double voxel_ = 0;
  ReachOptions options_;
  CLI::Option *box_opt_ = nullptr, *directions_opt_ = nullptr, *rolls_opt_ = nullptr;
  bool reached_only_ = false, progress_asked_ = false, json_ = false;
  Progress progress_;
  SolverFlags flags_;
};

}  // namespace

std::unique_ptr<Command> make_reach_command(CLI::App& app) { return std::make_unique<ReachCommand>(app); }

}  // namespace evoik::cli
