// evoik's C interface (evoik/evoik.h) over the C++ library. The options are
// the CLI's solver flags: a JSON object's keys (a fixed list, kOptionKeys)
// become "--key=value" arguments for the very SolverFlags the CLI parses, so
// that names, defaults, ranges, the backend's checks and the messages are
// the CLI's; values are type-checked here first (no empty strings, which the
// command line's tokens could not carry).
#include "evoik/evoik.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <clocale>
#include <locale.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "../cli/cli_common.hpp"
#include "../cli/json_options.hpp"
#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/path.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
#include "evoik/threads_backend.hpp"
#include "evoik/version.hpp"
#if EVOIK_HAS_OPENCL
#include "evoik/opencl_backend.hpp"
#endif

struct evoik_solver {
  std::unique_ptr<evoik::Solver> solver;  // with options.solutions 1 and order Found, but in evoik_solutions
  std::string description;
  evoik::SolutionOrder order = evoik::SolutionOrder::Found;  // the "order" evoik_solutions lists by
  // evoik_path: the path options, and the path solver (its own backends, of the same kind) built on first use
  evoik::PathOptions path_options;
  std::function<std::unique_ptr<evoik::Backend>()> make_backend;
  std::unique_ptr<evoik::PathSolver> path;
  // evoik_solver_cancel: 0 no call running, 1 a call running, 2 that call
  // cancelled. One word, so that a cancel can only ever reach the call that
  // runs at the instant it is made (never the next one); lock-free, so that a
  // signal handler may set it.
  std::atomic<int> call{0};
  // whether the call's stop check said stop (read and written on the calling thread): a cancel that came after
  // every target was finished leaves the call EVOIK_OK
  bool stopped = false;
  bool stop() {
    if (call.load(std::memory_order_relaxed) != 2) return false;
    stopped = true;
    return true;
  }
};
static_assert(std::atomic<int>::is_always_lock_free, "evoik_solver_cancel runs in signal handlers");

namespace {

using evoik::InputError;

/// The last failed call's message on this thread, overwritten in place, so a
/// pointer evoik_last_error() returned stays valid (its text changes).
thread_local char last_error[16384] = "";

/// Copies `prefix` and `message` into last_error (cut short past its size),
/// allocating nothing: it runs in the catch handlers, out of memory too.
void set_last_error(const char* prefix, const char* message) noexcept {
  const int written = std::snprintf(last_error, sizeof last_error, "%s%s", prefix, message);
  if (written >= static_cast<int>(sizeof last_error)) {
    // cut at a character's first byte, not inside a UTF-8 sequence
    size_t at = sizeof last_error - 5;
    while (at > 0 && (static_cast<unsigned char>(last_error[at]) & 0xC0) == 0x80) --at;
    std::memcpy(last_error + at, " ...", 5);
  }
}

/// The "C" locale for this thread during a call, whatever the host set
/// (setlocale(LC_ALL, "") in a GUI or a Python program): numbers in robot
/// files and options read with a decimal point.
class CLocale {
 public:
  CLocale() : previous_(c_locale() ? uselocale(c_locale()) : nullptr) {}
  ~CLocale() {
    if (previous_) uselocale(previous_);
  }
  CLocale(const CLocale&) = delete;
  CLocale& operator=(const CLocale&) = delete;

 private:
  static locale_t c_locale() {
    static const locale_t c = newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(nullptr));
    return c;
  }
  locale_t previous_;
};

