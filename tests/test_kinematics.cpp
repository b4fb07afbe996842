// Forward kinematics and the geometric Jacobian of the Eigen reference
// (host/src/kinematics.cpp), checked against computations written here:
//  - a chain of plain 4x4 matrices, each filled element by element from the
//    D-H formulas, for every catalog robot and random chains of 1 to 32
//    joints (bench/random_chains.hpp) at home and at random joints;
//  - the same physical arm written in standard and in modified D-H;
//  - the Jacobian against central finite differences of the FK;
//  - the paper's Table II: the FK of its printed joint solutions.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/paper_table2.hpp"
#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "test_helpers.hpp"

namespace evoik {
namespace {

constexpr double kDeg = M_PI / 180.0;

// ---------------------------------------------------------------------------
// The independent computation: one D-H step as a 4x4 matrix, element by element.

/// Standard D-H: A = Rz(theta) Tz(d) Tx(a) Rx(alpha).
Eigen::Matrix4d dh_standard(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Matrix4d A;
  A << ct, -st * ca,  st * sa, a * ct,
       st,  ct * ca, -ct * sa, a * st,
      0.0,       sa,       ca,      d,
      0.0,      0.0,      0.0,    1.0;
  return A;
}

/// Modified (Craig) D-H: A = Rx(alpha) Tx(a) Rz(theta) Tz(d).
Eigen::Matrix4d dh_modified(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Matrix4d A;
  A <<      ct,      -st, 0.0,       a,
       st * ca,  ct * ca, -sa, -sa * d,
       st * sa,  ct * sa,  ca,  ca * d,
           0.0,      0.0, 0.0,     1.0;
  return A;
}

/// T_base_i for i = 0..n as plain matrix products, from the model's D-H table.
std::vector<Eigen::Matrix4d> reference_frames(const RobotModel& r, const Eigen::VectorXd& q) {
  std::vector<Eigen::Matrix4d> T{Eigen::Matrix4d::Identity()};
  for (int i = 0; i < r.dof(); ++i) {
    const Joint& j = r.joint(i);
    const bool prismatic = j.type == JointType::Prismatic;
    const double theta = j.theta + (prismatic ? 0.0 : q[i]);
    const double d = j.d + (prismatic ? q[i] : 0.0);
    const Eigen::Matrix4d A = r.convention() == DhConvention::Standard ? dh_standard(theta, d, j.a, j.alpha)
                                                                       : dh_modified(theta, d, j.a, j.alpha);
    T.push_back(T.back() * A);
  }
  return T;
}

Eigen::Matrix4d reference_tool(const RobotModel& r, const Eigen::VectorXd& q) {
  return reference_frames(r, q).back() * r.T_flange_tool().matrix();
}

Eigen::Isometry3d iso(const Eigen::Matrix4d& M) {
  Eigen::Isometry3d T;
  T.matrix() = M;
  return T;
}

using test::random_joints;

std::string joints_str(const Eigen::VectorXd& q) {
  std::ostringstream s;
  s << "q = [" << q.transpose() << "]";
  return s.str();
}

/// Central differences of the FK: positions, and the rotation vector of
/// R(q + h) R(q - h)^T in the base frame.
Eigen::MatrixXd finite_difference_jacobian(const RobotModel& r, const Eigen::VectorXd& q, double h) {
  Eigen::MatrixXd J(6, r.dof());
  for (int c = 0; c < r.dof(); ++c) {
    Eigen::VectorXd qp = q, qm = q;
    qp[c] += h;
    qm[c] -= h;
    const Eigen::Isometry3d Tp = tool_pose(r, qp), Tm = tool_pose(r, qm);
    J.col(c).head<3>() = (Tp.translation() - Tm.translation()) / (2 * h);
    // rotation vector of the relative rotation R(q + h) R(q - h)^T, in the base frame
    const Eigen::AngleAxisd w(Tp.linear() * Tm.linear().transpose());
    J.col(c).tail<3>() = w.angle() * w.axis() / (2 * h);
  }
  return J;
}

// Every catalog robot, one gtest parameter each.
class CatalogFk : public ::testing::TestWithParam<std::string> {};

TEST_P(CatalogFk, ToolAndFramePosesEqualPlainMatrixChainAtHomeAndRandomJoints) {
  const RobotModel r = test::robot_named(GetParam());
  std::mt19937_64 rng(20240611);
  std::vector<Eigen::VectorXd> configs{r.home(), Eigen::VectorXd::Zero(r.dof())};
  for (int k = 0; k < 20; ++k) configs.push_back(random_joints(r, rng));
  for (const Eigen::VectorXd& q : configs) {
    SCOPED_TRACE(joints_str(q));
    const std::vector<Eigen::Matrix4d> ref = reference_frames(r, q);
    const std::vector<Eigen::Isometry3d> frames = frame_poses(r, q);
    ASSERT_EQ(frames.size(), static_cast<size_t>(r.dof()) + 1);
    for (size_t i = 0; i < frames.size(); ++i) {
      SCOPED_TRACE("frame " + std::to_string(i));
      EXPECT_MATRIX_NEAR(frames[i].matrix(), ref[i], 1e-12);
    }
    EXPECT_POSE_NEAR(tool_pose(r, q), iso(reference_tool(r, q)), 1e-12, 1e-12);
  }
}

TEST_P(CatalogFk, FirstFrameIsTheBaseAndToolIsLastFrameTimesFlangeTool) {
  const RobotModel r = test::robot_named(GetParam());
  const std::vector<Eigen::Isometry3d> frames = frame_poses(r, r.home());
  EXPECT_MATRIX_NEAR(frames.front().matrix(), Eigen::Matrix4d::Identity(), 0.0);
  EXPECT_MATRIX_NEAR(tool_pose(r, r.home()).matrix(), (frames.back() * r.T_flange_tool()).matrix(), 1e-15);
}

TEST_P(CatalogFk, JacobianMatchesCentralDifferencesOfFk) {
  const RobotModel r = test::robot_named(GetParam());
  std::mt19937_64 rng(99);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = random_joints(r, rng);
    SCOPED_TRACE(joints_str(q));
    EXPECT_MATRIX_NEAR(geometric_jacobian(r, q), finite_difference_jacobian(r, q, 1e-6), 1e-7);
    const auto [T, J] = tool_pose_and_jacobian(r, q);  // both from one pass
    EXPECT_MATRIX_NEAR(T.matrix(), tool_pose(r, q).matrix(), 0.0);
    EXPECT_MATRIX_NEAR(J, finite_difference_jacobian(r, q, 1e-6), 1e-7);
  }
}

// Manipulability and isotropy against determinants and eigenvalues: sqrt of
// det(J J^T) (n >= 6) or det(J^T J) (n < 6), and sqrt(lambda_min / lambda_max)
// of the same matrix.
TEST_P(CatalogFk, ManipulabilityAndIsotropyFromTheGramMatrix) {
  const RobotModel r = test::robot_named(GetParam());
  std::mt19937_64 rng(17);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = random_joints(r, rng);
    const Eigen::MatrixXd J = geometric_jacobian(r, q);
    const Eigen::MatrixXd G = r.dof() >= 6 ? Eigen::MatrixXd(J * J.transpose()) : Eigen::MatrixXd(J.transpose() * J);
    const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G).eigenvalues();  // ascending
    const double m = std::sqrt(std::max(0.0, G.determinant()));
    EXPECT_NEAR(manipulability(r, q), m, 1e-9 * std::max(1.0, m)) << joints_str(q);
    EXPECT_NEAR(isotropy(r, q), std::sqrt(std::max(0.0, lambda[0]) / lambda[lambda.size() - 1]), 1e-7) << joints_str(q);
    EXPECT_GE(isotropy(r, q), 0.0);
    EXPECT_LE(isotropy(r, q), 1.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Catalog, CatalogFk, ::testing::ValuesIn(catalog_names()),
                         test::StringParamName());

/// Random chains (bench/random_chains.hpp), three of each size from 1 to 12,
/// 16, 24 and 32 joints: prismatic joints anywhere, skew axes, both
/// conventions, tools.
std::vector<std::string> random_chain_names() {
  std::vector<std::string> names;
  for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 16, 24, 32})
    for (int k = 0; k < 3; ++k) names.push_back("random" + std::to_string(n) + "-" + std::to_string(k));
  return names;
}
INSTANTIATE_TEST_SUITE_P(RandomChains, CatalogFk, ::testing::ValuesIn(random_chain_names()), test::StringParamName());

