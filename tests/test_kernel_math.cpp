// The kernels' per-child math (kernels/evk_math.h, evk_common.h) compiled as
// C++ (host/src/kernel_math.hpp: evoik::kern::d in double, ::f in float),
// checked against the Eigen reference and Eigen's decompositions.
//
// Kernel units: joints rad (revolute) / mm (prismatic), positions mm, rotations
// row-major. evk_fk_jacobian is in "scaled" units: rows mm and deg, per joint
// unit deg (revolute) or mm (prismatic), column-major J[6 * c + r].
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
#include "evoik/threads_backend.hpp"
#include "kernel_math.hpp"
#include "kernel_pack.hpp"
#include "test_helpers.hpp"

namespace evoik {
namespace {

constexpr double kDeg = M_PI / 180.0;

using test::random_joints;

/// SI joints -> kernel units (rad, mm).
template <typename Real>
std::vector<Real> kernel_joints(const RobotModel& r, const Eigen::VectorXd& q) {
  std::vector<Real> k(static_cast<size_t>(r.dof()));
  for (int j = 0; j < r.dof(); ++j) k[static_cast<size_t>(j)] = static_cast<Real>(q[j] * kern::to_kernel_unit(r, j));
  return k;
}

/// A kernel frame as an Isometry in metres.
template <typename Frame>
Eigen::Isometry3d to_iso(const Frame& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) X.linear()(i, j) = static_cast<double>(T.r[3 * i + j]);
    X.translation()[i] = static_cast<double>(T.p[i]) * 1e-3;
  }
  return X;
}

/// The reference Jacobian (SI) converted to the kernel's scaled units.
Eigen::MatrixXd scaled_reference_jacobian(const RobotModel& r, const Eigen::VectorXd& q) {
  Eigen::MatrixXd J = geometric_jacobian(r, q);
  for (int c = 0; c < r.dof(); ++c) {
    if (r.joint(c).type == JointType::Revolute) {
      J.col(c).head<3>() *= 1000.0 * kDeg;  // m/rad -> mm/deg
      // angular rows: rad/rad = deg/deg
    } else {
      // linear rows: m/m = mm/mm; angular rows are zero (deg/mm)
      J.col(c).tail<3>() *= (180.0 / M_PI) / 1000.0;
    }
  }
  return J;
}

template <typename Real>
Eigen::MatrixXd from_column_major(const std::vector<Real>& J, int rows, int cols) {
  Eigen::MatrixXd M(rows, cols);
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < rows; ++r) M(r, c) = static_cast<double>(J[static_cast<size_t>(rows * c + r)]);
  return M;
}

class KernelFk : public ::testing::TestWithParam<std::string> {};

TEST_P(KernelFk, DoubleFkAndJacobianEqualTheEigenReference) {
  const RobotModel r = load_catalog_robot(GetParam());
  const std::vector<double> blob = kern::robot_blob<double>(r);
  const int modified = r.convention() == DhConvention::Modified;
  std::mt19937_64 rng(21);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = k == 0 ? r.home() : random_joints(r, rng);
    SCOPED_TRACE("q = [" + std::to_string(k) + "]");
    const std::vector<double> qk = kernel_joints<double>(r, q);
    kern::d::evk_frame T;
    kern::d::evk_fk(blob.data(), r.dof(), modified, qk.data(), &T);
    EXPECT_POSE_NEAR(to_iso(T), tool_pose(r, q), 1e-12, 1e-12);

    std::vector<double> J(static_cast<size_t>(6 * r.dof()));
    kern::d::evk_frame TJ;
    kern::d::evk_fk_jacobian(blob.data(), r.dof(), modified, qk.data(), &TJ, J.data());
    EXPECT_POSE_NEAR(to_iso(TJ), tool_pose(r, q), 1e-12, 1e-12);
    EXPECT_MATRIX_NEAR(from_column_major(J, 6, r.dof()), scaled_reference_jacobian(r, q), 1e-9);
  }
}

TEST_P(KernelFk, FloatFkAndJacobianAreCloseToTheEigenReference) {
  const RobotModel r = load_catalog_robot(GetParam());
  const std::vector<float> blob = kern::robot_blob<float>(r);
  const int modified = r.convention() == DhConvention::Modified;
  std::mt19937_64 rng(22);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random_joints(r, rng);
    const std::vector<float> qk = kernel_joints<float>(r, q);
    kern::f::evk_frame T;
    kern::f::evk_fk(blob.data(), r.dof(), modified, qk.data(), &T);
    // float: ~1e-7 relative per operation over reaches of up to 3 m
    EXPECT_POSE_NEAR(to_iso(T), tool_pose(r, q), 5e-6, 5e-6) << "sample " << k;
    std::vector<float> J(static_cast<size_t>(6 * r.dof()));
    kern::f::evk_frame TJ;
    kern::f::evk_fk_jacobian(blob.data(), r.dof(), modified, qk.data(), &TJ, J.data());
    // linear rows ~ reach * pi/180 ~ 50 mm/deg at most
    EXPECT_MATRIX_NEAR(from_column_major(J, 6, r.dof()), scaled_reference_jacobian(r, q), 2e-4) << "sample " << k;
  }
}

TEST_P(KernelFk, NumericJacobianOfEq4IsCloseToTheAnalyticOne) {
  // Forward differences with a 0.01 deg / 0.01 mm step: first-order accurate.
  const RobotModel r = load_catalog_robot(GetParam());
  const std::vector<double> blob = kern::robot_blob<double>(r);
  const int modified = r.convention() == DhConvention::Modified;
  std::mt19937_64 rng(23);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = random_joints(r, rng);
    const std::vector<double> qk = kernel_joints<double>(r, q);
    std::vector<double> Jn(static_cast<size_t>(6 * r.dof()));
    kern::d::evk_frame T;
    kern::d::evk_fk_numeric_jacobian(blob.data(), r.dof(), modified, qk.data(), &T, Jn.data());
    EXPECT_POSE_NEAR(to_iso(T), tool_pose(r, q), 1e-12, 1e-12);
    EXPECT_MATRIX_NEAR(from_column_major(Jn, 6, r.dof()), scaled_reference_jacobian(r, q), 1e-2) << "sample " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Catalog, KernelFk, ::testing::ValuesIn(catalog_names()),
                         test::StringParamName());

TEST(KernelFk, PrismaticAndToolRobotInBothConventions) {
  // RPRPR with offsets, a continuous joint and a rotated tool.
  for (const char* convention : {"standard", "modified"}) {
    const RobotModel r = parse_robot_yaml(std::string("name: rprpr\nconvention: ") + convention +
                                              "\nunits: {length: mm, angle: deg}\njoints:\n"
                                              "  - {type: revolute,  a: 120, alpha: -90, d: 300, theta: 15, min: -170, max: 170}\n"
                                              "  - {type: prismatic, a: 40,  alpha: 90,  d: 200, theta: -30, min: -150, max: 250}\n"
                                              "  - {type: revolute,  a: 250, alpha: 45,  d: -60, theta: 0}\n"
                                              "  - {type: prismatic, a: 0,   alpha: -90, d: 80,  theta: 90, min: 0, max: 300}\n"
                                              "  - {type: revolute,  a: 30,  alpha: 0,   d: 90,  theta: 10, min: -180, max: 180}\n"
                                              "tool: {xyz: [10, -20, 55], zyx: [30, -20, 10]}\n",
                                          "rprpr");
    const std::vector<double> blob = kern::robot_blob<double>(r);
    const int modified = r.convention() == DhConvention::Modified;
    std::mt19937_64 rng(24);
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd q = random_joints(r, rng);
      const std::vector<double> qk = kernel_joints<double>(r, q);
      std::vector<double> J(30);
      kern::d::evk_frame T;
      kern::d::evk_fk_jacobian(blob.data(), r.dof(), modified, qk.data(), &T, J.data());
      EXPECT_POSE_NEAR(to_iso(T), tool_pose(r, q), 1e-12, 1e-12) << convention;
      EXPECT_MATRIX_NEAR(from_column_major(J, 6, 5), scaled_reference_jacobian(r, q), 1e-9) << convention;
    }
  }
}