/// The options this interface takes: the CLI's solver flags but --solutions
/// (evoik_solutions' max_solutions) and --nearest ("order": "nearest"), and
/// evoik path's flags (for evoik_path).
using evoik::cli::OptionKind;
const std::vector<evoik::cli::OptionKey> kOptionKeys = {
    {"backend", OptionKind::Text},       {"threads", OptionKind::Number},      {"device", OptionKind::Device},
    {"precision", OptionKind::Text},     {"method", OptionKind::Text},         {"population", OptionKind::Number},
    {"parents", OptionKind::Number},     {"noise", OptionKind::Number},        {"tol-pos", OptionKind::Number},
    {"tol-ori", OptionKind::Number},     {"weight-pos", OptionKind::Number},   {"weight-ori", OptionKind::Number},
    {"max-generations", OptionKind::Number}, {"seed", OptionKind::Seed},       {"orientation", OptionKind::Text},
    {"ignore-limits", OptionKind::Flag}, {"time-limit-ms", OptionKind::Number}, {"solution-generations", OptionKind::Number},
    {"solution-separation", OptionKind::Number}, {"order", OptionKind::Text},  {"max-step-angle", OptionKind::Number},
    {"max-step-length", OptionKind::Number}, {"search-solutions", OptionKind::Number}, {"redundancy", OptionKind::Text},
    {"redundancy-gain", OptionKind::Number}, {"stall", OptionKind::Number},      {"alpha-floor", OptionKind::Number},
    {"alpha-decay", OptionKind::Number},
};

/// Runs f, turning exceptions into the interface's codes and messages.
template <class F>
int guarded(F&& f) noexcept {
  try {
    const CLocale c;
    try {
      f();
    } catch (const evoik::InputError& e) {  // a solver option the library or the CLI's flags name: as its key, "tol-pos: ..."
      throw evoik::InputError(evoik::cli::as_option_keys(evoik::cli::flag_message(e.what()), kOptionKeys));
    } catch (const evoik::DeviceError& e) {  // "precision double: ... use precision float", "device 'x': ..."
      throw evoik::DeviceError(evoik::cli::as_option_keys(e.what(), kOptionKeys));
    }
    return EVOIK_OK;
  } catch (const evoik::InputError& e) {
    set_last_error("", e.what());
    return EVOIK_BAD_INPUT;
  } catch (const evoik::DeviceError& e) {
    set_last_error("", e.what());
    return EVOIK_NO_DEVICE;
  } catch (const std::bad_alloc&) {
    set_last_error("", "out of memory");
    return EVOIK_INTERNAL;
  } catch (const std::exception& e) {
    set_last_error("internal error (a bug: please report it): ", e.what());
    return EVOIK_INTERNAL;
  } catch (...) {
    set_last_error("internal error (a bug: please report it): ", "an unknown exception");
    return EVOIK_INTERNAL;
  }
}

/// guarded(f) as a call evoik_solver_cancel can cut short: EVOIK_CANCELLED
/// where it did (with every output written), else f's code.
template <class F>
int cancellable(evoik_solver* s, F&& f) noexcept {
  if (!s) return guarded(f);  // (f names the NULL solver)
  s->stopped = false;
  s->call.store(1);
  int rc = guarded(f);
  if (rc == EVOIK_OK && s->stopped) {
    set_last_error("", "cancelled (evoik_solver_cancel): the targets not finished have status EVOIK_STOPPED");
    rc = EVOIK_CANCELLED;
  }
  s->call.store(0);
  return rc;
}

void require(const void* p, const char* what) {
  if (!p) throw InputError(std::string(what) + ": expected a pointer, found NULL");
}

evoik::Solver& solver_of(evoik_solver* s) {
  require(s, "solver");
  return *s->solver;
}
const evoik::Solver& solver_of(const evoik_solver* s) {
  require(s, "solver");
  return *s->solver;
}

/// `count` arrays of `width` doubles must be addressable.
void check_count(std::size_t count, std::size_t width) {
  const std::size_t most = std::numeric_limits<std::size_t>::max() / (sizeof(double) * width);
  if (count > most) throw InputError("count: expected at most " + std::to_string(most) + ", found " + std::to_string(count));
}


/// The keys that apply to evoik_solutions only (the CLI's "with --solutions" flags).
bool for_several(const std::string& key) { return key == "solution-generations" || key == "solution-separation" || key == "order"; }

