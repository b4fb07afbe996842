// Poses (host/src/pose.cpp): ZYX Euler angles R = Rz(a) Ry(b) Rx(c), their
// inverse including the gimbal lock at pitch +-90 deg, and the geodesic
// rotation distance, checked against formulas written here and Eigen.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "evoik/pose.hpp"
#include "test_helpers.hpp"

namespace evoik {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// Rz(a) Ry(b) Rx(c) written out element by element.
Eigen::Matrix3d zyx_by_hand(double a, double b, double c) {
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c), sc = std::sin(c);
  Eigen::Matrix3d R;
  R << ca * cb, ca * sb * sc - sa * cc, ca * sb * cc + sa * sc,
       sa * cb, sa * sb * sc + ca * cc, sa * sb * cc - ca * sc,
           -sb,                cb * sc,                cb * cc;
  return R;
}

std::string angles_str(double a, double b, double c) {
  std::ostringstream s;
  s.precision(17);
  s << "(a, b, c) = (" << a << ", " << b << ", " << c << ") rad";
  return s.str();
}

double wrap_pi(double x) {  // into (-pi, pi]
  x = std::remainder(x, 2 * M_PI);
  return x <= -M_PI ? x + 2 * M_PI : x;
}

TEST(Zyx, RotationFromZyxIsRzRyRx) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-2 * M_PI, 2 * M_PI);
  for (int k = 0; k < 100; ++k) {
    const double a = u(rng), b = u(rng), c = u(rng);
    EXPECT_MATRIX_NEAR(rotation_from_zyx(a, b, c), zyx_by_hand(a, b, c), 1e-15) << angles_str(a, b, c);
  }
  // R(2, 0) = -sin b, one axis at a time.
  EXPECT_MATRIX_NEAR(rotation_from_zyx(0.3, 0, 0), Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-15);
  EXPECT_MATRIX_NEAR(rotation_from_zyx(0, 0.3, 0), Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix(), 1e-15);
  EXPECT_MATRIX_NEAR(rotation_from_zyx(0, 0, 0.3), Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-15);
}

TEST(Zyx, RoundTripOfRandomPrincipalAnglesGivesTheSameAngles) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> ac(-M_PI, M_PI), bb(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3);
  for (int k = 0; k < 1000; ++k) {
    const double a = ac(rng), b = bb(rng), c = ac(rng);
    const Eigen::Vector3d zyx = zyx_from_rotation(rotation_from_zyx(a, b, c));
    EXPECT_MATRIX_NEAR(zyx, Eigen::Vector3d(a, b, c), 1e-12) << angles_str(a, b, c);
  }
}

TEST(Zyx, RoundTripOfAnyAnglesGivesTheSameRotationWithAnglesInRange) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3 * M_PI, 3 * M_PI);
  for (int k = 0; k < 1000; ++k) {
    const double a = u(rng), b = u(rng), c = u(rng);
    const Eigen::Matrix3d R = rotation_from_zyx(a, b, c);
    const Eigen::Vector3d zyx = zyx_from_rotation(R);
    SCOPED_TRACE(angles_str(a, b, c));
    EXPECT_MATRIX_NEAR(rotation_from_zyx(zyx[0], zyx[1], zyx[2]), R, 1e-12);
    EXPECT_GT(zyx[0], -M_PI);
    EXPECT_LE(zyx[0], M_PI);
    EXPECT_GE(zyx[1], -M_PI / 2);
    EXPECT_LE(zyx[1], M_PI / 2);
    EXPECT_GT(zyx[2], -M_PI);
    EXPECT_LE(zyx[2], M_PI);
  }
}