// ---------------------------------------------------------------------------
// evk_log_rotation: rotation vector of a row-major rotation matrix.

template <typename Real>
std::array<Real, 9> row_major(const Eigen::Matrix3d& R) {
  std::array<Real, 9> m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[static_cast<size_t>(3 * i + j)] = static_cast<Real>(R(i, j));
  return m;
}

Eigen::Vector3d random_axis(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Eigen::Matrix3d exp_rotation(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  return angle == 0 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

class LogRotation : public ::testing::TestWithParam<double> {};

TEST_P(LogRotation, DoubleEqualsEigenAngleAxis) {
  const double angle = GetParam();
  std::mt19937_64 rng(31);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d axis = random_axis(rng);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    const auto m = row_major<double>(R);
    double w[3];
    const double got_angle = kern::d::evk_log_rotation(m.data(), w);
    const Eigen::Vector3d wv(w[0], w[1], w[2]);
    SCOPED_TRACE("angle " + std::to_string(angle) + ", axis " + std::to_string(axis.x()) + " " + std::to_string(axis.y()) +
                 " " + std::to_string(axis.z()));
    // Near pi the angle is ill-conditioned in the entries (~ eps / (pi - angle)
    // in the axis, ~ sqrt(eps) in the angle at exactly pi).
    const double tol = angle > M_PI - 1e-3 ? 2e-8 : 1e-12;
    EXPECT_NEAR(got_angle, angle, tol);
    EXPECT_NEAR(wv.norm(), angle, tol);
    if (angle < M_PI - 1e-9) {
      const Eigen::AngleAxisd ref(R);
      EXPECT_MATRIX_NEAR(wv, ref.angle() * ref.axis(), angle > M_PI - 1e-3 ? 1e-7 : 1e-12);
    }
    // In every case exp(w) gives R back (at exactly pi, w and -w both do).
    EXPECT_MATRIX_NEAR(exp_rotation(wv), R, angle > M_PI - 1e-3 ? 1e-7 : 1e-12);
  }
}

TEST_P(LogRotation, FloatIsCloseToEigenAngleAxis) {
  const double angle = GetParam();
  std::mt19937_64 rng(32);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d axis = random_axis(rng);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    const auto m = row_major<float>(R);
    float w[3];
    const float got_angle = kern::f::evk_log_rotation(m.data(), w);
    const Eigen::Vector3d wv(w[0], w[1], w[2]);
    EXPECT_TRUE(std::isfinite(got_angle) && wv.allFinite()) << "angle " << angle;
    // float near pi: the rounding of R to float alone moves the angle by ~sqrt(6e-8)
    const double tol = angle > M_PI - 1e-2 ? 1e-3 : 1e-5;
    EXPECT_NEAR(got_angle, angle, tol) << "angle " << angle;
    EXPECT_MATRIX_NEAR(exp_rotation(wv), R, tol) << "angle " << angle;
  }
}

INSTANTIATE_TEST_SUITE_P(Angles, LogRotation,
                         ::testing::Values(0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.3, 1.0, 2.0,
                                           // either side of the c = -0.8 switch (143.13 deg)
                                           std::acos(-0.8) - 1e-6, std::acos(-0.8) + 1e-6, 3.0, M_PI - 1e-3,
                                           M_PI - 1e-6, M_PI));

TEST(LogRotation, IdentityGivesZero) {
  const auto m = row_major<double>(Eigen::Matrix3d::Identity());
  double w[3] = {1, 1, 1};
  EXPECT_EQ(kern::d::evk_log_rotation(m.data(), w), 0.0);
  EXPECT_EQ(w[0], 0.0);
  EXPECT_EQ(w[1], 0.0);
  EXPECT_EQ(w[2], 0.0);
}

TEST(PoseError, PositionAndRotationErrorAgainstEigen) {
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> u(-1000, 1000);
  for (int k = 0; k < 50; ++k) {
    kern::d::evk_frame T;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(3.0 * (k + 1) / 51.0, random_axis(rng)).toRotationMatrix();
    const Eigen::Matrix3d Rt = Eigen::AngleAxisd(2.0, random_axis(rng)).toRotationMatrix();
    const auto r = row_major<double>(R), rt = row_major<double>(Rt);
    for (int i = 0; i < 9; ++i) T.r[i] = r[static_cast<size_t>(i)];
    const Eigen::Vector3d p(u(rng), u(rng), u(rng)), pt(u(rng), u(rng), u(rng));
    for (int i = 0; i < 3; ++i) T.p[i] = p[i];
    double e[6], pos_err;
    const double ori_deg = kern::d::evk_pose_error(&T, rt.data(), pt.data(), EVK_ORIENT_FULL, e, &pos_err);
    EXPECT_MATRIX_NEAR(Eigen::Vector3d(e[0], e[1], e[2]), pt - p, 1e-12);
    EXPECT_NEAR(pos_err, (pt - p).norm(), 1e-9);
    // e[3..5] = log(Rt R^T) in degrees
    const Eigen::AngleAxisd ref(Rt * R.transpose());
    EXPECT_MATRIX_NEAR(Eigen::Vector3d(e[3], e[4], e[5]), ref.angle() * ref.axis() / kDeg, 1e-9);
    EXPECT_NEAR(ori_deg, rotation_distance(Rt, R) / kDeg, 1e-9);
  }
}

// The tool-z-axis target: the rotation vector is Eigen's shortest rotation
// taking z onto zt (Quaternion::FromTwoVectors), rotating T by it puts its z
// on zt, and the angle between the axes is the error; anti-parallel axes turn
// half a turn about the tool's x. Position only: no rotation, no error.
TEST(PoseError, ZAxisAndPositionOnlyTargetsAgainstEigen) {
  std::mt19937_64 rng(34);
  std::uniform_real_distribution<double> u(-1000, 1000);
  // angles between the axes from 0 to pi, the last ones (anti-)parallel to float precision
  std::vector<double> angles;
  for (int k = 0; k <= 40; ++k) angles.push_back(M_PI * k / 40.0);
  for (const double a : {1e-9, 1e-7, M_PI - 1e-7, M_PI - 1e-9}) angles.push_back(a);
  for (const double angle : angles) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(u(rng) / 300.0, random_axis(rng)).toRotationMatrix();
    const Eigen::Vector3d z = R.col(2);
    Eigen::Vector3d perp = z.cross(random_axis(rng)).normalized();
    // a target whose z makes `angle` with the tool's, turned about its own z at random
    const Eigen::Matrix3d Rt = Eigen::AngleAxisd(angle, perp).toRotationMatrix() * R *
                               Eigen::AngleAxisd(u(rng) / 300.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d zt = Rt.col(2);
    kern::d::evk_frame T;
    const auto r = row_major<double>(R), rt = row_major<double>(Rt);
    for (int i = 0; i < 9; ++i) T.r[i] = r[static_cast<size_t>(i)];
    const Eigen::Vector3d p(u(rng), u(rng), u(rng)), pt(u(rng), u(rng), u(rng));
    for (int i = 0; i < 3; ++i) T.p[i] = p[i];
    double e[6], pos_err;
    const double ori_deg = kern::d::evk_pose_error(&T, rt.data(), pt.data(), EVK_ORIENT_Z_AXIS, e, &pos_err);
    EXPECT_MATRIX_NEAR(Eigen::Vector3d(e[0], e[1], e[2]), pt - p, 1e-12);
    EXPECT_NEAR(pos_err, (pt - p).norm(), 1e-9);
    const double ref_angle = std::atan2(z.cross(zt).norm(), z.dot(zt));
    EXPECT_NEAR(ori_deg, ref_angle / kDeg, 1e-6) << "angle " << angle;
    const Eigen::Vector3d w = Eigen::Vector3d(e[3], e[4], e[5]) * kDeg;
    EXPECT_NEAR(w.norm(), ref_angle, 1e-6) << "angle " << angle;
    // the step's rotation takes z onto zt
    const Eigen::Matrix3d turned =
        w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * R : R;
    EXPECT_MATRIX_NEAR(turned.col(2), zt, 1e-6) << "angle " << angle;
    if (angle > 1e-3 && angle < M_PI - 1e-3) {
      // away from (anti-)parallel: Eigen's shortest rotation, which has no part about z
      const Eigen::AngleAxisd shortest(Eigen::Quaterniond::FromTwoVectors(z, zt));
      EXPECT_MATRIX_NEAR(w, shortest.angle() * shortest.axis(), 1e-9) << "angle " << angle;
      EXPECT_NEAR(w.dot(z), 0.0, 1e-9);
    }
    if (angle > M_PI - 1e-6) {
      EXPECT_MATRIX_NEAR(w.normalized(), R.col(0), 1e-9) << "anti-parallel: about x";
    }
    // position only
    double e2[6], pos2;
    EXPECT_EQ(kern::d::evk_pose_error(&T, rt.data(), pt.data(), EVK_ORIENT_NONE, e2, &pos2), 0.0);
    EXPECT_EQ(pos2, pos_err);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(e2[i], i < 3 ? e[i] : 0.0) << i;
  }
}