/// The solver and path flags of a JSON options object, parsed by the CLI's
/// own SolverFlags and PathFlags (registered on `app`, which must outlive their use).
void parse_options(const char* text, CLI::App& app, evoik::cli::SolverFlags& flags, evoik::cli::PathFlags& path) {
  flags.add_to(&app);
  path.add_to(&app);
  for (const evoik::cli::OptionKey& k : kOptionKeys)
    if (!app.get_option_no_throw(std::string("--") + k.name)) throw std::logic_error(std::string("no solver flag --") + k.name);
  if (!text) return;
  nlohmann::json j;
  if (const std::string why = evoik::cli::parse_json_object(text, j); !why.empty()) throw InputError("options: " + why);
  std::vector<std::string> args = evoik::cli::option_arguments(j, kOptionKeys, "options", [](const std::string& key) -> std::string {
    return key == "solutions" ? " (evoik_solve returns one answer per target; evoik_solutions takes the count)"
           : key == "nearest" ? " (give \"order\": \"nearest\")"
                              : "";
  });
  // the several-solutions flags are the CLI's "with --solutions", checked as such; the solver made of them
  // gives one answer (evoik_solve), and evoik_solutions asks for more per call
  if (std::any_of(j.items().begin(), j.items().end(), [](const auto& kv) { return for_several(kv.key()); }))
    args.push_back("--solutions=2");
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector in reverse order
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    throw InputError(std::string("options: ") + evoik::one_line(e.what()));  // CLI11 quotes values as they were typed
  }
}

/// A target (7 doubles, SI) as a pose; InputError naming it (`which`: "target 3: ").
Eigen::Isometry3d target_pose(const double* v, const std::string& which) {
  static const char* const names[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  for (int k = 0; k < 7; ++k)
    if (!std::isfinite(v[k]))
      throw InputError(which + "expected finite numbers (x, y, z, qx, qy, qz, qw), found " + names[k] + " = " + evoik::cli::number_text(v[k]));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (const std::string why = evoik::cli::unit_quaternion_rotation(Eigen::Quaterniond(v[6], v[3], v[4], v[5]), "qx,qy,qz,qw", T.linear());
      !why.empty())
    throw InputError(which + why);
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  if (const std::string why = evoik::target_problem(T); !why.empty()) throw InputError(which + why);
  return T;
}

/// A problem of `target` (7 doubles) from `start` (dof doubles, or NULL: home), checked;
/// InputError naming them "target<tag>: ", "start<tag>: " (tag " 3" in a batch, "" alone).
evoik::ProblemSetup problem_setup(const evoik::Solver& s, const double* target, const double* start, std::uint32_t id,
                                  const std::string& tag) {
  const evoik::RobotModel& r = s.robot();
  evoik::ProblemSetup p;
  p.id = id;
  p.target = target_pose(target, "target" + tag + ": ");
  // (a float backend's tolerance that far out: checked with the rest, before any chunk is solved)
  if (const std::string why = s.target_tolerance_problem(p.target); !why.empty()) throw InputError("target" + tag + ": " + why);
  p.start = start ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(start, r.dof())) : r.home();
  if (const std::string why = evoik::cli::limits_violation(r, p.start, false, true); !why.empty())
    throw InputError("start" + tag + ": " + why);
  return p;
}

int status_code(evoik::Status s) {
  switch (s) {
    case evoik::Status::Converged: return EVOIK_CONVERGED;
    case evoik::Status::GenerationCap: return EVOIK_GENERATION_CAP;
    case evoik::Status::OutOfReach: return EVOIK_OUT_OF_REACH;
    case evoik::Status::TimeLimit: return EVOIK_TIME_LIMIT;
    case evoik::Status::Stopped: return EVOIK_STOPPED;
    case evoik::Status::Stalled: return EVOIK_STALLED;
  }
  return EVOIK_GENERATION_CAP;
}

}  // namespace

