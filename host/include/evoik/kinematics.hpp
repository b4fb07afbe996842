#pragma once
// Double-precision reference kinematics: the ground truth that the solver's
// kernels (both backends) are tested against, and that measures a float
// backend's answers. SI units throughout. Each D-H transform is applied to
// the frame's columns, its elementary rotations and translations multiplied
// out; tests/test_kinematics.cpp checks the frames against the 4x4 D-H
// matrices multiplied element by element.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <utility>
#include <vector>

#include "evoik/backend.hpp"
#include "evoik/robot_model.hpp"

namespace evoik {

/// A joint's theta offset (rad) as the kinematics take it: within half a turn,
/// the same angle (the remainder by 2 pi, in long double where |theta| > pi,
/// so that -1e5 rad keeps its digits in theta + q; a float kernel's sum lost
/// the joint's value). Offsets within half a turn are themselves.
inline double theta_offset(const Joint& j) {
  constexpr long double kPi = 3.14159265358979323846264338327950288L;
  return std::abs(j.theta) <= static_cast<double>(kPi) ? j.theta
                                                       : static_cast<double>(std::remainder(static_cast<long double>(j.theta), 2 * kPi));
}

/// T_base_i for i = 0..n: element 0 is the D-H table's frame 0 (robot.T_base_0(),
/// the identity unless the robot has a base), element i the frame after joint
/// i's D-H transform. Throws InputError on a size mismatch.
std::vector<Eigen::Isometry3d> frame_poses(const RobotModel& robot, const Eigen::VectorXd& q);

/// T_base_tool = T_base_0 * T_0_n * T_flange_tool.
Eigen::Isometry3d tool_pose(const RobotModel& robot, const Eigen::VectorXd& q);

/// Geometric Jacobian of the tool point in the base frame, 6 x n: rows 0-2 the
/// linear velocity (m per rad or m per m), rows 3-5 the angular velocity.
Eigen::MatrixXd geometric_jacobian(const RobotModel& robot, const Eigen::VectorXd& q);
/// tool_pose and geometric_jacobian at q from one pass along the chain.
std::pair<Eigen::Isometry3d, Eigen::MatrixXd> tool_pose_and_jacobian(const RobotModel& robot, const Eigen::VectorXd& q);

/// Yoshikawa's manipulability at q: the product of the min(6, n) largest
/// singular values of geometric_jacobian (SI rows: m and rad per joint unit),
/// that is sqrt(det(J J^T)) for n >= 6; 0 at a singularity.
double manipulability(const RobotModel& robot, const Eigen::VectorXd& q);
/// The inverse condition number at q: the smallest of the min(6, n) largest
/// singular values of geometric_jacobian over the largest, in [0, 1] (1: the
/// tool moves equally well every way; 0 at a singularity).
double isotropy(const RobotModel& robot, const Eigen::VectorXd& q);

/// The orientation error of rotation R against a target's, in degrees, as
/// SolverOptions::orientation asks: the geodesic angle (Full), the angle
/// between the two z axes (ZAxis), 0 (None).
double orientation_error_deg(const Eigen::Matrix3d& R, const Eigen::Matrix3d& target, Orientation o);

/// The errors of tool pose T at a target as the solver measures them: the
/// distance in mm, and orientation_error_deg for `o`.
std::pair<double, double> pose_errors(const Eigen::Isometry3d& T, const Eigen::Isometry3d& target, Orientation o);

/// Which revolute joints nearest_turns moves by whole turns.
enum class TurnJoints {
  All,      ///< continuous ones too, by any number of turns (a path unwinds them)
  Limited,  ///< limited ones only: continuous ones keep their value, in (-pi, pi] as the solver answers
};

/// `q` with its revolute joints moved by whole turns (the same pose) to lie
/// nearest `reference`: a continuous joint by any number of turns (with
/// TurnJoints::All); a limited one to its value nearest the reference within
/// the limits, where a value past a limit by at most slack_rad counts as at
/// the limit (and is clamped to it: an answer found a hair beyond the other
/// side of a turn). In closed form, so limits of many turns cost no more. A
/// joint is moved only where that brings it nearer; prismatic joints are left
/// as they are. Whole turns change the pose only by rounding: measure again.
Eigen::VectorXd nearest_turns(const RobotModel& robot, const Eigen::VectorXd& reference, Eigen::VectorXd q, double slack_rad = 0,
                              TurnJoints which = TurnJoints::All);

}  // namespace evoik
