#pragma once
// Assertions that print both sides and the difference on failure.
#include <gtest/gtest.h>

#include <iomanip>

#include <Eigen/Geometry>
#include <locale.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "evoik/backend.hpp"
#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/robot_model.hpp"
#include "evoik/solver.hpp"
#include "bench/random_chains.hpp"

namespace evoik::test {

/// body() run in a fork()'s child of this process: its return value as the
/// child's exit code, an exception as 101, a hang past `seconds` as SIGALRM
/// (-14: minus the signal that ended the child).
inline int in_forked_child(const std::function<int()>& body, unsigned seconds = 60) {
  const pid_t pid = fork();
  if (pid == 0) {
    alarm(seconds);
    int code = 101;
    try {
      code = body();
    } catch (...) {
    }
    std::fflush(stdout);
    std::fflush(stderr);
    _exit(code);
  }
  if (pid < 0) return -1000;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

/// The orientation error SolverOptions::orientation asks for, in double
/// (evoik::orientation_error_deg: the geodesic angle, the angle between the
/// tool's and the target's z axes, or none).
inline double reference_orientation_error_deg(const Eigen::Isometry3d& T, const Eigen::Isometry3d& target, Orientation o) {
  return orientation_error_deg(T.linear(), target.linear(), o);
}

/// Built with AddressSanitizer or ThreadSanitizer (CMakePresets.json's asan,
/// tsan). Their runtime aborts where an allocation fails (operator new reports
/// out of memory, never throws std::bad_alloc), and maps terabytes of shadow
/// memory at start, which `ulimit -v` refuses: the tests of what the system
/// refuses skip there.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizerRuntime = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitizerRuntime = true;
#else
inline constexpr bool kSanitizerRuntime = false;
#endif
#else
inline constexpr bool kSanitizerRuntime = false;
#endif

/// The seed of the random chains the tests draw (bench/random_chains.hpp).
inline constexpr std::uint64_t kRandomChainSeed = 20261216;

/// A robot by test name: a catalog name, or "random<DOF>-<INDEX>", chain INDEX
/// of DOF joints drawn by bench::random_chain with kRandomChainSeed.
inline RobotModel robot_named(const std::string& name) {
  int dof = 0, index = 0;
  char dash = 0;
  std::istringstream s(name.rfind("random", 0) == 0 ? name.substr(6) : std::string());
  if (s >> dof >> dash >> index && dash == '-' && s.peek() == std::char_traits<char>::eof())
    return bench::random_chain(kRandomChainSeed, dof, index);
  return load_catalog_robot(name);
}

/// Chain c of n joints (bench::random_chain with kRandomChainSeed) on a base
/// drawn from rng: frame 0 up to 1 m away, turned any way.
inline RobotModel on_a_base(int n, int c, std::mt19937_64& rng) {
  const RobotModel r = bench::random_chain(kRandomChainSeed, n, c);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Isometry3d base = pose_from_xyz_zyx(Eigen::Vector3d(u(rng), u(rng), u(rng)),
                                                   Eigen::Vector3d(u(rng) * M_PI, u(rng) * M_PI / 2, u(rng) * M_PI));
  return RobotModel(r.name() + "-on-a-base", r.convention(), r.declared_units(), r.joints(), r.home(), r.T_flange_tool(), base);
}

/// `r` with every length (a, d) times k: the same arm, k times as large.
inline RobotModel scaled(const RobotModel& r, double k) {
  std::vector<Joint> joints = r.joints();
  for (Joint& j : joints) {
    j.a *= k;
    j.d *= k;
  }
  return RobotModel(r.name() + "-scaled", r.convention(), r.declared_units(), joints, r.home());
}

/// A robot without a reach bound: an arm of 0.5 m on a prismatic joint
/// without limits (a rail), for the float backends' tolerance that grows with
/// the distance (float_margins).
inline const char* const kRailRobot =
    "name: lin\nconvention: standard\nunits: {length: m, angle: deg}\njoints:\n"
    "  - {type: revolute, a: 0.5, alpha: 0, d: 0, theta: 0, min: -170, max: 170}\n"
    "  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0}\n";

/// A converged answer within the limits (limits_tolerance, SI) whose tool
/// pose, recomputed with the double-precision reference FK, meets both
/// tolerances of `o` for what its orientation mode asks (on a float backend
/// too: the Solver allows for float rounding, float_margins).
inline ::testing::AssertionResult solved(const RobotModel& r, const Result& res, const Eigen::Isometry3d& target,
                                         const SolverOptions& o, double limits_tolerance = 1e-9) {
  if (!res.converged())
    return ::testing::AssertionFailure() << "status " << to_string(res.status) << " after " << res.generations
                                         << " generations, errors " << res.position_error_mm << " mm / "
                                         << res.orientation_error_deg << " deg";
  if (o.joint_limits && !r.within_limits(res.joints, limits_tolerance))
    return ::testing::AssertionFailure() << "joints outside the limits: " << res.joints.transpose();
  const Eigen::Isometry3d T = tool_pose(r, res.joints);
  const double dp_mm = (T.translation() - target.translation()).norm() * 1000.0;
  const double da_deg = orientation_error_deg(T.linear(), target.linear(), o.orientation);
  if (dp_mm > o.tolerance_position_mm || da_deg > o.tolerance_orientation_deg)
    return ::testing::AssertionFailure() << "reference FK of the answer misses the target: " << dp_mm << " mm, " << da_deg
                                         << " deg; solver said " << res.position_error_mm << " mm, " << res.orientation_error_deg << " deg";
  // the errors reported are the answer's own: by the reference FK, or a double backend's rounded to float (ChildError),
  // whose double arithmetic rounds positions to a few 1e-16 of the chain's size (a robot of kilometres: 1e-9 mm;
  // without a reach bound, an unlimited prismatic joint, of the target's distance)
  const double size_mm = 1000 * (std::isfinite(r.reach_bound()) ? r.reach_bound() : 2 * r.in_frame0(target).translation().norm());
  if (std::abs(res.position_error_mm - dp_mm) > 1e-7 * dp_mm + 1e-13 * size_mm + 1e-12 ||
      std::abs(res.orientation_error_deg - da_deg) > 1e-7 * da_deg + 1e-12)
    return ::testing::AssertionFailure() << std::setprecision(17) << "errors reported " << res.position_error_mm << " mm, "
                                         << res.orientation_error_deg << " deg; the reference FK's " << dp_mm << " mm, " << da_deg << " deg";
  return ::testing::AssertionSuccess();
}

/// A locale whose decimal separator is a comma (de_DE.UTF-8), to check that
/// numbers are read with a decimal point whatever locale a host sets: the
/// installed one, else one compiled with localedef (glibc's, from Debian's
/// locale sources) into a temporary LOCPATH. Empty when neither works.
inline std::string comma_locale() {
  static const std::string name = [] {
    const auto works = [] {
      const locale_t l = newlocale(LC_NUMERIC_MASK, "de_DE.UTF-8", static_cast<locale_t>(nullptr));
      if (!l) return false;
      freelocale(l);
      return true;
    };
    if (works()) return std::string("de_DE.UTF-8");
    static const std::string dir = "/tmp/evoik-test-locale-" + std::to_string(::getpid());
    std::atexit([] { (void)std::system(("rm -rf " + dir).c_str()); });
    if (std::system(("mkdir -p " + dir + " && localedef -c -i de_DE -f UTF-8 " + dir + "/de_DE.UTF-8 >/dev/null 2>&1").c_str()) == -1)
      return std::string();
    ::setenv("LOCPATH", dir.c_str(), 1);  // read by each newlocale and setlocale
    return works() ? std::string("de_DE.UTF-8") : std::string();
  }();
  return name;
}

/// Scoped environment variable (restored on destruction).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    const char* old = std::getenv(name);
    if (old) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

/// A gtest parameter name from any text: letters and digits kept, the rest '_'.
inline std::string test_name(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

/// Name generator for suites parameterised by a string (a catalog robot name).
struct StringParamName {
  std::string operator()(const ::testing::TestParamInfo<std::string>& info) const { return test_name(info.param); }
};

/// Largest joint difference, continuous revolute joints compared modulo 2 pi.
inline double joint_distance(const RobotModel& r, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double d = 0;
  for (int j = 0; j < r.dof(); ++j) {
    double x = std::abs(a[j] - b[j]);
    if (r.joint(j).type == JointType::Revolute && !r.joint(j).limited) x = std::min(x, std::abs(2 * M_PI - x));
    d = std::max(d, x);
  }
  return d;
}

/// `count` problems (ids 0..count-1, from home) whose targets are the FK of
/// joints drawn over whole turns, past the limits: on the Puma about 40 % of
/// them no branch within the limits reaches (the stall's tests).
inline std::vector<ProblemSetup> targets_past_limits(const RobotModel& r, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<ProblemSetup> out;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd q(r.dof());
    for (int j = 0; j < r.dof(); ++j) q[j] = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
    out.push_back({static_cast<std::uint32_t>(i), tool_pose(r, q), r.home()});
  }
  return out;
}

/// Uniform joints within the limits; continuous revolute joints in [-pi, pi].
inline Eigen::VectorXd random_joints(const RobotModel& r, std::mt19937_64& rng) {
  Eigen::VectorXd q(r.dof());
  for (int i = 0; i < r.dof(); ++i) {
    const Joint& j = r.joint(i);
    const double lo = j.limited ? j.min : -M_PI, hi = j.limited ? j.max : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

/// `count` problems (ids 0..count-1, from home) whose targets are the FK of
/// random_joints drawn from `seed`.
inline std::vector<ProblemSetup> random_problems(const RobotModel& r, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<ProblemSetup> p;
  for (int i = 0; i < count; ++i) p.push_back({static_cast<std::uint32_t>(i), tool_pose(r, random_joints(r, rng)), r.home()});
  return p;
}

/// A float backend (`make`) at the finest tolerances float takes
/// (float_margins): on every catalog robot and orientation mode, 60 random
/// reachable targets from home, 60 generations: at least 57 converge, each
/// within the tolerances by the reference FK (float joints: within the
/// limits to 1e-6); finer tolerances are bad input in float.
inline void expect_float_answers_meet_the_finest_tolerance(const std::function<std::unique_ptr<Backend>()>& make) {
  for (const std::string& name : catalog_names()) {
    const RobotModel r = load_catalog_robot(name);
    const FloatMargins f = float_margins(r, Eigen::Isometry3d::Identity());
    for (Orientation mode : {Orientation::Full, Orientation::ZAxis, Orientation::None}) {
      SolverOptions o;
      o.precision = Precision::Float;
      o.orientation = mode;
      o.tolerance_position_mm = 2 * f.position_mm;
      o.tolerance_orientation_deg = 2 * f.orientation_deg;
      o.max_generations = 60;
      std::mt19937_64 rng(91);
      std::vector<ProblemSetup> batch;
      for (int i = 0; i < 60; ++i) batch.push_back({static_cast<std::uint32_t>(i), tool_pose(r, random_joints(r, rng)), r.home()});
      const std::vector<Result> res = Solver(r, o, make()).solve_batch(batch);
      int converged = 0;
      for (size_t i = 0; i < res.size(); ++i) {
        if (!res[i].converged()) continue;
        ++converged;
        EXPECT_TRUE(solved(r, res[i], batch[i].target, o, 1e-6)) << name << " " << to_string(mode) << " target " << i;
      }
      EXPECT_GE(converged, 57) << name << " " << to_string(mode);
    }
  }
  const RobotModel r = load_catalog_robot("kuka");
  SolverOptions o;
  o.precision = Precision::Float;
  o.tolerance_position_mm = 1e-5;
  EXPECT_THROW(Solver(r, o, make()), InputError);
  o.tolerance_position_mm = 1;
  o.tolerance_orientation_deg = 1e-5;
  EXPECT_THROW(Solver(r, o, make()), InputError);
}

/// A joint-space segment from random joints to random joints at most `reach`
/// (rad) away per revolute joint and 0.1 m per 60 deg of `reach` per prismatic
/// one, clamped to the limits, in `count` waypoints: the FK of each is a target
/// whose joints move continuously, by at most reach / (count - 1) a step.
inline std::vector<Eigen::VectorXd> joint_segment(const RobotModel& r, std::mt19937_64& rng, int count, double reach) {
  const Eigen::VectorXd a = random_joints(r, rng);
  Eigen::VectorXd b = a;
  for (int j = 0; j < r.dof(); ++j) {
    const Joint& jt = r.joint(j);
    const double span = jt.type == JointType::Revolute ? reach : 0.1 * reach / (M_PI / 3);
    double x = a[j] + std::uniform_real_distribution<double>(-span, span)(rng);
    if (jt.limited) x = std::clamp(x, jt.min, jt.max);
    b[j] = x;
  }
  std::vector<Eigen::VectorXd> q;
  for (int i = 0; i < count; ++i) q.push_back(a + (b - a) * (static_cast<double>(i) / (count - 1)));
  return q;
}

/// The target with the rotation its orientation mode leaves free drawn at
/// random: turned about its own z axis (ZAxis), any rotation (None), as it is
/// (Full). The draws are sequenced, so every compiler gives the same targets.
inline Eigen::Isometry3d with_free_rotation_drawn(Eigen::Isometry3d T, Orientation o, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> turn(-M_PI, M_PI);
  if (o == Orientation::ZAxis) {
    T.linear() = T.linear() * Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  } else if (o == Orientation::None) {
    const double angle = turn(rng);
    Eigen::Vector3d axis;
    for (int i = 0; i < 3; ++i) axis[i] = turn(rng);
    T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  }
  return T;
}

inline ::testing::AssertionResult pose_near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                            double tol_position_m, double tol_angle_rad) {
  const double dp = (a.translation() - b.translation()).norm();
  const double da = rotation_distance(a.linear(), b.linear());
  if (dp <= tol_position_m && da <= tol_angle_rad) return ::testing::AssertionSuccess();
  std::ostringstream s;
  s << "poses differ: position by " << dp << " m (tol " << tol_position_m << "), rotation by " << da
    << " rad (tol " << tol_angle_rad << ")\n a =\n" << a.matrix() << "\n b =\n" << b.matrix();
  return ::testing::AssertionFailure() << s.str();
}

inline ::testing::AssertionResult matrix_near(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << "sizes differ: " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  const double d = (a - b).cwiseAbs().maxCoeff();
  if (d <= tol) return ::testing::AssertionSuccess();
  Eigen::IOFormat f(6, 0, ", ", "\n", "  [", "]");
  return ::testing::AssertionFailure() << "max |a - b| = " << d << " > " << tol << "\n a =\n"
                                       << a.format(f) << "\n b =\n" << b.format(f) << "\n a - b =\n" << (a - b).format(f);
}

}  // namespace evoik::test

#define EXPECT_POSE_NEAR(a, b, tp, ta) EXPECT_TRUE(::evoik::test::pose_near((a), (b), (tp), (ta)))
#define EXPECT_MATRIX_NEAR(a, b, tol) EXPECT_TRUE(::evoik::test::matrix_near((a), (b), (tol)))