extern "C" {

const char* evoik_version(void) { return EVOIK_VERSION_STRING; }

const char* evoik_last_error(void) { return last_error; }

int evoik_api_version(void) { return EVOIK_C_API_VERSION; }

int evoik_solver_create(evoik_solver** solver, const char* robot, const char* options) {
  if (solver) *solver = nullptr;
  std::unique_ptr<evoik_solver> s;
  const int rc = guarded([&] {
    require(solver, "solver");
    require(robot, "robot");
    CLI::App app{"evoik options"};
    evoik::cli::SolverFlags flags;
    evoik::cli::PathFlags path;
    parse_options(options, app, flags, path);
    evoik::SolverOptions o;
    evoik::RobotModel model = evoik::load_robot(robot);
    evoik::PathOptions po;
    std::unique_ptr<evoik::Backend> backend;
    try {
      o = flags.options();
      po = path.options(model, o);
      backend = evoik::cli::make_backend(flags, nullptr, &o);
    } catch (const InputError& e) {
      throw InputError(std::string("options: ") + e.what());
    }
    s = std::make_unique<evoik_solver>();
    s->order = o.order;
    s->path_options = po;
    // evoik_path's backends: the kind the flags gave this one (auto's choice), on the same device
    if (backend->name() == "opencl") {
#if EVOIK_HAS_OPENCL
      // the device this solver's backend took, by its index (not the flag's text, which an
      // empty value or $EVOIK_DEVICE could later resolve to another device)
      s->make_backend = [device = std::to_string(dynamic_cast<const evoik::OpenClBackend&>(*backend).device().index)] {
        evoik::OpenClOptions c;
        c.device = device;
        return evoik::make_opencl_backend(c);
      };
#endif
    } else {
      s->make_backend = [threads = flags.threads] { return evoik::make_threads_backend(threads); };
    }
    o.solutions = 1;  // evoik_solve: one answer per target (evoik_solutions sets its count per call)
    o.order = evoik::SolutionOrder::Found;
    try {
      s->solver = std::make_unique<evoik::Solver>(std::move(model), o, std::move(backend));
    } catch (const InputError& e) {  // one about an option (the float tolerance check) named as the parser's are
      const std::string what = e.what();
      const bool of_an_option = std::any_of(kOptionKeys.begin(), kOptionKeys.end(), [&](const evoik::cli::OptionKey& k) {
        return what.rfind(std::string(k.name) + ": ", 0) == 0;
      });
      if (of_an_option) throw InputError("options: " + what);
      throw;  // (the backend's own: EVOIK_OPENCL_LANES, ...)
    }
    s->solver->set_stop_check([p = s.get()] { return p->stop(); });
    s->description = s->solver->backend().description();
  });
  if (rc == EVOIK_OK) *solver = s.release();
  return rc;
}

void evoik_solver_cancel(evoik_solver* solver) {
  if (!solver) return;
  int running = 1;
  solver->call.compare_exchange_strong(running, 2);
}

void evoik_solver_destroy(evoik_solver* solver) { delete solver; }

int evoik_dof(const evoik_solver* solver) { return solver ? solver->solver->robot().dof() : 0; }

const char* evoik_backend_description(const evoik_solver* solver) { return solver ? solver->description.c_str() : ""; }

int evoik_joint_limits(const evoik_solver* solver, double* min, double* max, double* home) {
  return guarded([&] {
    const evoik::RobotModel& r = solver_of(solver).robot();  // without revolute limits where ignore-limits
    const double inf = std::numeric_limits<double>::infinity();
    for (int i = 0; i < r.dof(); ++i) {
      const evoik::Joint& j = r.joint(i);
      if (min) min[i] = j.limited ? j.min : -inf;
      if (max) max[i] = j.limited ? j.max : inf;
      if (home) home[i] = r.home()[i];
    }
  });
}

int evoik_fk(const evoik_solver* solver, size_t count, const double* joints, double* poses) {
  return guarded([&] {
    const evoik::RobotModel& r = solver_of(solver).robot();
    if (count == 0) return;
    require(joints, "joints");
    require(poses, "poses");
    const auto n = static_cast<std::size_t>(r.dof());
    check_count(count, std::max<std::size_t>(7, n));
    const auto at = [&](std::size_t i) { return Eigen::Map<const Eigen::VectorXd>(joints + n * i, static_cast<Eigen::Index>(n)); };
    for (std::size_t i = 0; i < count; ++i)  // bad input: nothing written
      if (const std::string why = evoik::cli::limits_violation(r, at(i), false, true); !why.empty())
        throw InputError("joints " + std::to_string(i) + ": " + why);
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Isometry3d T = evoik::tool_pose(r, at(i));
      const Eigen::Quaterniond quat = evoik::positive_quaternion(T.linear());
      const double v[7] = {T.translation().x(), T.translation().y(), T.translation().z(), quat.x(), quat.y(), quat.z(), quat.w()};
      std::copy(v, v + 7, poses + 7 * i);
    }
  });
}

