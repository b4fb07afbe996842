#pragma once
// Poses: a position and a rotation. Euler angles are for input and output only:
// ZYX, R = Rz(a) * Ry(b) * Rx(c), which is the (phi_r, phi_p, phi_y) triple of
// the paper's Table II.
#include <Eigen/Geometry>

#include "evoik/detail/eigen_abi.hpp"
#include <string>

namespace evoik {

/// R = Rz(a) Ry(b) Rx(c), angles in radians.
Eigen::Matrix3d rotation_from_zyx(double a, double b, double c);
/// Inverse of rotation_from_zyx: b in [-pi/2, pi/2], a and c in (-pi, pi].
/// At |b| = pi/2 (gimbal lock) c is set to 0 and a carries the whole rotation.
Eigen::Vector3d zyx_from_rotation(const Eigen::Matrix3d& R);

/// Pose from x, y, z (metres) and ZYX angles (radians).
Eigen::Isometry3d pose_from_xyz_zyx(const Eigen::Vector3d& xyz, const Eigen::Vector3d& zyx);

/// The unit quaternion of a rotation with w >= 0 (q and -q are the same
/// rotation: this one is what evoik prints).
Eigen::Quaterniond positive_quaternion(const Eigen::Matrix3d& R);

/// Geodesic angle between two rotations (radians, in [0, pi]).
double rotation_distance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B);

/// The pose a fraction t in [0, 1] of the way from a to b: the position along
/// the straight line, the rotation along the shortest arc (slerp: a constant
/// angular speed about one axis). t = 0 and t = 1 give a and b exactly.
Eigen::Isometry3d interpolate_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t);

/// The steps (at least 1) that take a to b by interpolate_pose at t = j / steps
/// with no step longer than `max_length_m` in position nor `max_angle_rad` in
/// rotation (rotation_distance), to a relative 1e-12 (a distance that is a whole
/// number of bounds, measured a rounding above, is that number of steps);
/// either bound may be infinity (not bounded),
/// both must be above 0. A double: two far poses and fine bounds need more
/// steps than an integer holds (the caller bounds them).
double interpolation_steps(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double max_length_m, double max_angle_rad);

/// What keeps R from being a rotation ("expected a rotation (orthonormal, determinant +1), found ..."), allowing
/// 1e-6 of rounding; empty for a rotation. A scaled, sheared or mirrored "pose" is not one.
std::string rotation_problem(const Eigen::Matrix3d& R);

/// What keeps T's bottom row from being (0, 0, 0, 1), allowing 1e-9 ("expected a bottom row of (0, 0, 0, 1), found
/// ..."); empty where it is. An Isometry3d built from a transposed 4x4 matrix holds a rotation (R^T is one) with
/// the translation in its bottom row.
std::string bottom_row_problem(const Eigen::Matrix4d& T);

}  // namespace evoik