// At a singularity both measures vanish: the Puma with its wrist joints lined up (q5 = 0).
TEST(Manipulability, VanishesAtTheWristSingularity) {
  const RobotModel r = load_catalog_robot("puma560");
  Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.3, -0.5, 0.4, 0.7, 0.0, -0.2).finished();
  EXPECT_LT(manipulability(r, q), 1e-12);
  EXPECT_LT(isotropy(r, q), 1e-9);
  q[4] = 0.5;
  EXPECT_GT(manipulability(r, q), 1e-4);
  EXPECT_GT(isotropy(r, q), 1e-3);
}

// Poses documented by the manufacturers (and in the catalog files' comments).
TEST(CatalogFk, KnownHomePosesOfTheModernArms) {
  {
    // UR5 at q = 0: flange at (a2 + a3, -(d4 + d6), d1 - d5).
    const RobotModel r = load_catalog_robot("ur5");
    const Eigen::Vector3d p = tool_pose(r, Eigen::VectorXd::Zero(6)).translation();
    EXPECT_MATRIX_NEAR(p, Eigen::Vector3d(-0.425 - 0.39225, -(0.10915 + 0.0823), 0.089159 - 0.09465), 1e-12);
  }
  {
    // iiwa 14 at q = 0: straight up, flange at 0.36 + 0.42 + 0.40 + 0.126 m.
    const RobotModel r = load_catalog_robot("iiwa14");
    EXPECT_MATRIX_NEAR(tool_pose(r, Eigen::VectorXd::Zero(7)).translation(), Eigen::Vector3d(0, 0, 1.306), 1e-12);
  }
  {
    // Panda at its "ready" home: flange (with the 0.107 m flange row) at about
    // (0.307, 0, 0.590) m, flange z axis pointing down.
    const RobotModel r = load_catalog_robot("panda");
    const Eigen::Isometry3d T = tool_pose(r, r.home());
    EXPECT_MATRIX_NEAR(T.translation(), Eigen::Vector3d(0.307, 0.0, 0.590), 1e-3);
    EXPECT_MATRIX_NEAR(T.linear().col(2), Eigen::Vector3d(0, 0, -1), 1e-5);
  }
}

