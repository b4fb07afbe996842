#include "evoik/pose.hpp"

#include <sstream>

#include <algorithm>
#include <cmath>

#include "evoik/errors.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik {

Eigen::Matrix3d rotation_from_zyx(double a, double b, double c) {
  return (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(c, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d zyx_from_rotation(const Eigen::Matrix3d& R) {
  // R = Rz(a) Ry(b) Rx(c): R(2,0) = -sin b, R(1,0)/R(0,0) = tan a, R(2,1)/R(2,2) = tan c.
  const double sb = std::clamp(-R(2, 0), -1.0, 1.0);
  const double cb = std::hypot(R(0, 0), R(1, 0));
  const double b = std::atan2(sb, cb);
  double a, c;
  if (cb > 1e-12) {  // (the lock branch errs by up to 2 cb rad)
    a = std::atan2(R(1, 0), R(0, 0));
    // c from Rx(c) = Ry(b)^T Rz(a)^T R (its row 1 is (0, cos c, -sin c)), not from
    // R(2,1), R(2,2) = cos b (sin c, cos c): near the gimbal lock those are tiny and
    // a and c would carry independent rounding errors of order eps / cos b.
    const double sa = std::sin(a), ca = std::cos(a);
    c = std::atan2(sa * R(0, 2) - ca * R(1, 2), ca * R(1, 1) - sa * R(0, 1));
  } else {
    // Gimbal lock: only a - c (b = +90deg) or a + c (b = -90deg) is defined; put it in a.
    c = 0.0;
    a = std::atan2(-R(0, 1), R(1, 1));
  }
  auto wrap = [](double x) { return x <= -M_PI ? x + 2 * M_PI : x; };
  return {wrap(a), b, wrap(c)};
}

Eigen::Isometry3d pose_from_xyz_zyx(const Eigen::Vector3d& xyz, const Eigen::Vector3d& zyx) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_zyx(zyx[0], zyx[1], zyx[2]);
  T.translation() = xyz;
  return T;
}

double rotation_distance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  const Eigen::Matrix3d E = A * B.transpose();
  const Eigen::Vector3d v(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
  return std::atan2(0.5 * v.norm(), 0.5 * (E.trace() - 1.0));
}

Eigen::Isometry3d interpolate_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t) {
  if (t <= 0) return a;
  if (t >= 1) return b;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = a.translation() + t * (b.translation() - a.translation());
  // (Eigen's slerp takes the shorter of q and -q's arcs)
  T.linear() = Eigen::Quaterniond(a.linear()).slerp(t, Eigen::Quaterniond(b.linear())).normalized().toRotationMatrix();
  return T;
}

double interpolation_steps(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double max_length_m, double max_angle_rad) {
  const double length = (b.translation() - a.translation()).norm(), angle = rotation_distance(a.linear(), b.linear());
  // (a bound of infinity asks for one step: length / inf is 0). A ratio a rounding above a whole number is that number:
  // 90 degrees measured as pi/2 + 2e-16 in steps of 10 took 10 steps of 9 degrees (a review)
  const auto steps = [](double ratio) { return std::ceil(ratio * (1 - 1e-12)); };
  return std::max({1.0, steps(length / max_length_m), steps(angle / max_angle_rad)});
}

std::string rotation_problem(const Eigen::Matrix3d& R) {
  if (!R.allFinite()) return "expected a rotation, found non-finite values";
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = R.determinant();
  if (off <= 1e-6 && det > 0) return "";
  detail::TextStream s;
  s << "expected a rotation (orthonormal, determinant +1), found |R^T R - I| = " << off << " and det R = " << det;
  return s.str();
}

std::string bottom_row_problem(const Eigen::Matrix4d& T) {
  const Eigen::RowVector4d row = T.row(3);
  if ((row - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= 1e-9) return "";
  // (each value as it is: 6 digits showed 1 + 2e-9 as the 1 expected)
  std::string s = "expected a bottom row of (0, 0, 0, 1), found (" + shortest_text(row[0]) + ", " + shortest_text(row[1]) +
                  ", " + shortest_text(row[2]) + ", " + shortest_text(row[3]) + ")";
  // a translation where the zeros belong, and the 1 in its place: a transposed pose
  if (row.head<3>().cwiseAbs().maxCoeff() > 1e-9 && std::abs(row[3] - 1) <= 1e-9)
    s += ": a transposed matrix (row-major storage read as column-major)?";
  return s;
}

Eigen::Quaterniond positive_quaternion(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace evoik
