// Paths (evoik/path.hpp): waypoints solved in order, each from the answer to
// the one before; checked with the reference FK, against joint-space paths
// whose every waypoint has a known continuous solution, and the search's
// choice against the solver's own answers.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <set>

#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/path.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
#include "test_helpers.hpp"
#if EVOIK_HAS_OPENCL
#include "opencl_test_support.hpp"
#endif

namespace evoik {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::function<std::unique_ptr<Backend>()> threads(int n = 1) {
  return [n] { return make_threads_backend(n); };
}

using test::joint_segment;

/// The tool poses of joint vectors: the targets of a path through them.
std::vector<Eigen::Isometry3d> poses_of(const RobotModel& r, const std::vector<Eigen::VectorXd>& q) {
  std::vector<Eigen::Isometry3d> poses;
  for (const Eigen::VectorXd& x : q) poses.push_back(tool_pose(r, x));
  return poses;
}

// A path led out of reach keeps to its branch: each waypoint beyond the reach
// bound keeps a best pose near the one before (the Solver's restarts out of
// reach, SolverOptions::out_of_reach_restarts, made them jump from branch to
// branch: J4 and J6 turned by 100-300 deg between waypoints), and the first
// near the last converged answer (the best of every island was taken, and the
// islands that set out from random joints gave it: a jump of 60 deg at seed 2).
TEST(PathSolver, APathLedOutOfReachKeepsToItsBranch) {
  const RobotModel puma = load_catalog_robot("puma560");
  Eigen::VectorXd q0(6);
  q0 << 0.3, -0.8, 0.6, 0.2, 0.5, -0.1;
  const Eigen::Isometry3d T0 = tool_pose(puma, q0);
  const Eigen::Vector3d out = T0.translation().normalized();
  std::vector<Eigen::Isometry3d> targets;
  for (int k = 0; k < 40; ++k) {
    Eigen::Isometry3d T = T0;
    T.translation() += out * (0.05 * k);
    targets.push_back(T);
  }
  for (const std::uint64_t seed : {0, 1, 2, 3}) {
    SolverOptions o;
    o.seed = seed;
    PathSolver path(puma, o, threads());
    const std::vector<PathPoint> got = path.solve(targets, q0);
    int beyond = 0;
    for (size_t k = 1; k < got.size(); ++k) {
      if (got[k].result.status != Status::OutOfReach) continue;
      ++beyond;
      const Eigen::VectorXd d = puma.joint_difference(got[k].result.joints, got[k - 1].result.joints);
      EXPECT_LT(d.cwiseAbs().maxCoeff() * 180 / M_PI, 45)
          << "seed " << seed << ", waypoint " << k << ": " << got[k].result.joints.transpose() * 180 / M_PI << " after "
          << to_string(got[k - 1].result.status) << " " << got[k - 1].result.joints.transpose() * 180 / M_PI;
    }
    EXPECT_GE(beyond, 15) << "seed " << seed;
  }
}

TEST(PathStep, JointsInTheirOwnUnits) {
  const RobotModel scara = load_robot("scara");  // RRPR, J4 limited to +-360 deg
  PathOptions o;
  Eigen::VectorXd a = Eigen::VectorXd::Zero(4), b = a;
  b << 10 * kDeg, -12 * kDeg, -0.05, 0;
  Step s = largest_step(scara, a, b, o);
  EXPECT_EQ(s.joint, 2) << "5 cm of 10 cm beats 12 deg of 30";
  EXPECT_NEAR(s.ratio, 0.5, 1e-12);
  EXPECT_NEAR(s.amount, 0.05, 1e-15) << "metres";
  EXPECT_NEAR(s.norm, 1.0 / 3 + 0.4 + 0.5, 1e-12) << "the sum over the joints";
  b[3] = 350 * kDeg;  // a limited joint goes the whole way
  s = largest_step(scara, a, b, o);
  EXPECT_EQ(s.joint, 3);
  EXPECT_NEAR(s.ratio, 350.0 / 30.0, 1e-12);
  EXPECT_NEAR(s.amount, 350 * kDeg, 1e-12) << "radians";
  // a continuous joint (no limits) is measured modulo a turn
  const RobotModel spin("spin", DhConvention::Standard, {}, {Joint{JointType::Revolute, 0.1, 0, 0, 0, false, 0, 0}});
  s = largest_step(spin, Eigen::VectorXd::Constant(1, 175 * kDeg), Eigen::VectorXd::Constant(1, -175 * kDeg), o);
  EXPECT_EQ(s.joint, 0);
  EXPECT_NEAR(s.ratio, 10.0 / 30.0, 1e-12);
  EXPECT_NEAR(s.amount, 10 * kDeg, 1e-12);
  s = largest_step(scara, a, a, o);
  EXPECT_EQ(s.joint, -1);
  EXPECT_EQ(s.ratio, 0.0);
  EXPECT_EQ(s.norm, 0.0);
  // a step of 1e-320 rad allowed: the amount is still the joint's move (not rebuilt from the ratio)
  PathOptions tiny;
  tiny.max_step_rad = 1e-300;
  s = largest_step(scara, a, b, tiny);
  EXPECT_EQ(s.joint, 3);
  EXPECT_NEAR(s.amount, 350 * kDeg, 1e-12);
}

class PathCatalog : public ::testing::TestWithParam<std::string> {};

TEST_P(PathCatalog, JointSpacePathsAreFollowedContinuously) {
  const RobotModel r = load_robot(GetParam());
  std::mt19937_64 rng(21);
  SolverOptions so;
  PathSolver path(r, so, threads());
  Solver plain(r, so, make_threads_backend(1));
  int points = 0, continuous = 0, searched = 0, independent_jumps = 0;
  double largest = 0;
  for (int k = 0; k < 6; ++k) {
    const std::vector<Eigen::VectorXd> q = joint_segment(r, rng, 30, 60 * kDeg);
    const std::vector<Eigen::Isometry3d> targets = poses_of(r, q);
    const std::vector<PathPoint> got = path.solve(targets, q.front());
    ASSERT_EQ(got.size(), targets.size());
    Eigen::VectorXd previous = q.front();
    for (size_t i = 0; i < got.size(); ++i) {
      const PathPoint& p = got[i];
      ++points;
      ASSERT_TRUE(p.result.converged()) << GetParam() << " path " << k << " waypoint " << i;
      const Eigen::Isometry3d T = tool_pose(r, p.result.joints);
      EXPECT_LE((T.translation() - targets[i].translation()).norm() * 1000, 1.0 * 1.001) << "reference FK, waypoint " << i;
      EXPECT_LE(rotation_distance(T.linear(), targets[i].linear()) / kDeg, 0.5 * 1.001) << "reference FK, waypoint " << i;
      EXPECT_TRUE(r.within_limits(p.result.joints, 1e-9));
      ASSERT_FALSE(p.result.solutions.empty());
      EXPECT_EQ(p.result.solutions[0].joints, p.result.joints) << "the answer first";
      const Step st = largest_step(r, previous, p.result.joints, path.path_options());
      EXPECT_EQ(p.step.joint, st.joint);
      EXPECT_EQ(p.step.amount, st.amount);
      EXPECT_EQ(p.continuous, st.ratio <= 1.0);
      continuous += p.continuous;
      searched += p.searched;
      if (st.joint >= 0 && r.joint(st.joint).type == JointType::Revolute) largest = std::max(largest, st.amount);
      // waypoint i is problem id i, solved from the previous answer: the same answer, whole turns aside
      ProblemSetup same;
      same.id = static_cast<std::uint32_t>(i);
      same.target = targets[i];
      same.start = previous;
      if (!p.searched) {  // its joints unwound, then moved toward the middle of the limits unless that makes a jump
        // (or the previous answer already met it: the joints held)
        const Result alone = plain.solve_batch({same}).front();
        Solution want{alone.joints, alone.position_error_mm, alone.orientation_error_deg, alone.generations};
        unwind_turns(r, so, targets[i], previous, want);
        if (Solution moved = want; alone.generations > 0 && toward_mid_range(r, so, path.path_options(), targets[i], moved) &&
                                   largest_step(r, previous, moved.joints, path.path_options()).ratio <= 1.0)
          want = moved;
        EXPECT_TRUE(test::matrix_near(want.joints, p.result.joints, 1e-12)) << "waypoint " << i;
        EXPECT_EQ(alone.generations, p.result.generations);
      }
      // the same waypoint solved from home, as a batch would, whole turns taken out
      same.start = r.home();
      const Result from_home = plain.solve_batch({same}).front();
      if (i > 0 && from_home.converged() &&
          largest_step(r, previous, nearest_turns(r, previous, from_home.joints), path.path_options()).ratio > 1)
        ++independent_jumps;
      previous = p.result.joints;
    }
  }
  std::cout << "[ path     ] " << GetParam() << ": " << continuous << "/" << points << " continuous, " << searched
            << " searched, largest revolute step " << largest / kDeg << " deg; solved from home instead, " << independent_jumps
            << " would change branch" << std::endl;
  // every waypoint has a continuous solution (the segment's joints, at most 1.3 deg a step)
  EXPECT_EQ(continuous, points);
}

INSTANTIATE_TEST_SUITE_P(Catalog, PathCatalog, ::testing::ValuesIn(catalog_names()), test::StringParamName());

/// Candidate a (its step and its sweep) is the better answer: continuous before not, then the smaller sweep.
bool better(const Step& a, double a_sweep, const Step& b, double b_sweep) {
  return (a.ratio <= 1) != (b.ratio <= 1) ? a.ratio <= 1 : a_sweep < b_sweep;
}

TEST(PathSearch, TakesTheSolutionThatMovesLeast) {
  // a step allowed so small that every waypoint searches: the answer is the
  // candidate (the plain solve's answer and the search's solutions) that moves least
  const RobotModel puma = load_robot("puma560");
  SolverOptions so;
  PathOptions po;
  po.max_step_rad = 1e-9;
  po.max_step_m = 1e-9;
  PathSolver path(puma, so, threads(), po);
  Solver plain(puma, so, make_threads_backend(1));
  std::mt19937_64 rng(5);
  const std::vector<Eigen::VectorXd> q = joint_segment(puma, rng, 8, 40 * kDeg);
  const std::vector<Eigen::Isometry3d> targets = poses_of(puma, q);
  const std::vector<PathPoint> got = path.solve(targets, q.front());
  Eigen::VectorXd previous = q.front();
  for (size_t i = 0; i < got.size(); ++i) {
    const PathPoint& p = got[i];
    ASSERT_TRUE(p.result.converged());
    if (i == 0) {  // the start reaches the first waypoint as it is: no step
      EXPECT_FALSE(p.searched);
      EXPECT_EQ(p.step.joint, -1);
      EXPECT_TRUE(p.continuous);
      continue;
    }
    EXPECT_TRUE(p.searched);
    EXPECT_FALSE(p.continuous);
    ASSERT_GE(p.result.solutions.size(), 3u) << "the plain answer and the search's";
    EXPECT_EQ(p.result.solutions[0].joints, p.result.joints) << "the answer first";
    ProblemSetup same;
    same.id = static_cast<std::uint32_t>(i);
    same.target = targets[i];
    same.start = previous;
    const Result alone = plain.solve_batch({same}).front();
    EXPECT_GT(p.result.generations, alone.generations) << "both solves' generations";
    // the plain answer is among the candidates, unwound
    Solution unwound{alone.joints, alone.position_error_mm, alone.orientation_error_deg, 0};
    unwind_turns(puma, so, targets[i], previous, unwound);
    bool found = false;
    for (const Solution& x : p.result.solutions) found = found || x.joints == unwound.joints;
    EXPECT_TRUE(found) << "waypoint " << i;
    const Step chosen = largest_step(puma, previous, p.result.joints, po);
    const double chosen_sweep = arm_sweep(puma, previous, p.result.joints);
    EXPECT_EQ(p.step.joint, chosen.joint);
    for (const Solution& x : p.result.solutions) {
      EXPECT_EQ(x.joints, nearest_turns(puma, previous, x.joints, 0.5 * kDeg)) << "every candidate unwound";
      EXPECT_FALSE(better(largest_step(puma, previous, x.joints, po), arm_sweep(puma, previous, x.joints), chosen, chosen_sweep))
          << "waypoint " << i;
      const Eigen::Isometry3d T = tool_pose(puma, x.joints);
      EXPECT_LE((T.translation() - targets[i].translation()).norm() * 1000, 1.001);
    }
    previous = p.result.joints;
  }
  // searched paths are the same every run
  const std::vector<PathPoint> again = path.solve(targets, q.front());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(again[i].result.joints, got[i].result.joints) << i;
}

/// The path of `robot` from `start` through the poses of start + k * per (k = 0..count) made with joint `wrist`
/// unlimited, so that the targets drive it on past its limit; checks that every waypoint converged and that each
/// jump moved `wrist` most and left every other joint within 5 deg, and returns the number of jumps.
int wrist_turns_back(const RobotModel& robot, int wrist, const Eigen::VectorXd& start, const Eigen::VectorXd& per, int count) {
  std::vector<Joint> joints = robot.joints();
  joints[static_cast<size_t>(wrist)].limited = false;
  const RobotModel free_wrist(robot.name() + " free wrist", robot.convention(), robot.declared_units(), joints, robot.home(),
                              robot.T_flange_tool());
  std::vector<Eigen::Isometry3d> targets;
  for (int k = 0; k <= count; ++k) targets.push_back(tool_pose(free_wrist, Eigen::VectorXd(start + k * per)));
  PathSolver path(robot, SolverOptions{}, threads());
  const std::vector<PathPoint> got = path.solve(targets, start);
  int jumps = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_TRUE(got[i].result.converged()) << robot.name() << ", waypoint " << i;
    if (i == 0 || got[i].continuous) continue;
    ++jumps;
    // the jump: the wrist back by about a turn, the rest of the arm where it was
    EXPECT_EQ(got[i].step.joint, wrist) << robot.name() << ", waypoint " << i;
    const Eigen::VectorXd d = got[i].result.joints - got[i - 1].result.joints;
    for (int j = 0; j < robot.dof(); ++j) {
      if (j == wrist) continue;
      EXPECT_LT(std::abs(d[j]), 5 * kDeg) << robot.name() << ", waypoint " << i << ", joint " << j + 1 << ": " << (d / kDeg).transpose();
    }
  }
  return jumps;
}