// A theta offset far past a turn is taken by its remainder (theta_offset),
// against a planar chain summed in long double: at -1e6 rad, theta + q in
// double is off by an ulp of 1e6 (1.2e-10 rad, 3e-11 m at the tool), which
// the remainder avoids. Offsets a hair past pi (the reduction's edge) and
// within it keep their frames.
TEST(Kinematics, ThetaOffsetsPastATurnAreTheirRemainder) {
  for (const double theta : {-1e6, 3e5 + 0.25, M_PI + 1e-9, -M_PI - 1e-9, M_PI, -2.5}) {
    std::vector<Joint> joints(2);
    for (Joint& J : joints) J.a = 0.3;
    joints[0].theta = theta;
    joints[1].theta = -theta / 3;
    const RobotModel r("planar", DhConvention::Standard, Units{}, joints, Eigen::VectorXd::Zero(2));
    Eigen::VectorXd q(2);
    q << 0.7, -0.2;
    long double phi = 0, x = 0, y = 0;
    for (int j = 0; j < 2; ++j) {
      phi += static_cast<long double>(joints[static_cast<size_t>(j)].theta) + static_cast<long double>(q[j]);
      x += 0.3L * std::cos(phi);
      y += 0.3L * std::sin(phi);
    }
    const Eigen::Vector3d p = tool_pose(r, q).translation();
    EXPECT_NEAR(p.x(), static_cast<double>(x), 2e-13) << "theta " << theta;
    EXPECT_NEAR(p.y(), static_cast<double>(y), 2e-13) << "theta " << theta;
    EXPECT_LE(std::abs(theta_offset(joints[0])), M_PI) << "theta " << theta;
    if (std::abs(theta) <= M_PI) {
      EXPECT_EQ(theta_offset(joints[0]), theta);
    }
  }
}