TEST(Zyx, HalfTurnsAreReportedAsPlusPi) {
  // (-pi, pi]: a half turn about z is +pi whichever sign it was given with.
  for (double a : {M_PI, -M_PI}) {
    const Eigen::Vector3d zyx = zyx_from_rotation(rotation_from_zyx(a, 0, 0));
    EXPECT_NEAR(zyx[0], M_PI, 1e-12) << "a = " << a;
    EXPECT_NEAR(zyx[2], 0, 1e-12) << "a = " << a;
  }
  const Eigen::Vector3d zyx = zyx_from_rotation(rotation_from_zyx(0.5, 0.2, -M_PI));
  EXPECT_MATRIX_NEAR(zyx, Eigen::Vector3d(0.5, 0.2, M_PI), 1e-12);
}

// Gimbal lock: at b = +-90 deg only a - c (b = +90) or a + c (b = -90) is
// defined. Compare rotations, not angles; by contract c is 0 and a carries it.
class GimbalLock : public ::testing::TestWithParam<double> {};

TEST_P(GimbalLock, ExactlyAtPlusMinus90DegreesTheRotationRoundTrips) {
  const double b = GetParam();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int k = 0; k < 200; ++k) {
    const double a = u(rng), c = u(rng);
    const Eigen::Matrix3d R = rotation_from_zyx(a, b, c);
    const Eigen::Vector3d zyx = zyx_from_rotation(R);
    SCOPED_TRACE(angles_str(a, b, c) + " -> " + angles_str(zyx[0], zyx[1], zyx[2]));
    EXPECT_MATRIX_NEAR(rotation_from_zyx(zyx[0], zyx[1], zyx[2]), R, 1e-12);
    EXPECT_DOUBLE_EQ(zyx[1], b);
    EXPECT_EQ(zyx[2], 0.0);
    const double combined = b > 0 ? a - c : a + c;  // the one defined angle
    EXPECT_NEAR(wrap_pi(zyx[0] - combined), 0.0, 1e-12);
  }
}

TEST_P(GimbalLock, NearPlusMinus90DegreesTheRotationRoundTrips) {
  // 1e-7 deg from the lock, and a sweep through the branch switch.
  const double lock = GetParam();
  const double sign = lock > 0 ? 1.0 : -1.0;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (double offset : {1e-7 * kDeg, 1e-3, 1e-6, 1e-8, 2e-9, 1e-9, 5e-10, 1e-12}) {
    const double b = sign * (std::abs(lock) - offset);
    for (int k = 0; k < 100; ++k) {
      const double a = u(rng), c = u(rng);
      const Eigen::Matrix3d R = rotation_from_zyx(a, b, c);
      const Eigen::Vector3d zyx = zyx_from_rotation(R);
      SCOPED_TRACE(angles_str(a, b, c) + " -> " + angles_str(zyx[0], zyx[1], zyx[2]));
      // Within 1e-12 rad of the lock (|cos b| <= 1e-12) the rotation is treated as
      // locked (c = 0), which costs up to about 2 |cos b| rad; elsewhere the round
      // trip is exact to rounding (with the lock at 1e-9, 2e-9 rad: robot files
      // written by the URDF converter missed its 1e-9 check).
      const double tol = offset <= 1e-12 ? 2.5 * offset + 1e-12 : 1e-12;
      EXPECT_LE(rotation_distance(rotation_from_zyx(zyx[0], zyx[1], zyx[2]), R), tol) << "offset " << offset;
      EXPECT_NEAR(zyx[1], b, 1e-8);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Pitch, GimbalLock, ::testing::Values(M_PI / 2, -M_PI / 2),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return std::string(info.param > 0 ? "plus90" : "minus90");
                         });

TEST(Zyx, PoseFromXyzZyx) {
  const Eigen::Isometry3d T = pose_from_xyz_zyx(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.4, -0.5, 0.6));
  EXPECT_MATRIX_NEAR(T.translation(), Eigen::Vector3d(0.1, -0.2, 0.3), 0.0);
  EXPECT_MATRIX_NEAR(T.linear(), zyx_by_hand(0.4, -0.5, 0.6), 1e-15);
  EXPECT_MATRIX_NEAR(T.matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1), 0.0);
}