TEST(PathSearch, ContinuousBeforeSmallerOverall) {
  // the candidate order: any continuous one before any other, then the smaller move over all joints
  const auto step = [](double ratio, double norm) {
    Step s;
    s.joint = 0;
    s.ratio = ratio;
    s.norm = norm;
    return s;
  };
  const Step one_far = step(1.2, 1.2), all_near = step(0.9, 2.0), two_far = step(5.0, 7.0);
  EXPECT_TRUE(better(all_near, 2.0, one_far, 1.0)) << "continuous first, whatever it sweeps";
  EXPECT_TRUE(better(one_far, 1.0, two_far, 2.0));
  EXPECT_TRUE(better(two_far, 1.0, one_far, 2.0)) << "then the smaller sweep, not the smaller sum of steps";
  // a UR5 path past its last joint's +360 deg (the targets of a wrist turning on past the limit):
  // where the wrist cannot go on, the answer turns the wrist back (one joint, 355 deg) rather than
  // swing the whole arm (each joint less, 600 deg in all)
  const Eigen::VectorXd start = (Eigen::VectorXd(6) << 10, -60, 80, -20, 30, 340).finished() * kDeg;
  const Eigen::VectorXd per = (Eigen::VectorXd(6) << 0.5, 0, 0, 0, 0, 5).finished() * kDeg;  // J6 340 to 380 deg
  EXPECT_EQ(wrist_turns_back(load_robot("ur5"), 5, start, per, 8), 1) << "one wrist turn back, where J6 would pass +360 deg";
}