TEST(Kinematics, WrongJointCountIsAnInputError) {
  const RobotModel r = load_catalog_robot("puma560");
  const Eigen::VectorXd q5 = Eigen::VectorXd::Zero(5);
  EXPECT_THROW(frame_poses(r, q5), InputError);
  EXPECT_THROW(tool_pose(r, q5), InputError);
  EXPECT_THROW(geometric_jacobian(r, q5), InputError);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(6);
  nan[3] = std::nan("");
  EXPECT_THROW(frame_poses(r, nan), InputError);
  EXPECT_THROW(tool_pose(r, nan), InputError);
  EXPECT_THROW(geometric_jacobian(r, nan), InputError);
  try {
    tool_pose(r, Eigen::VectorXd::Zero(7));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("7"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// Standard vs modified D-H: the same physical arm written both ways.
//
// Standard:  prod_i Rz(th_i) Tz(d_i) Tx(a_i) Rx(al_i). Since Tx(a) and Rx(al)
// commute, regroup as  Rz(th_1) Tz(d_1) * prod_{i>=2} [Rx(al_{i-1}) Tx(a_{i-1}) Rz(th_i) Tz(d_i)]
//                      * Rx(al_n) Tx(a_n):
// the modified table has row i = (al_{i-1}, a_{i-1}, th_i, d_i) with al_0 = a_0 = 0,
// and the leftover Rx(al_n) Tx(a_n) becomes the tool (xyz [a_n, 0, 0], zyx [0, 0, al_n]).
// The modified -> standard direction is the mirror image, with the leftover
// Rx(al_0) Tx(a_0) as a base transform (zero for the Panda, whose al_0 = a_0 = 0).

struct ArmPair {
  std::string name;
  std::string standard_yaml;
  std::string modified_yaml;
};

// Kuka of Table I(b) (standard) and its modified table, derived by hand.
const char* kKukaStandard = R"(name: kuka-std
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 750,  alpha: -90, d: 700,  theta: 0}
  - {type: revolute, a: 1250, alpha: 0,   d: 0,    theta: 0}
  - {type: revolute, a: -55,  alpha: -90, d: 0,    theta: 0}
  - {type: revolute, a: 0,    alpha: 90,  d: 1500, theta: 0}
  - {type: revolute, a: 0,    alpha: 90,  d: 0,    theta: 0}
  - {type: revolute, a: 0,    alpha: 180, d: -230, theta: 0}
)";
const char* kKukaModified = R"(name: kuka-mod
convention: modified
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 0,    alpha: 0,   d: 700,  theta: 0}
  - {type: revolute, a: 750,  alpha: -90, d: 0,    theta: 0}
  - {type: revolute, a: 1250, alpha: 0,   d: 0,    theta: 0}
  - {type: revolute, a: -55,  alpha: -90, d: 1500, theta: 0}
  - {type: revolute, a: 0,    alpha: 90,  d: 0,    theta: 0}
  - {type: revolute, a: 0,    alpha: 90,  d: -230, theta: 0}
tool: {xyz: [0, 0, 0], zyx: [0, 0, 180]}   # Rx(alpha_6 = 180) Tx(a_6 = 0)
)";

// A generic 6R arm with non-zero a_6, alpha_6 and theta offsets, and a tool.
const char* kArmStandard = R"(name: arm-std
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 120, alpha: -90, d: 400, theta: 10}
  - {type: revolute, a: 560, alpha: 0,   d: 35,  theta: -90}
  - {type: revolute, a: 40,  alpha: -90, d: 0,   theta: 5}
  - {type: revolute, a: 0,   alpha: 90,  d: 510, theta: 0}
  - {type: revolute, a: 15,  alpha: -90, d: 0,   theta: 0}
  - {type: revolute, a: 30,  alpha: 60,  d: 90,  theta: 20}