// In float (what the OpenCL kernels compute), near parallel and anti-parallel
// axes too: the rotation vector is normal to the tool's z axis and turns it
// onto the target's within 1e-3 deg (before its part along z was removed, a
// half turn about an axis tilted by the cross product's rounding missed by
// up to 3.1 deg at pi - 1.01e-6).
TEST(PoseError, ZAxisTargetInFloatNearParallelAndAntiParallelAxes) {
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_miss = 0, worst_along = 0;
  for (const double angle : {0.0, 1e-7, 1e-6, 1e-5, 1e-3, 0.5, 2.0, M_PI - 1e-3, M_PI - 1e-5, M_PI - 1.01e-6, M_PI - 1e-6,
                             M_PI - 1e-7, M_PI}) {
    for (int k = 0; k < 500; ++k) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(3 * u(rng), random_axis(rng)).toRotationMatrix();
      const Eigen::Vector3d perp = R.col(2).cross(random_axis(rng)).normalized();
      const Eigen::Matrix3d Rt = Eigen::AngleAxisd(angle, perp).toRotationMatrix() * R;
      const auto r = row_major<float>(R), rt = row_major<float>(Rt);
      kern::f::evk_frame T;
      for (int i = 0; i < 9; ++i) T.r[i] = r[static_cast<size_t>(i)];
      for (int i = 0; i < 3; ++i) T.p[i] = 0.0f;
      const float pt[3] = {0, 0, 0};
      float e[6], pos;
      const float deg = kern::f::evk_pose_error(&T, rt.data(), pt, EVK_ORIENT_Z_AXIS, e, &pos);
      // the frames as float holds them
      Eigen::Matrix3d Rf, Rtf;
      for (int i = 0; i < 9; ++i) {
        Rf(i / 3, i % 3) = r[static_cast<size_t>(i)];
        Rtf(i / 3, i % 3) = rt[static_cast<size_t>(i)];
      }
      const Eigen::Vector3d z = Rf.col(2).normalized(), zt = Rtf.col(2).normalized();
      const Eigen::Vector3d w = Eigen::Vector3d(e[3], e[4], e[5]) * kDeg;
      const double ref = std::atan2(z.cross(zt).norm(), z.dot(zt));
      EXPECT_NEAR(deg * kDeg, ref, 1e-5) << "angle " << angle;
      const Eigen::Vector3d turned = w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()) * z : z;
      worst_miss = std::max(worst_miss, std::atan2(turned.cross(zt).norm(), turned.dot(zt)) / kDeg);
      if (w.norm() > 0) worst_along = std::max(worst_along, std::abs(w.normalized().dot(z)));
    }
  }
  EXPECT_LT(worst_miss, 1e-3) << "deg";
  EXPECT_LT(worst_along, 1e-5);
}

// ---------------------------------------------------------------------------
// evk_damped_step: damped (pseudo-)inverse step.

/// A random 6 x n column-major J with singular values in [1, 10] (well conditioned).
std::vector<double> random_jacobian(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd A(6, n);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < n; ++c) A(r, c) = g(rng);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const int k = std::min(6, n);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(6, n);
  for (int i = 0; i < k; ++i) S(i, i) = 1.0 + 9.0 * i / std::max(1, k - 1);
  const Eigen::MatrixXd J = svd.matrixU() * S * svd.matrixV().transpose();
  std::vector<double> out(static_cast<size_t>(6 * n));
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < 6; ++r) out[static_cast<size_t>(6 * c + r)] = J(r, c);
  return out;
}

Eigen::VectorXd random_error(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::VectorXd e(6);
  for (int i = 0; i < 6; ++i) e[i] = 10 * g(rng);
  return e;
}

Eigen::VectorXd damped_step_d(const std::vector<double>& J, int n, const Eigen::VectorXd& e, double l2) {
  std::vector<double> dq(static_cast<size_t>(n));
  kern::d::evk_damped_step(n, J.data(), e.data(), l2, dq.data());
  return Eigen::Map<Eigen::VectorXd>(dq.data(), n);
}

TEST(DampedStep, SixJointsWithTinyDampingIsTheInverse) {
  std::mt19937_64 rng(41);
  for (int k = 0; k < 20; ++k) {
    const std::vector<double> Jv = random_jacobian(6, rng);
    const Eigen::MatrixXd J = from_column_major(Jv, 6, 6);
    const Eigen::VectorXd e = random_error(rng);
    const Eigen::VectorXd expected = J.partialPivLu().solve(e);
    EXPECT_MATRIX_NEAR(damped_step_d(Jv, 6, e, 0.0), expected, 1e-6 * expected.norm());
  }
}

TEST(DampedStep, SevenJointsWithTinyDampingIsTheRightPseudoInverse) {
  std::mt19937_64 rng(42);
  for (int k = 0; k < 20; ++k) {
    const std::vector<double> Jv = random_jacobian(7, rng);
    const Eigen::MatrixXd J = from_column_major(Jv, 6, 7);
    const Eigen::VectorXd e = random_error(rng);
    const Eigen::VectorXd expected = J.transpose() * (J * J.transpose()).ldlt().solve(e);
    // the minimum-norm solution, as the complete orthogonal decomposition has it
    EXPECT_MATRIX_NEAR(J.completeOrthogonalDecomposition().pseudoInverse() * e, expected, 1e-9 * expected.norm());
    const Eigen::VectorXd dq = damped_step_d(Jv, 7, e, 0.0);
    EXPECT_MATRIX_NEAR(dq, expected, 1e-6 * expected.norm());
    EXPECT_MATRIX_NEAR(J * dq, e, 1e-6 * e.norm()) << "J dq = e";
  }
}

TEST(DampedStep, FourJointsWithTinyDampingIsTheLeftPseudoInverse) {
  std::mt19937_64 rng(43);
  for (int k = 0; k < 20; ++k) {
    const std::vector<double> Jv = random_jacobian(4, rng);
    const Eigen::MatrixXd J = from_column_major(Jv, 6, 4);
    const Eigen::VectorXd e = random_error(rng);
    const Eigen::VectorXd expected = (J.transpose() * J).ldlt().solve(J.transpose() * e);
    EXPECT_MATRIX_NEAR(J.completeOrthogonalDecomposition().pseudoInverse() * e, expected, 1e-9 * expected.norm());
    EXPECT_MATRIX_NEAR(damped_step_d(Jv, 4, e, 0.0), expected, 1e-6 * expected.norm());
  }
}