// The Puma's wrist (J4) driven past its +180 deg limit: the answer turns the wrist back by a turn (one joint, 359
// deg: 12 allowed steps) rather than swing the shoulder and elbow round (67 and 135 deg, 9 steps in all, which the
// sum of steps preferred: a review). The arm sweeps least that way.
TEST(PathSearch, AWristTurnedBackBeatsTheArmSwungRound) {
  const Eigen::VectorXd start = (Eigen::VectorXd(6) << 0, -45, 160, 150, 45, 0).finished() * kDeg;
  const Eigen::VectorXd per = (Eigen::VectorXd(6) << 0, 0, 0, 1, 0, 0).finished() * kDeg;  // J4 150 to 190 deg
  EXPECT_EQ(wrist_turns_back(load_robot("puma560"), 3, start, per, 40), 1) << "one wrist turn back, where J4 would pass +180 deg";
}

TEST(PathSearch, TheSweepIsEachJointsMoveTimesItsLever) {
  // one joint at a time: its move times the tool point's distance from its axis (the Jacobian's column), plus a
  // tenth of the chain's fixed lengths per radian for a revolute joint
  const RobotModel puma = load_robot("puma560");
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 10, -30, 120, 20, 40, -10).finished() * kDeg;
  const Eigen::MatrixXd J = geometric_jacobian(puma, q);
  for (int j = 0; j < 6; ++j) {
    Eigen::VectorXd to = q;
    to[j] += 0.2;
    EXPECT_NEAR(arm_sweep(puma, q, to), 0.2 * (J.col(j).head<3>().norm() + 0.1 * puma.fixed_lengths()), 1e-12) << "joint " << j + 1;
  }
  EXPECT_EQ(arm_sweep(puma, q, q), 0.0);
  EXPECT_GT(arm_sweep(puma, q, Eigen::VectorXd(q + 0.1 * Eigen::VectorXd::Ones(6))), 0.0);
}

TEST(PathSearch, AnUnreachableWaypointIsSkippedOver) {
  const RobotModel puma = load_robot("puma560");
  std::mt19937_64 rng(9);
  const std::vector<Eigen::VectorXd> q = joint_segment(puma, rng, 3, 10 * kDeg);
  std::vector<Eigen::Isometry3d> targets = {tool_pose(puma, q[0]), tool_pose(puma, q[1]), tool_pose(puma, q[2])};
  targets[1].translation() = Eigen::Vector3d(0, 0, 5.0);  // 5 m up: beyond the reach bound
  SolverOptions so;
  so.max_generations = 50;
  PathSolver path(puma, so, threads());
  const std::vector<PathPoint> got = path.solve(targets, q[0]);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_TRUE(got[0].continuous);
  EXPECT_FALSE(got[1].result.converged());
  EXPECT_FALSE(got[1].continuous);
  EXPECT_FALSE(got[1].searched);
  EXPECT_EQ(got[1].step.joint, -1) << "a waypoint not reached has no step";
  ASSERT_TRUE(got[2].result.converged());
  // measured from the last converged answer, waypoint 0's
  const Step st = largest_step(puma, got[0].result.joints, got[2].result.joints, path.path_options());
  EXPECT_EQ(got[2].step.joint, st.joint);
  EXPECT_EQ(got[2].step.amount, st.amount);
  EXPECT_TRUE(got[2].continuous);
  // without a start, the first waypoint has nothing to be continuous with (from home, 100 deg away or not)
  const std::vector<PathPoint> unstarted = path.solve({targets[0], targets[2]});
  EXPECT_TRUE(unstarted[0].continuous);
  EXPECT_FALSE(unstarted[0].searched);
  EXPECT_EQ(unstarted[0].step.joint, -1);
  EXPECT_GE(unstarted[1].step.joint, 0) << "the second is measured from the first";
}

// A stop check ends a path's waypoints where it says stop: each one after
// it is the last converged answer, Stopped, no generation run; once it says
// go again, the path goes on from that answer.
TEST(PathSearch, AStopCheckEndsTheWaypoints) {
  const RobotModel puma = load_robot("puma560");
  std::mt19937_64 rng(19);
  const std::vector<Eigen::VectorXd> q = joint_segment(puma, rng, 6, 10 * kDeg);
  const std::vector<Eigen::Isometry3d> targets = poses_of(puma, q);
  SolverOptions so;
  PathSolver plain(puma, so, threads()), stopping(puma, so, threads());
  const std::vector<PathPoint> want = plain.solve(targets, q[0]);
  bool stop = false;
  stopping.set_stop_check([&] { return stop; });
  stopping.restart(q[0]);
  std::vector<PathPoint> got;
  for (size_t k = 0; k < targets.size(); ++k) {
    stop = k == 2 || k == 3;
    got.push_back(stopping.next(targets[k]));
  }
  for (size_t k : {0, 1}) {
    ASSERT_TRUE(got[k].result.converged()) << k;
    EXPECT_EQ(got[k].result.joints, want[k].result.joints) << k;
  }
  for (size_t k : {2, 3}) {
    EXPECT_EQ(got[k].result.status, Status::Stopped) << k;
    EXPECT_EQ(got[k].result.generations, 0) << k;
    EXPECT_EQ(got[k].result.joints, got[1].result.joints) << k << ": from the last converged answer";
    EXPECT_FALSE(got[k].continuous) << k;
    EXPECT_FALSE(got[k].searched) << k;
    const double mm = (tool_pose(puma, got[k].result.joints).translation() - targets[k].translation()).norm() * 1000;
    EXPECT_NEAR(got[k].result.position_error_mm, mm, 1e-9 * mm) << k;
  }
  for (size_t k : {4, 5}) {
    ASSERT_TRUE(got[k].result.converged()) << k;
    EXPECT_TRUE(got[k].continuous) << k;
    EXPECT_TRUE(test::solved(puma, got[k].result, targets[k], so)) << k;
  }
}

TEST(PathSearch, SameAnswersEveryRunAndBadInputRefused) {
  const RobotModel ur5 = load_robot("ur5");
  std::mt19937_64 rng(3);
  const std::vector<Eigen::VectorXd> q = joint_segment(ur5, rng, 10, 60 * kDeg);
  const std::vector<Eigen::Isometry3d> targets = poses_of(ur5, q);
  PathSolver one(ur5, SolverOptions{}, threads(1)), two(ur5, SolverOptions{}, threads(2));
  const auto a = one.solve(targets, q.front()), b = one.solve(targets, q.front()), c = two.solve(targets, q.front());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].result.joints, b[i].result.joints) << "restart: the same ids again";
    EXPECT_EQ(a[i].result.joints, c[i].result.joints) << "any thread count";
  }
  EXPECT_THROW(one.restart(Eigen::VectorXd::Zero(5)), InputError);
  EXPECT_THROW(one.restart(Eigen::VectorXd::Constant(6, 100.0)), InputError);
  SolverOptions several;
  several.solutions = 2;
  EXPECT_THROW(PathSolver(ur5, several, threads()), InputError);
  PathOptions bad;
  bad.max_step_rad = 0;
  EXPECT_THROW(PathSolver(ur5, SolverOptions{}, threads(), bad), InputError);
  bad = {};
  bad.search_solutions = 1;
  EXPECT_THROW(PathSolver(ur5, SolverOptions{}, threads(), bad), InputError);
}

