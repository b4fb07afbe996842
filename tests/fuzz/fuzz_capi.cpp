// Harness capi: the input is evoik_solver_create's options (its first line:
// JSON, as a caller passes it; an empty line is NULL) and a robot file (the rest, written to a file
// whose path is passed; the catalog's puma560 where the rest is empty). What
// is asked of a solver that is made: a robot of 1 to 32 joints whose home lies
// within its limits, FK of home a finite pose with a unit quaternion, and a
// few generations' solve of two targets with finite joints within the limits;
// then, of the second target, evoik_solutions (up to 3: distinct solutions
// within the limits, the count and statuses in range) and evoik_path over
// the two targets and back (answers within the limits, flags 0 or 1).
//
// So that no input makes a call slow, options without "max-generations",
// "population", "threads" or "solution-generations" get 5, 8 (parents 2), 1
// and 5 (inserted into the text), and a solver with more than 20 generations
// (or solution generations) or 64 children is made but not asked to solve. OpenCL is out of reach (OCL_ICD_VENDORS names no
// folder): "backend": "opencl" is EVOIK_NO_DEVICE, "auto" the threads backend.
// EVOIK_INTERNAL (a bug, or out of memory) is a finding.
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "evoik/evoik.h"
#include "fuzz_target.hpp"

namespace {

using namespace evoik::fuzz;
using json = nlohmann::json;

const std::string& robot_path() {
  static const std::string path = [] {
    setenv("OCL_ICD_VENDORS", "/nonexistent/evoik-fuzz", 1);
    static char dir[] = "/tmp/evoik-fuzz-capi-XXXXXX";
    if (!mkdtemp(dir)) finding("mkdtemp failed");
    std::atexit([] {
      std::remove((std::string(dir) + "/robot.yaml").c_str());
      rmdir(dir);
    });
    return std::string(dir) + "/robot.yaml";
  }();
  return path;
}

void check_rc(int rc, const std::string& what) {
  check(rc != EVOIK_INTERNAL, what + ": EVOIK_INTERNAL: " + evoik_last_error());
  if (rc != EVOIK_OK) check_message(evoik_last_error());
}

/// `options` (JSON text of an object) with `key`: `value` inserted where the object lacks it.
void insert_absent(std::string& options, const char* key, const char* value) {
  const json parsed = json::parse(options);
  if (parsed.contains(key)) return;
  const size_t close = options.rfind('}');
  const bool empty = parsed.empty();
  options.insert(close, std::string(empty ? "" : ",") + "\"" + key + "\":" + value);
}

struct Limits {
  std::vector<double> min, max, home;
};

void check_joints(const Limits& l, const double* q, const std::string& what) {
  for (size_t i = 0; i < l.home.size(); ++i) {
    check(std::isfinite(q[i]), what + ": q" + std::to_string(i + 1) + " not finite");
    check(q[i] >= l.min[i] - 1e-9 && q[i] <= l.max[i] + 1e-9, what + ": q" + std::to_string(i + 1) + " outside its limits");
  }
}

/// A solve of the pose of joints q from home; the pose is left in `pose`.
void solve_pose_of(evoik_solver* s, const Limits& l, const std::vector<double>& q, const std::string& what, double* pose) {
  int rc = evoik_fk(s, 1, q.data(), pose);
  check_rc(rc, what + ": evoik_fk");
  check(rc == EVOIK_OK, what + ": evoik_fk of joints within the limits: " + evoik_last_error());
  for (int k = 0; k < 7; ++k) check(std::isfinite(pose[k]), what + ": evoik_fk: a pose with non-finite values");
  const double norm = std::sqrt(pose[3] * pose[3] + pose[4] * pose[4] + pose[5] * pose[5] + pose[6] * pose[6]);
  check(std::abs(norm - 1) <= 1e-9 && pose[6] >= 0, what + ": evoik_fk: a quaternion of norm " + std::to_string(norm));
  std::vector<double> joints(l.home.size());
  int status = -1, generations = -1;
  double pos = -1, ori = -1;
  rc = evoik_solve(s, 1, pose, nullptr, 0, joints.data(), &status, &generations, &pos, &ori);
  check_rc(rc, what + ": evoik_solve");
  if (rc != EVOIK_OK) return;  // (a target beyond 1e6 m)
  check_joints(l, joints.data(), what + ": evoik_solve");
  check(status >= EVOIK_CONVERGED && status <= EVOIK_STALLED, what + ": evoik_solve: status " + std::to_string(status));
  check(generations >= 0 && std::isfinite(pos) && pos >= 0 && std::isfinite(ori) && ori >= 0, what + ": evoik_solve: bad errors");
}

void check_errors(double pos, double ori, const std::string& what) {
  check(std::isfinite(pos) && pos >= 0 && std::isfinite(ori) && ori >= 0, what + ": bad errors");
}

/// evoik_solutions of `pose` from home, up to 3.
void solutions_of(evoik_solver* s, const Limits& l, const double* pose) {
  constexpr int kMost = 3;
  const size_t n = l.home.size();
  std::vector<double> joints(kMost * n), pos(kMost, -1), ori(kMost, -1);
  std::vector<int> gens(kMost, -1);
  int found = -1, status = -1;
  const int rc = evoik_solutions(s, pose, nullptr, 1, kMost, joints.data(), &found, &status, gens.data(), pos.data(), ori.data());
  check_rc(rc, "evoik_solutions");
  if (rc != EVOIK_OK) return;
  check(found >= 0 && found <= kMost, "evoik_solutions: found " + std::to_string(found));
  check(status >= EVOIK_CONVERGED && status <= EVOIK_STALLED, "evoik_solutions: status " + std::to_string(status));
  check((found > 0) == (status == EVOIK_CONVERGED), "evoik_solutions: found " + std::to_string(found) + " with status " + std::to_string(status));
  for (int k = 0; k < std::max(found, 1); ++k) {
    const std::string what = "evoik_solutions: solution " + std::to_string(k);
    check_joints(l, &joints[static_cast<size_t>(k) * n], what);
    check_errors(pos[static_cast<size_t>(k)], ori[static_cast<size_t>(k)], what);
    check(gens[static_cast<size_t>(k)] >= 0, what + ": generation " + std::to_string(gens[static_cast<size_t>(k)]));
  }
}

/// evoik_path over `count` poses (7 each) from home.
void path_of(evoik_solver* s, const Limits& l, const std::vector<double>& poses) {
  const size_t count = poses.size() / 7, n = l.home.size();
  std::vector<double> joints(count * n), pos(count, -1), ori(count, -1);
  std::vector<int> status(count, -1), continuous(count, -1), searched(count, -1), gens(count, -1);
  const int rc = evoik_path(s, count, poses.data(), nullptr, joints.data(), status.data(), continuous.data(), searched.data(), gens.data(),
                            pos.data(), ori.data());
  check_rc(rc, "evoik_path");
  if (rc != EVOIK_OK) return;
  for (size_t k = 0; k < count; ++k) {
    const std::string what = "evoik_path: waypoint " + std::to_string(k);
    check_joints(l, &joints[k * n], what);
    check_errors(pos[k], ori[k], what);
    check(status[k] >= EVOIK_CONVERGED && status[k] <= EVOIK_STALLED, what + ": status " + std::to_string(status[k]));
    check(continuous[k] == 0 || continuous[k] == 1, what + ": continuous " + std::to_string(continuous[k]));
    check(searched[k] == 0 || searched[k] == 1, what + ": searched " + std::to_string(searched[k]));
    check(continuous[k] == 0 || status[k] == EVOIK_CONVERGED, what + ": continuous but not converged");
    check(gens[k] >= 0, what + ": generations " + std::to_string(gens[k]));
  }
}

}  // namespace

