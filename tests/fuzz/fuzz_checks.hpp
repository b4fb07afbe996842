#pragma once
// Invariants the fuzz harnesses check on what evoik accepted: a robot model,
// a pose, joints, a solver's answer; and the robots the harnesses parse
// targets and requests for.
#include <Eigen/Geometry>

#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/robot_model.hpp"
#include "evoik/solver.hpp"
#include "fuzz_target.hpp"

namespace evoik::fuzz {

inline std::string text(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

/// A pose evoik accepted or computed: finite, a rotation.
inline void check_pose(const Eigen::Isometry3d& T, const std::string& what) {
  check(T.matrix().allFinite(), what + ": a pose with non-finite values");
  const std::string why = rotation_problem(T.linear());
  check(why.empty(), what + ": " + why);
  check(T.matrix().row(3) == Eigen::RowVector4d(0, 0, 0, 1), what + ": a pose whose last row is not 0 0 0 1");
}

/// Joints evoik accepted or returned for `robot`: dof of them, finite, within
/// the limits (revolute limits aside where `ignore_revolute_limits`), within
/// kMaxAngle or kMaxLength of 0 where a joint has none.
inline void check_joints(const RobotModel& robot, const Eigen::VectorXd& q, bool ignore_revolute_limits, const std::string& what,
                         double tolerance = 1e-9) {
  check(q.size() == robot.dof(), what + ": " + std::to_string(q.size()) + " joints for a robot of " + std::to_string(robot.dof()));
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& j = robot.joint(i);
    const std::string qi = what + ": q" + std::to_string(i + 1) + " = " + text(q[i]);
    check(std::isfinite(q[i]), qi + " is not finite");
    const bool limited = j.limited && !(ignore_revolute_limits && j.type == JointType::Revolute);
    if (limited)
      check(q[i] >= j.min - tolerance && q[i] <= j.max + tolerance, qi + " outside [" + text(j.min) + ", " + text(j.max) + "]");
    else
      check(std::abs(q[i]) <= (j.type == JointType::Revolute ? kMaxAngle : kMaxLength) * (1 + 1e-15), qi + " beyond the bound of a joint without limits");
  }
}

/// Joints to try a model's FK at: home, each joint at its lower and upper
/// limit (or the bound of a joint without limits), the middle.
inline std::vector<Eigen::VectorXd> sample_joints(const RobotModel& r) {
  const int n = r.dof();
  Eigen::VectorXd lo(n), hi(n), mid(n);
  for (int i = 0; i < n; ++i) {
    const Joint& j = r.joint(i);
    const double bound = j.type == JointType::Revolute ? kMaxAngle : kMaxLength;
    lo[i] = j.limited ? j.min : -bound;
    hi[i] = j.limited ? j.max : bound;
    mid[i] = j.limited ? 0.5 * (j.min + j.max) : (j.type == JointType::Revolute ? 1.0 : 0.1);
  }
  return {r.home(), lo, hi, mid};
}

/// The invariants of a model that was built: its values finite and within
/// bounds, its home within its limits, its FK and Jacobian finite, the tool
/// within the reach bound, declared units that convert back.
inline void check_model(const RobotModel& r) {
  check(!r.name().empty(), "a robot without a name");
  check(r.dof() >= 1 && r.dof() <= kMaxJoints, "a robot of " + std::to_string(r.dof()) + " joints");
  bool unbounded_reach = false;
  for (int i = 0; i < r.dof(); ++i) {
    const Joint& j = r.joint(i);
    const std::string at = "joint " + std::to_string(i + 1);
    for (double v : {j.a, j.d}) check(std::isfinite(v) && std::abs(v) <= kMaxLength, at + ": a length " + text(v));
    for (double v : {j.alpha, j.theta}) check(std::isfinite(v) && std::abs(v) <= kMaxAngle, at + ": an angle " + text(v));
    const double bound = j.type == JointType::Revolute ? kMaxAngle : kMaxLength;
    if (j.limited)
      check(std::isfinite(j.min) && std::isfinite(j.max) && j.min < j.max && std::abs(j.min) <= bound && std::abs(j.max) <= bound,
            at + ": limits [" + text(j.min) + ", " + text(j.max) + "]");
    if (j.type == JointType::Prismatic && !j.limited) unbounded_reach = true;
  }
  check_joints(r, r.home(), false, "home", 1e-12);
  check(r.within_limits(r.home()), "home not within_limits");
  check_pose(r.T_flange_tool(), "tool");
  check_pose(r.T_base_0(), "base");
  for (const Eigen::Isometry3d* T : {&r.T_flange_tool(), &r.T_base_0()})
    check(T->translation().cwiseAbs().maxCoeff() <= kMaxLength, "a tool or base offset beyond kMaxLength");
  check(!std::isnan(r.reach_bound()) && r.reach_bound() >= 0, "reach bound " + text(r.reach_bound()));
  check(std::isinf(r.reach_bound()) == unbounded_reach, "reach bound " + text(r.reach_bound()) + (unbounded_reach ? " with" : " without") +
                                                            " a prismatic joint without limits");
  const Eigen::VectorXd declared = r.joints_to_declared(r.home());
  check(declared.allFinite(), "home in declared units not finite");
  const Eigen::VectorXd back = r.joints_from_declared(declared);
  for (int i = 0; i < r.dof(); ++i)
    check(std::abs(back[i] - r.home()[i]) <= 1e-12 * std::max(1.0, std::abs(r.home()[i])),
          "home[" + std::to_string(i) + "] " + text(r.home()[i]) + " reads back from declared units as " + text(back[i]));
  for (const Eigen::VectorXd& q : sample_joints(r)) {
    const std::vector<Eigen::Isometry3d> frames = frame_poses(r, q);
    check(frames.size() == static_cast<size_t>(r.dof()) + 1, "frame_poses: " + std::to_string(frames.size()) + " frames");
    for (size_t i = 0; i < frames.size(); ++i) check_pose(frames[i], "frame " + std::to_string(i));
    const Eigen::Isometry3d T = tool_pose(r, q);
    check_pose(T, "tool pose");
    const double from0 = r.in_frame0(T).translation().norm();
    check(from0 <= r.reach_bound() * (1 + 1e-9) + 1e-9,
          "the tool " + text(from0) + " m from frame 0, beyond the reach bound " + text(r.reach_bound()));
    check(geometric_jacobian(r, q).allFinite(), "a Jacobian with non-finite values");
  }
}

/// A small solve's options: a few children and generations, so that no input
/// makes a harness slow.
inline SolverOptions small_options(int generations = 4) {
  SolverOptions o;
  o.population = 8;
  o.parents = 2;
  o.max_generations = generations;
  return o;
}

/// The invariants of an answer: joints as check_joints says (the solver keeps
/// every limit unless options.joint_limits is off, which drops the revolute
/// joints'), errors finite and >= 0, the converged within the tolerances.
inline void check_result(const RobotModel& r, const SolverOptions& o, const Result& res, const std::string& what) {
  check_joints(r, res.joints, !o.joint_limits, what + " joints");
  check(std::isfinite(res.position_error_mm) && res.position_error_mm >= 0, what + ": position error " + text(res.position_error_mm));
  check(std::isfinite(res.orientation_error_deg) && res.orientation_error_deg >= 0,
        what + ": orientation error " + text(res.orientation_error_deg));
  check(res.generations >= 0 && res.generations <= o.max_generations, what + ": " + std::to_string(res.generations) + " generations");
  if (res.converged())
    check(res.position_error_mm <= o.tolerance_position_mm && res.orientation_error_deg <= o.tolerance_orientation_deg,
          what + ": converged outside the tolerances");
  for (const Solution& s : res.solutions) check_joints(r, s.joints, !o.joint_limits, what + " solution joints");
}

/// The robots the target and request harnesses read for (byte & 3): one in
/// mm and deg with limits (puma560), one in m and rad (panda), one with a
/// prismatic joint (scara), and one with a base, a tool, a continuous joint
/// and a prismatic joint without limits (no reach bound).
inline const RobotModel& robot_for(unsigned k) {
  static const std::vector<RobotModel> robots = [] {
    std::vector<RobotModel> v;
    for (const char* name : {"puma560", "panda", "scara"}) v.push_back(load_catalog_robot(name));
    v.push_back(parse_robot_yaml("name: rail\nconvention: modified\nunits: {length: m, angle: deg}\njoints:\n"
                                 "  - {type: revolute, a: 0.5, alpha: 0, d: 0, theta: 0, min: -170, max: 170}\n"
                                 "  - {type: prismatic, a: 0, alpha: 90, d: 0, theta: 0}\n"
                                 "  - {type: revolute, a: 0.1, alpha: -90, d: 0.2, theta: 10}\n"
                                 "base: {xyz: [1, 2, 3], zyx: [90, 0, 0]}\ntool: {xyz: [0, 0, 0.1], zyx: [0, 45, 0]}\n",
                                 "fuzz:rail"));
    return v;
  }();
  return robots[k % robots.size()];
}

}  // namespace evoik::fuzz