// Bad input in the library's path calls is an evoik error, checked first
// (a review): a waypoint that is no rigid pose anywhere in the path is
// named before any solve (a NaN at waypoint 1500 was found after 1500 solves,
// unnamed), the path's state untouched; a moved-from PathSolver throws from
// every call (its accessors crashed); steps and joint differences of the
// wrong size are refused (they read past the shorter vector).
TEST(PathSolver, BadInputIsNamedBeforeAnySolve) {
  const RobotModel ur5 = load_robot("ur5");
  std::mt19937_64 rng(5);
  const std::vector<Eigen::VectorXd> q = joint_segment(ur5, rng, 40, 60 * kDeg);
  const std::vector<Eigen::Isometry3d> targets = poses_of(ur5, q);
  PathSolver path(ur5, SolverOptions{}, threads(1));
  int solves = 0;
  path.set_stop_check([&solves] { return ++solves < 0; });  // asked each generation: counts the work done
  const std::vector<PathPoint> good = path.solve(targets, q.front());
  ASSERT_GT(solves, 0);
  std::vector<Eigen::Isometry3d> bad = targets;
  bad[30].matrix()(0, 3) = std::nan("");
  solves = 0;
  try {
    path.solve(bad, q.front());
    ADD_FAILURE() << "a NaN waypoint was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "waypoint 30: expected finite values");
  }
  EXPECT_EQ(solves, 0) << "checked before the first solve";
  bad[30] = targets[30];
  bad[31].linear() *= 2;  // not a rotation
  EXPECT_THROW(path.solve(bad, q.front()), InputError);
  EXPECT_EQ(solves, 0);
  // the state as the good solve left it: the next waypoint from its last answer, as on a path that saw no bad one
  PathSolver fresh(ur5, SolverOptions{}, threads(1));
  fresh.solve(targets, q.front());
  const Eigen::Isometry3d further = tool_pose(ur5, q.back() + Eigen::VectorXd::Constant(6, 0.01));
  EXPECT_EQ(path.next(further).result.joints, fresh.next(further).result.joints) << "the state as it was";

  PathSolver moved = std::move(path);
  EXPECT_EQ(moved.robot().name(), "ur5");
  EXPECT_THROW(path.robot(), Error);
  EXPECT_THROW(path.options(), Error);
  EXPECT_THROW(path.path_options(), Error);
  EXPECT_THROW(path.backend_description(), Error);
  EXPECT_THROW(path.next(targets[0]), Error);

  EXPECT_THROW(largest_step(ur5, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), PathOptions{}), InputError);
  EXPECT_THROW(ur5.joint_difference(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(6)), InputError);
  EXPECT_THROW(ur5.normalized(Eigen::VectorXd::Zero(7)), InputError);
  EXPECT_THROW(ur5.joints_to_declared(Eigen::VectorXd::Zero(5)), InputError);
  EXPECT_THROW(ur5.joints_from_declared(Eigen::VectorXd::Zero(5)), InputError);
  try {
    ur5.joint(6);
    ADD_FAILURE() << "joint 6 of 6 taken";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "robot 'ur5': expected a joint index from 0 to 5, found 6");
  }
  // a start names its joint (it said "expected joint values within the limits")
  Eigen::VectorXd start = ur5.home();
  start[4] = 7.0;
  EXPECT_EQ(start_problem(ur5, start), "expected q5 within [-6.28318531, 6.28318531] rad, found 7");
  start[4] = std::nan("");
  EXPECT_EQ(start_problem(ur5, start), "expected a finite q5, found nan");
  start[4] = 2 * M_PI + 3e-9;  // past by more than kLimitSlack, the same to 9 digits: shown to the digits that tell
  EXPECT_EQ(start_problem(ur5, start), "expected q5 within [-6.283185307, 6.283185307] rad, found 6.28318531");
}

/// The sum over the limited joints of (q - middle)^2 in half ranges: what Redundancy::MidRange lowers.
double limit_cost(const RobotModel& r, const Eigen::VectorXd& q) {
  double sum = 0;
  for (int j = 0; j < r.dof(); ++j)
    if (const Joint& jt = r.joint(j); jt.limited) sum += std::pow((q[j] - 0.5 * (jt.max + jt.min)) / (0.5 * (jt.max - jt.min)), 2);
  return sum;
}

/// Reference errors of q at a target, as the solver measures them (mm; deg as the orientation asks).
std::pair<double, double> errors_at(const RobotModel& r, const Eigen::VectorXd& q, const Eigen::Isometry3d& target, Orientation o) {
  const Eigen::Isometry3d T = tool_pose(r, q);
  return {(T.translation() - target.translation()).norm() * 1000, orientation_error_deg(T.linear(), target.linear(), o)};
}

/// What toward_mid_range must give, when it moves an answer: within both tolerances by the reference FK, with
/// those errors, no worse than the answer's own (or within 1e-6), within the limits, nearer the middle, and no
/// joint more than half its allowed step away.
void expect_a_good_move(const RobotModel& r, const SolverOptions& so, const PathOptions& po, const Eigen::Isometry3d& target,
                        const Solution& before, const Solution& after, const std::string& what) {
  const auto [mm, deg] = errors_at(r, after.joints, target, so.orientation);
  EXPECT_LE(mm, so.tolerance_position_mm) << what;
  EXPECT_LE(deg, so.tolerance_orientation_deg) << what;
  EXPECT_NEAR(after.position_error_mm, mm, 1e-9) << what << ": the reference FK's errors";
  EXPECT_NEAR(after.orientation_error_deg, deg, 1e-9) << what;
  EXPECT_LE(mm, std::max(before.position_error_mm, 1e-6)) << what << ": no less accurate than the answer";
  EXPECT_LE(deg, std::max(before.orientation_error_deg, 1e-6)) << what;
  EXPECT_EQ(after.generation, before.generation) << what;
  EXPECT_TRUE(r.within_limits(after.joints, 0)) << what << "\n" << after.joints.transpose();
  EXPECT_LT(limit_cost(r, after.joints), limit_cost(r, before.joints)) << what << ": nearer the middle";
  const Step st = largest_step(r, before.joints, after.joints, po);
  EXPECT_LE(st.ratio, 0.5) << what << ": at most half a step";
  EXPECT_GT(st.amount, 0) << what;
}