EVOIK_FUZZ_TARGET(capi) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t nl = input.find('\n');
  std::string options = input.substr(0, nl);
  const std::string robot = nl == std::string::npos ? "" : input.substr(nl + 1);
  {
    std::ofstream f(robot_path(), std::ios::binary | std::ios::trunc);
    f << robot;
    if (!f) finding("cannot write " + robot_path());
  }
  bool solve = true;
  const json parsed = json::parse(options, nullptr, false);
  if (parsed.is_object()) {
    insert_absent(options, "max-generations", "5");
    if (!parsed.contains("population")) insert_absent(options, "parents", "2");
    insert_absent(options, "population", "8");
    insert_absent(options, "threads", "1");
    insert_absent(options, "solution-generations", "5");
    for (const auto& [key, most] :
         {std::pair<const char*, double>{"max-generations", 20}, {"population", 64}, {"solution-generations", 20}})
      if (parsed.contains(key) && !(parsed[key].is_number() && parsed[key].get<double>() <= most)) solve = false;
  }
  if (options.empty()) solve = false;  // NULL: the defaults, 1000 generations
  evoik_solver* s = nullptr;  // (options as a C string: to a NUL byte, if any)
  const int rc = evoik_solver_create(&s, robot.empty() ? "puma560" : robot_path().c_str(), options.empty() ? nullptr : options.c_str());
  check_rc(rc, "evoik_solver_create");
  check((rc == EVOIK_OK) == (s != nullptr), "evoik_solver_create: a solver and an error, or neither");
  if (!s) return 0;
  const int n = evoik_dof(s);
  check(n >= 1 && n <= 32, "a solver of " + std::to_string(n) + " joints");
  Limits l{std::vector<double>(static_cast<size_t>(n)), std::vector<double>(static_cast<size_t>(n)), std::vector<double>(static_cast<size_t>(n))};
  check(evoik_joint_limits(s, l.min.data(), l.max.data(), l.home.data()) == EVOIK_OK, "evoik_joint_limits failed");
  for (int i = 0; i < n; ++i) check(l.min[static_cast<size_t>(i)] < l.max[static_cast<size_t>(i)], "limits with min >= max");
  check_joints(l, l.home.data(), "home");
  if (solve) {
    std::vector<double> poses(3 * 7);
    solve_pose_of(s, l, l.home, "home", &poses[0]);
    std::vector<double> mid(static_cast<size_t>(n));
    for (size_t i = 0; i < mid.size(); ++i)
      mid[i] = std::isfinite(l.min[i]) && std::isfinite(l.max[i]) ? 0.5 * (l.min[i] + l.max[i]) : l.home[i] + (l.home[i] > 0 ? -0.5 : 0.5);
    solve_pose_of(s, l, mid, "the middle of the limits", &poses[7]);
    std::copy(poses.begin(), poses.begin() + 7, poses.begin() + 14);
    solutions_of(s, l, &poses[7]);
    path_of(s, l, poses);
  }
  evoik_solver_destroy(s);
  return 0;
}
