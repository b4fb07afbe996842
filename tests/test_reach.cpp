// Reachability maps (evoik/reach.hpp): the orientation set, the grid, and maps
// checked against a workspace worked out by hand (the Scara's) and against
// poses from the reference FK (every catalog robot).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/reach.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
#include "test_helpers.hpp"
#if EVOIK_HAS_OPENCL
#include "opencl_test_support.hpp"
#endif

namespace evoik {
namespace {

constexpr double kDeg = M_PI / 180.0;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

TEST(ReachOrientations, CountsAxesAndRolls) {
  const auto full = reach_orientations(Orientation::Full, 26, 3);
  ASSERT_EQ(full.size(), 78u);
  for (const Eigen::Matrix3d& R : full) {
    EXPECT_MATRIX_NEAR(R * R.transpose(), Eigen::Matrix3d::Identity(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
  // the tool z axes: straight up first, straight down last, cos t falling evenly
  for (int i = 0; i < 26; ++i) {
    EXPECT_NEAR(full[static_cast<size_t>(3 * i)].col(2).z(), 1.0 - 2.0 * i / 25.0, 1e-12) << "direction " << i;
    for (int r = 1; r < 3; ++r) {
      const Eigen::Matrix3d& R0 = full[static_cast<size_t>(3 * i)];
      const Eigen::Matrix3d& Rr = full[static_cast<size_t>(3 * i + r)];
      EXPECT_LT(angle_between(R0.col(2), Rr.col(2)), 1e-12) << "a roll keeps the axis";
      // turned about the axis by 120 degrees per roll, counter-clockwise
      const Eigen::Matrix3d turn = R0.transpose() * Rr;
      EXPECT_MATRIX_NEAR(turn, Eigen::AngleAxisd(2.0 * M_PI * r / 3, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12);
    }
  }
  EXPECT_LT(angle_between(full.front().col(2), Eigen::Vector3d::UnitZ()), 1e-12);
  EXPECT_LT(angle_between(full.back().col(2), -Eigen::Vector3d::UnitZ()), 1e-12);

  const auto axes = reach_orientations(Orientation::ZAxis, 26, 1);
  ASSERT_EQ(axes.size(), 26u);
  for (int i = 0; i < 26; ++i) EXPECT_MATRIX_NEAR(axes[static_cast<size_t>(i)], full[static_cast<size_t>(3 * i)], 0);
  const auto one = reach_orientations(Orientation::Full, 1, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_LT(angle_between(one[0].col(2), -Eigen::Vector3d::UnitZ()), 1e-12) << "one direction: straight down";
  const auto none = reach_orientations(Orientation::None, 26, 1);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_MATRIX_NEAR(none[0], Eigen::Matrix3d::Identity(), 0);

  EXPECT_THROW(reach_orientations(Orientation::Full, 0, 1), InputError);
  EXPECT_THROW(reach_orientations(Orientation::Full, kMaxReachDirections + 1, 1), InputError);
  EXPECT_THROW(reach_orientations(Orientation::Full, 26, 0), InputError);
  EXPECT_THROW(reach_orientations(Orientation::Full, 26, kMaxReachRolls + 1), InputError);
  EXPECT_THROW(reach_orientations(Orientation::ZAxis, 26, 2), InputError);
  EXPECT_EQ(reach_orientations(Orientation::Full, 1000, 100).size(), static_cast<size_t>(kMaxReachOrientations));
  EXPECT_THROW(reach_orientations(Orientation::Full, 1000, 101), InputError) << "more than kMaxReachOrientations in all";
}

TEST(ReachOrientations, SpreadEvenlyOverTheSphere) {
  // D directions share the sphere's 4 pi: about s = sqrt(4 pi / D) apart. No two
  // nearer than s / 2, and no point of the sphere farther than s from one.
  for (int d : {26, 100, 500}) {
    const auto R = reach_orientations(Orientation::ZAxis, d, 1);
    const double s = std::sqrt(4.0 * M_PI / d);
    double nearest_pair = M_PI;
    for (int i = 0; i < d; ++i)
      for (int j = i + 1; j < d; ++j)
        nearest_pair = std::min(nearest_pair, angle_between(R[static_cast<size_t>(i)].col(2), R[static_cast<size_t>(j)].col(2)));
    EXPECT_GT(nearest_pair, 0.5 * s) << d << " directions";
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g;
    double farthest = 0;
    for (int k = 0; k < 5000; ++k) {
      Eigen::Vector3d p;
      for (int i = 0; i < 3; ++i) p[i] = g(rng);
      double nearest = M_PI;
      for (const auto& Ri : R) nearest = std::min(nearest, angle_between(p, Ri.col(2)));
      farthest = std::max(farthest, nearest);
    }
    EXPECT_LT(farthest, s) << d << " directions";
  }
}

TEST(ReachGrid, CoversTheBoxCentredOnIt) {
  const ReachGrid g({0, -0.2, 0.5}, {1.0, 0.2, 0.5}, 0.3);
  EXPECT_EQ(g.counts(), Eigen::Vector3i(4, 2, 1));
  EXPECT_EQ(g.size(), 8);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3i c = g.cell(i);
    EXPECT_EQ(c[0] + 4 * (c[1] + 2 * c[2]), i) << "x fastest, then y, then z";
  }
  EXPECT_MATRIX_NEAR(g.centre(0), Eigen::Vector3d(0.05, -0.15, 0.5), 1e-12);
  EXPECT_MATRIX_NEAR(g.centre(7), Eigen::Vector3d(0.95, 0.15, 0.5), 1e-12);
  // a whole number of voxels, up to rounding, does not gain one
  EXPECT_EQ(ReachGrid({0, 0, 0}, {1.0, 0.3, 0.7}, 0.1).counts(), Eigen::Vector3i(10, 3, 7));
  // nor far from the base, where the bounds' own rounding (from mm as the CLI converts them, times 0.001: 1e8 and
  // 100000010) is larger than the extent's
  EXPECT_EQ(ReachGrid({1e8 * 0.001, 0, 0}, {100000010 * 0.001, 0.001, 0.001}, 1 * 0.001).counts(), Eigen::Vector3i(10, 1, 1));
  EXPECT_EQ(ReachGrid({10000000 * 0.001, 0, 0}, {10000000.3 * 0.001, 1, 1}, 0.1 * 0.001).counts()[0], 3);
  EXPECT_EQ(ReachGrid({10000000 * 0.001, 0, 0}, {10000300 * 0.001, 1, 1}, 1 * 0.001).counts()[0], 300);
  EXPECT_EQ(ReachGrid({1e5, 0, 0}, {1e5 + 0.0105, 1, 1}, 0.001).counts()[0], 11) << "a part voxel still counts";
  // a robot's cube: symmetric about the base
  const RobotModel puma = load_robot("puma560");
  const ReachGrid around = ReachGrid::around(puma, 0.1);
  EXPECT_MATRIX_NEAR(around.lo(), Eigen::Vector3d::Constant(-puma.reach_bound()), 0);
  EXPECT_MATRIX_NEAR(around.hi(), Eigen::Vector3d::Constant(puma.reach_bound()), 0);
  EXPECT_MATRIX_NEAR(around.centre(0), -around.centre(around.size() - 1), 1e-12);
  // on a base: the cube is about frame 0's origin; one whose corners would lie beyond 1e6 m is refused
  const Eigen::Isometry3d up(Eigen::Translation3d(2, -1, 0.5));
  const RobotModel raised("raised", puma.convention(), puma.declared_units(), puma.joints(), puma.home(), puma.T_flange_tool(), up);
  const ReachGrid around_raised = ReachGrid::around(raised, 0.1);
  EXPECT_MATRIX_NEAR(around_raised.lo(), up.translation() - Eigen::Vector3d::Constant(puma.reach_bound()), 1e-12);
  EXPECT_MATRIX_NEAR(around_raised.hi(), up.translation() + Eigen::Vector3d::Constant(puma.reach_bound()), 1e-12);
  const RobotModel afar("afar", puma.convention(), puma.declared_units(), puma.joints(), puma.home(), puma.T_flange_tool(),
                        Eigen::Isometry3d(Eigen::Translation3d(6e5, 6e5, 6e5)));
  EXPECT_THROW(ReachGrid::around(afar, 1000.0), InputError) << "each coordinate within 1e6 m, the distance 1.04e6 m";

  const auto bad = [](Eigen::Vector3d lo, Eigen::Vector3d hi, double v, const std::string& says) {
    try {
      ReachGrid(lo, hi, v);
      ADD_FAILURE() << "no error; expected: " << says;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  bad({0, 0, 0}, {1, 1, 1}, 0, "voxel: expected an edge above 0");
  bad({0, 0, 0}, {1, 1, 1}, -0.1, "voxel: expected an edge above 0");
  bad({0, 0, 0}, {1, 1, 1}, NAN, "voxel: expected an edge above 0");
  bad({0, 0, 0}, {1, -1, 1}, 0.1, "box y: expected min <= max");
  bad({0, 0, NAN}, {1, 1, 1}, 0.1, "box z: expected finite bounds");
  bad({0, 0, 0}, {2e6, 1, 1}, 0.1, "box x: expected finite bounds within");
  bad({0, 0, 0}, {10, 10, 10}, 1e-5, "voxel: expected at most 2147483647 voxels in the box, found 1e+18");
  // the counts stay ints: 2^31 along one axis is one too many, 2^30 is fine
  bad({-1e6, 0, 0}, {1e6, 0, 0}, 2e6 / 2147483648.0, "voxel: expected at most 2147483647 voxels in the box, found 2.15e+09");
  EXPECT_EQ(ReachGrid({-1e6, 0, 0}, {1e6, 0, 0}, 2e6 / 1073741824.0).counts(), Eigen::Vector3i(1073741824, 1, 1));

  const RobotModel free_slide("slide", DhConvention::Standard, {}, {Joint{JointType::Prismatic, 0, 0, 0, 0, false, 0, 0}});
  EXPECT_THROW(ReachGrid::around(free_slide, 0.1), InputError);
  // a reach bound beyond where targets may lie (1e6 m): the box must be given
  const Joint far_slide{JointType::Prismatic, 0, 0, 0, 0, true, -9e5, 9e5};
  const RobotModel far("far", DhConvention::Standard, {}, {far_slide, far_slide, far_slide});
  EXPECT_THROW(ReachGrid::around(far, 1000.0), InputError);
}

/// The Scara's workspace, worked out from its D-H table (host/robots/scara.yaml):
/// the tool points straight down, at radius r from the base axis with
/// r^2 = a1^2 + a2^2 + 2 a1 a2 cos q2, q2 in [-150, 150] deg, at the azimuth
/// q1 + atan2(a2 sin q2, a1 + a2 cos q2) with q1 in [-160, 160] deg, and at
/// z = -(d3 + 114.5) mm with d3 in [-550, 100] mm. +1: inside by more than
/// `margin` mm, -1: outside by more, 0: nearer the boundary than that.
int scara_inside(const Eigen::Vector3d& p_m, double margin) {
  const double a1 = 250, a2 = 350, x = p_m.x() * 1000, y = p_m.y() * 1000, z = p_m.z() * 1000;
  const double r = std::hypot(x, y);
  const double r_min = std::sqrt(a1 * a1 + a2 * a2 + 2 * a1 * a2 * std::cos(150 * kDeg)), r_max = a1 + a2;
  const double z_lo = -(100 + 114.5), z_hi = 550 - 114.5;
  if (r < r_min - margin || r > r_max + margin || z < z_lo - margin || z > z_hi + margin) return -1;
  if (r < r_min + margin || r > r_max - margin || z < z_lo + margin || z > z_hi - margin) return 0;
  const double q2 = std::acos(std::clamp((r * r - a1 * a1 - a2 * a2) / (2 * a1 * a2), -1.0, 1.0));
  const double slack = margin / r;  // the margin as an angle at this radius
  int verdict = -1;
  for (double s : {1.0, -1.0}) {  // elbow either way
    const double offset = std::atan2(a2 * std::sin(s * q2), a1 + a2 * std::cos(s * q2));
    const double q1 = std::remainder(std::atan2(y, x) - offset, 2 * M_PI);
    if (std::abs(q1) < 160 * kDeg - slack) return 1;
    if (std::abs(q1) < 160 * kDeg + slack) verdict = 0;
  }
  return verdict;
}

struct ReachCase {
  Orientation orientation;
  int directions, rolls;
  int reachable;  // orientations reached inside the workspace: those pointing straight down
};

class ReachScara : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Backend> backend() {
#if EVOIK_HAS_OPENCL
    if (GetParam() == "opencl") {
      EXPECT_TRUE(test::opencl_device()) << "no OpenCL device";
      return make_opencl_backend();
    }
#endif
    return make_threads_backend();
  }
};

TEST_P(ReachScara, MapMatchesTheWorkspaceWorkedOutByHand) {
#if EVOIK_HAS_OPENCL
  if (GetParam() == "opencl") EVOIK_NEED_OPENCL();
#else
  if (GetParam() == "opencl") GTEST_SKIP() << "built without OpenCL";
#endif
  const RobotModel scara = load_robot("scara");
  const ReachGrid grid({-0.65, -0.65, -0.25}, {0.65, 0.65, 0.45}, 0.1);  // 13 x 13 x 7
  for (const ReachCase c : {ReachCase{Orientation::ZAxis, 6, 1, 1}, ReachCase{Orientation::Full, 2, 3, 3},
                            ReachCase{Orientation::None, 1, 1, 1}}) {
    SolverOptions o;
    o.orientation = c.orientation;
    o.max_generations = 100;
    o.precision = default_precision(GetParam());  // OpenCL in float, threads in double (its reference)
    Solver solver(scara, o, backend());
    ReachOptions ro;
    ro.directions = c.directions;
    ro.rolls = c.rolls;
    int inside = 0, outside = 0, wrong = 0;
    std::int64_t next = 0;
    const ReachSummary sum = map_reach(solver, grid, ro, [&](const ReachCell& cell) {
      EXPECT_EQ(cell.index, next++) << "voxels in index order";
      EXPECT_EQ(cell.tried, static_cast<int>(reach_orientations(c.orientation, c.directions, c.rolls).size()));
      const int v = scara_inside(cell.centre, 2.0);
      if (v == 0) return;
      const int expected = v > 0 ? c.reachable : 0;
      (v > 0 ? inside : outside)++;
      if (cell.reached != expected && ++wrong <= 10)
        ADD_FAILURE() << "voxel " << cell.cell.transpose() << " at " << (cell.centre * 1000).transpose() << " mm: reached "
                      << cell.reached << ", expected " << expected << " (" << (v > 0 ? "inside" : "outside") << ")";
    });
    EXPECT_EQ(wrong, 0) << "orientation mode " << static_cast<int>(c.orientation);
    EXPECT_EQ(next, grid.size());
    EXPECT_GT(inside, 300) << "the box holds much of the workspace";
    EXPECT_GT(outside, 300);
    EXPECT_EQ(sum.voxels, grid.size());
    EXPECT_EQ(sum.voxels_tried, grid.size()) << "every centre is within the reach bound";
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, ReachScara, ::testing::Values("threads", "opencl"), test::StringParamName());

class ReachCatalog : public ::testing::TestWithParam<std::string> {};

TEST_P(ReachCatalog, VoxelsAtReachablePositionsAreReached) {
  // one-voxel grids at tool positions of random joints, position only: each must be reached
  const RobotModel r = load_robot(GetParam());
  SolverOptions o;
  o.orientation = Orientation::None;
  o.max_generations = 100;
  Solver solver(r, o, make_threads_backend(1));
  std::mt19937_64 rng(11);
  for (int t = 0; t < 25; ++t) {
    const Eigen::VectorXd q = test::random_joints(r, rng);
    const Eigen::Vector3d p = tool_pose(r, q).translation();
    const ReachGrid one(p, p, 0.01);
    ASSERT_EQ(one.size(), 1);
    ASSERT_TRUE(test::matrix_near(one.centre(0), p, 1e-15));
    ReachCell got;
    const ReachSummary sum = map_reach(solver, one, {}, [&](const ReachCell& c) { got = c; });
    EXPECT_EQ(got.tried, 1);
    EXPECT_EQ(got.reached, 1) << GetParam() << " at " << p.transpose() << " m (FK of " << q.transpose() << ")";
    EXPECT_EQ(sum.targets_reached, got.reached);
  }
  // beyond the reach bound: not solved, not reached
  const Eigen::Vector3d far(0, 0, 1.01 * r.reach_bound() + 0.01);
  ReachCell got;
  got.tried = -1;
  const ReachSummary sum = map_reach(solver, ReachGrid(far, far, 0.01), {}, [&](const ReachCell& c) { got = c; });
  EXPECT_EQ(got.tried, 0);
  EXPECT_EQ(got.reached, 0);
  EXPECT_EQ(sum.voxels_tried, 0);
  EXPECT_EQ(sum.generations, 0);
}

INSTANTIATE_TEST_SUITE_P(Catalog, ReachCatalog, ::testing::ValuesIn(catalog_names()), test::StringParamName());

TEST(ReachMap, SameMapForAnyChunkAndThreadCount) {
  const RobotModel puma = load_robot("puma560");
  const ReachGrid grid({-0.9, -0.9, -0.5}, {0.9, 0.9, 0.9}, 0.3);
  std::vector<std::vector<int>> maps;
  std::vector<ReachSummary> sums;
  // 180 voxels of 6 orientations: all in one batch, 7 voxels a batch (the last one 5), one voxel a batch
  for (const auto& [threads, chunk] : std::vector<std::pair<int, int>>{{2, 0}, {1, 45}, {2, 1}}) {
    SolverOptions o;
    o.max_generations = 60;
    o.seed = 5;
    Solver solver(puma, o, make_threads_backend(threads));
    ReachOptions ro;
    ro.directions = 6;
    ro.chunk = chunk;
    std::vector<int> map;
    long within = 0;  // centres within the reach bound, counted here
    sums.push_back(map_reach(solver, grid, ro, [&](const ReachCell& c) {
      map.push_back(c.reached);
      const bool in = c.centre.norm() <= puma.reach_bound() + o.tolerance_position_mm / 1000.0;
      within += in;
      EXPECT_EQ(c.tried, in ? 6 : 0) << "voxel " << c.index;
    }));
    maps.push_back(map);
    EXPECT_EQ(sums.back().voxels_tried, within);
    EXPECT_GT(within, 20);
    EXPECT_LT(within, grid.size());
    long reached = 0, voxels = 0;
    for (int v : map) reached += v, voxels += v > 0;
    EXPECT_EQ(sums.back().targets_reached, reached);
    EXPECT_EQ(sums.back().voxels_reached, voxels);
    EXPECT_EQ(sums.back().orientations, 6);
  }
  EXPECT_EQ(maps[0], maps[1]);
  EXPECT_EQ(maps[0], maps[2]);
  EXPECT_EQ(sums[0].generations, sums[1].generations);
  EXPECT_EQ(sums[0].generations, sums[2].generations);
  EXPECT_GT(sums[0].targets_reached, 0);
  EXPECT_LT(sums[0].targets_reached, sums[0].targets_tried) << "the box holds unreachable targets too";
}

TEST(ReachMap, StartsFromTheStartGiven) {
  // the robot's home given as the start is the default exactly; another start
  // takes other generation counts to much the same map
  const RobotModel puma = load_robot("puma560");
  const ReachGrid grid({-0.6, -0.6, 0.0}, {0.6, 0.6, 0.6}, 0.3);
  SolverOptions o;
  o.max_generations = 40;
  Solver solver(puma, o, make_threads_backend(2));
  const auto run = [&](const Eigen::VectorXd& start) {
    ReachOptions ro;
    ro.directions = 3;
    ro.start = start;
    std::vector<int> map;
    const ReachSummary sum = map_reach(solver, grid, ro, [&](const ReachCell& c) { map.push_back(c.reached); });
    return std::make_pair(map, sum);
  };
  const auto home = run({}), given_home = run(puma.home());
  Eigen::VectorXd other(6);
  other << 90 * kDeg, -60 * kDeg, 120 * kDeg, 45 * kDeg, -60 * kDeg, 30 * kDeg;
  const auto moved = run(other);
  EXPECT_EQ(home.first, given_home.first);
  EXPECT_EQ(home.second.generations, given_home.second.generations);
  EXPECT_NE(home.second.generations, moved.second.generations) << "the start is used";
  EXPECT_NEAR(static_cast<double>(moved.second.targets_reached), static_cast<double>(home.second.targets_reached),
              0.05 * static_cast<double>(home.second.targets_reached));
  EXPECT_GT(home.second.targets_reached, 20);
}

TEST(ReachMap, RefusesBeforeSolvingWhatItCannotNumber) {
  const RobotModel puma = load_robot("puma560");
  Solver solver(puma, SolverOptions{}, make_threads_backend(1));
  const ReachGrid big({-1, -1, -1}, {1, 1, 1}, 2.0 / 1200);  // 1200^3 = 1.7e9 voxels
  ReachOptions ro;
  ro.directions = 3;
  int calls = 0;
  EXPECT_THROW(map_reach(solver, big, ro, [&](const ReachCell&) { ++calls; }), InputError);
  ro.directions = 1;
  ro.chunk = -1;
  EXPECT_THROW(map_reach(solver, ReachGrid({0, 0, 0}, {0, 0, 0}, 0.1), ro, [&](const ReachCell&) { ++calls; }), InputError);
  // a bad start, with the first voxels beyond the reach bound (not solved): refused before any voxel
  ro.chunk = 1;
  ro.start = Eigen::VectorXd::Constant(6, 100.0);
  EXPECT_THROW(map_reach(solver, ReachGrid({-5, 0, 0}, {0.1, 0, 0}, 0.1), ro, [&](const ReachCell&) { ++calls; }), InputError);
  ro.start = Eigen::VectorXd::Zero(5);
  EXPECT_THROW(map_reach(solver, ReachGrid({-5, 0, 0}, {0.1, 0, 0}, 0.1), ro, [&](const ReachCell&) { ++calls; }), InputError);
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace evoik