tool: {xyz: [0, 0, 50], zyx: [0, 0, 0]}
)";
// Tool: Rx(60) Tx(30) * Tz(50)  =  translation Rx(60) (30, 0, 50) = (30, -50 sin 60, 50 cos 60), zyx [0, 0, 60].
const char* kArmModified = R"(name: arm-mod
convention: modified
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 0,   alpha: 0,   d: 400, theta: 10}
  - {type: revolute, a: 120, alpha: -90, d: 35,  theta: -90}
  - {type: revolute, a: 560, alpha: 0,   d: 0,   theta: 5}
  - {type: revolute, a: 40,  alpha: -90, d: 510, theta: 0}
  - {type: revolute, a: 0,   alpha: 90,  d: 0,   theta: 0}
  - {type: revolute, a: 15,  alpha: -90, d: 90,  theta: 20}
tool: {xyz: [30, -43.30127018922193, 25], zyx: [0, 0, 60]}
)";

// Panda (modified, Franka's table) and its standard table, derived by hand.
const char* kPandaModified = R"(name: panda-mod
convention: modified
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0,       alpha: 0,   d: 0.333, theta: 0}
  - {type: revolute, a: 0,       alpha: -90, d: 0,     theta: 0}
  - {type: revolute, a: 0,       alpha: 90,  d: 0.316, theta: 0}
  - {type: revolute, a: 0.0825,  alpha: 90,  d: 0,     theta: 0}
  - {type: revolute, a: -0.0825, alpha: -90, d: 0.384, theta: 0}
  - {type: revolute, a: 0,       alpha: 90,  d: 0,     theta: 0}
  - {type: revolute, a: 0.088,   alpha: 90,  d: 0,     theta: 0}
tool: {xyz: [0, 0, 0.107], zyx: [0, 0, 0]}
)";
const char* kPandaStandard = R"(name: panda-std
convention: standard
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0,       alpha: -90, d: 0.333, theta: 0}
  - {type: revolute, a: 0,       alpha: 90,  d: 0,     theta: 0}
  - {type: revolute, a: 0.0825,  alpha: 90,  d: 0.316, theta: 0}
  - {type: revolute, a: -0.0825, alpha: -90, d: 0,     theta: 0}
  - {type: revolute, a: 0,       alpha: 90,  d: 0.384, theta: 0}
  - {type: revolute, a: 0.088,   alpha: 90,  d: 0,     theta: 0}
  - {type: revolute, a: 0,       alpha: 0,   d: 0,     theta: 0}
tool: {xyz: [0, 0, 0.107], zyx: [0, 0, 0]}
)";

// Scara of Table I(d) with its prismatic joint 3, both ways.
const char* kScaraStandard = R"(name: scara-std
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute,  a: 250, alpha: 0,   d: 0,     theta: 0}
  - {type: revolute,  a: 350, alpha: 180, d: 0,     theta: 0}
  - {type: prismatic, a: 0,   alpha: 0,   d: 0,     theta: 0, min: -550, max: 100}
  - {type: revolute,  a: 0,   alpha: 0,   d: 114.5, theta: 0}
)";
const char* kScaraModified = R"(name: scara-mod
convention: modified
units: {length: mm, angle: deg}
joints:
  - {type: revolute,  a: 0,   alpha: 0,   d: 0,     theta: 0}
  - {type: revolute,  a: 250, alpha: 0,   d: 0,     theta: 0}
  - {type: prismatic, a: 350, alpha: 180, d: 0,     theta: 0, min: -550, max: 100}
  - {type: revolute,  a: 0,   alpha: 0,   d: 114.5, theta: 0}
)";

class BothConventions : public ::testing::TestWithParam<ArmPair> {};

