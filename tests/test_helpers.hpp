#pragma once
// Assertions that print both sides and the difference on failure.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdlib>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "evoik/backend.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_model.hpp"

namespace evoik::test {

/// The orientation error SolverOptions::orientation asks for, in double
/// (evoik::orientation_error_deg: the geodesic angle, the angle between the
/// tool's and the target's z axes, or none).
inline double reference_orientation_error_deg(const Eigen::Isometry3d& T, const Eigen::Isometry3d& target, Orientation o) {
  return orientation_error_deg(T.linear(), target.linear(), o);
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