TEST(PathRedundancy, MovesAlongTheSelfMotionTowardTheMiddle) {
  // 7 joints with the whole pose; 6 joints with the z axis or the position only; the Scara's prismatic joint in metres
  const std::vector<std::pair<std::string, Orientation>> cases = {
      {"iiwa14", Orientation::Full},   {"panda", Orientation::Full}, {"pa10-7c", Orientation::Full}, {"puma560", Orientation::ZAxis},
      {"kuka", Orientation::ZAxis},    {"ur5", Orientation::None},   {"scara", Orientation::None}};
  for (const auto& [name, o] : cases) {
    const RobotModel r = load_robot(name);
    SolverOptions so;
    so.orientation = o;
    const PathOptions po;
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 2e-5);
    int moved = 0, at_limits = 0, tried_at_limits = 0;
    for (int k = 0; k < 40; ++k) {
      const Eigen::VectorXd exact = test::random_joints(r, rng);
      Eigen::VectorXd q = exact;
      if (k >= 20)  // one or two joints at a limit
        for (int t = 0; t < 1 + k % 2; ++t) {
          const int j = static_cast<int>(rng() % static_cast<std::uint64_t>(r.dof()));
          if (r.joint(j).limited) q[j] = rng() % 2 ? r.joint(j).max : r.joint(j).min;
        }
      const Eigen::Isometry3d target = tool_pose(r, q);
      // an answer as the solver gives one: near the target, its errors measured
      for (int j = 0; j < r.dof(); ++j)
        if (!r.joint(j).limited || (q[j] != r.joint(j).max && q[j] != r.joint(j).min)) q[j] += noise(rng);
      for (int j = 0; j < r.dof(); ++j)
        if (r.joint(j).limited) q[j] = std::clamp(q[j], r.joint(j).min, r.joint(j).max);
      Solution s{q, 0, 0, 3};
      std::tie(s.position_error_mm, s.orientation_error_deg) = errors_at(r, q, target, o);
      const Solution before = s;
      tried_at_limits += k >= 20;
      if (!toward_mid_range(r, so, po, target, s)) {
        EXPECT_EQ(s.joints, q) << name << ": kept as it was";
        continue;
      }
      ++moved;
      at_limits += k >= 20;
      expect_a_good_move(r, so, po, target, before, s, name + " " + std::to_string(k));
    }
    std::cout << "[ redund   ] " << name << ": " << moved << " of 40 moved, " << at_limits << " of " << tried_at_limits
              << " with joints at a limit" << std::endl;
    EXPECT_GE(moved, 30) << name;  // random joints are seldom where the self-motion cannot move them
  }
}

TEST(PathRedundancy, NothingToMoveOrNothingToMoveFor) {
  std::mt19937_64 rng(2);
  const RobotModel puma = load_robot("puma560"), iiwa = load_robot("iiwa14");
  const Eigen::VectorXd q = test::random_joints(puma, rng), qi = test::random_joints(iiwa, rng);
  Solution s{q, 0.1, 0.1, 1};
  EXPECT_FALSE(toward_mid_range(puma, SolverOptions{}, PathOptions{}, tool_pose(puma, q), s)) << "6 joints, the whole pose: no self-motion";
  EXPECT_EQ(s.joints, q);
  PathOptions none;
  none.redundancy = Redundancy::None;
  s = {qi, 0.1, 0.1, 1};
  EXPECT_FALSE(toward_mid_range(iiwa, SolverOptions{}, none, tool_pose(iiwa, qi), s));
  EXPECT_EQ(s.joints, qi);
  // four continuous joints reaching a point: redundant, but no limit to keep off
  std::vector<Joint> spin(4, Joint{JointType::Revolute, 0.2, M_PI / 2, 0.1, 0, false, 0, 0});
  const RobotModel free("free", DhConvention::Standard, {}, spin);
  SolverOptions position;
  position.orientation = Orientation::None;
  const Eigen::VectorXd qf = Eigen::VectorXd::Constant(4, 0.3);
  s = {qf, 0.1, 0, 1};
  EXPECT_FALSE(toward_mid_range(free, position, PathOptions{}, tool_pose(free, qf), s));
  EXPECT_EQ(s.joints, qf);
  // the gain is a fraction in (0, 1]
  for (double g : {0.0, -0.1, 1.5, std::nan("")}) {
    PathOptions bad;
    bad.redundancy_gain = g;
    EXPECT_THROW(bad.validate(), InputError) << g;
  }
  PathOptions one;
  one.redundancy_gain = 1;
  EXPECT_NO_THROW(one.validate());
}

// A path that holds its pose holds its joints, with the default mid-range
// redundancy too: a waypoint the last answer already meets is that answer
// (generations 0, no step), not a move along the self-motion (the iiwa's
// joints once drifted 5.9, 5.2, 4.5 deg... on a dwell, from a start that met
// the pose exactly; hunt). Where the dwell follows a solved waypoint too.
TEST(PathRedundancy, AHeldPoseHoldsItsJoints) {
  for (const auto& [name, o] : std::vector<std::pair<std::string, Orientation>>{{"iiwa14", Orientation::Full}, {"ur5", Orientation::ZAxis}}) {
    const RobotModel r = load_robot(name);
    SolverOptions so;
    so.orientation = o;
    std::mt19937_64 rng(23);
    const Eigen::VectorXd start = test::random_joints(r, rng), other = test::random_joints(r, rng);
    PathSolver path(r, so, threads());
    const std::vector<PathPoint> held = path.solve(std::vector<Eigen::Isometry3d>(5, tool_pose(r, start)), start);
    for (size_t k = 0; k < held.size(); ++k) {
      EXPECT_EQ(held[k].result.generations, 0) << name << " waypoint " << k;
      EXPECT_EQ(held[k].result.joints, r.normalized(start)) << name << " waypoint " << k;
      EXPECT_TRUE(held[k].continuous) << name << " waypoint " << k;
      EXPECT_EQ(held[k].step.joint, -1) << name << " waypoint " << k;
    }
    // a dwell after a waypoint solved (and moved toward the middle): the answer stays
    std::vector<Eigen::Isometry3d> dwell(4, tool_pose(r, other));
    const std::vector<PathPoint> after = path.solve(dwell, start);
    ASSERT_TRUE(after[0].result.converged()) << name;
    for (size_t k = 1; k < after.size(); ++k) {
      EXPECT_EQ(after[k].result.generations, 0) << name << " waypoint " << k;
      EXPECT_EQ(after[k].result.joints, after[0].result.joints) << name << " waypoint " << k;
    }
  }
}

/// A backend whose every child is the joints that `answer` gives for its
/// problem's target: the solver's answer is exactly those joints (errors by
/// the reference FK), so that the path's own choices can be tested apart from
/// what the evolutionary search finds.
class ScriptedBackend : public Backend {
 public:
  explicit ScriptedBackend(std::function<Eigen::VectorXd(const Eigen::Isometry3d&)> answer) : answer_(std::move(answer)) {}
  std::string name() const override { return "threads"; }
  std::string description() const override { return "scripted"; }
  void configure(const RobotModel& robot, const KernelConfig& config) override {
    robot_.emplace(robot);
    config_ = config;
  }
  void load(const std::vector<ProblemSetup>& problems) override {
    answers_.clear();
    errors_.clear();
    for (const ProblemSetup& p : problems) {
      answers_.push_back(answer_(p.target));
      const Eigen::Isometry3d T = tool_pose(*robot_, answers_.back());
      errors_.push_back({static_cast<float>((T.translation() - p.target.translation()).norm() * 1000),
                         static_cast<float>(orientation_error_deg(T.linear(), p.target.linear(), config_.orientation))});
    }
  }
  void evaluate(const GenerationRequest& request, std::vector<ChildError>& errors) override {
    errors.clear();
    for (int slot : request.active)
      for (size_t c = 0; c < request.children.size(); ++c) errors.push_back(errors_[static_cast<size_t>(slot)]);
  }
  std::vector<Eigen::VectorXd> gather_joints(const std::vector<std::pair<int, int>>& slot_child) override {
    std::vector<Eigen::VectorXd> out;
    for (const auto& [slot, child] : slot_child) out.push_back(answers_[static_cast<size_t>(slot)]);
    return out;
  }

 private:
  std::function<Eigen::VectorXd(const Eigen::Isometry3d&)> answer_;
  std::optional<RobotModel> robot_;
  KernelConfig config_;
  std::vector<Eigen::VectorXd> answers_;
  std::vector<ChildError> errors_;
};

