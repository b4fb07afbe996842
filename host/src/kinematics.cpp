#include "evoik/kinematics.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "evoik/errors.hpp"
#include "evoik/pose.hpp"

namespace evoik {

namespace {

/// T <- T * A_j(q): the D-H transform of joint j applied to T's columns
/// (x, y, z of its rotation), as a product of the elementary rotations and
/// translations with their zeros and ones left out. Written out, not as
/// Eigen products of four transforms: a fifth of the operations, and the
/// solver measures every float answer with it (tests/test_kinematics.cpp
/// checks it against the 4x4 matrices multiplied out).
void apply_joint(Eigen::Isometry3d& T, DhConvention convention, const Joint& j, double q) {
  const bool prismatic = j.type == JointType::Prismatic;
  const double theta = theta_offset(j) + (prismatic ? 0.0 : q);
  const double d = j.d + (prismatic ? q : 0.0);
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(j.alpha), sa = std::sin(j.alpha);
  auto R = T.linear();
  const Eigen::Vector3d X = R.col(0), Y = R.col(1), Z = R.col(2);
  if (convention == DhConvention::Standard) {  // Rz(theta) Tz(d) Tx(a) Rx(alpha)
    const Eigen::Vector3d X1 = ct * X + st * Y, Y1 = ct * Y - st * X;
    R.col(0) = X1;
    R.col(1) = ca * Y1 + sa * Z;
    R.col(2) = ca * Z - sa * Y1;
    T.translation() += d * Z + j.a * X1;
  } else {  // Rx(alpha) Tx(a) Rz(theta) Tz(d)
    const Eigen::Vector3d Y1 = ca * Y + sa * Z, Z1 = ca * Z - sa * Y;
    R.col(0) = ct * X + st * Y1;
    R.col(1) = ct * Y1 - st * X;
    R.col(2) = Z1;
    T.translation() += j.a * X + d * Z1;
  }
}

void check_size(const RobotModel& robot, const Eigen::VectorXd& q) {
  robot.check_count(q);
  if (!q.allFinite()) throw InputError("robot '" + robot.name() + "': expected finite joint values");
}

}  // namespace

std::vector<Eigen::Isometry3d> frame_poses(const RobotModel& robot, const Eigen::VectorXd& q) {
  check_size(robot, q);
  std::vector<Eigen::Isometry3d> T(static_cast<size_t>(robot.dof()) + 1);
  T[0] = robot.T_base_0();
  for (int i = 0; i < robot.dof(); ++i) {
    T[static_cast<size_t>(i) + 1] = T[static_cast<size_t>(i)];
    apply_joint(T[static_cast<size_t>(i) + 1], robot.convention(), robot.joint(i), q[i]);
  }
  return T;
}

Eigen::Isometry3d tool_pose(const RobotModel& robot, const Eigen::VectorXd& q) {
  check_size(robot, q);  // frame_poses' last frame, without the others
  Eigen::Isometry3d T = robot.T_base_0();
  for (int i = 0; i < robot.dof(); ++i) apply_joint(T, robot.convention(), robot.joint(i), q[i]);
  return T * robot.T_flange_tool();
}

Eigen::MatrixXd geometric_jacobian(const RobotModel& robot, const Eigen::VectorXd& q) { return tool_pose_and_jacobian(robot, q).second; }

std::pair<Eigen::Isometry3d, Eigen::MatrixXd> tool_pose_and_jacobian(const RobotModel& robot, const Eigen::VectorXd& q) {
  const std::vector<Eigen::Isometry3d> T = frame_poses(robot, q);
  const Eigen::Isometry3d tool = T.back() * robot.T_flange_tool();
  const Eigen::Vector3d p_tool = tool.translation();
  Eigen::MatrixXd J(6, robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    // Standard D-H: joint i moves about z of frame i-1. Modified (Craig): about z of frame i.
    const Eigen::Isometry3d& F =
        robot.convention() == DhConvention::Standard ? T[static_cast<size_t>(i)] : T[static_cast<size_t>(i) + 1];
    const Eigen::Vector3d z = F.linear().col(2);
    if (robot.joint(i).type == JointType::Revolute) {
      J.col(i) << z.cross(p_tool - F.translation()), z;
    } else {
      J.col(i) << z, Eigen::Vector3d::Zero();
    }
  }
  return {tool, J};
}

namespace {
/// The min(6, n) largest singular values of the geometric Jacobian at q, largest first.
Eigen::VectorXd jacobian_singular_values(const RobotModel& robot, const Eigen::VectorXd& q) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(geometric_jacobian(robot, q)).singularValues();
  return s.head(std::min<Eigen::Index>(6, robot.dof()));
}
}  // namespace

double manipulability(const RobotModel& robot, const Eigen::VectorXd& q) { return jacobian_singular_values(robot, q).prod(); }

double isotropy(const RobotModel& robot, const Eigen::VectorXd& q) {
  const Eigen::VectorXd s = jacobian_singular_values(robot, q);
  return s[0] > 0 ? s[s.size() - 1] / s[0] : 0.0;
}

double orientation_error_deg(const Eigen::Matrix3d& R, const Eigen::Matrix3d& target, Orientation o) {
  if (o == Orientation::None) return 0.0;
  if (o == Orientation::ZAxis) {
    const Eigen::Vector3d z = R.col(2), zt = target.col(2);
    return std::atan2(z.cross(zt).norm(), z.dot(zt)) * 180.0 / M_PI;
  }
  return rotation_distance(R, target) * 180.0 / M_PI;
}

std::pair<double, double> pose_errors(const Eigen::Isometry3d& T, const Eigen::Isometry3d& target, Orientation o) {
  return {(T.translation() - target.translation()).norm() * 1000.0, orientation_error_deg(T.linear(), target.linear(), o)};
}

Eigen::VectorXd nearest_turns(const RobotModel& robot, const Eigen::VectorXd& reference, Eigen::VectorXd q, double slack_rad,
                              TurnJoints which) {
  check_size(robot, q);
  check_size(robot, reference);
  const double turn = 2.0 * M_PI;
  for (int j = 0; j < robot.dof(); ++j) {
    const Joint& jt = robot.joint(j);
    if (jt.type != JointType::Revolute || (!jt.limited && which == TurnJoints::Limited)) continue;
    // q within limits narrower than a turn (with the slack): no other turn fits
    if (jt.limited && jt.max - jt.min + 2 * slack_rad < turn && q[j] >= jt.min && q[j] <= jt.max) continue;
    // the value nearest the reference, limits aside
    double c = q[j] + turn * std::round((reference[j] - q[j]) / turn);
    if (jt.limited) {  // then the fewest whole turns back within them
      const double lo = jt.min - slack_rad, hi = jt.max + slack_rad;
      if (c > hi) c -= turn * std::ceil((c - hi) / turn);
      if (c < lo) c += turn * std::ceil((lo - c) / turn);
      if (!(c >= lo && c <= hi)) continue;  // a range narrower than a turn: only q itself
      c = std::clamp(c, jt.min, jt.max);
    }
    if (std::abs(c - reference[j]) < std::abs(q[j] - reference[j])) q[j] = c;
  }
  return q;
}

}  // namespace evoik