// Damping semantics, as evk_math.h documents them (Marquardt's scale-free
// damping): A = J J^T (dim 6) for n >= 6, A = J^T J (dim n) for n < 6, and
//   D = mu diag(A) + 1e-9 trace(A) I,  mu = max(l2, 1e-9).
Eigen::MatrixXd marquardt_damping(const Eigen::MatrixXd& A, double l2) {
  const double mu = std::max(l2, 1e-9);
  return mu * Eigen::MatrixXd(A.diagonal().asDiagonal()) + 1e-9 * A.trace() * Eigen::MatrixXd::Identity(A.rows(), A.cols());
}

Eigen::VectorXd reference_damped_step(const Eigen::MatrixXd& J, const Eigen::VectorXd& e, double l2) {
  if (J.cols() >= 6) {
    const Eigen::MatrixXd A = J * J.transpose();
    return J.transpose() * (A + marquardt_damping(A, l2)).ldlt().solve(e);
  }
  const Eigen::MatrixXd A = J.transpose() * J;
  return (A + marquardt_damping(A, l2)).ldlt().solve(J.transpose() * e);
}

TEST(DampedStep, DampingIsMarquardtsDiagonalPlusTraceFloor) {
  std::mt19937_64 rng(44);
  for (int n : {4, 6, 7}) {
    for (double l2 : {0.0, 1e-4, 1e-2, 1e-1, 1.0}) {
      const std::vector<double> Jv = random_jacobian(n, rng);
      const Eigen::MatrixXd J = from_column_major(Jv, 6, n);
      const Eigen::VectorXd e = random_error(rng);
      const Eigen::VectorXd expected = reference_damped_step(J, e, l2);
      EXPECT_MATRIX_NEAR(damped_step_d(Jv, n, e, l2), expected, 1e-9 * expected.norm()) << "n = " << n << ", l2 = " << l2;
    }
  }
  // and it is not plain isotropic damping (l2 + floor) I, which differs visibly at l2 = 0.1
  const std::vector<double> Jv = random_jacobian(6, rng);
  const Eigen::MatrixXd J = from_column_major(Jv, 6, 6);
  const Eigen::VectorXd e = random_error(rng);
  const Eigen::MatrixXd A = J * J.transpose();
  const Eigen::VectorXd isotropic = J.transpose() * (A + 0.1 * A.trace() / 6 * Eigen::MatrixXd::Identity(6, 6)).ldlt().solve(e);
  EXPECT_GT((damped_step_d(Jv, 6, e, 0.1) - isotropic).norm(), 1e-3 * isotropic.norm());
}

TEST(DampedStep, DampingScalesWithTheJacobian) {
  // Scaling J by s scales the step by 1/s exactly.
  std::mt19937_64 rng(45);
  for (int n : {4, 6, 7}) {
    const std::vector<double> Jv = random_jacobian(n, rng);
    std::vector<double> Js = Jv;
    for (double& x : Js) x *= 100.0;
    const Eigen::VectorXd e = random_error(rng);
    const Eigen::VectorXd dq = damped_step_d(Jv, n, e, 1e-2), dqs = damped_step_d(Js, n, e, 1e-2);
    EXPECT_MATRIX_NEAR(100.0 * dqs, dq, 1e-9 * dq.norm()) << "n = " << n;
  }
}

TEST(DampedStep, DampingDoesNotDependOnUnits) {
  // "millimetres and degrees need no common scale": for n >= 6, measuring the
  // position rows in other units (rows and error scaled by s) leaves the step
  // unchanged; for n < 6, other joint units (columns scaled by s) scale the
  // step by 1/s. Only the 1e-9 trace floor breaks the invariance, by ~1e-5 here.
  std::mt19937_64 rng(48);
  const double s = 10.0, l2 = 0.1;
  for (int n : {6, 7}) {
    const std::vector<double> Jv = random_jacobian(n, rng);
    const Eigen::VectorXd e = random_error(rng);
    std::vector<double> Js = Jv;
    Eigen::VectorXd es = e;
    for (int c = 0; c < n; ++c)
      for (int r = 0; r < 3; ++r) Js[static_cast<size_t>(6 * c + r)] *= s;
    es.head<3>() *= s;
    const Eigen::VectorXd dq = damped_step_d(Jv, n, e, l2);
    EXPECT_MATRIX_NEAR(damped_step_d(Js, n, es, l2), dq, 1e-4 * dq.norm()) << "n = " << n;
  }
  const int n = 4;
  const std::vector<double> Jv = random_jacobian(n, rng);
  const Eigen::VectorXd e = random_error(rng);
  std::vector<double> Js = Jv;
  for (int r = 0; r < 6; ++r) Js[static_cast<size_t>(6 * 2 + r)] *= s;  // joint 3 in other units
  Eigen::VectorXd expected = damped_step_d(Jv, n, e, l2);
  expected[2] /= s;
  EXPECT_MATRIX_NEAR(damped_step_d(Js, n, e, l2), expected, 1e-4 * expected.norm());
}

// With D >= lambda I (lambda = the smallest diagonal entry of D),
// |J^T (J J^T + D)^-1 e| <= |e| / (2 sqrt(lambda)), and likewise for the left
// pseudo-inverse: a singular J gives a finite, bounded step.
void expect_bounded_step(const std::vector<double>& Jv, int n, const Eigen::VectorXd& e, double l2) {
  const Eigen::MatrixXd J = from_column_major(Jv, 6, n);
  const Eigen::MatrixXd A = n >= 6 ? Eigen::MatrixXd(J * J.transpose()) : Eigen::MatrixXd(J.transpose() * J);
  const double lambda = marquardt_damping(A, l2).diagonal().minCoeff();
  const Eigen::VectorXd dq = damped_step_d(Jv, n, e, l2);
  EXPECT_TRUE(dq.allFinite()) << dq.transpose();
  EXPECT_LE(dq.norm(), 1.01 * e.norm() / (2 * std::sqrt(lambda))) << "l2 = " << l2 << ", dq = " << dq.transpose();
}

TEST(DampedStep, SingularJacobianWithTwoEqualColumnsGivesABoundedStep) {
  std::mt19937_64 rng(46);
  for (int n : {4, 6, 7}) {
    std::vector<double> Jv = random_jacobian(n, rng);
    for (int r = 0; r < 6; ++r) Jv[static_cast<size_t>(6 * 1 + r)] = Jv[static_cast<size_t>(r)];  // column 1 = column 0
    const Eigen::VectorXd e = random_error(rng);
    for (double l2 : {0.0, 1e-6, 1e-2}) {
      SCOPED_TRACE("n = " + std::to_string(n));
      expect_bounded_step(Jv, n, e, l2);
    }
  }
}

TEST(DampedStep, PumaAtZeroIsSingularAndGivesABoundedStep) {
  // q = 0: joints 4 and 6 are aligned (wrist singularity).
  const RobotModel r = load_catalog_robot("puma560");
  const std::vector<double> blob = kern::robot_blob<double>(r);
  const std::vector<double> q(6, 0.0);
  std::vector<double> J(36);
  kern::d::evk_frame T;
  kern::d::evk_fk_jacobian(blob.data(), 6, 0, q.data(), &T, J.data());
  const Eigen::MatrixXd Jm = from_column_major(J, 6, 6);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jm);
  ASSERT_LT(svd.singularValues()[5], 1e-9 * svd.singularValues()[0]) << "expected singular: " << svd.singularValues().transpose();
  Eigen::VectorXd e(6);
  e << 10, -20, 30, 5, -5, 8;
  for (double l2 : {0.0, 1e-6, 1e-3}) expect_bounded_step(J, 6, e, l2);
}

