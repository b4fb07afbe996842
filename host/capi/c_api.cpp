// evoik's C interface (evoik/evoik.h) over the C++ library. The options are
// the CLI's solver flags: a JSON object's keys become "--key=value" arguments
// for the very SolverFlags the CLI parses, so that names, defaults, ranges,
// the backend's checks and the messages are the CLI's.
#include "evoik/evoik.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "../cli/cli_common.hpp"
#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"

struct evoik_solver {
  std::unique_ptr<evoik::Solver> solver;
  std::string description;
};

namespace {

using evoik::InputError;

thread_local std::string last_error;

/// Runs f, turning exceptions into the interface's codes and messages.
template <class F>
int guarded(F&& f) noexcept {
  try {
    f();
    return EVOIK_OK;
  } catch (const evoik::InputError& e) {
    last_error = e.what();
    return EVOIK_BAD_INPUT;
  } catch (const evoik::DeviceError& e) {
    last_error = e.what();
    return EVOIK_NO_DEVICE;
  } catch (const std::bad_alloc&) {
    last_error = "out of memory";
    return EVOIK_INTERNAL;
  } catch (const std::exception& e) {
    last_error = std::string("internal error (a bug: please report it): ") + e.what();
    return EVOIK_INTERNAL;
  } catch (...) {
    last_error = "internal error (a bug: please report it): an unknown exception";
    return EVOIK_INTERNAL;
  }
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

/// Flags that give several solutions per target: not in this interface,
/// which returns one answer per target.
bool several_solutions_flag(const std::string& key) {
  return key == "solutions" || key == "solution-generations" || key == "solution-separation" || key == "order" ||
         key == "nearest";
}

/// A key of the options object: a solver flag of the CLI, other than the
/// several-solutions ones and CLI11's --help.
bool option_key(const std::string& key) { return !several_solutions_flag(key) && key != "help"; }

/// The solver flags of a JSON options object, parsed as the CLI parses them
/// into `flags` (registered on `app`, which must outlive their use).
void parse_options(const char* text, CLI::App& app, evoik::cli::SolverFlags& flags) {
  flags.add_to(&app);
  if (!text) return;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(std::string("options: expected a JSON object, found text that is not JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError("options: expected a JSON object, found " + std::string(j.type_name()));
  std::vector<std::string> args;
  for (const auto& [key, value] : j.items()) {
    const CLI::Option* opt = option_key(key) ? app.get_option_no_throw("--" + key) : nullptr;
    if (!opt) {
      std::string known;
      for (const CLI::Option* o : app.get_options())
        if (o->get_lnames().size() == 1 && option_key(o->get_lnames()[0])) known += (known.empty() ? "" : ", ") + o->get_lnames()[0];
      throw InputError("options: expected one of " + known + ", found key '" + key + "'" +
                       (several_solutions_flag(key) ? " (the C interface returns one answer per target)" : ""));
    }
    const bool flag = opt->get_expected_max() == 0;
    const bool text_value = key == "backend" || key == "device" || key == "precision" || key == "method" || key == "orientation";
    if (flag) {
      if (!value.is_boolean()) throw InputError("options: " + key + ": expected true or false, found " + value.dump());
      if (value.get<bool>()) args.push_back("--" + key);
    } else if (text_value || (key == "seed" && value.is_string())) {
      if (!value.is_string()) throw InputError("options: " + key + ": expected a string, found " + value.dump());
      args.push_back("--" + key + "=" + value.get<std::string>());
    } else {
      if (!value.is_number()) throw InputError("options: " + key + ": expected a number, found " + value.dump());
      args.push_back("--" + key + "=" + value.dump());
    }
  }
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector in reverse order
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    throw InputError(std::string("options: ") + e.what());
  }
}

/// Target i (7 doubles, SI) as a pose; InputError naming it.
Eigen::Isometry3d target_pose(const double* v, std::size_t i) {
  const std::string which = "target " + std::to_string(i) + ": ";
  for (int k = 0; k < 7; ++k)
    if (!std::isfinite(v[k])) throw InputError(which + "expected 7 finite numbers (x, y, z, qx, qy, qz, qw), found " + std::to_string(v[k]) + " at " + std::to_string(k));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (const std::string why = evoik::cli::unit_quaternion_rotation(Eigen::Quaterniond(v[6], v[3], v[4], v[5]), "qx,qy,qz,qw", T.linear());
      !why.empty())
    throw InputError(which + why);
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  if (const std::string why = evoik::target_problem(T); !why.empty()) throw InputError(which + why);
  return T;
}

/// "expected qJ within [min, max] (SI), found v" for the first joint of q
/// outside its limits or not finite.
std::string limits_problem(const evoik::RobotModel& r, const Eigen::VectorXd& q) {
  for (int j = 0; j < r.dof(); ++j) {
    const evoik::Joint& jt = r.joint(j);
    if (std::isfinite(q[j]) && (!jt.limited || (q[j] >= jt.min - 1e-9 && q[j] <= jt.max + 1e-9))) continue;
    return "expected q" + std::to_string(j + 1) + (jt.limited ? " within [" + evoik::cli::number_text(jt.min) + ", " + evoik::cli::number_text(jt.max) + "]" : " finite") +
           (jt.type == evoik::JointType::Revolute ? " rad" : " m") + ", found " + evoik::cli::number_text(q[j]);
  }
  return "expected joint values within the limits";
}

int status_code(evoik::Status s) {
  switch (s) {
    case evoik::Status::Converged: return EVOIK_CONVERGED;
    case evoik::Status::GenerationCap: return EVOIK_GENERATION_CAP;
    case evoik::Status::OutOfReach: return EVOIK_OUT_OF_REACH;
    case evoik::Status::TimeLimit: return EVOIK_TIME_LIMIT;
  }
  return EVOIK_GENERATION_CAP;
}

}  // namespace

extern "C" {

const char* evoik_version(void) { return EVOIK_VERSION_STRING; }

const char* evoik_last_error(void) { return last_error.c_str(); }

int evoik_solver_create(evoik_solver** solver, const char* robot, const char* options) {
  if (solver) *solver = nullptr;
  std::unique_ptr<evoik_solver> s;
  const int rc = guarded([&] {
    require(solver, "solver");
    require(robot, "robot");
    CLI::App app{"evoik options"};
    evoik::cli::SolverFlags flags;
    parse_options(options, app, flags);
    const evoik::SolverOptions o = flags.options();
    evoik::RobotModel model = evoik::load_robot(robot);
    std::unique_ptr<evoik::Backend> backend = evoik::cli::make_backend(flags, nullptr);
    s = std::make_unique<evoik_solver>();
    s->solver = std::make_unique<evoik::Solver>(std::move(model), o, std::move(backend));
    s->description = s->solver->backend().description();
  });
  if (rc == EVOIK_OK) *solver = s.release();
  return rc;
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
    std::vector<double> out(7 * count);
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Map<const Eigen::VectorXd> q(joints + n * i, static_cast<Eigen::Index>(n));
      if (!r.within_limits(q)) throw InputError("joints " + std::to_string(i) + ": " + limits_problem(r, q));
      const Eigen::Isometry3d T = evoik::tool_pose(r, q);
      Eigen::Quaterniond quat(T.linear());
      if (quat.w() < 0) quat.coeffs() = -quat.coeffs();
      const double v[7] = {T.translation().x(), T.translation().y(), T.translation().z(), quat.x(), quat.y(), quat.z(), quat.w()};
      std::copy(v, v + 7, out.begin() + static_cast<std::ptrdiff_t>(7 * i));
    }
    std::copy(out.begin(), out.end(), poses);
  });
}