int evoik_solve(evoik_solver* solver, size_t count, const double* targets, const double* starts, uint32_t first_id, double* joints,
                int* status, int* generations, double* position_error_mm, double* orientation_error_deg) {
  return cancellable(solver, [&] {
    evoik::Solver& s = solver_of(solver);
    if (count == 0) return;
    require(targets, "targets");
    require(joints, "joints");
    check_count(count, std::max<std::size_t>(7, static_cast<std::size_t>(s.robot().dof())));
    if (count - 1 > std::numeric_limits<std::uint32_t>::max() - static_cast<std::size_t>(first_id))
      throw InputError("first_id: expected first_id + count within 2^32, found " + std::to_string(first_id) + " + " + std::to_string(count));
    if (count > 1 && s.options().time_limit_s > 0)
      throw InputError("options: --time-limit-ms: applies to solves of one target (count 1), found count " + std::to_string(count));
    const evoik::RobotModel& r = s.robot();
    const auto n = static_cast<std::size_t>(r.dof());
    const auto problem = [&](std::size_t i) {
      return problem_setup(s, targets + 7 * i, starts ? starts + n * i : nullptr, first_id + static_cast<std::uint32_t>(i),
                           " " + std::to_string(i));
    };
    // a chunk at a time, so that memory is bounded by the chunk, not the call;
    // bad input writes nothing, so a call of several chunks checks them all first
    const std::size_t chunk = std::max<std::size_t>(1, s.backend().preferred_batch());
    std::vector<evoik::ProblemSetup> part;
    if (count > chunk)
      for (std::size_t i = 0; i < count; ++i) (void)problem(i);
    for (std::size_t at = 0; at < count; at += chunk) {
      part.clear();
      for (std::size_t i = at; i < std::min(count, at + chunk); ++i) part.push_back(problem(i));
      const std::vector<evoik::Result> results = s.solve_batch(part);
      for (std::size_t k = 0; k < results.size(); ++k) {
        const evoik::Result& x = results[k];
        const std::size_t i = at + k;
        std::copy(x.joints.data(), x.joints.data() + n, joints + n * i);
        if (status) status[i] = status_code(x.status);
        if (generations) generations[i] = x.generations;
        if (position_error_mm) position_error_mm[i] = x.position_error_mm;
        if (orientation_error_deg) orientation_error_deg[i] = x.orientation_error_deg;
      }
    }
  });
}