TEST(PathRedundancy, AMoveNeverMakesAJump) {
  // The solver's answers scripted: joints from far out in their ranges (0.7 of each half range), every joint
  // moving 0.9 of its allowed step a waypoint, one way or the other. Moving them toward the middle (the whole
  // way asked for, gain 1) would often make a step a jump; where it would, the answer stays the solver's.
  const RobotModel r = load_robot("iiwa14");  // limits symmetric about 0
  SolverOptions so;
  PathOptions po;
  po.max_step_rad = 2 * kDeg;
  po.redundancy_gain = 1;
  std::mt19937_64 rng(8);
  int refused = 0, moved = 0;
  for (int k = 0; k < 4; ++k) {
    std::vector<Eigen::VectorXd> q(1, Eigen::VectorXd(r.dof()));
    Eigen::VectorXd delta(r.dof());
    for (int j = 0; j < r.dof(); ++j) {
      q[0][j] = 0.7 * (rng() % 2 ? 1.0 : -1.0) * r.joint(j).max;
      delta[j] = (rng() % 2 ? 0.9 : -0.9) * po.max_step_rad;
    }
    for (int i = 1; i < 12; ++i) q.push_back(q.back() + delta);
    const std::vector<Eigen::Isometry3d> targets = poses_of(r, q);
    const auto script = [&](const Eigen::Isometry3d& T) {  // the segment's joints for that waypoint
      for (size_t i = 0; i < targets.size(); ++i)
        if (targets[i].isApprox(T, 1e-12)) return q[i];
      ADD_FAILURE() << "a target not on the segment";
      return q[0];
    };
    PathSolver path(r, so, [&] { return std::make_unique<ScriptedBackend>(script); }, po);
    const std::vector<PathPoint> got = path.solve(targets, q.front());
    Eigen::VectorXd previous = q.front();
    for (size_t i = 0; i < got.size(); ++i) {
      ASSERT_TRUE(got[i].result.converged()) << i;
      // from the previous answer (moved or not), the solver's answer steps `before`, the moved one `after`
      Solution x{q[i], 0, 0, 1};
      // (not the first: its start meets it, generations 0, and a held pose holds its joints)
      const bool moves = got[i].result.generations > 0 && toward_mid_range(r, so, po, targets[i], x);
      const double before = largest_step(r, previous, q[i], po).ratio, after = largest_step(r, previous, x.joints, po).ratio;
      const std::string what = "segment " + std::to_string(k) + " waypoint " + std::to_string(i);
      if (moves && after > std::max(1.0, before)) {
        refused += before <= 1;
        EXPECT_EQ(got[i].result.joints, q[i]) << what << ": the move would make a jump, or a larger one";
      } else if (moves) {
        ++moved;
        EXPECT_EQ(got[i].result.joints, x.joints) << what;
      } else {
        EXPECT_EQ(got[i].result.joints, q[i]) << what;
      }
      EXPECT_EQ(got[i].continuous, largest_step(r, previous, got[i].result.joints, po).ratio <= 1) << what;
      if (before <= 1) {
        EXPECT_TRUE(got[i].continuous) << what << ": a continuous answer stays continuous";
      }
      previous = got[i].result.joints;
    }
  }
  std::cout << "[ redund   ] " << moved << " moves kept, " << refused << " refused as jumps" << std::endl;
  EXPECT_GT(refused, 0) << "the case this test is for";
  EXPECT_GT(moved, 0);
}

TEST(PathRedundancy, PathsOnRandomChainsOnABase) {
  // random chains on random bases, both D-H conventions, prismatic joints, each orientation mode where the chain
  // is redundant for it: every answer within the tolerances (reference FK) and the limits, and moved
  std::mt19937_64 rng(17);
  const std::vector<std::pair<int, Orientation>> sizes = {{7, Orientation::Full}, {8, Orientation::Full}, {6, Orientation::ZAxis},
                                                          {5, Orientation::None}};
  std::set<DhConvention> conventions;
  for (const auto& [n, o] : sizes)
    for (int c = 0; c < 3; ++c) {
      const RobotModel r = test::on_a_base(n, c, rng);
      conventions.insert(r.convention());
      SolverOptions so;
      so.orientation = o;
      PathOptions none;
      none.redundancy = Redundancy::None;
      PathSolver mid(r, so, threads()), least(r, so, threads(), none);
      const std::vector<Eigen::VectorXd> q = joint_segment(r, rng, 25, 40 * kDeg);
      const std::vector<Eigen::Isometry3d> targets = poses_of(r, q);
      const auto a = mid.solve(targets, q.front()), b = least.solve(targets, q.front());
      int differ = 0;
      for (size_t i = 0; i < a.size(); ++i) {
        const std::string what = r.name() + " waypoint " + std::to_string(i);
        ASSERT_TRUE(a[i].result.converged()) << what;
        const auto [mm, deg] = errors_at(r, a[i].result.joints, targets[i], o);
        EXPECT_LE(mm, so.tolerance_position_mm) << what;
        EXPECT_LE(deg, so.tolerance_orientation_deg) << what;
        EXPECT_TRUE(r.within_limits(a[i].result.joints, 1e-9)) << what;
        differ += a[i].result.joints != b[i].result.joints;
      }
      EXPECT_GT(differ, 0) << r.name() << ": mid-range moved some answers";
    }
  EXPECT_EQ(conventions.size(), 2u) << "both D-H conventions";
}

TEST(PathRedundancy, ACyclicPathRepeatsItself) {
  // The tool traces a closed loop 8 times. Following the least motion, a
  // 7-joint arm's joints drift along the self-motion from lap to lap (the
  // pseudo-inverse's known lack of repeatability); pulled toward the middle
  // of the limits they settle on one joint loop.
  const RobotModel r = load_robot("iiwa14");
  std::mt19937_64 rng(11);
  const int laps = 8, per_lap = 60;
  Solver alone(r, SolverOptions{}, make_threads_backend(1));
  int drifting = 0, tries = 0;
  for (int k = 0; k < 4; ++k) {
    // a start within the middle half of each range, whose loop is reachable (every point solved alone, from home)
    Eigen::VectorXd a(r.dof());
    std::vector<Eigen::Isometry3d> loop;
    for (bool reachable = false; !reachable;) {
      ASSERT_LT(++tries, 40) << "no start found whose loop is reachable";
      for (int j = 0; j < r.dof(); ++j) a[j] = std::uniform_real_distribution<double>(0.5 * r.joint(j).min, 0.5 * r.joint(j).max)(rng);
      const Eigen::Isometry3d T0 = tool_pose(r, a);
      loop.clear();
      for (int i = 1; i <= laps * per_lap; ++i) {
        const double t = 2 * M_PI * i / per_lap;
        Eigen::Isometry3d T = T0;
        T.translation() += Eigen::Vector3d(0.05 * (std::cos(t) - 1), 0.05 * std::sin(t), 0.02 * std::sin(2 * t));
        loop.push_back(T);
      }
      reachable = true;
      for (int i = 0; i < per_lap && reachable; ++i) reachable = alone.solve(loop[static_cast<size_t>(i)]).converged();
    }
    double drift[2];
    for (Redundancy mode : {Redundancy::MidRange, Redundancy::None}) {
      PathOptions po;
      po.redundancy = mode;
      PathSolver path(r, SolverOptions{}, threads(), po);
      const std::vector<PathPoint> got = path.solve(loop, a);
      for (size_t i = 0; i < got.size(); ++i) {
        ASSERT_TRUE(got[i].result.converged()) << "start " << k << " waypoint " << i;
        const auto [mm, deg] = errors_at(r, got[i].result.joints, loop[i], Orientation::Full);
        EXPECT_LE(mm, 1.0) << i;
        EXPECT_LE(deg, 0.5) << i;
        EXPECT_TRUE(r.within_limits(got[i].result.joints, 0)) << i;
        if (mode == Redundancy::MidRange) {
          EXPECT_TRUE(got[i].continuous) << "start " << k << " waypoint " << i;
        }
      }
      // how far the last lap's end lies from the lap's before (the same pose)
      const Eigen::VectorXd& last = got[laps * per_lap - 1].result.joints;
      const Eigen::VectorXd& before = got[(laps - 1) * per_lap - 1].result.joints;
      drift[mode == Redundancy::None] = (last - before).cwiseAbs().maxCoeff();
    }
    std::cout << "[ cyclic   ] start " << k << ": last lap's drift " << drift[0] / kDeg << " deg mid-range, " << drift[1] / kDeg
              << " deg least motion" << std::endl;
    EXPECT_LT(drift[0], 1e-3 * kDeg) << "start " << k << ": mid-range repeats its joints lap after lap";
    drifting += drift[1] > 0.1 * kDeg;
  }
  EXPECT_GE(drifting, 2) << "the least motion drifts: what the pull toward the middle is for";
}