int evoik_solve(evoik_solver* solver, size_t count, const double* targets, const double* starts, uint32_t first_id, double* joints,
                int* status, int* generations, double* position_error_mm, double* orientation_error_deg) {
  return guarded([&] {
    evoik::Solver& s = solver_of(solver);
    if (count == 0) return;
    require(targets, "targets");
    require(joints, "joints");
    if (count - 1 > std::numeric_limits<std::uint32_t>::max() - static_cast<std::size_t>(first_id))
      throw InputError("first_id: expected first_id + count within 2^32, found " + std::to_string(first_id) + " + " + std::to_string(count));
    if (count > 1 && s.options().time_limit_s > 0)
      throw InputError("time-limit-ms: applies to solves of one target (count 1), found count " + std::to_string(count));
    const evoik::RobotModel& r = s.robot();
    const auto n = static_cast<std::size_t>(r.dof());
    std::vector<evoik::ProblemSetup> problems(count);
    for (std::size_t i = 0; i < count; ++i) {
      problems[i].id = first_id + static_cast<std::uint32_t>(i);
      problems[i].target = target_pose(targets + 7 * i, i);
      problems[i].start = starts ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(starts + n * i, static_cast<Eigen::Index>(n))) : r.home();
      if (const std::string why = evoik::start_problem(r, problems[i].start); !why.empty())
        throw InputError("start " + std::to_string(i) + ": " + why);
    }
    // every answer first, then the outputs: nothing written on an error
    std::vector<evoik::Result> results;
    results.reserve(count);
    const std::size_t chunk = std::max<std::size_t>(1, s.backend().preferred_batch());
    for (std::size_t at = 0; at < count; at += chunk) {
      const auto first = problems.begin() + static_cast<std::ptrdiff_t>(at);
      std::vector<evoik::Result> part =
          s.solve_batch(std::vector<evoik::ProblemSetup>(first, first + static_cast<std::ptrdiff_t>(std::min(chunk, count - at))));
      std::move(part.begin(), part.end(), std::back_inserter(results));
    }
    for (std::size_t i = 0; i < count; ++i) {
      const evoik::Result& x = results[i];
      std::copy(x.joints.data(), x.joints.data() + n, joints + n * i);
      if (status) status[i] = status_code(x.status);
      if (generations) generations[i] = x.generations;
      if (position_error_mm) position_error_mm[i] = x.position_error_mm;
      if (orientation_error_deg) orientation_error_deg[i] = x.orientation_error_deg;
    }
  });
}

}  // extern "C"