int evoik_solutions(evoik_solver* solver, const double* target, const double* start, uint32_t id, int max_solutions, double* joints,
                    int* found, int* status, int* generations, double* position_error_mm, double* orientation_error_deg) {
  if (found) *found = 0;
  return cancellable(solver, [&] {
    evoik::Solver& s = solver_of(solver);
    require(target, "target");
    require(joints, "joints");
    require(found, "found");
    if (max_solutions < 1 || max_solutions > evoik::kMaxSolutions)
      throw InputError("max_solutions: expected 1 to " + std::to_string(evoik::kMaxSolutions) + ", found " + std::to_string(max_solutions));
    const evoik::RobotModel& r = s.robot();
    const auto n = static_cast<std::size_t>(r.dof());
    const evoik::ProblemSetup p = problem_setup(s, target, start, id, "");
    // the count and order for this call only: evoik_solve keeps one answer (restored on either way out, not from
    // a destructor: set_solutions may throw, and a throw there, during a solve's exception, ended the program)
    s.set_solutions(max_solutions, solver->order);
    evoik::Result x;
    try {
      x = s.solve_batch({p})[0];
    } catch (...) {
      s.set_solutions(1);
      throw;
    }
    s.set_solutions(1);
    if (status) *status = status_code(x.status);
    const auto row = [&](std::size_t k, const Eigen::VectorXd& q, int gen, double pos, double ori) {
      std::copy(q.data(), q.data() + n, joints + n * k);
      if (generations) generations[k] = gen;
      if (position_error_mm) position_error_mm[k] = pos;
      if (orientation_error_deg) orientation_error_deg[k] = ori;
    };
    if (!x.converged()) {
      row(0, x.joints, x.generations, x.position_error_mm, x.orientation_error_deg);
      return;
    }
    const std::size_t count = std::min<std::size_t>(x.solutions.size(), static_cast<std::size_t>(max_solutions));
    for (std::size_t k = 0; k < count; ++k) {
      const evoik::Solution& y = x.solutions[k];
      row(k, y.joints, y.generation, y.position_error_mm, y.orientation_error_deg);
    }
    *found = static_cast<int>(count);
  });
}

int evoik_path(evoik_solver* solver, size_t count, const double* waypoints, const double* start, double* joints, int* status,
               int* continuous, int* searched, int* generations, double* position_error_mm, double* orientation_error_deg) {
  return cancellable(solver, [&] {
    evoik::Solver& s = solver_of(solver);
    const evoik::RobotModel& r = s.robot();
    const auto n = static_cast<std::size_t>(r.dof());
    // bad input writes nothing: the start and every waypoint checked first
    Eigen::VectorXd q0;
    if (start) {
      q0 = Eigen::Map<const Eigen::VectorXd>(start, static_cast<Eigen::Index>(n));
      if (const std::string why = evoik::cli::limits_violation(r, q0, false, true); !why.empty()) throw InputError("start: " + why);
    }
    if (count == 0) return;
    require(waypoints, "waypoints");
    require(joints, "joints");
    check_count(count, std::max<std::size_t>(7, n));
    if (count - 1 > std::numeric_limits<std::uint32_t>::max())
      throw InputError("count: expected at most 2^32 waypoints (waypoint k is problem id k), found " + std::to_string(count));
    for (std::size_t i = 0; i < count; ++i) {  // (also a float backend's finest tolerance far out: the path's backends are s's kind)
      const std::string at = "waypoint " + std::to_string(i) + ": ";
      if (const std::string why = s.target_tolerance_problem(target_pose(waypoints + 7 * i, at)); !why.empty()) throw InputError(at + why);
    }
    if (!solver->path) {
      if (!solver->make_backend) throw evoik::DeviceError("evoik_path: this build has no OpenCL backend");
      solver->path = std::make_unique<evoik::PathSolver>(r, s.options(), solver->make_backend, solver->path_options);
      solver->path->set_stop_check([p = solver] { return p->stop(); });
    }
    evoik::PathSolver& path = *solver->path;
    path.restart(q0);
    for (std::size_t i = 0; i < count; ++i) {
      const evoik::PathPoint p = path.next(target_pose(waypoints + 7 * i, ""));
      const evoik::Result& x = p.result;
      std::copy(x.joints.data(), x.joints.data() + n, joints + n * i);
      if (status) status[i] = status_code(x.status);
      if (continuous) continuous[i] = p.continuous ? 1 : 0;
      if (searched) searched[i] = p.searched ? 1 : 0;
      if (generations) generations[i] = x.generations;
      if (position_error_mm) position_error_mm[i] = x.position_error_mm;
      if (orientation_error_deg) orientation_error_deg[i] = x.orientation_error_deg;
    }
  });
}

}  // extern "C"