// ---------------------------------------------------------------------------
// rotation_distance: the geodesic angle, against Eigen::AngleAxisd.

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d random_axis(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(RotationDistance, EqualsAngleAxisAngleOfTheRelativeRotation) {
  std::mt19937_64 rng(6);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Matrix3d A = random_rotation(rng), B = random_rotation(rng);
    const double expected = Eigen::AngleAxisd(A * B.transpose()).angle();
    EXPECT_NEAR(rotation_distance(A, B), expected, 1e-12);
    EXPECT_NEAR(rotation_distance(B, A), expected, 1e-12) << "symmetric";
  }
}

TEST(RotationDistance, KnownAnglesIncludingNearZeroAndNearPi) {
  std::mt19937_64 rng(7);
  for (double angle : {0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.5, 1.0, M_PI / 2, 2.5, M_PI - 1e-3, M_PI - 1e-6, M_PI - 1e-8, M_PI}) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Matrix3d A = random_rotation(rng);
      const Eigen::Matrix3d B = Eigen::AngleAxisd(angle, random_axis(rng)).toRotationMatrix() * A;
      // Relative precision near 0, absolute near pi, where the angle is badly
      // conditioned in the matrix entries (d angle / d entry ~ 1/sqrt(pi - angle)).
      const double tol = angle < 1e-3 ? 1e-9 * angle + 1e-15 : (angle > M_PI - 1e-5 ? 2e-8 : 1e-12);
      EXPECT_NEAR(rotation_distance(A, B), angle, tol) << "angle " << angle;
      EXPECT_NEAR(rotation_distance(A, B), Eigen::AngleAxisd(B * A.transpose()).angle(), tol) << "angle " << angle;
    }
  }
  EXPECT_EQ(rotation_distance(Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()), 0.0);
}

TEST(RotationDistance, IsInZeroToPi) {
  std::mt19937_64 rng(8);
  for (int k = 0; k < 200; ++k) {
    const double d = rotation_distance(random_rotation(rng), random_rotation(rng));
    EXPECT_GE(d, 0.0);
    EXPECT_LE(d, M_PI);
  }
}

// Interpolation between two poses, checked by what a geodesic path is rather
// than by the formula: positions equally spaced on the segment, the angle from
// a growing as t times the whole angle and the angle to b as (1 - t) times it
// (rotation_distance: an atan2 of the relative rotation, not slerp), the ends
// exact; the step count the fewest that keep each step within both bounds.
TEST(InterpolatePose, IsTheGeodesicWithExactEnds) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-M_PI, M_PI), x(-2, 2);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Isometry3d a = pose_from_xyz_zyx({x(rng), x(rng), x(rng)}, {u(rng), u(rng) / 2, u(rng)});
    // (the last trials: half turns and nearly so, where q and -q's arcs are nearly the same length)
    const Eigen::Isometry3d b = trial < 190 ? pose_from_xyz_zyx({x(rng), x(rng), x(rng)}, {u(rng), u(rng) / 2, u(rng)})
                                            : Eigen::Isometry3d(a * Eigen::AngleAxisd(M_PI - (trial - 190) * 1e-3, Eigen::Vector3d(1, 2, 3).normalized()));
    const double theta = rotation_distance(a.linear(), b.linear()), length = (b.translation() - a.translation()).norm();
    EXPECT_TRUE(interpolate_pose(a, b, 0).isApprox(a, 0)) << "t = 0 is a, exactly";
    EXPECT_TRUE(interpolate_pose(a, b, 1).isApprox(b, 0)) << "t = 1 is b, exactly";
    for (const double t : {0.1, 0.25, 0.5, 0.7, 0.999}) {
      const Eigen::Isometry3d T = interpolate_pose(a, b, t);
      EXPECT_NEAR((T.translation() - a.translation()).norm(), t * length, 1e-12) << "trial " << trial << ", t " << t;
      EXPECT_NEAR((b.translation() - T.translation()).norm(), (1 - t) * length, 1e-12) << "trial " << trial << ", t " << t;
      EXPECT_NEAR(rotation_distance(a.linear(), T.linear()), t * theta, 1e-9) << "trial " << trial << ", t " << t << ", angle " << theta;
      EXPECT_NEAR(rotation_distance(T.linear(), b.linear()), (1 - t) * theta, 1e-9) << "trial " << trial << ", t " << t << ", angle " << theta;
      EXPECT_TRUE(rotation_problem(T.linear()).empty()) << rotation_problem(T.linear());
    }
  }
}

