// "Any serial manipulator": random chains of 1 to 32 joints, revolute and
// prismatic in any mix, both D-H conventions, random tools
// (bench/random_chains.hpp). Their robot files in every unit, and round trips
// q -> FK -> IK -> FK from home on the threads backend. Their FK and
// Jacobians against plain matrices and finite differences are CatalogFk's
// (test_kinematics.cpp); the OpenCL kernels' and backend's on random chains
// are in test_opencl_kernel.cpp and test_opencl_backend.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <sstream>
#include <string>

#include "bench/random_chains.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
#include "evoik/threads_backend.hpp"
#include "test_helpers.hpp"

namespace evoik {
namespace {

using test::kRandomChainSeed;
using test::random_joints;

const std::vector<int>& chain_sizes() {
  static const std::vector<int> sizes{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 16, 24, 32};
  return sizes;
}

// The draw covers what it claims (FK and Jacobians of random chains: CatalogFk in test_kinematics.cpp).
TEST(RandomChains, TheDrawHasPrismaticJointsAndBothConventions) {
  int prismatic = 0, modified = 0, chains = 0, tools = 0;
  for (int n : chain_sizes()) {
    for (int c = 0; c < 10; ++c, ++chains) {
      const RobotModel r = bench::random_chain(kRandomChainSeed, n, c);
      const std::string types = r.joint_types_string();
      prismatic += static_cast<int>(std::count(types.begin(), types.end(), 'P'));
      modified += r.convention() == DhConvention::Modified;
      tools += !r.T_flange_tool().isApprox(Eigen::Isometry3d::Identity());
      EXPECT_EQ(r.home(), Eigen::VectorXd::Zero(n)) << r.name();
      EXPECT_EQ(bench::random_chain(kRandomChainSeed, n, c).joints().front().a, r.joints().front().a) << "reproducible";
    }
  }
  EXPECT_GT(prismatic, chains / 2);
  EXPECT_GT(modified, chains / 4);
  EXPECT_LT(modified, 3 * chains / 4);
  EXPECT_GT(tools, chains / 4);
}

/// The chain as a robot file in the given units, every number printed with 17 digits.
std::string robot_file(const RobotModel& r, bool mm, bool deg) {
  const double L = mm ? 1000.0 : 1.0, A = deg ? 180.0 / M_PI : 1.0;
  const auto num = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  std::ostringstream s;
  s << "name: " << r.name() << "\nconvention: " << (r.convention() == DhConvention::Standard ? "standard" : "modified")
    << "\nunits: {length: " << (mm ? "mm" : "m") << ", angle: " << (deg ? "deg" : "rad") << "}\njoints:\n";
  for (const Joint& j : r.joints()) {
    const bool rev = j.type == JointType::Revolute;
    s << "  - {type: " << (rev ? "revolute" : "prismatic") << ", a: " << num(j.a * L) << ", alpha: " << num(j.alpha * A)
      << ", d: " << num(j.d * L) << ", theta: " << num(j.theta * A);
    if (j.limited) s << ", min: " << num(j.min * (rev ? A : L)) << ", max: " << num(j.max * (rev ? A : L));
    s << "}\n";
  }
  const auto transform = [&](const char* key, const Eigen::Isometry3d& T) {
    const Eigen::Vector3d p = T.translation() * L, zyx = zyx_from_rotation(T.linear()) * A;
    s << key << ": {xyz: [" << num(p[0]) << ", " << num(p[1]) << ", " << num(p[2]) << "], zyx: [" << num(zyx[0]) << ", "
      << num(zyx[1]) << ", " << num(zyx[2]) << "]}\n";
  };
  transform("tool", r.T_flange_tool());
  if (r.has_base()) transform("base", r.T_base_0());
  return s.str();
}

TEST(RandomChains, RobotFilesInEveryUnitGiveTheSameChain) {
  for (int n : {1, 3, 6, 7, 11}) {
    for (int c = 0; c < 6; ++c) {
      const RobotModel r = bench::random_chain(kRandomChainSeed, n, c);
      std::mt19937_64 rng(static_cast<std::uint64_t>(7 * n + c));
      const Eigen::VectorXd q = random_joints(r, rng);
      for (bool mm : {false, true})
        for (bool deg : {false, true}) {
          const std::string text = robot_file(r, mm, deg);
          const RobotModel f = parse_robot_yaml(text, "test:" + r.name());
          ASSERT_EQ(f.dof(), n);
          for (int i = 0; i < n; ++i) {
            const Joint &a = r.joint(i), &b = f.joint(i);
            EXPECT_EQ(a.type, b.type);
            EXPECT_EQ(a.limited, b.limited);
            for (auto [x, y] : {std::pair{a.a, b.a}, {a.d, b.d}, {a.alpha, b.alpha}, {a.theta, b.theta}, {a.min, b.min}, {a.max, b.max}})
              EXPECT_NEAR(x, y, 1e-12) << "joint " << i << " of\n" << text;
          }
          // joints in the file's units: degrees or radians, millimetres or metres
          const Eigen::VectorXd qd = f.joints_to_declared(q);
          for (int i = 0; i < n; ++i) {
            const double factor = r.joint(i).type == JointType::Revolute ? (deg ? 180.0 / M_PI : 1.0) : (mm ? 1000.0 : 1.0);
            EXPECT_NEAR(qd[i], q[i] * factor, 1e-12 * std::max(1.0, std::abs(q[i] * factor))) << "joint " << i;
          }
          EXPECT_POSE_NEAR(tool_pose(f, f.joints_from_declared(qd)), tool_pose(r, q), 1e-12, 1e-12) << text;
        }
    }
  }
}

// A base moves the whole chain rigidly: the tool pose is T_base_0 times the
// chain's, the Jacobian turns with it (the same Jacobian seen from the base
// frame, checked against central differences too), the robot file keeps it in
// every unit, and the solver takes targets in the base frame on both of its
// reach tests (frame 0's origin, not the base's, is what the reach bound is about).
TEST(RandomChains, ABaseMovesTheWholeChainRigidly) {
  std::mt19937_64 rng(77);
  for (int n : {1, 2, 4, 6, 7, 9}) {
    for (int c = 0; c < 4; ++c) {
      const RobotModel plain = bench::random_chain(kRandomChainSeed, n, c);
      const RobotModel r = test::on_a_base(n, c, rng);
      ASSERT_TRUE(r.has_base());
      ASSERT_FALSE(plain.has_base());
      const Eigen::Isometry3d& B = r.T_base_0();
      for (int k = 0; k < 5; ++k) {
        const Eigen::VectorXd q = random_joints(r, rng);
        EXPECT_POSE_NEAR(tool_pose(r, q), B * tool_pose(plain, q), 1e-12, 1e-12) << r.name();
        Eigen::MatrixXd turned(6, n);
        const Eigen::MatrixXd J = geometric_jacobian(plain, q);
        turned << B.linear() * J.topRows<3>(), B.linear() * J.bottomRows<3>();
        EXPECT_MATRIX_NEAR(geometric_jacobian(r, q), turned, 1e-12);
        EXPECT_NEAR(manipulability(r, q), manipulability(plain, q), 1e-9 * std::max(1.0, manipulability(plain, q)));
      }
      for (bool mm : {false, true})
        for (bool deg : {false, true}) {
          const RobotModel f = parse_robot_yaml(robot_file(r, mm, deg), "test:" + r.name());
          EXPECT_POSE_NEAR(f.T_base_0(), B, 1e-12, 1e-12) << robot_file(r, mm, deg);
        }
      SolverOptions o;
      Solver solver(r, o, make_threads_backend(1));
      for (int t = 0; t < 3; ++t) {
        const Eigen::Isometry3d target = tool_pose(r, random_joints(r, rng));
        EXPECT_TRUE(test::solved(r, solver.solve(target), target, o)) << r.name() << " target " << t;
      }
    }
  }
}

TEST(RandomChains, ReachIsMeasuredFromFrameZero) {
  // a 2-joint planar arm (reach 1 m) whose frame 0 sits 5 m up the base's x axis
  Joint j;
  j.a = 0.5;
  const Eigen::Isometry3d base(Eigen::Translation3d(5, 0, 0));
  const RobotModel r("far", DhConvention::Standard, Units{}, {j, j}, {}, Eigen::Isometry3d::Identity(), base);
  EXPECT_NEAR(r.reach_bound(), 1.0, 1e-15);
  EXPECT_FALSE(r.beyond_reach(Eigen::Vector3d(5.9, 0, 0), 1.0));
  EXPECT_TRUE(r.beyond_reach(Eigen::Vector3d(0.5, 0, 0), 1.0)) << "1 m from the base's origin, 4.5 m from frame 0's";
  SolverOptions o;
  o.orientation = Orientation::None;
  Solver solver(r, o, make_threads_backend(1));
  Eigen::Isometry3d near = Eigen::Isometry3d::Identity();
  near.translation() << 5.3, 0.6, 0;
  EXPECT_TRUE(test::solved(r, solver.solve(near), near, o));
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  origin.translation() << 0.5, 0, 0;
  const Result far = solver.solve(origin);
  EXPECT_EQ(far.status, Status::OutOfReach) << to_string(far.status);
  EXPECT_GT(far.position_error_mm, 3000.0);
}

/// Round trips on random chains from home: every target the FK of random
/// joints within the limits, every answer checked with the reference FK and
/// the limits; counts and generations printed per size.
void round_trips(const SolverOptions& o, int chains, int targets, const std::vector<int>& sizes) {
  for (int n : sizes) {
    int solved = 0, total = 0, worst = 0;
    double generations = 0;
    for (int c = 0; c < chains; ++c) {
      const RobotModel r = bench::random_chain(kRandomChainSeed, n, c);
      Solver solver(r, o, make_threads_backend(2));
      std::mt19937_64 rng(static_cast<std::uint64_t>(1000 * n + c));
      for (int t = 0; t < targets; ++t, ++total) {
        const Eigen::Isometry3d target = tool_pose(r, random_joints(r, rng));
        const Result res = solver.solve(target);
        const ::testing::AssertionResult ok = test::solved(r, res, target, o);
        EXPECT_TRUE(ok) << r.name() << " (" << r.joint_types_string() << ", "
                        << (r.convention() == DhConvention::Standard ? "standard" : "modified") << ") target " << t;
        if (!ok) continue;
        ++solved;
        generations += res.generations;
        worst = std::max(worst, res.generations);
      }
    }
    std::cout << "[ chains   ] " << n << " joints, " << o.tolerance_position_mm << " mm / " << o.tolerance_orientation_deg
              << " deg: " << solved << "/" << total << " solved, mean " << (solved ? generations / solved : 0.0)
              << " generations, worst " << worst << std::endl;
  }
}

TEST(RandomChains, RoundTripsFromHome) {
  round_trips(SolverOptions{}, 60, 5, chain_sizes());
}

TEST(RandomChains, RoundTripsAtTracIksTolerance) {
  SolverOptions o;
  o.tolerance_position_mm = 1e-2;                  // 1e-5 m
  o.tolerance_orientation_deg = 1e-5 * 180 / M_PI;  // 1e-5 rad
  round_trips(o, 12, 4, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
}

TEST(RandomChains, ZAxisAndPositionOnlyTargets) {
  for (Orientation orientation : {Orientation::ZAxis, Orientation::None}) {
    SolverOptions o;
    o.orientation = orientation;
    std::mt19937_64 turn(5);
    for (int n : {2, 3, 4, 5, 6, 7, 9}) {
      for (int c = 0; c < 10; ++c) {
        const RobotModel r = bench::random_chain(kRandomChainSeed, n, c);
        Solver solver(r, o, make_threads_backend(1));
        std::mt19937_64 rng(static_cast<std::uint64_t>(3000 * n + c));
        for (int t = 0; t < 3; ++t) {
          const Eigen::Isometry3d target = test::with_free_rotation_drawn(tool_pose(r, random_joints(r, rng)), orientation, turn);
          EXPECT_TRUE(test::solved(r, solver.solve(target), target, o))
              << r.name() << " (" << r.joint_types_string() << ") " << to_string(orientation) << " target " << t;
        }
      }
    }
  }
}

}  // namespace
}  // namespace evoik