TEST(PathTurns, WholeTurnsWithinTheLimits) {
  const RobotModel ur5 = load_robot("ur5");  // every joint +-360 deg
  Eigen::VectorXd previous = Eigen::VectorXd::Zero(6), q = previous;
  previous[0] = 359 * kDeg;
  q[0] = -1e-4 * kDeg;  // a turn up: 359.9999, inside
  EXPECT_NEAR(nearest_turns(ur5, previous, q)[0], (360 - 1e-4) * kDeg, 1e-12);
  q[0] = 1e-4 * kDeg;  // a turn up is past +360 by 1e-4 deg: only with slack, and clamped
  EXPECT_EQ(nearest_turns(ur5, previous, q)[0], q[0]);
  EXPECT_EQ(nearest_turns(ur5, previous, q, 1e-3 * kDeg)[0], 2 * M_PI);
  EXPECT_EQ(nearest_turns(ur5, previous, q, 1e-5 * kDeg)[0], q[0]) << "past by more than the slack";
  q[0] = 100 * kDeg;  // nearer as it is than a turn away
  EXPECT_EQ(nearest_turns(ur5, previous, q)[0], q[0]);
  // a joint of a turn or less (the Kuka's J1, +-185 deg is more; the Puma's J1, +-160, less)
  const RobotModel puma = load_robot("puma560");
  Eigen::VectorXd pp = Eigen::VectorXd::Zero(6), pq = pp;
  pp[0] = 150 * kDeg;
  pq[0] = -150 * kDeg;
  EXPECT_EQ(nearest_turns(puma, pp, pq)[0], pq[0]);
  pp[5] = 250 * kDeg;  // the Puma's J6, +-266 deg
  pq[5] = -100 * kDeg;
  EXPECT_NEAR(nearest_turns(puma, pp, pq)[5], 260 * kDeg, 1e-12);
  // a continuous joint: any number of turns
  const RobotModel spin("spin", DhConvention::Standard, {}, {Joint{JointType::Revolute, 0.1, 0, 0, 0, false, 0, 0}});
  EXPECT_NEAR(nearest_turns(spin, Eigen::VectorXd::Constant(1, 710 * kDeg), Eigen::VectorXd::Constant(1, 10 * kDeg))[0], 730 * kDeg, 1e-12);
  // ... except where only limited joints are moved (the Solver's answers: continuous ones stay in (-180, 180])
  EXPECT_EQ(nearest_turns(spin, Eigen::VectorXd::Constant(1, 710 * kDeg), Eigen::VectorXd::Constant(1, 10 * kDeg), 0,
                          TurnJoints::Limited)[0],
            10 * kDeg);
  // limits of many turns: the turn nearest the reference, however far out, and the fewest turns back
  // within the limits where that lies past one (in closed form: no loop over the turns between)
  const RobotModel wide("wide", DhConvention::Standard, {}, {Joint{JointType::Revolute, 0.1, 0, 0, 0, true, -1e5, 1e5}});
  const auto moved = [&](double reference, double q) {
    return nearest_turns(wide, Eigen::VectorXd::Constant(1, reference), Eigen::VectorXd::Constant(1, q), 0, TurnJoints::Limited)[0];
  };
  EXPECT_NEAR(moved(9e4, 1), 1 + 2 * M_PI * std::round((9e4 - 1) / (2 * M_PI)), 1e-9);
  EXPECT_NEAR(std::abs(moved(9e4, 1) - 9e4), std::abs(std::remainder(9e4 - 1, 2 * M_PI)), 1e-9);
  const double top = moved(1e5, 1);  // the nearest value lies past +1e5 or not: either way within, at most a turn below
  EXPECT_LE(top, 1e5);
  EXPECT_GT(top, 1e5 - 2 * M_PI);
  EXPECT_NEAR(std::remainder(top - 1, 2 * M_PI), 0, 1e-9);
}

TEST(PathTurns, AClampedTurnKeepsThePoseWithinTheTolerances) {
  // the UR5's J1 at 0.05 deg, from 359.5: a turn up lands 0.05 deg past +360, within the
  // 0.5 deg slack; clamped to 360 the tool moves about 0.6 mm (0.05 deg at 0.65 m)
  const RobotModel ur5 = load_robot("ur5");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6), previous = q;
  q << 0.05, -60, 80, -20, 30, 40;
  q *= kDeg;
  previous = q;
  previous[0] = 359.5 * kDeg;
  const Eigen::Isometry3d target = tool_pose(ur5, q);
  Eigen::VectorXd at_limit = q;
  at_limit[0] = 2 * M_PI;
  const double moved_mm = (tool_pose(ur5, at_limit).translation() - target.translation()).norm() * 1000;
  ASSERT_GT(moved_mm, 0.3);
  ASSERT_LT(moved_mm, 1.0);
  SolverOptions loose;  // 1 mm: clamped, and the errors are the reference's
  Solution s{q, 0.01, 0.01, 1};
  unwind_turns(ur5, loose, target, previous, s);
  EXPECT_EQ(s.joints[0], 2 * M_PI);
  EXPECT_NEAR(s.position_error_mm, moved_mm, 1e-9);
  EXPECT_NEAR(s.orientation_error_deg, 0.05, 1e-6);
  SolverOptions tight;  // 0.2 mm: the clamped pose is out, the joint stays (no turn without the clamp)
  tight.tolerance_position_mm = 0.2;
  Solution t{q, 0.01, 0.01, 1};
  unwind_turns(ur5, tight, target, previous, t);
  EXPECT_EQ(t.joints, q);
  EXPECT_EQ(t.position_error_mm, 0.01);
  // the Solver's answers (TurnJoints::Limited) are never clamped: the joint stays, within 1 mm too
  Solution u{q, 0.01, 0.01, 1};
  unwind_turns(ur5, loose, target, previous, u, TurnJoints::Limited);
  EXPECT_EQ(u.joints, q);
  EXPECT_EQ(u.position_error_mm, 0.01);
  // the Puma's J4 (+-180 deg, a turn exactly) at 179.9 deg from a start at -10 deg: -180.1 is past the limit,
  // so it stays for the Solver, and the path takes -180 (clamped within the slack)
  const RobotModel puma = load_robot("puma560");
  Eigen::VectorXd pq(6), start = Eigen::VectorXd::Zero(6);
  pq << 10, -40, 150, 179.9, 30, 20;
  pq *= kDeg;
  start[3] = -10 * kDeg;
  const Eigen::Isometry3d pt = tool_pose(puma, pq);
  Solution v{pq, 0.0, 0.0, 1};
  unwind_turns(puma, loose, pt, start, v, TurnJoints::Limited);
  EXPECT_EQ(v.joints, pq);
  unwind_turns(puma, loose, pt, start, v, TurnJoints::All);
  EXPECT_EQ(v.joints[3], puma.joint(3).min);
  EXPECT_GT(v.orientation_error_deg, 0.05);
}