TEST_P(BothConventions, SameToolPosesAtRandomJoints) {
  const RobotModel s = parse_robot_yaml(GetParam().standard_yaml, GetParam().name + "-standard");
  const RobotModel m = parse_robot_yaml(GetParam().modified_yaml, GetParam().name + "-modified");
  ASSERT_EQ(s.convention(), DhConvention::Standard);
  ASSERT_EQ(m.convention(), DhConvention::Modified);
  ASSERT_EQ(s.dof(), m.dof());
  std::mt19937_64 rng(5);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random_joints(s, rng);
    SCOPED_TRACE(joints_str(q));
    EXPECT_POSE_NEAR(tool_pose(s, q), tool_pose(m, q), 1e-12, 1e-12);
    // The geometric Jacobian describes the physical tool motion, so it is
    // the same matrix whichever way the chain is written.
    EXPECT_MATRIX_NEAR(geometric_jacobian(s, q), geometric_jacobian(m, q), 1e-12);
  }
}

TEST_P(BothConventions, EachConventionMatchesItsPlainMatrixChain) {
  for (const std::string* text : {&GetParam().standard_yaml, &GetParam().modified_yaml}) {
    const RobotModel r = parse_robot_yaml(*text, GetParam().name);
    std::mt19937_64 rng(6);
    for (int k = 0; k < 5; ++k) {
      const Eigen::VectorXd q = random_joints(r, rng);
      EXPECT_POSE_NEAR(tool_pose(r, q), iso(reference_tool(r, q)), 1e-12, 1e-12) << joints_str(q);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, BothConventions,
                         ::testing::Values(ArmPair{"kuka", kKukaStandard, kKukaModified},
                                           ArmPair{"arm6", kArmStandard, kArmModified},
                                           ArmPair{"panda", kPandaStandard, kPandaModified},
                                           ArmPair{"scara", kScaraStandard, kScaraModified}),
                         [](const ::testing::TestParamInfo<ArmPair>& info) { return info.param.name; });

TEST(BothConventions, CatalogPandaEqualsItsHandDerivedStandardTable) {
  const RobotModel catalog = load_catalog_robot("panda");
  const RobotModel standard = parse_robot_yaml(kPandaStandard, "panda-std");
  std::mt19937_64 rng(8);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = random_joints(catalog, rng);
    EXPECT_POSE_NEAR(tool_pose(catalog, q), tool_pose(standard, q), 1e-12, 1e-12) << joints_str(q);
  }
}

// ---------------------------------------------------------------------------
// Jacobian against central finite differences, revolute and prismatic joints,
// both conventions (a custom RPRPR chain with offsets, a continuous joint and a
// rotated tool).

/// "standard" or "modified", with "+base" a base (frame 0 moved and turned).
std::string rprpr_yaml(const std::string& variant) {
  const bool base = variant.size() > 5 && variant.substr(variant.size() - 5) == "+base";
  const std::string convention = base ? variant.substr(0, variant.size() - 5) : variant;
  return "name: rprpr\n"
         "convention: " + convention + "\n"
         "units: {length: mm, angle: deg}\n"
         "joints:\n"
         "  - {type: revolute,  a: 120, alpha: -90, d: 300, theta: 15, min: -170, max: 170}\n"
         "  - {type: prismatic, a: 40,  alpha: 90,  d: 200, theta: -30, min: -150, max: 250}\n"
         "  - {type: revolute,  a: 250, alpha: 45,  d: -60, theta: 0}\n"
         "  - {type: prismatic, a: 0,   alpha: -90, d: 80,  theta: 90, min: 0, max: 300}\n"
         "  - {type: revolute,  a: 30,  alpha: 0,   d: 90,  theta: 10, min: -180, max: 180}\n"
         "tool: {xyz: [10, -20, 55], zyx: [30, -20, 10]}\n" +
         std::string(base ? "base: {xyz: [400, -250, 1200], zyx: [-120, 35, 170]}\n" : "");
}

class JacobianRprpr : public ::testing::TestWithParam<std::string> {};

TEST_P(JacobianRprpr, MatchesCentralDifferences) {
  const RobotModel r = parse_robot_yaml(rprpr_yaml(GetParam()), "rprpr-" + GetParam());
  ASSERT_EQ(r.joint_types_string(), "RPRPR");
  std::mt19937_64 rng(11);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = random_joints(r, rng);
    SCOPED_TRACE(joints_str(q));
    const Eigen::MatrixXd J = geometric_jacobian(r, q);
    ASSERT_EQ(J.rows(), 6);
    ASSERT_EQ(J.cols(), 5);
    EXPECT_MATRIX_NEAR(J, finite_difference_jacobian(r, q, 1e-6), 1e-7);
    // A prismatic joint moves the tool along its unit axis and does not turn it.
    for (int c : {1, 3}) {
      EXPECT_NEAR(J.col(c).head<3>().norm(), 1.0, 1e-12) << "column " << c;
      EXPECT_MATRIX_NEAR(J.col(c).tail<3>(), Eigen::Vector3d::Zero(), 0.0);
    }
    // A revolute joint turns the tool about a unit axis.
    for (int c : {0, 2, 4}) EXPECT_NEAR(J.col(c).tail<3>().norm(), 1.0, 1e-12) << "column " << c;
  }
}