TEST(DampedStep, FloatInverseIsCloseAndSingularIsFinite) {
  std::mt19937_64 rng(47);
  for (int n : {4, 6, 7}) {
    const std::vector<double> Jd = random_jacobian(n, rng);
    std::vector<float> Jf(Jd.begin(), Jd.end());
    const Eigen::VectorXd e = random_error(rng);
    const std::vector<float> ef(e.data(), e.data() + 6);
    std::vector<float> dqf(static_cast<size_t>(n));
    kern::f::evk_damped_step(n, Jf.data(), ef.data(), 1e-3f, dqf.data());
    const Eigen::VectorXd dq = damped_step_d(Jd, n, e, 1e-3);
    for (int i = 0; i < n; ++i) EXPECT_NEAR(dqf[static_cast<size_t>(i)], dq[i], 1e-4 * dq.norm()) << "n = " << n << ", i = " << i;
    // singular in float: two equal columns, no damping asked for
    for (int r = 0; r < 6; ++r) Jf[static_cast<size_t>(6 + r)] = Jf[static_cast<size_t>(r)];
    kern::f::evk_damped_step(n, Jf.data(), ef.data(), 0.0f, dqf.data());
    for (float x : dqf) EXPECT_TRUE(std::isfinite(x)) << "n = " << n;
  }
}

// ---------------------------------------------------------------------------
// One family of the threads backend against an independent computation: the
// Eigen reference FK, Jacobian and damped step. Child 1 is a damped Newton
// step from the parent; children 2 and 3 are chord steps (each from the
// previous child, no longer than the step before it, with the Jacobian of the
// previous step after Broyden's secant update for chains of up to 6 joints,
// the parent's for longer ones); child 4 a step with other damping and
// child 5 its chord step. Each step's damping is scaled by the error where its
// Jacobian was taken (evk_damping_scale).

/// Pose error in the kernels' scaled units: [pt - p (mm); log(Rt R^T) (deg)].
Eigen::VectorXd scaled_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& T) {
  Eigen::VectorXd e(6);
  e.head<3>() = (target.translation() - T.translation()) * 1000.0;
  const Eigen::AngleAxisd aa(target.linear() * T.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle() / kDeg;
  return e;
}

TEST(ThreadsFamily, DampedAndChordStepsEqualTheEigenReference) {
  for (const char* name : {"puma560", "pa10-7c", "scara"}) {
    const RobotModel r = load_catalog_robot(name);
    const int n = r.dof();
    std::mt19937_64 rng(48);
    Eigen::VectorXd q0(n), qt(n);
    for (int j = 0; j < n; ++j) {  // well inside the limits, so that no step reaches one
      const Joint& J = r.joint(j);
      const double mid = 0.5 * (J.min + J.max), half = 0.25 * (J.max - J.min);
      q0[j] = mid + std::uniform_real_distribution<double>(-half, half)(rng);
      qt[j] = q0[j] + (J.type == JointType::Prismatic ? 0.01 : 0.15) * (j % 2 ? 1.0 : -1.0);
    }
    const Eigen::Isometry3d target = tool_pose(r, qt);
    KernelConfig config;
    config.population = 6;
    config.parents = 1;
    auto backend = make_threads_backend(1);
    backend->configure(r, config);
    backend->load({{7, target, q0}});
    GenerationRequest rq;
    rq.children = {{0.0, 0.0, 0.0, false}, {1.0, 1e-4, 0.0, false}, {1.0, 1e-4, 0.0, true},
                   {1.0, 1e-4, 0.0, true}, {1.0, 1e-1, 0.0, false}, {1.0, 1e-1, 0.0, true}};
    rq.active = {0};
    rq.parents = {0};
    std::vector<ChildError> errors;
    backend->evaluate(rq, errors);
    const auto got = backend->gather_joints({{0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}});

    // reference: J in scaled units (rows mm and deg, per deg or per the prismatic unit)
    Eigen::MatrixXd Js = geometric_jacobian(r, q0);
    Eigen::VectorXd unit(n);  // scaled joint unit in SI: deg -> rad, mm -> m
    for (int j = 0; j < n; ++j) unit[j] = r.joint(j).type == JointType::Prismatic ? 1e-3 : kDeg;
    Js.topRows<3>() *= 1000.0;
    Js.bottomRows<3>() /= kDeg;
    Js = Js * unit.asDiagonal();
    // where revolute and prismatic joints mix, a prismatic joint's unit is the norm of the largest revolute column
    // in mm (evk_prismatic_scale), for the whole family
    double largest = 1.0;
    bool prismatic = false, revolute = false;
    for (int j = 0; j < n; ++j) {
      (r.joint(j).type == JointType::Prismatic ? prismatic : revolute) = true;
      if (r.joint(j).type == JointType::Revolute) largest = std::max(largest, Js.col(j).norm());
    }
    for (int j = 0; j < n; ++j)
      if (prismatic && revolute && r.joint(j).type == JointType::Prismatic) {
        unit[j] *= largest;
        Js.col(j) *= largest;
      }
    const auto error = [&](const Eigen::VectorXd& q) { return scaled_error(target, tool_pose(r, q)); };
    const auto scaled_step = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return Eigen::VectorXd((b - a).cwiseQuotient(unit));
    };
    // a step of J, taken at the joints `at`, from q: damping l2 scaled by min(1, |e(at)| / 300),
    // shortened to the length of the step from `before` to q where that is shorter
    const auto step = [&](const Eigen::MatrixXd& J, const Eigen::VectorXd& at, const Eigen::VectorXd& q, double l2,
                          const Eigen::VectorXd* before) {
      Eigen::VectorXd dq = reference_damped_step(J, error(q), l2 * std::min(1.0, error(at).norm() / 300.0));
      if (before) dq *= std::min(1.0, scaled_step(*before, q).norm() / dq.norm());
      return Eigen::VectorXd(q + unit.cwiseProduct(dq));
    };
    // Broyden: J + ((e(a) - e(b)) - J dq) dq^T / (dq^T dq), dq = b - a in scaled units
    const bool secant_chords = n <= 6;
    const auto secant = [&](const Eigen::MatrixXd& J, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      if (!secant_chords) return J;
      const Eigen::VectorXd dq = scaled_step(a, b);
      return Eigen::MatrixXd(J + (error(a) - error(b) - J * dq) * dq.transpose() / dq.squaredNorm());
    };
    std::vector<Eigen::VectorXd> expected(6);
    expected[0] = q0;
    // a chord's Jacobian is taken at the previous child (secant update) or at the parent
    const auto at = [&](const Eigen::VectorXd& previous) { return secant_chords ? previous : q0; };
    expected[1] = step(Js, q0, q0, 1e-4, nullptr);
    const Eigen::MatrixXd J2 = secant(Js, q0, expected[1]);
    expected[2] = step(J2, at(expected[1]), expected[1], 1e-4, &q0);
    expected[3] = step(secant(J2, expected[1], expected[2]), at(expected[2]), expected[2], 1e-4, &expected[1]);
    expected[4] = step(Js, q0, q0, 1e-1, nullptr);
    expected[5] = step(secant(Js, q0, expected[4]), at(expected[4]), expected[4], 1e-1, &q0);
    for (int k = 0; k < 6; ++k) {
      EXPECT_MATRIX_NEAR(got[static_cast<size_t>(k)], expected[static_cast<size_t>(k)], 1e-9) << name << ", child " << k;
      const Eigen::VectorXd e = scaled_error(target, tool_pose(r, expected[static_cast<size_t>(k)]));
      const double pos = e.head<3>().norm(), ori = e.tail<3>().norm();  // mm, deg
      EXPECT_NEAR(errors[static_cast<size_t>(k)].position_mm, pos, 1e-4 * (1.0 + pos)) << name << ", child " << k;
      EXPECT_NEAR(errors[static_cast<size_t>(k)].orientation_deg, ori, 1e-4 * (1.0 + ori)) << name << ", child " << k;
    }
    // the chord steps converge: each child of the chain is closer than the one before
    EXPECT_LT(errors[2].position_mm, errors[1].position_mm) << name;
    EXPECT_LT(errors[3].position_mm, errors[2].position_mm) << name;
  }
}