TEST(PathTurns, AContinuousJointIsUnwrapped) {
  // one continuous joint turning 720 deg in 5 deg steps: the answers count the turns
  const RobotModel spin("spin", DhConvention::Standard, {}, {Joint{JointType::Revolute, 0.3, 0, 0, 0, false, 0, 0},
                                                              Joint{JointType::Revolute, 0.2, 0, 0, 0, true, -2.0, 2.0}});
  SolverOptions so;
  so.orientation = Orientation::None;
  PathSolver path(spin, so, threads());
  std::vector<Eigen::Isometry3d> targets;
  std::vector<double> angle;
  for (int i = 0; i <= 144; ++i) {
    Eigen::VectorXd q(2);
    q << i * 5 * kDeg, 0.5;
    angle.push_back(q[0]);
    targets.push_back(tool_pose(spin, q));
  }
  Eigen::VectorXd start(2);
  start << 0, 0.5;
  const auto got = path.solve(targets, start);
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_TRUE(got[i].continuous) << i;
    EXPECT_NEAR(got[i].result.joints[0], angle[i], 0.02) << "waypoint " << i;
  }
}

// A continuous joint far out (many turns from 0): the unwound answer is
// measured again, so that its reported errors are its own and it is kept only
// within the tolerances; a start beyond 1e6 rad is bad input (a start of 1e17
// came back converged, 905 mm off).
TEST(PathTurns, AContinuousJointFarOutIsMeasuredAgain) {
  const RobotModel spin("spin", DhConvention::Standard, {}, {Joint{JointType::Revolute, 0.3, 0, 0, 0, false, 0, 0},
                                                              Joint{JointType::Revolute, 0.2, 0, 0, 0, true, -2.0, 2.0}});
  SolverOptions so;
  so.orientation = Orientation::None;
  so.tolerance_position_mm = 1e-3;
  Eigen::VectorXd q(2);
  q << 0.3, 0.5;
  const Eigen::Isometry3d target = tool_pose(spin, q);
  for (double turns : {1e3, 1e5}) {
    Eigen::VectorXd start(2);
    start << 0.3 + 2 * M_PI * turns, 0.5;
    PathSolver path(spin, so, threads());
    const auto got = path.solve({target}, start);
    ASSERT_TRUE(got[0].result.converged()) << turns;
    EXPECT_NEAR(got[0].result.joints[0], start[0], 1e-3) << "unwound to the start's turn, " << turns;
    const auto [mm, deg] = pose_errors(tool_pose(spin, got[0].result.joints), target, so.orientation);
    EXPECT_EQ(mm, got[0].result.position_error_mm) << "the unwound joints' own error, " << turns;
    EXPECT_LE(mm, so.tolerance_position_mm) << turns;
  }
  Eigen::VectorXd far(2);
  far << 1e17, 0.5;
  PathSolver path(spin, so, threads());
  EXPECT_THROW(path.solve({target}, far), InputError);
  // wound up to the 1e6 rad a joint without limits may take, and on: past it, the solver's joints (a jump),
  // not a waypoint that the next one's start check would refuse
  Eigen::VectorXd edge(2);
  edge << 1e6 - 0.5, 0.5;
  std::vector<Eigen::Isometry3d> turning;
  for (int i = 1; i <= 6; ++i) {
    Eigen::VectorXd x(2);
    x << edge[0] + 0.2 * i, 0.5;
    turning.push_back(tool_pose(spin, x));
  }
  PathSolver winding(spin, so, threads());
  const auto wound = winding.solve(turning, edge);
  int jumps = 0;
  for (size_t i = 0; i < wound.size(); ++i) {
    EXPECT_TRUE(wound[i].result.converged()) << i;
    EXPECT_LE(std::abs(wound[i].result.joints[0]), 1e6) << i;
    // past the edge the numbers jump back by some 159,000 turns: not continuous for whoever reads them (it was; hunt)
    const double previous = i == 0 ? edge[0] : wound[i - 1].result.joints[0];
    const bool jumped = std::abs(wound[i].result.joints[0] - previous) > M_PI;
    EXPECT_EQ(wound[i].continuous, !jumped) << i << ": " << previous << " to " << wound[i].result.joints[0];
    jumps += jumped;
  }
  EXPECT_EQ(jumps, 1);
}

#if EVOIK_HAS_OPENCL
TEST(PathOpenCl, FollowsThePathsAsThreadsDo) {
  // float kernels: the same continuity, answers within float rounding of the threads backend's where no search ran
  EVOIK_NEED_OPENCL();
  for (const std::string name : {"puma560", "panda"}) {
    const RobotModel r = load_robot(name);
    std::mt19937_64 rng(33);
    SolverOptions so;
    so.precision = Precision::Float;
    PathSolver cl(r, so, [] { return make_opencl_backend(); });
    SolverOptions reference = so;  // the threads backend in double, its reference arithmetic
    reference.precision = Precision::Double;
    PathSolver th(r, reference, threads(2));
    for (int k = 0; k < 2; ++k) {
      const std::vector<Eigen::VectorXd> q = joint_segment(r, rng, 20, 60 * kDeg);
      const std::vector<Eigen::Isometry3d> targets = poses_of(r, q);
      const auto a = cl.solve(targets, q.front()), b = th.solve(targets, q.front());
      for (size_t i = 0; i < a.size(); ++i) {
        ASSERT_TRUE(a[i].result.converged()) << name << " waypoint " << i;
        EXPECT_TRUE(a[i].continuous) << name << " waypoint " << i;
        const Eigen::Isometry3d T = tool_pose(r, a[i].result.joints);
        EXPECT_LE((T.translation() - targets[i].translation()).norm() * 1000, 1.001) << name << " waypoint " << i;
        EXPECT_LE(rotation_distance(T.linear(), targets[i].linear()) / kDeg, 0.5 * 1.001) << name << " waypoint " << i;
        EXPECT_LT((a[i].result.joints - b[i].result.joints).cwiseAbs().maxCoeff(), 2 * kDeg) << name << " waypoint " << i;
      }
    }
  }
}

// A float backend on a robot without a reach bound: a waypoint too far out
// for the tolerance is bad input before any waypoint is solved, named by its
// index (next() threw at it, after the waypoints before it were solved).
TEST(PathOpenCl, AToleranceTooFineFarOutIsRefusedBeforeSolving) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = parse_robot_yaml(test::kRailRobot, "lin.yaml");
  SolverOptions so;
  so.precision = Precision::Float;
  so.orientation = Orientation::None;
  so.tolerance_position_mm = 0.01;
  PathSolver cl(r, so, [] { return make_opencl_backend(); });
  int stop_checks = 0;  // asked once per solve before its problems go to the backend
  cl.set_stop_check([&] { return ++stop_checks, false; });
  std::vector<Eigen::Isometry3d> waypoints(3, Eigen::Isometry3d::Identity());
  waypoints[0].translation() = Eigen::Vector3d(0.5, 0, 0.3);
  waypoints[1].translation() = Eigen::Vector3d(0.5, 0, 0.4);
  waypoints[2].translation() = Eigen::Vector3d(0.5, 0, 8000);
  try {
    (void)cl.solve(waypoints);
    FAIL() << "solved a path whose last waypoint float cannot resolve to 0.01 mm";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("waypoint 2: tol-pos: 0.01 mm is finer than a float backend resolves on lin", 0), 0u) << e.what();
  }
  EXPECT_EQ(stop_checks, 0) << "no waypoint is solved";
  EXPECT_EQ(cl.target_tolerance_problem(waypoints[1]), "");
  EXPECT_NE(cl.target_tolerance_problem(waypoints[2]), "");
  waypoints.pop_back();
  for (const PathPoint& p : cl.solve(waypoints)) EXPECT_TRUE(p.result.converged());
  EXPECT_GT(stop_checks, 0);
}
#endif

}  // namespace
}  // namespace evoik