TEST(InterpolatePose, StepsAreTheFewestWithinBothBounds) {
  const Eigen::Isometry3d a = pose_from_xyz_zyx({0, 0, 0}, {0, 0, 0});
  const Eigen::Isometry3d b = pose_from_xyz_zyx({0.3, 0.4, 0}, {0, 0, 90 * kDeg});  // 0.5 m and 90 deg
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(interpolation_steps(a, b, 0.1, inf), 5);
  EXPECT_EQ(interpolation_steps(a, b, 0.11, inf), 5);
  EXPECT_EQ(interpolation_steps(a, b, 0.125, inf), 4) << "0.5 / 0.125 = 4 steps of exactly the bound";
  EXPECT_EQ(interpolation_steps(a, b, inf, 10 * kDeg), 9);
  // 90 degrees that rotation_distance measures a rounding above pi/2 (ZYX 180,180,0 to 90,180,0, as a review found)
  const Eigen::Isometry3d c = pose_from_xyz_zyx({0, 0, 0}, {M_PI, M_PI, 0}), d = pose_from_xyz_zyx({0, 0, 0}, {M_PI / 2, M_PI, 0});
  EXPECT_NEAR(rotation_distance(c.linear(), d.linear()), M_PI / 2, 1e-15);
  EXPECT_EQ(interpolation_steps(c, d, inf, 10 * kDeg), 9) << "not 10 steps of 9 degrees";
  EXPECT_EQ(interpolation_steps(a, b, 0.1, 10 * kDeg), 9) << "the finer of the two";
  EXPECT_EQ(interpolation_steps(a, b, inf, inf), 1);
  EXPECT_EQ(interpolation_steps(a, a, 1e-9, 1e-9), 1) << "the same pose: one step";
  EXPECT_NEAR(interpolation_steps(a, b, 1e-300, inf), 5e299, 5e288) << "more steps than an integer holds, as a double";
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI), x(-2, 2), bound(0.01, 1);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Isometry3d p = pose_from_xyz_zyx({x(rng), x(rng), x(rng)}, {u(rng), u(rng) / 2, u(rng)});
    const Eigen::Isometry3d q = pose_from_xyz_zyx({x(rng), x(rng), x(rng)}, {u(rng), u(rng) / 2, u(rng)});
    const double L = bound(rng), A = bound(rng);
    const double k = interpolation_steps(p, q, L, A);
    const double length = (q.translation() - p.translation()).norm(), theta = rotation_distance(p.linear(), q.linear());
    for (double j = 0; j < k; ++j) {
      const Eigen::Isometry3d s = interpolate_pose(p, q, j / k), e = interpolate_pose(p, q, (j + 1) / k);
      ASSERT_LE((e.translation() - s.translation()).norm(), L * (1 + 1e-9)) << "trial " << trial << ", step " << j << " of " << k;
      ASSERT_LE(rotation_distance(s.linear(), e.linear()), A * (1 + 1e-9)) << "trial " << trial << ", step " << j << " of " << k;
    }
    if (k > 1) {
      EXPECT_TRUE(length / (k - 1) > L || theta / (k - 1) > A) << "trial " << trial << ": " << k - 1 << " steps would do";
    }
  }
}

}  // namespace
}  // namespace evoik