// ---------------------------------------------------------------------------
// Philox4x32-10 against the Random123 known-answer vectors (kat_vectors,
// "philox4x32 10 ..."): counter c0..c3, key k0 k1 -> out0..out3.

struct PhiloxKat {
  std::array<std::uint32_t, 4> counter;
  std::array<std::uint32_t, 2> key;
  std::array<std::uint32_t, 4> expected;
};

TEST(Philox, Random123KnownAnswers) {
  const PhiloxKat kats[] = {
      {{0, 0, 0, 0}, {0, 0}, {0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u}},
      {{0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu},
       {0xffffffffu, 0xffffffffu},
       {0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu}},
      {{0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u},
       {0xa4093822u, 0x299f31d0u},
       {0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}},
  };
  for (const PhiloxKat& k : kats) {
    kern::evk_u32 out[4];
    kern::evk_philox4x32(k.counter[0], k.counter[1], k.counter[2], k.counter[3], k.key[0], k.key[1], out);
    for (int i = 0; i < 4; ++i)
      EXPECT_EQ(out[i], k.expected[static_cast<size_t>(i)])
          << std::hex << "counter " << k.counter[0] << " " << k.counter[1] << " " << k.counter[2] << " " << k.counter[3]
          << " key " << k.key[0] << " " << k.key[1] << ": word " << i << " is 0x" << out[i] << ", expected 0x"
          << k.expected[static_cast<size_t>(i)];
  }
}

TEST(Philox, DifferentCountersGiveDifferentWords) {
  kern::evk_u32 a[4], b[4];
  kern::evk_philox4x32(0, 1, 2, 3, 7, 9, a);
  kern::evk_philox4x32(1, 1, 2, 3, 7, 9, b);
  EXPECT_NE(std::vector<kern::evk_u32>(a, a + 4), std::vector<kern::evk_u32>(b, b + 4));
}

// The threads backend's packs run Philox on all lanes at once (64-bit vector
// lanes): every lane gives the scalar generator's words, as the kind's reals
// (the float packs: rounded as the scalar conversion rounds).
template <class K>
void expect_pack_lanes_equal_the_scalar_generator() {
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 200; ++trial) {
    typename K::Rng pack{static_cast<kern::evk_u32>(rng()), static_cast<kern::evk_u32>(rng()),
                         static_cast<kern::evk_u32>(rng()), {}, {}};
    for (int lane = 0; lane < K::kLanes; ++lane) {
      pack.problem[lane] = trial == 0 ? 0xffffffffu : static_cast<kern::evk_u32>(rng());
      pack.child[lane] = trial == 0 ? 0xffffffffu : static_cast<kern::evk_u32>(rng());
    }
    const kern::evk_u32 block = trial == 0 ? 0xffffffffu : static_cast<kern::evk_u32>(rng());
    typename K::Pack w[4];
    evk_stream_words(pack, block, w);
    for (int lane = 0; lane < K::kLanes; ++lane) {
      kern::evk_u32 out[4];
      kern::evk_philox4x32(block, pack.child[lane], pack.generation, pack.problem[lane], pack.k0, pack.k1, out);
      for (int k = 0; k < 4; ++k)
        ASSERT_EQ(w[k].v[lane], static_cast<typename K::Real>(out[k])) << "trial " << trial << ", lane " << lane << ", word " << k;
    }
  }
}

TEST(Philox, PackLanesEqualTheScalarGenerator) { expect_pack_lanes_equal_the_scalar_generator<kern::p::Kind>(); }
TEST(Philox, FloatPackLanesEqualTheScalarGeneratorRounded) { expect_pack_lanes_equal_the_scalar_generator<kern::pf::Kind>(); }

// ---------------------------------------------------------------------------
// The float packs (kern::pf, --precision float on the threads backend): their
// own rounding, exponent bits, sincos and atan2, lane by lane against libm,
// and their FK and Jacobian against the Eigen reference.

/// A pack of kern::pf with lane i = v[i % v.size()].
kern::pf::Pack float_pack(const std::vector<float>& v, size_t first) {
  kern::pf::Pack p;
  for (int i = 0; i < kern::pf::kLanes; ++i) p.v[i] = v[(first + static_cast<size_t>(i)) % v.size()];
  return p;
}

TEST(FloatPacks, RintFloorAndExponentBitsEqualLibm) {
  std::vector<float> x{0.0f, -0.0f, 0.5f, -0.5f, 1.5f, 2.5f, -2.5f, 0.49999997f, 3.7f, -3.7f, 1e-30f, -7.25f,
                       4194303.5f, 4194304.5f, -4194304.5f, 8388607.5f, 8388608.0f, 1e7f, -1e7f, 3e38f,
                       INFINITY, -INFINITY, NAN};
  std::mt19937 rng(5);
  for (int i = 0; i < 2000; ++i) x.push_back(std::uniform_real_distribution<float>(-1e4f, 1e4f)(rng));
  const auto same = [](float a, float b) {
    return (a == b && std::signbit(a) == std::signbit(b)) || (std::isnan(a) && std::isnan(b));
  };
  for (size_t first = 0; first < x.size(); first += kern::pf::kLanes) {
    const kern::pf::Pack p = float_pack(x, first);
    const kern::pf::Pack r = kern::pf::rint(p), f = kern::pf::floor(p);
    for (int i = 0; i < kern::pf::kLanes; ++i) {
      EXPECT_TRUE(same(r.v[i], std::rint(p.v[i]))) << "rint(" << p.v[i] << ") = " << r.v[i] << ", libm " << std::rint(p.v[i]);
      EXPECT_TRUE(same(f.v[i], std::floor(p.v[i]))) << "floor(" << p.v[i] << ") = " << f.v[i] << ", libm " << std::floor(p.v[i]);
    }
  }
  // evk_pow2_rsqrt: the power of two p with p^2 x in [1, 4), for positive normal x, as kern::f computes it
  std::vector<float> positive{1.0f, 2.0f, 3.999f, 4.0f, 0.25f, 1.17549435e-38f, 3.4e38f, 7e-3f, 12345.678f};
  for (int i = 0; i < 200; ++i) positive.push_back(std::exp2(std::uniform_real_distribution<float>(-120.0f, 120.0f)(rng)));
  for (size_t first = 0; first < positive.size(); first += kern::pf::kLanes) {
    const kern::pf::Pack p = float_pack(positive, first);
    const kern::pf::Pack q = kern::pf::evk_pow2_rsqrt(p);
    for (int i = 0; i < kern::pf::kLanes; ++i) {
      EXPECT_EQ(q.v[i], kern::evk_pow2_rsqrt(p.v[i])) << "x = " << p.v[i];
      const float scaled = q.v[i] * q.v[i] * p.v[i];
      EXPECT_TRUE(scaled >= 1.0f && scaled < 4.0f) << "x = " << p.v[i] << ": p^2 x = " << scaled;
    }
  }
}