INSTANTIATE_TEST_SUITE_P(Conventions, JacobianRprpr, ::testing::Values("standard", "modified", "standard+base", "modified+base"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           std::replace(n.begin(), n.end(), '+', '_');
                           return n;
                         });

TEST(Jacobian, ScaraPrismaticColumnIsTheQuillAxis) {
  // Scara: alpha_2 = 180, so joint 3 slides along -z of the base.
  const RobotModel r = load_catalog_robot("scara");
  std::mt19937_64 rng(12);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = random_joints(r, rng);
    Eigen::Matrix<double, 6, 1> expected;
    expected << 0, 0, -1, 0, 0, 0;
    EXPECT_MATRIX_NEAR(geometric_jacobian(r, q).col(2), expected, 1e-12) << joints_str(q);
  }
}

// ---------------------------------------------------------------------------
// The paper's Table II: FK of the printed joint solutions.
//
// The positions must agree within the paper's own error column plus the
// rounding of the printed joints (0.01 deg, 0.1 deg in places), and in any case
// within 1.1 mm (the largest printed error is 1.02 mm).

using TableRow = bench::PaperRow;
const std::vector<TableRow>& table_ii() { return bench::paper_table2_rows(); }


struct TableIiFk {
  RobotModel robot;
  Eigen::Isometry3d T;    // FK of the printed joints, mm
  Eigen::Vector3d p_mm;
  Eigen::Vector3d printed_mm;
};

TableIiFk fk_of_row(const TableRow& row) {
  RobotModel r = load_catalog_robot(row.robot);
  const Eigen::VectorXd q_declared = Eigen::Map<const Eigen::VectorXd>(row.joints.data(), static_cast<Eigen::Index>(row.joints.size()));
  const Eigen::VectorXd q = r.joints_from_declared(q_declared);
  EXPECT_TRUE(r.within_limits(q)) << "the catalog limits must admit Table II's joints: " << q_declared.transpose();
  const Eigen::Isometry3d T = tool_pose(r, q);
  return {r, T, T.translation() * 1000.0, Eigen::Vector3d(row.pose[0], row.pose[1], row.pose[2])};
}

class TableII : public ::testing::TestWithParam<TableRow> {};

TEST_P(TableII, FkOfPrintedJointsReproducesPrintedPosition) {
  const TableRow& row = GetParam();
  TableIiFk fk = fk_of_row(row);
  if (row.robot == "scara" && (row.row == 1 || row.row == 4)) {
    // Misprint in the paper: with Table I(d), z = -(d3 + 114.5), so the printed
    // z = 120 and z = 400 need d3 = -234.5 and -514.5, but the table prints
    // d3 = -34.5 and -314.5: both exactly 200 mm off (x and y agree). Check
    // the documented offset so the rest of the row is still tested.
    EXPECT_NEAR(fk.printed_mm.z() - fk.p_mm.z(), 200.0, 1e-9) << "FK z " << fk.p_mm.z() << ", printed " << fk.printed_mm.z();
    fk.p_mm.z() += 200.0;
  }
  const double dp = (fk.p_mm - fk.printed_mm).norm();
  EXPECT_LE(dp, 1.1) << "FK " << fk.p_mm.transpose() << " vs printed " << fk.printed_mm.transpose();
  EXPECT_LE(dp, row.error_mm + 0.1) << "paper's error column says " << row.error_mm << " mm; FK " << fk.p_mm.transpose()
                                    << " vs printed " << fk.printed_mm.transpose();
}