TEST(FloatPacks, SincosAndAtan2AreCloseToLibm) {
  std::mt19937 rng(6);
  std::vector<float> x{0.0f, -0.0f, 0.7853982f, 1.5707964f, 3.1415927f, -3.1415927f, 6.2831855f, 100.0f, -1000.0f};
  for (int i = 0; i < 4000; ++i) x.push_back(std::uniform_real_distribution<float>(-4.0f * static_cast<float>(M_PI), 4.0f * static_cast<float>(M_PI))(rng));
  for (int i = 0; i < 400; ++i) x.push_back(std::uniform_real_distribution<float>(-1e4f, 1e4f)(rng));
  double worst = 0;
  for (size_t first = 0; first < x.size(); first += kern::pf::kLanes) {
    const kern::pf::Pack p = float_pack(x, first);
    kern::pf::Pack s, c;
    kern::pf::evk_sincos_f(p, &s, &c);
    for (int i = 0; i < kern::pf::kLanes; ++i) {
      const double xi = p.v[i];
      // the reduction by pi/2 in float rounds j * (pi/2) to half an ulp of x: the error grows with |x|
      // (less than the float rounding of x itself)
      const double bound = 3e-7 + 6e-8 * std::abs(xi);
      const double es = std::abs(s.v[i] - std::sin(xi)), ec = std::abs(c.v[i] - std::cos(xi));
      worst = std::max(worst, std::max(es, ec) / bound);
      EXPECT_LE(es, bound) << "sin(" << xi << ") = " << s.v[i] << ", libm " << std::sin(xi);
      EXPECT_LE(ec, bound) << "cos(" << xi << ") = " << c.v[i] << ", libm " << std::cos(xi);
    }
  }
  std::cout << "[ sincos   ] worst error " << worst << " of the bound" << std::endl;
  std::vector<float> y;
  for (int i = 0; i < 4000; ++i) y.push_back(std::uniform_real_distribution<float>(-2.0f, 2.0f)(rng));
  for (float special : {0.0f, -0.0f, 1.0f, -1.0f, 1e-20f}) y.push_back(special);
  for (size_t first = 0; first + 1 < y.size(); first += kern::pf::kLanes) {
    const kern::pf::Pack a = float_pack(y, first), b = float_pack(y, first + 1);
    const kern::pf::Pack t = kern::pf::evk_atan2_f(a, b);
    for (int i = 0; i < kern::pf::kLanes; ++i) {
      const double want = std::atan2(static_cast<double>(a.v[i]), static_cast<double>(b.v[i]));
      // atan2(+-0, x <= -0) = +-pi in libm: the kernels pass y >= 0 (the log of a rotation) and x = -0 is not met there
      if (a.v[i] == 0.0f && (b.v[i] < 0.0f || std::signbit(b.v[i]))) continue;
      EXPECT_LE(std::abs(t.v[i] - want), 4e-7 * std::max(1.0, std::abs(want))) << "atan2(" << a.v[i] << ", " << b.v[i] << ") = " << t.v[i]
                                                                               << ", libm " << want;
    }
  }
}

TEST(FloatPacks, WordsRoundAsTheScalarConversion) {
  // the words nearest 2^32 and 2^24, where float rounds: to nearest, ties to even
  const kern::evk_u32 words[] = {0xffffffffu, 0xffffff80u, 0xffffff7fu, 0xffffff7fu + 2, (1u << 24) + 1, (1u << 24) + 3, 0, 1,
                                 0x80000000u, 0x7fffffc0u, 0x7fffffbfu, 12345678u, 0xdeadbeefu, (1u << 25) + 2, 16777217u, 4u};
  typedef unsigned long long vu __attribute__((vector_size(8 * kern::pf::kLanes)));
  for (size_t first = 0; first < std::size(words); first += kern::pf::kLanes) {
    vu w;
    for (int i = 0; i < kern::pf::kLanes; ++i) w[i] = words[first + static_cast<size_t>(i)];
    const kern::pf::Pack p = kern::pf::evk_lanes_of_words(w);
    for (int i = 0; i < kern::pf::kLanes; ++i)
      EXPECT_EQ(p.v[i], static_cast<float>(words[first + static_cast<size_t>(i)])) << "word " << words[first + static_cast<size_t>(i)];
  }
}

// Every lane of the float packs computes what kern::f (the OpenCL float
// kernels' arithmetic) computes for it, bit for bit: FK and the Jacobian
// (the polynomial sincos), the pose error (the polynomial atan2 of the
// rotation's log), the damped system's factor and step (the exponent bits of
// the equilibration); kern::f itself is checked against the Eigen reference
// above. Eight different joint vectors and targets per pack, every catalog
// robot and orientation mode.
TEST_P(KernelFk, FloatPackLanesEqualTheScalarFloatKernel) {
  const RobotModel r = load_catalog_robot(GetParam());
  const int modified = r.convention() == DhConvention::Modified, n = r.dof(), dim = std::min(n, 6);
  constexpr int L = kern::pf::kLanes;
  std::mt19937_64 rng(24);
  for (const Orientation mode : {Orientation::Full, Orientation::ZAxis, Orientation::None}) {
    const std::vector<float> blob = kern::robot_blob<float>(r, mode);
    for (int k = 0; k < 4; ++k) {
      std::vector<std::vector<float>> q, target;
      kern::pf::Pack qk[EVK_MAX_JOINTS], Rt[9], pt[3];
      for (int lane = 0; lane < L; ++lane) {
        q.push_back(kernel_joints<float>(r, random_joints(r, rng)));
        const Eigen::Isometry3d T = tool_pose(r, random_joints(r, rng));
        target.push_back({});
        for (int i = 0; i < 9; ++i) target.back().push_back(static_cast<float>(T.linear()(i / 3, i % 3)));
        for (int i = 0; i < 3; ++i) target.back().push_back(static_cast<float>(T.translation()[i] * 1000.0));
        for (int j = 0; j < n; ++j) qk[j].v[lane] = q.back()[static_cast<size_t>(j)];
        for (int i = 0; i < 9; ++i) Rt[i].v[lane] = target.back()[static_cast<size_t>(i)];
        for (int i = 0; i < 3; ++i) pt[i].v[lane] = target.back()[static_cast<size_t>(9 + i)];
      }
      kern::pf::evk_frame T;
      kern::pf::Pack J[6 * EVK_MAX_JOINTS], e[6], pos, G[36], dq[EVK_MAX_JOINTS];
      kern::pf::evk_fk_jacobian(blob.data(), n, modified, qk, &T, J);
      const kern::pf::Pack ori = kern::pf::evk_pose_error(&T, Rt, pt, mode == Orientation::ZAxis ? EVK_ORIENT_Z_AXIS
                                                                      : mode == Orientation::None ? EVK_ORIENT_NONE
                                                                                                  : EVK_ORIENT_FULL,
                                                          e, &pos);
      kern::pf::evk_gram(n, J, G);
      kern::pf::evk_factor F;
      kern::pf::evk_damped_factor(n, G, kern::pf::Pack(1e-3f), &F);
      kern::pf::evk_damped_apply(n, J, &F, e, dq);
      for (int lane = 0; lane < L; ++lane) {
        SCOPED_TRACE(GetParam() + " " + to_string(mode) + ", sample " + std::to_string(k) + ", lane " + std::to_string(lane));
        kern::f::evk_frame t;
        std::vector<float> j(static_cast<size_t>(6 * n)), g(36), d(static_cast<size_t>(n));
        float es[6], ps;
        kern::f::evk_fk_jacobian(blob.data(), n, modified, q[static_cast<size_t>(lane)].data(), &t, j.data());
        const float os = kern::f::evk_pose_error(&t, target[static_cast<size_t>(lane)].data(), target[static_cast<size_t>(lane)].data() + 9,
                                                 mode == Orientation::ZAxis ? EVK_ORIENT_Z_AXIS
                                                 : mode == Orientation::None ? EVK_ORIENT_NONE
                                                                             : EVK_ORIENT_FULL,
                                                 es, &ps);
        kern::f::evk_gram(n, j.data(), g.data());
        kern::f::evk_factor f;
        kern::f::evk_damped_factor(n, g.data(), 1e-3f, &f);
        kern::f::evk_damped_apply(n, j.data(), &f, es, d.data());
        for (int i = 0; i < 9; ++i) EXPECT_EQ(T.r[i].v[lane], t.r[i]) << "R[" << i << "]";
        for (int i = 0; i < 3; ++i) EXPECT_EQ(T.p[i].v[lane], t.p[i]) << "p[" << i << "]";
        for (int i = 0; i < 6 * n; ++i) EXPECT_EQ(J[i].v[lane], j[static_cast<size_t>(i)]) << "J[" << i << "]";
        for (int i = 0; i < 6; ++i) EXPECT_EQ(e[i].v[lane], es[i]) << "e[" << i << "]";
        EXPECT_EQ(pos.v[lane], ps);
        EXPECT_EQ(ori.v[lane], os);
        for (int i = 0; i < dim; ++i) EXPECT_EQ(F.sc[i].v[lane], f.sc[i]) << "sc[" << i << "]";
        for (int i = 0; i < n; ++i) EXPECT_EQ(dq[i].v[lane], d[static_cast<size_t>(i)]) << "dq[" << i << "]";
      }
    }
  }
}

// ---------------------------------------------------------------------------
// evk_limit_joint: clamps limited joints, wraps continuous revolute joints.

// Broyden's update against its defining properties, computed with Eigen: the
// secant condition Jn dq = e0 - ec, and Jn w = J w for every w orthogonal to
// dq; the step of a continuous joint is taken the short way round.
TEST(Secant, JointStepAndBroydensUpdate) {
  const RobotModel r = parse_robot_yaml(
      "name: b\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n"
      "  - {type: revolute,  a: 100, alpha: 90, d: 50, theta: 0, min: -170, max: 170}\n"
      "  - {type: revolute,  a: 200, alpha: 0, d: 0, theta: 0}\n"
      "  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, min: -10, max: 200}\n",
      "b");
  const std::vector<double> blob = kern::robot_blob<double>(r);
  const int n = 3;
  // joint 1 crosses +-180 deg: 179 -> -179 is a step of +2 deg
  const std::vector<double> q0 = {0.3, 179.0 * kDeg, 12.0}, qc = {0.2, -179.0 * kDeg, 15.5};
  const Eigen::Vector3d expected_dq(-0.1 / kDeg, 2.0, 3.5);  // scaled units: deg, deg, mm
  std::vector<double> dq(n);
  const double ss = kern::d::evk_joint_step(blob.data(), n, q0.data(), qc.data(), 1.0, dq.data());
  const Eigen::Vector3d got_dq(dq[0], dq[1], dq[2]);
  EXPECT_MATRIX_NEAR(got_dq, expected_dq, 1e-9);
  EXPECT_NEAR(ss, expected_dq.squaredNorm(), 1e-9);
  {  // a prismatic unit of 2.5 mm (evk_prismatic_scale): 3.5 mm is 1.4 of them
    std::vector<double> dq_s(n);
    kern::d::evk_joint_step(blob.data(), n, q0.data(), qc.data(), 2.5, dq_s.data());
    EXPECT_MATRIX_NEAR(Eigen::Vector3d(dq_s[0], dq_s[1], dq_s[2]), Eigen::Vector3d(expected_dq[0], expected_dq[1], 1.4), 1e-9);
  }

  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd J(6, n);
  for (int c = 0; c < n; ++c)
    for (int k = 0; k < 6; ++k) J(k, c) = 10.0 * u(rng);
  Eigen::VectorXd e0(6), ec(6);
  for (int k = 0; k < 6; ++k) {
    e0[k] = 5.0 * u(rng);
    ec[k] = 5.0 * u(rng);
  }
  std::vector<double> Jk(6 * n), Jn(6 * n);
  for (int c = 0; c < n; ++c)
    for (int k = 0; k < 6; ++k) Jk[static_cast<size_t>(6 * c + k)] = J(k, c);
  kern::d::evk_secant_update(n, Jk.data(), dq.data(), ss, e0.data(), ec.data(), Jn.data());
  Eigen::MatrixXd Jnew(6, n);
  for (int c = 0; c < n; ++c)
    for (int k = 0; k < 6; ++k) Jnew(k, c) = Jn[static_cast<size_t>(6 * c + k)];
  EXPECT_MATRIX_NEAR(Eigen::VectorXd(Jnew * expected_dq), Eigen::VectorXd(e0 - ec), 1e-10);
  const Eigen::Vector3d w = Eigen::Vector3d(1.0, -2.0, 0.5).cross(expected_dq);  // orthogonal to dq
  EXPECT_MATRIX_NEAR(Eigen::VectorXd(Jnew * w), Eigen::VectorXd(J * w), 1e-10);
  // a zero step leaves J as it is
  const std::vector<double> zero(n, 0.0);
  kern::d::evk_secant_update(n, Jk.data(), zero.data(), 0.0, e0.data(), ec.data(), Jn.data());
  for (size_t i = 0; i < Jk.size(); ++i) EXPECT_EQ(Jn[i], Jk[i]) << "entry " << i;
}

// evk_prismatic_scale: prismatic columns multiplied by the norm of the
// largest revolute column (at least 1); nothing changes without a prismatic
// or a revolute joint, or for eq. (4)'s numeric Jacobian.
TEST(PrismaticScale, PrismaticColumnsAtTheLargestRevoluteColumnsNorm) {
  const auto blob_of = [](const std::string& types) {
    std::string yaml = "name: s\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n";
    for (char t : types)
      yaml += t == 'R' ? "  - {type: revolute,  a: 100, alpha: 90, d: 0, theta: 0}\n" : "  - {type: prismatic, a: 0, alpha: 90, d: 0, theta: 0}\n";
    return kern::robot_blob<double>(parse_robot_yaml(yaml, "s"));
  };
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (const std::string types : {"RPR", "PRRP", "RRR", "PPP"}) {
    const int n = static_cast<int>(types.size());
    const std::vector<double> blob = blob_of(types);
    std::vector<double> J(6 * static_cast<size_t>(n));
    for (double& v : J) v = u(rng);
    double largest = 1.0;
    bool prismatic = false, revolute = false;
    for (int c = 0; c < n; ++c) {
      (types[static_cast<size_t>(c)] == 'P' ? prismatic : revolute) = true;
      if (types[static_cast<size_t>(c)] == 'R')
        largest = std::max(largest, Eigen::Map<const Eigen::VectorXd>(J.data() + 6 * c, 6).norm());
    }
    const double want = prismatic && revolute ? largest : 1.0;
    for (int numeric : {0, 1}) {
      std::vector<double> Js = J;
      const double ps = kern::d::evk_prismatic_scale(blob.data(), n, numeric, Js.data());
      EXPECT_NEAR(ps, numeric ? 1.0 : want, 1e-12 * want) << types << " numeric " << numeric;
      for (int c = 0; c < n; ++c)
        for (int k = 0; k < 6; ++k) {
          const size_t i = static_cast<size_t>(6 * c + k);
          EXPECT_EQ(Js[i], types[static_cast<size_t>(c)] == 'P' ? J[i] * ps : J[i]) << types << " column " << c << " row " << k;
        }
    }
  }
}

TEST(LimitJoint, ClampsLimitedAndWrapsContinuousJoints) {
  const RobotModel r = parse_robot_yaml(
      "name: lim\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n"
      "  - {type: revolute,  a: 0, alpha: 0, d: 0, theta: 0, min: -90, max: 45}\n"
      "  - {type: revolute,  a: 0, alpha: 0, d: 0, theta: 0}\n"
      "  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, min: -10, max: 20}\n",
      "lim");
  const std::vector<double> blob = kern::robot_blob<double>(r);
  EXPECT_NEAR(kern::d::evk_limit_joint(blob.data(), 0, 1.0), 45 * kDeg, 1e-15);
  EXPECT_NEAR(kern::d::evk_limit_joint(blob.data(), 0, -2.0), -90 * kDeg, 1e-15);
  EXPECT_EQ(kern::d::evk_limit_joint(blob.data(), 0, 0.25), 0.25);
  EXPECT_NEAR(kern::d::evk_limit_joint(blob.data(), 1, 3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(kern::d::evk_limit_joint(blob.data(), 1, -3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(kern::d::evk_limit_joint(blob.data(), 1, 7 * M_PI), M_PI, 1e-12);
  EXPECT_EQ(kern::d::evk_limit_joint(blob.data(), 1, std::nan("")), 0.0);
  EXPECT_EQ(kern::d::evk_limit_joint(blob.data(), 2, 25.0), 20.0);  // mm
  EXPECT_EQ(kern::d::evk_limit_joint(blob.data(), 2, -11.0), -10.0);
}

}  // namespace
}  // namespace evoik