// Orientation: the printed (phi_r, phi_p, phi_y) is our ZYX triple, R = Rz Ry Rx.
// For the Kuka rows and Puma row 3 it matches directly. The other rows match
// only after a half turn about the base z (roll + 180), about the tool x
// (yaw + 180), or both with the pitch negated - frame choices the paper does
// not state. Each row is checked against the one form it matches, so a wrong
// FK rotation still fails.
double orientation_distance_deg(const Eigen::Matrix3d& R, double a, double b, double c) {
  return rotation_distance(R, rotation_from_zyx(a * kDeg, b * kDeg, c * kDeg)) / kDeg;
}

TEST_P(TableII, FkOfPrintedJointsReproducesPrintedOrientation) {
  const TableRow& row = GetParam();
  const TableIiFk fk = fk_of_row(row);
  const Eigen::Matrix3d R = fk.T.linear();
  const double a = row.pose[3], b = row.pose[4], c = row.pose[5];
  const bool direct = row.robot == "kuka" || (row.robot == "puma560" && row.row == 3);
  // Kuka row 1 is 1.15 deg off (the paper prints 0.54 deg for it); the rest < 0.6 deg.
  const double tol = 1.2;
  if (direct) {
    EXPECT_LE(orientation_distance_deg(R, a, b, c), tol)
        << "FK zyx " << (zyx_from_rotation(R) / kDeg).transpose() << " vs printed " << a << " " << b << " " << c;
  } else {
    const double d_roll = orientation_distance_deg(R, a + 180, b, c);
    const double d_yaw = orientation_distance_deg(R, a, b, c + 180);
    const double d_both = orientation_distance_deg(R, a + 180, -b, c + 180);
    EXPECT_LE(std::min({d_roll, d_yaw, d_both}), tol)
        << "FK zyx " << (zyx_from_rotation(R) / kDeg).transpose() << " vs printed " << a << " " << b << " " << c
        << ": roll+180 " << d_roll << ", yaw+180 " << d_yaw << ", both " << d_both << " deg";
    EXPECT_GT(orientation_distance_deg(R, a, b, c), 90.0) << "documented as not matching directly";
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, TableII, ::testing::ValuesIn(table_ii()),
                         [](const ::testing::TestParamInfo<TableRow>& info) { return test::test_name(info.param.robot + "_row" + std::to_string(info.param.row)); });

}  // namespace
}  // namespace evoik

// gtest's name for a Table II row (found by argument-dependent lookup)
namespace evoik::bench {
void PrintTo(const PaperRow& r, std::ostream* os) { *os << r.robot << " row " << r.row; }
}  // namespace evoik::bench

namespace evoik {
namespace {

// The reference orientation errors, from rotations built for known angles.
TEST(OrientationError, GeodesicZAxisAndNone) {
  const double deg = M_PI / 180.0;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Matrix3d target =
        (Eigen::AngleAxisd(u(rng), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(u(rng), Eigen::Vector3d::UnitY())).toRotationMatrix();
    const double tilt = (5 + 8 * k) * deg, turn = u(rng);
    // tilted about the target's x axis, then turned about the tool's own z axis
    const Eigen::Matrix3d R = target * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                              Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_NEAR(orientation_error_deg(R, target, Orientation::ZAxis), tilt / deg, 1e-9) << "the turn about z is free";
    EXPECT_EQ(orientation_error_deg(R, target, Orientation::None), 0.0);
    const Eigen::Matrix3d only_tilt = target * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
    EXPECT_NEAR(orientation_error_deg(only_tilt, target, Orientation::Full), tilt / deg, 1e-9);
    EXPECT_GE(orientation_error_deg(R, target, Orientation::Full), orientation_error_deg(R, target, Orientation::ZAxis) - 1e-9);
  }
}

}  // namespace
}  // namespace evoik
