// The C interface (evoik/evoik.h, libevoik_c.so) against the C++ solver it
// wraps: the same answers bit for bit for the same ids and options, its FK
// against the reference, its options parsed as the CLI's flags, and every
// error a code and a message with nothing written.
#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <locale>
#include <memory>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <signal.h>
#include <sys/time.h>
#include <unistd.h>

#include "evoik/evoik.h"
#include "evoik/version.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/path.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
#include "evoik/threads_backend.hpp"
#include "test_helpers.hpp"
#if EVOIK_HAS_OPENCL
#include "opencl_test_support.hpp"
#endif

namespace evoik {
namespace {

struct SolverDeleter {
  void operator()(evoik_solver* s) const { evoik_solver_destroy(s); }
};
using CSolver = std::unique_ptr<evoik_solver, SolverDeleter>;

CSolver make(const char* robot, const char* options) {
  evoik_solver* s = nullptr;
  EXPECT_EQ(evoik_solver_create(&s, robot, options), EVOIK_OK) << robot << " " << (options ? options : "NULL") << ": " << evoik_last_error();
  return CSolver(s);
}

/// The message of a call that must fail with `code`, checked to contain `part`.
::testing::AssertionResult fails(int rc, int code, const std::string& part) {
  const std::string message = evoik_last_error();
  if (rc != code) return ::testing::AssertionFailure() << "returned " << rc << ", expected " << code << " (" << message << ")";
  if (message.find(part) == std::string::npos)
    return ::testing::AssertionFailure() << "message '" << message << "' does not contain '" << part << "'";
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult create_fails(const char* robot, const char* options, const std::string& part, int code = EVOIK_BAD_INPUT) {
  evoik_solver* s = reinterpret_cast<evoik_solver*>(&code);  // set to NULL on an error
  const int rc = evoik_solver_create(&s, robot, options);
  CSolver owned(rc == EVOIK_OK ? s : nullptr);
  if (rc == EVOIK_OK) return ::testing::AssertionFailure() << "created a solver for " << (options ? options : "NULL");
  if (s) return ::testing::AssertionFailure() << "*solver not set to NULL on an error";
  return fails(rc, code, part);
}

/// x, y, z, qx, qy, qz, qw of a pose.
std::vector<double> pose7(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(), q.z(), q.w()};
}

struct Targets {
  std::vector<ProblemSetup> problems;
  std::vector<double> poses;  ///< count x 7
  std::vector<Eigen::VectorXd> joints;  ///< whose FK each target is
};

Targets random_targets(const RobotModel& r, int count, std::uint32_t first_id, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Targets t;
  for (int i = 0; i < count; ++i) {
    t.joints.push_back(test::random_joints(r, rng));
    const Eigen::Isometry3d T = tool_pose(r, t.joints.back());
    const std::vector<double> p = pose7(T);
    t.poses.insert(t.poses.end(), p.begin(), p.end());
    // the pose as the interface reads it back (a unit quaternion, normalised)
    Eigen::Isometry3d back = Eigen::Isometry3d::Identity();
    back.linear() = Eigen::Quaterniond(p[6], p[3], p[4], p[5]).normalized().toRotationMatrix();
    back.translation() = T.translation();
    t.problems.push_back({first_id + static_cast<std::uint32_t>(i), back, r.home()});
  }
  return t;
}

TEST(CApi, VersionAndRobot) {
  EXPECT_STREQ(evoik_version(), EVOIK_TEST_PROJECT_VERSION);
  EXPECT_STREQ(EVOIK_VERSION_STRING, EVOIK_TEST_PROJECT_VERSION) << "evoik/version.hpp";
  EXPECT_EQ(std::to_string(EVOIK_VERSION_MAJOR) + "." + std::to_string(EVOIK_VERSION_MINOR) + "." + std::to_string(EVOIK_VERSION_PATCH),
            EVOIK_TEST_PROJECT_VERSION);
  EXPECT_EQ(EVOIK_VERSION, EVOIK_VERSION_MAJOR * 10000 + EVOIK_VERSION_MINOR * 100 + EVOIK_VERSION_PATCH);
  CSolver s = make("puma560", nullptr);
  ASSERT_TRUE(s);
  EXPECT_EQ(evoik_dof(s.get()), 6);
  EXPECT_NE(std::string(evoik_backend_description(s.get())).find("threads"), std::string::npos) << evoik_backend_description(s.get());
  EXPECT_EQ(evoik_dof(nullptr), 0);
  EXPECT_STREQ(evoik_backend_description(nullptr), "");
  const std::string path = std::string(EVOIK_SOURCE_DIR) + "/host/robots/scara.yaml";
  CSolver by_path = make(path.c_str(), nullptr);
  ASSERT_TRUE(by_path);
  EXPECT_EQ(evoik_dof(by_path.get()), 4);
}

// The same ids, targets and options: the C++ solver's answers, bit for bit.
TEST(CApi, SolveGivesTheSolversAnswers) {
  for (const char* options : {static_cast<const char*>(nullptr),
                              "{\"tol-pos\": 0.01, \"tol-ori\": 0.001, \"max-generations\": 300, \"seed\": 77, \"threads\": 1}",
                              "{\"method\": \"paper\", \"noise\": 0.25, \"ignore-limits\": true, \"seed\": \"18446744073709551615\"}"}) {
    CSolver s = make("kuka", options);
    ASSERT_TRUE(s);
    const RobotModel r = load_catalog_robot("kuka");
    SolverOptions o;
    if (options && std::string(options).find("tol-pos") != std::string::npos) {
      o.tolerance_position_mm = 0.01;
      o.tolerance_orientation_deg = 0.001;
      o.max_generations = 300;
      o.seed = 77;
    } else if (options) {
      o.method = Method::Paper;
      o.noise = 0.25;
      o.joint_limits = false;
      o.seed = std::numeric_limits<std::uint64_t>::max();
    }
    const Targets t = random_targets(r, 40, 1000, 5);
    const std::vector<Result> ref = Solver(r, o, make_threads_backend(2)).solve_batch(t.problems);
    const std::size_t n = 6, count = t.problems.size();
    std::vector<double> q(count * n), ep(count), eo(count);
    std::vector<int> status(count), gens(count);
    ASSERT_EQ(evoik_solve(s.get(), count, t.poses.data(), nullptr, 1000, q.data(), status.data(), gens.data(), ep.data(), eo.data()), EVOIK_OK)
        << evoik_last_error();
    int converged = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const std::string which = std::string(options ? options : "defaults") + ", target " + std::to_string(i);
      EXPECT_EQ(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(q.data() + n * i, 6)), ref[i].joints) << which;
      const int expected = ref[i].status == Status::Converged       ? EVOIK_CONVERGED
                           : ref[i].status == Status::GenerationCap ? EVOIK_GENERATION_CAP
                           : ref[i].status == Status::OutOfReach    ? EVOIK_OUT_OF_REACH
                           : ref[i].status == Status::Stalled       ? EVOIK_STALLED
                                                                    : EVOIK_TIME_LIMIT;
      EXPECT_EQ(status[i], expected) << which;
      EXPECT_EQ(gens[i], ref[i].generations) << which;
      EXPECT_EQ(ep[i], ref[i].position_error_mm) << which;
      EXPECT_EQ(eo[i], ref[i].orientation_error_deg) << which;
      converged += status[i] == EVOIK_CONVERGED;
    }
    EXPECT_GE(converged, 36) << (options ? options : "defaults");
    // outputs other than the joints are optional; starts given explicitly (home) change nothing
    std::vector<double> starts, q2(count * n);
    for (std::size_t i = 0; i < count; ++i) starts.insert(starts.end(), r.home().data(), r.home().data() + 6);
    ASSERT_EQ(evoik_solve(s.get(), count, t.poses.data(), starts.data(), 1000, q2.data(), nullptr, nullptr, nullptr, nullptr), EVOIK_OK);
    EXPECT_EQ(q2, q);
  }
}

TEST(CApi, StatusOfAnUnreachableTargetAndTheTimeLimit) {
  // the Scara turns its tool about z only: a tilted tool inside its reach is unreachable, and runs to the cap
  CSolver s = make("scara", "{\"max-generations\": 30}");
  ASSERT_TRUE(s);
  const double far[7] = {5.0, 0, 0, 0, 0, 0, 1};                  // 5 m: beyond the reach bound
  const double tilted[7] = {0.4, 0.2, 0.1, 0.3826834, 0, 0, 0.9238795};  // 45 deg about x
  double q[4];
  int status = -1, gens = 0;
  ASSERT_EQ(evoik_solve(s.get(), 1, far, nullptr, 0, q, &status, &gens, nullptr, nullptr), EVOIK_OK);
  EXPECT_EQ(status, EVOIK_OUT_OF_REACH);
  ASSERT_EQ(evoik_solve(s.get(), 1, tilted, nullptr, 0, q, &status, &gens, nullptr, nullptr), EVOIK_OK);
  EXPECT_EQ(status, EVOIK_GENERATION_CAP);
  EXPECT_EQ(gens, 30);
  // a time limit of a microsecond ends it after its first generation
  CSolver limited = make("scara", "{\"time-limit-ms\": 0.001, \"max-generations\": 100000}");
  ASSERT_TRUE(limited);
  ASSERT_EQ(evoik_solve(limited.get(), 1, tilted, nullptr, 0, q, &status, &gens, nullptr, nullptr), EVOIK_OK) << evoik_last_error();
  EXPECT_EQ(status, EVOIK_TIME_LIMIT);
  EXPECT_EQ(gens, 1);
  // "stall": 10 generations without progress end it long before the cap (API version 5)
  CSolver stalling = make("scara", "{\"stall\": 10, \"max-generations\": 100000}");
  ASSERT_TRUE(stalling) << evoik_last_error();
  ASSERT_EQ(evoik_solve(stalling.get(), 1, tilted, nullptr, 0, q, &status, &gens, nullptr, nullptr), EVOIK_OK) << evoik_last_error();
  EXPECT_EQ(status, EVOIK_STALLED);
  EXPECT_GE(gens, 11);
  EXPECT_LT(gens, 1000);
  evoik_solver* bad = nullptr;
  EXPECT_TRUE(fails(evoik_solver_create(&bad, "scara", "{\"stall\": -1}"), EVOIK_BAD_INPUT,
                    "stall: expected an integer from 0 to 2147483647, found '-1'"));
  EXPECT_EQ(bad, nullptr);
  const double two[14] = {0.4, 0.2, 0.1, 0, 0, 0, 1, 0.4, 0.3, 0.1, 0, 0, 0, 1};
  double q2[8];
  EXPECT_TRUE(fails(evoik_solve(limited.get(), 2, two, nullptr, 0, q2, nullptr, nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "options: time-limit-ms: applies to solves of one target (count 1)"));
}

// Several solutions of a target: the C++ solver's with solutions = K, bit for
// bit; the first is evoik_solve's answer; the order option applies; evoik_solve
// keeps one answer after them; an unreached target writes its best pose only.
TEST(CApi, SolutionsAreTheSolversWithSeveral) {
  EXPECT_GE(evoik_api_version(), 2);
  const RobotModel r = load_catalog_robot("ur5");
  for (const char* order : {"found", "nearest", "manipulability"}) {
    const std::string options = std::string("{\"threads\": 1, \"order\": \"") + order + "\", \"solution-generations\": 40}";
    CSolver s = make("ur5", options.c_str());
    ASSERT_TRUE(s);
    SolverOptions o;
    o.solutions = 6;
    o.solution_generations = 40;
    o.order = solution_order_from_string(order);
    Solver reference(r, o, make_threads_backend(1));
    const Targets t = random_targets(r, 5, 30, 8);
    for (std::size_t i = 0; i < t.problems.size(); ++i) {
      const Result want = reference.solve_batch({t.problems[i]})[0];
      ASSERT_TRUE(want.converged());
      std::vector<double> q(6 * 6, -7.0), pos(6, -1), ori(6, -1);
      std::vector<int> gens(6, -1);
      int found = -1, status = -1;
      ASSERT_EQ(evoik_solutions(s.get(), t.poses.data() + 7 * i, nullptr, 30 + static_cast<std::uint32_t>(i), 6, q.data(), &found, &status,
                                gens.data(), pos.data(), ori.data()),
                EVOIK_OK)
          << evoik_last_error();
      EXPECT_EQ(status, EVOIK_CONVERGED);
      ASSERT_EQ(found, static_cast<int>(want.solutions.size())) << order;
      EXPECT_GE(found, 2) << "the UR5 has up to 8 solutions per pose";
      for (int k = 0; k < found; ++k) {
        EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(q.data() + 6 * k, 6), want.solutions[static_cast<std::size_t>(k)].joints) << order << " " << k;
        EXPECT_EQ(pos[static_cast<std::size_t>(k)], want.solutions[static_cast<std::size_t>(k)].position_error_mm);
        EXPECT_EQ(ori[static_cast<std::size_t>(k)], want.solutions[static_cast<std::size_t>(k)].orientation_error_deg);
        EXPECT_EQ(gens[static_cast<std::size_t>(k)], want.solutions[static_cast<std::size_t>(k)].generation);
      }
      for (std::size_t k = static_cast<std::size_t>(found); k < 6; ++k) EXPECT_EQ(q[6 * k], -7.0) << "rows past found are not written";
      // found order: the first is evoik_solve's answer
      double one[6];
      ASSERT_EQ(evoik_solve(s.get(), 1, t.poses.data() + 7 * i, nullptr, 30 + static_cast<std::uint32_t>(i), one, nullptr, nullptr, nullptr,
                            nullptr),
                EVOIK_OK);
      if (std::string(order) == "found") {
        EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(one, 6), Eigen::Map<const Eigen::VectorXd>(q.data(), 6));
      }
    }
    // evoik_solve after evoik_solutions: still one answer, the same as a solver that never listed several
    SolverOptions one_o;
    Solver single(r, one_o, make_threads_backend(1));
    double a[6];
    ASSERT_EQ(evoik_solve(s.get(), 1, t.poses.data(), nullptr, 30, a, nullptr, nullptr, nullptr, nullptr), EVOIK_OK);
    EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(a, 6), single.solve_batch({t.problems[0]})[0].joints);
  }
  // unreachable: row 0 holds the best pose found, found 0
  CSolver s = make("scara", "{\"max-generations\": 20}");
  const double tilted[7] = {0.4, 0.2, 0.1, 0.3826834, 0, 0, 0.9238795};
  double q[8] = {9, 9, 9, 9, 9, 9, 9, 9};
  int found = -1, status = -1;
  int gens = -1;
  ASSERT_EQ(evoik_solutions(s.get(), tilted, nullptr, 0, 2, q, &found, &status, &gens, nullptr, nullptr), EVOIK_OK);
  EXPECT_EQ(found, 0);
  EXPECT_EQ(status, EVOIK_GENERATION_CAP);
  EXPECT_EQ(gens, 20);
  EXPECT_NE(q[0], 9.0);
  EXPECT_EQ(q[4], 9.0);
  // a time limit cuts the search short, and a failed call leaves evoik_solve as it was
  CSolver timed = make("ur5", "{\"time-limit-ms\": 0.001}");
  const Targets u5 = random_targets(load_catalog_robot("ur5"), 1, 0, 9);
  double before[6], after[6], many[6 * 8];
  ASSERT_EQ(evoik_solve(timed.get(), 1, u5.poses.data(), nullptr, 0, before, nullptr, nullptr, nullptr, nullptr), EVOIK_OK);
  ASSERT_EQ(evoik_solutions(timed.get(), u5.poses.data(), nullptr, 0, 8, many, &found, &status, nullptr, nullptr, nullptr), EVOIK_OK);
  EXPECT_TRUE(status == EVOIK_TIME_LIMIT || (status == EVOIK_CONVERGED && found >= 1)) << status << " " << found;
  EXPECT_EQ(evoik_solutions(timed.get(), u5.poses.data(), nullptr, 0, 99, many, &found, &status, nullptr, nullptr, nullptr), EVOIK_BAD_INPUT);
  ASSERT_EQ(evoik_solve(timed.get(), 1, u5.poses.data(), nullptr, 0, after, nullptr, nullptr, nullptr, nullptr), EVOIK_OK);
  // (a microsecond: both end after one generation, with the same best pose)
  EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(before, 6), Eigen::Map<const Eigen::VectorXd>(after, 6));
  // bad input
  EXPECT_TRUE(fails(evoik_solutions(s.get(), tilted, nullptr, 0, 0, q, &found, nullptr, nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "max_solutions: expected 1 to 64, found 0"));
  EXPECT_TRUE(fails(evoik_solutions(s.get(), tilted, nullptr, 0, 2, q, nullptr, nullptr, nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "found: expected a pointer"));
  const double bad_start[4] = {100, 0, 0, 0};
  EXPECT_TRUE(fails(evoik_solutions(s.get(), tilted, bad_start, 0, 2, q, &found, nullptr, nullptr, nullptr, nullptr), EVOIK_BAD_INPUT, "start: "));
  EXPECT_TRUE(create_fails("ur5", "{\"nearest\": true}", "give \"order\": \"nearest\""));
  EXPECT_TRUE(create_fails("ur5", "{\"order\": \"random\"}", "order"));
}

// The chunks (the backend's preferred batch, 4096 on threads) and the way the
// calls split the targets change no answer.
/// Waypoints along a joint-space segment (test::joint_segment): the poses as
/// 7 doubles each, and as the interface reads them back (normalised quaternions).
std::pair<std::vector<double>, std::vector<Eigen::Isometry3d>> segment_waypoints(const RobotModel& r, int count, std::uint64_t seed,
                                                                                  Eigen::VectorXd* first) {
  std::mt19937_64 rng(seed);
  const std::vector<Eigen::VectorXd> q = test::joint_segment(r, rng, count, 50 * M_PI / 180);
  *first = q.front();
  std::vector<double> poses;
  std::vector<Eigen::Isometry3d> back;
  for (const Eigen::VectorXd& x : q) {
    const std::vector<double> p = pose7(tool_pose(r, x));
    poses.insert(poses.end(), p.begin(), p.end());
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(p[6], p[3], p[4], p[5]).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    back.push_back(T);
  }
  return {poses, back};
}

// A cancel from another thread ends a batch within a generation, with every
// output written: targets converged by then have the very answers they get
// alone; the others are stopped, with their best pose (a real pose: the
// errors are its reference FK's), or their start where not begun. A cancel
// while no call runs does nothing.
TEST(CApi, CancelEndsTheCallWithEveryOutputWritten) {
  CSolver s = make("puma560", "{\"threads\": 1}");
  ASSERT_TRUE(s);
  const RobotModel r = load_catalog_robot("puma560");
  const Targets t = random_targets(r, 60000, 0, 11);  // about half a second on one core: cancelled after 50 ms
  const std::size_t n = 6, count = t.problems.size();
  // every other target starts beside its answer (most of those converge in the first generation), the rest from home
  std::mt19937_64 rng(12);
  std::vector<double> starts;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::VectorXd q = i % 2 ? r.home() : r.normalized(t.joints[i] + Eigen::VectorXd::Constant(6, 0.3 * M_PI / 180));
    starts.insert(starts.end(), q.data(), q.data() + n);
  }
  std::vector<double> q(count * n, -99), ep(count, -1), eo(count, -1);
  std::vector<int> status(count, -1), gens(count, -1);
  // from 50 ms on, every 5 ms until the call returns (one that came before the call began would be lost)
  std::atomic<bool> returned{false};
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (; !returned; std::this_thread::sleep_for(std::chrono::milliseconds(5))) evoik_solver_cancel(s.get());
  });
  const int rc = evoik_solve(s.get(), count, t.poses.data(), starts.data(), 0, q.data(), status.data(), gens.data(), ep.data(), eo.data());
  returned = true;
  canceller.join();
  ASSERT_TRUE(fails(rc, EVOIK_CANCELLED, "cancelled (evoik_solver_cancel)"));
  int converged = 0, stopped = 0, begun = 0;
  std::vector<std::size_t> answers;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::VectorXd qi = Eigen::Map<const Eigen::VectorXd>(q.data() + n * i, 6);
    ASSERT_TRUE(status[i] == EVOIK_CONVERGED || status[i] == EVOIK_STOPPED) << "target " << i << ": status " << status[i];
    if (status[i] == EVOIK_CONVERGED) {
      ++converged;
      if (answers.size() < 50 || i % 97 == 0) answers.push_back(i);
      continue;
    }
    ++stopped;
    begun += gens[i] > 0;
    if (gens[i] == 0) {
      ASSERT_EQ(qi, Eigen::Map<const Eigen::VectorXd>(starts.data() + n * i, 6)) << "target " << i << ": not begun, its start";
    }
    const Eigen::Isometry3d T = tool_pose(r, qi);
    const double mm = (T.translation() - t.problems[i].target.translation()).norm() * 1000;
    ASSERT_NEAR(ep[i], mm, 1e-5 * mm) << "target " << i;
    const double deg = test::reference_orientation_error_deg(T, t.problems[i].target, Orientation::Full);
    ASSERT_NEAR(eo[i], deg, 1e-5 * deg + 1e-9) << "target " << i;
  }
  // (how many converged first depends on the machine's load: none where the cancel came before the first
  // generation ended; the Solver's stop check is tested generation by generation in test_solver.cpp)
  std::cout << "[ cancel   ] " << converged << " converged, " << stopped << " stopped (" << begun << " of them begun)" << std::endl;
  EXPECT_GT(stopped, static_cast<int>(count) / 2);
  for (std::size_t i : answers) {  // alone, in a call of its own: the same answer
    std::vector<double> q1(n);
    int st = -1, g = -1;
    ASSERT_EQ(evoik_solve(s.get(), 1, t.poses.data() + 7 * i, starts.data() + n * i, static_cast<std::uint32_t>(i), q1.data(), &st, &g,
                          nullptr, nullptr),
              EVOIK_OK);
    EXPECT_EQ(st, EVOIK_CONVERGED) << "target " << i;
    EXPECT_EQ(g, gens[i]) << "target " << i;
    EXPECT_EQ(q1, std::vector<double>(q.begin() + static_cast<std::ptrdiff_t>(n * i), q.begin() + static_cast<std::ptrdiff_t>(n * i + n)))
        << "target " << i;
  }
  // no call running: the cancel is lost, and the next call runs in full
  evoik_solver_cancel(s.get());
  evoik_solver_cancel(nullptr);
  ASSERT_EQ(evoik_solve(s.get(), 200, t.poses.data(), nullptr, 0, q.data(), status.data(), gens.data(), nullptr, nullptr), EVOIK_OK)
      << evoik_last_error();
  for (int i = 0; i < 200; ++i) EXPECT_EQ(status[static_cast<std::size_t>(i)], EVOIK_CONVERGED) << "target " << i;
}

std::atomic<evoik_solver*> g_to_cancel{nullptr};
extern "C" void cancel_on_alarm(int) { evoik_solver_cancel(g_to_cancel.load()); }

// A cancel from a signal handler (as a C program's Ctrl-C would) ends a path:
// the waypoints not begun are the last converged answer, stopped.
TEST(CApi, CancelFromASignalHandlerEndsAPath) {
  CSolver s = make("puma560", "{\"threads\": 1}");
  ASSERT_TRUE(s);
  const RobotModel r = load_catalog_robot("puma560");
  const int n = 6, count = 5000;  // random poses (jumps, searched): seconds on one core, cancelled after 50 ms
  const std::vector<double> poses = random_targets(r, count, 0, 41).poses;
  const Eigen::VectorXd first = r.home();
  std::vector<double> q(static_cast<size_t>(count * n));
  std::vector<int> status(count, -1), gens(count, -1), cont(count, -1);
  g_to_cancel = s.get();
  struct sigaction act {};
  act.sa_handler = cancel_on_alarm;
  sigemptyset(&act.sa_mask);
  struct sigaction before {};
  ASSERT_EQ(sigaction(SIGALRM, &act, &before), 0);
  itimerval timer{};  // from 50 ms on, every 5 ms until the call returns
  timer.it_value.tv_usec = 50000;
  timer.it_interval.tv_usec = 5000;
  ASSERT_EQ(setitimer(ITIMER_REAL, &timer, nullptr), 0);
  const int rc = evoik_path(s.get(), count, poses.data(), first.data(), q.data(), status.data(), cont.data(), nullptr, gens.data(), nullptr,
                            nullptr);
  timer = itimerval{};
  setitimer(ITIMER_REAL, &timer, nullptr);
  sigaction(SIGALRM, &before, nullptr);
  EXPECT_TRUE(fails(rc, EVOIK_CANCELLED, "cancelled"));
  std::vector<double> last(first.data(), first.data() + n);  // the last converged answer (the start before any)
  int stopped = 0;
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<size_t>(i);
    const std::vector<double> qk(q.begin() + i * n, q.begin() + (i + 1) * n);
    if (status[k] != EVOIK_STOPPED) {
      ASSERT_EQ(stopped, 0) << "waypoint " << i << " solved after a stopped one";
      if (status[k] == EVOIK_CONVERGED) last = qk;
      continue;
    }
    EXPECT_EQ(cont[k], 0) << "waypoint " << i;
    if (stopped++ == 0 && gens[k] > 0) continue;  // the one in progress: its best pose
    ASSERT_EQ(gens[k], 0) << "waypoint " << i;
    ASSERT_EQ(qk, last) << "waypoint " << i << ": not begun, from the last converged answer";
  }
  std::cout << "[ cancel   ] " << count - stopped << " waypoints solved, " << stopped << " stopped" << std::endl;
  EXPECT_GT(stopped, count / 2);
}

// A path: PathSolver's answers bit for bit with the same options (solver and
// path flags), from a start and from home, twice (each call starts anew).
TEST(CApi, PathIsThePathSolvers) {
  struct Case {
    const char* robot;
    const char* options;
    PathOptions path;
  };
  PathOptions least, tight;
  least.redundancy = Redundancy::None;
  tight.max_step_rad = 0.2 * M_PI / 180;  // the Puma's angles are in degrees: 0.2 deg, so that steps jump and the search runs
  tight.search_solutions = 3;
  tight.search_generations = 20;
  const std::vector<Case> cases = {
      {"panda", "{\"threads\": 1}", PathOptions{}},
      {"panda", "{\"threads\": 1, \"redundancy\": \"none\"}", least},
      {"puma560", "{\"threads\": 1, \"max-step-angle\": 0.2, \"search-solutions\": 3, \"solution-generations\": 20}", tight},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.robot) + " " + c.options);
    CSolver s = make(c.robot, c.options);
    ASSERT_TRUE(s);
    const RobotModel r = load_catalog_robot(c.robot);
    const int n = r.dof(), count = 20;
    Eigen::VectorXd first;
    const auto [poses, back] = segment_waypoints(r, count, 31, &first);
    SolverOptions o;
    PathSolver lib(r, o, [] { return make_threads_backend(1); }, c.path);
    for (const bool from_start : {true, false, true}) {
      std::vector<double> q(static_cast<size_t>(count * n)), pos(count), ori(count);
      std::vector<int> status(count), cont(count), searched(count), gens(count);
      ASSERT_EQ(evoik_path(s.get(), count, poses.data(), from_start ? first.data() : nullptr, q.data(), status.data(), cont.data(),
                           searched.data(), gens.data(), pos.data(), ori.data()),
                EVOIK_OK)
          << evoik_last_error();
      const std::vector<PathPoint> want = lib.solve(back, from_start ? first : Eigen::VectorXd());
      int searches = 0;
      for (int i = 0; i < count; ++i) {
        const auto k = static_cast<size_t>(i);
        EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(q.data() + n * i, n), want[k].result.joints) << "waypoint " << i;
        EXPECT_EQ(status[k], want[k].result.converged() ? EVOIK_CONVERGED : EVOIK_GENERATION_CAP);
        EXPECT_EQ(cont[k], want[k].continuous ? 1 : 0) << i;
        EXPECT_EQ(searched[k], want[k].searched ? 1 : 0) << i;
        EXPECT_EQ(gens[k], want[k].result.generations) << i;
        EXPECT_EQ(pos[k], want[k].result.position_error_mm) << i;
        EXPECT_EQ(ori[k], want[k].result.orientation_error_deg) << i;
        searches += searched[k];
      }
      if (c.path.search_solutions == 3) {
        EXPECT_GT(searches, 0) << "the step limit of 0.2 deg reached the search";
      }
    }
  }
  // the outputs but joints may be NULL
  CSolver s = make("ur5", nullptr);
  ASSERT_TRUE(s);
  const RobotModel r = load_catalog_robot("ur5");
  Eigen::VectorXd first;
  const auto [poses, back] = segment_waypoints(r, 5, 2, &first);
  std::vector<double> q(5 * 6);
  ASSERT_EQ(evoik_path(s.get(), 5, poses.data(), first.data(), q.data(), nullptr, nullptr, nullptr, nullptr, nullptr, nullptr), EVOIK_OK)
      << evoik_last_error();
  for (int i = 0; i < 5; ++i)
    EXPECT_LE((tool_pose(r, Eigen::Map<const Eigen::VectorXd>(q.data() + 6 * i, 6)).translation() - back[static_cast<size_t>(i)].translation()).norm(),
              1e-3 * 1.001)
        << "reference FK, waypoint " << i;
  EXPECT_EQ(evoik_path(s.get(), 0, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr), EVOIK_OK);
}

TEST(CApi, BadPathsWriteNothing) {
  EXPECT_TRUE(create_fails("panda", "{\"redundancy\": \"sideways\"}", "redundancy: expected mid-range or none, found 'sideways'"));
  EXPECT_TRUE(create_fails("panda", "{\"redundancy\": \"none\", \"redundancy-gain\": 0.2}",
                           "options: redundancy-gain: applies to redundancy mid-range only"));
  EXPECT_TRUE(create_fails("panda", "{\"redundancy-gain\": 2}", "redundancy-gain: expected a fraction above 0 and at most 1, found 2"));
  EXPECT_TRUE(create_fails("puma560", "{\"max-step-angle\": 0}", "max-step-angle: expected a finite angle above 0 (deg), found 0"));
  EXPECT_TRUE(create_fails("panda", "{\"max-step-length\": -1}", "max-step-length: expected a finite length above 0 (m), found -1"));
  EXPECT_TRUE(create_fails("puma560", "{\"search-solutions\": 1}", "search-solutions"));
  EXPECT_TRUE(create_fails("puma560", "{\"redundancy\": 1}", "options: redundancy: expected a string"));
  EXPECT_TRUE(create_fails("puma560", "{\"max-step-angle\": 5e-324}", "max-step-angle: expected a finite angle above 0 (deg)"));
  CSolver s = make("puma560", nullptr);
  ASSERT_TRUE(s);
  const RobotModel r = load_catalog_robot("puma560");
  Eigen::VectorXd first;
  const auto [poses, back] = segment_waypoints(r, 4, 3, &first);
  std::vector<double> q(4 * 6, 42.0);
  std::vector<int> status(4, 42);
  std::vector<double> bad = poses;
  bad[7 * 3 + 2] = std::nan("");
  EXPECT_TRUE(fails(evoik_path(s.get(), 4, bad.data(), nullptr, q.data(), status.data(), nullptr, nullptr, nullptr, nullptr, nullptr),
                    EVOIK_BAD_INPUT, "waypoint 3: expected finite numbers (x, y, z, qx, qy, qz, qw), found z = nan"));
  bad = poses;
  bad[7 * 1 + 6] = 3.0;
  EXPECT_TRUE(fails(evoik_path(s.get(), 4, bad.data(), nullptr, q.data(), status.data(), nullptr, nullptr, nullptr, nullptr, nullptr),
                    EVOIK_BAD_INPUT, "waypoint 1: expected a unit quaternion"));
  Eigen::VectorXd out = first;
  out[0] = 10.0;
  EXPECT_TRUE(fails(evoik_path(s.get(), 4, poses.data(), out.data(), q.data(), status.data(), nullptr, nullptr, nullptr, nullptr, nullptr),
                    EVOIK_BAD_INPUT, "start: expected q1 within [-2.79253, 2.79253] rad, found 10"));
  EXPECT_TRUE(fails(evoik_path(s.get(), 0, nullptr, out.data(), nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr),
                    EVOIK_BAD_INPUT, "start: expected q1 within"))
      << "a bad start with no waypoints";
  EXPECT_TRUE(fails(evoik_path(s.get(), 4, nullptr, nullptr, q.data(), nullptr, nullptr, nullptr, nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "waypoints: expected a pointer"));
  EXPECT_TRUE(fails(evoik_path(s.get(), 4, poses.data(), nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr),
                    EVOIK_BAD_INPUT, "joints: expected a pointer"));
  EXPECT_TRUE(fails(evoik_path(nullptr, 4, poses.data(), nullptr, q.data(), nullptr, nullptr, nullptr, nullptr, nullptr, nullptr),
                    EVOIK_BAD_INPUT, "solver: expected a pointer"));
  for (double v : q) EXPECT_EQ(v, 42.0);
  for (int v : status) EXPECT_EQ(v, 42);
}

TEST(CApi, AnswersDoNotDependOnChunksOrCalls) {
  CSolver s = make("ur5", "{\"threads\": 2}");
  ASSERT_TRUE(s);
  const RobotModel r = load_catalog_robot("ur5");
  const std::size_t count = 4100, n = 6;
  const Targets t = random_targets(r, static_cast<int>(count), 0, 17);
  std::vector<double> whole(count * n), parts(count * n);
  ASSERT_EQ(evoik_solve(s.get(), count, t.poses.data(), nullptr, 0, whole.data(), nullptr, nullptr, nullptr, nullptr), EVOIK_OK);
  const std::size_t half = 2050;
  ASSERT_EQ(evoik_solve(s.get(), half, t.poses.data(), nullptr, 0, parts.data(), nullptr, nullptr, nullptr, nullptr), EVOIK_OK);
  ASSERT_EQ(evoik_solve(s.get(), count - half, t.poses.data() + 7 * half, nullptr, static_cast<std::uint32_t>(half), parts.data() + n * half,
                        nullptr, nullptr, nullptr, nullptr),
            EVOIK_OK);
  EXPECT_EQ(whole, parts);
  // and the last chunk's answers are the solver's
  SolverOptions o;
  const std::vector<ProblemSetup> tail(t.problems.end() - 4, t.problems.end());
  const std::vector<Result> ref = Solver(r, o, make_threads_backend(1)).solve_batch(tail);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_EQ(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(whole.data() + n * (count - 4 + i), 6)), ref[i].joints) << i;
}

TEST(CApi, ForwardKinematicsAndLimits) {
  CSolver s = make("scara", nullptr);
  ASSERT_TRUE(s);
  const RobotModel r = load_catalog_robot("scara");
  std::mt19937_64 rng(3);
  std::vector<double> q, poses(5 * 7);
  for (int i = 0; i < 5; ++i) {
    const Eigen::VectorXd x = test::random_joints(r, rng);
    q.insert(q.end(), x.data(), x.data() + 4);
  }
  ASSERT_EQ(evoik_fk(s.get(), 5, q.data(), poses.data()), EVOIK_OK) << evoik_last_error();
  for (int i = 0; i < 5; ++i) {
    const double* p = poses.data() + 7 * i;
    EXPECT_GE(p[6], 0.0) << "w >= 0";
    EXPECT_NEAR(std::hypot(std::hypot(p[3], p[4]), std::hypot(p[5], p[6])), 1.0, 1e-12);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(p[6], p[3], p[4], p[5]).toRotationMatrix();
    T.translation() << p[0], p[1], p[2];
    EXPECT_POSE_NEAR(T, tool_pose(r, Eigen::Map<const Eigen::VectorXd>(q.data() + 4 * i, 4)), 1e-12, 1e-12) << i;
  }
  std::vector<double> mn(4), mx(4), home(4, -1);
  ASSERT_EQ(evoik_joint_limits(s.get(), mn.data(), mx.data(), home.data()), EVOIK_OK);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(mn[j], r.joint(j).min);
    EXPECT_EQ(mx[j], r.joint(j).max);
    EXPECT_EQ(home[j], r.home()[j]);
  }
  ASSERT_EQ(evoik_joint_limits(s.get(), nullptr, mx.data(), nullptr), EVOIK_OK);
  // without revolute limits: +-inf for the revolute joints, the quill's stroke kept
  CSolver free = make("scara", "{\"ignore-limits\": true}");
  ASSERT_TRUE(free);
  ASSERT_EQ(evoik_joint_limits(free.get(), mn.data(), mx.data(), nullptr), EVOIK_OK);
  for (int j = 0; j < 4; ++j) {
    if (r.joint(j).type == JointType::Revolute) {
      EXPECT_EQ(mn[j], -std::numeric_limits<double>::infinity());
      EXPECT_EQ(mx[j], std::numeric_limits<double>::infinity());
    } else {
      EXPECT_EQ(mn[j], r.joint(j).min);
    }
  }
  // joints outside the limits, or not finite: bad input, nothing written
  std::vector<double> bad = q, out(5 * 7, 42.0);
  bad[4 * 3 + 2] = 10.0;  // joint 3 (the quill) of configuration 3, 10 m
  EXPECT_TRUE(fails(evoik_fk(s.get(), 5, bad.data(), out.data()), EVOIK_BAD_INPUT, "joints 3: expected q3 within ["));
  bad[4 * 3 + 2] = std::nan("");
  EXPECT_TRUE(fails(evoik_fk(s.get(), 5, bad.data(), out.data()), EVOIK_BAD_INPUT, "joints 3: expected q3"));
  for (double v : out) EXPECT_EQ(v, 42.0);
  EXPECT_TRUE(fails(evoik_fk(nullptr, 1, q.data(), out.data()), EVOIK_BAD_INPUT, "solver: expected a pointer, found NULL"));
  EXPECT_TRUE(fails(evoik_fk(s.get(), 1, nullptr, out.data()), EVOIK_BAD_INPUT, "joints: expected a pointer"));
  EXPECT_EQ(evoik_fk(s.get(), 0, nullptr, nullptr), EVOIK_OK) << "nothing to do";
}

TEST(CApi, OptionsAreTheCliFlags) {
  EXPECT_TRUE(create_fails("puma560", "{\"tol_pos\": 1}", "options: expected one of "));
  EXPECT_TRUE(create_fails("puma560", "{\"tol_pos\": 1}", "tol-pos"));  // the list names the keys
  EXPECT_TRUE(create_fails("puma560", "{\"solutions\": 4}", "one answer per target"));
  EXPECT_TRUE(create_fails("puma560", "{\"help\": true}", "found key 'help'"));
  EXPECT_TRUE(create_fails("puma560", "{\"population\": 24.5}", "population"));
  EXPECT_TRUE(create_fails("puma560", "{\"tol-pos\": \"1\"}", "options: tol-pos: expected a number, found a string"));
  EXPECT_TRUE(create_fails("puma560", "{\"ignore-limits\": 1}", "options: ignore-limits: expected true or false"));
  EXPECT_TRUE(create_fails("puma560", "{\"backend\": 1}", "options: backend: expected a string"));
  EXPECT_TRUE(create_fails("puma560", "{\"tol-pos\": 1,}", "options: expected a JSON object, found text that is not JSON"));
  EXPECT_TRUE(create_fails("puma560", "[1, 2]", "options: expected a JSON object, found an array"));
  // at most 100 deep, the object counted
  EXPECT_TRUE(create_fails("puma560", ("{\"seed\":" + std::string(100, '[') + std::string(100, ']') + "}").c_str(),
                           "options: expected JSON nested at most 100 deep, found arrays or objects nested deeper"));
  EXPECT_TRUE(create_fails("puma560", ("{\"seed\":" + std::string(99, '[') + std::string(99, ']') + "}").c_str(),
                           "options: seed: expected a number or a string of digits, found an array"));
  // the parser's reason shows the text it read: bytes that are no UTF-8 escaped, so that the message is UTF-8
  EXPECT_TRUE(create_fails("puma560", "{\"\x8c\": 1}", "ill-formed UTF-8 byte; last read: '\"\\x8c'; expected string literal)"));
  // the CLI's own checks and messages
  EXPECT_TRUE(create_fails("puma560", "{\"population\": 0}", "options: population: expected an integer from 1 to 4096, found '0'"));
  // flags in what a message quotes stay as they are: a path, a value (they lost their dashes, a review)
  EXPECT_TRUE(create_fails("/tmp/no--seed.yaml", nullptr, "/tmp/no--seed.yaml: expected a readable robot file, found no such file"));
  EXPECT_TRUE(create_fails("puma560", "{\"orientation\": \"--threads\"}", "found '--threads'"));
  // keys, not flags, wherever a message names one (it said "--parents: ... (give --parents too)")
  EXPECT_TRUE(create_fails("puma560", "{\"population\": 1}", "options: parents: expected 1 to population (1), found 4, its default (give parents too)"));
  EXPECT_TRUE(create_fails("puma560", "{\"parents\": 30}", "options: parents: expected 1 to population (16, the method's default), found 30"));
  EXPECT_TRUE(create_fails("puma560", "{\"max-generations\": 99999999999}",
                           "options: max-generations: expected an integer from 1 to 2147483647, found '99999999999'"));
  EXPECT_TRUE(create_fails("puma560", "{\"solution-generations\": 0}",
                           "options: solution-generations: expected an integer from 1 to 2147483647, found '0'"));
  EXPECT_TRUE(create_fails("puma560", "{\"tol-pos\": 0}", "options: tol-pos: expected a finite value > 0 (mm), found 0"));
  // the solver's own check of the options, named as the parser's are (it had no "options: ")
  EXPECT_TRUE(create_fails("puma560", "{\"precision\": \"float\", \"tol-pos\": 1e-5}",
                           "options: tol-pos: 1e-05 mm is finer than a float backend resolves on puma560"));
  EXPECT_TRUE(create_fails("puma560", "{\"threads\": 2000}", "options: threads: expected an integer from 0 (all cores) to 1024, found '2000'"));
  EXPECT_TRUE(create_fails("puma560", "{\"noise\": 0.3}", "noise: applies to method paper"));
  EXPECT_TRUE(create_fails("puma560", "{\"alpha-decay\": 0.9}", "alpha-decay: applies to method paper"));
  EXPECT_TRUE(create_fails("puma560", "{\"method\": \"paper\", \"alpha-floor\": 2}", "alpha-floor: expected a value in (0, 1], found 2"));
  EXPECT_TRUE(create_fails("puma560", "{\"backend\": \"threads\", \"device\": \"0\"}", "device: applies to the OpenCL backend"));
  EXPECT_TRUE(create_fails("puma560", "{\"backend\": \"gpu\"}", "backend"));
  EXPECT_TRUE(create_fails("puma560", "{\"seed\": -1}", "seed"));
  EXPECT_TRUE(create_fails("puma560", "{\"orientation\": \"none\", \"tol-ori\": 1}", "tol-ori: does not apply with orientation none"));
  EXPECT_TRUE(create_fails("puma560", "{\"threads\": 1, \"threads\": 2}", "options: expected each key once in an object, found 'threads' twice"));
  EXPECT_TRUE(create_fails("puma560", "{\"tol-pos\": 1e400}", "options: expected numbers a double holds, found '1e400', which is past a double's range (about 1.8e308 in magnitude)"));
  EXPECT_TRUE(create_fails("puma560", "{\"device\": \"\", \"method\": \"paper\"}", "options: device: expected a non-empty string"));
  EXPECT_TRUE(create_fails("puma560", "{\"seed\": \"\"}", "options: seed: expected a non-empty string"));
  EXPECT_TRUE(create_fails("puma560", "{\"backend\": \"threads\\u0000x\"}", "expected text without NUL characters"));
  EXPECT_TRUE(create_fails("puma560", "{\"seed\": 1e19}", "seed"));
  // one line, whatever a value or a robot's name holds (CLI11 quoted values as typed; a path was shown raw)
  EXPECT_TRUE(create_fails("puma560", "{\"method\": \"evoik\\nsecond\\u001b[31m\"}", "method: expected evoik or paper, found 'evoik\\x0asecond\\x1b[31m'"));
  EXPECT_TRUE(create_fails("/tmp/no\nsuch.yaml", nullptr, "/tmp/no\\x0asuch.yaml: expected a readable robot file"));
  EXPECT_EQ(std::string(evoik_last_error()).find('\n'), std::string::npos) << evoik_last_error();
  EXPECT_TRUE(create_fails("nope", nullptr, "nope"));
  EXPECT_TRUE(create_fails(nullptr, nullptr, "robot: expected a pointer, found NULL"));
  EXPECT_EQ(evoik_solver_create(nullptr, "puma560", nullptr), EVOIK_BAD_INPUT);
  EXPECT_NE(std::string(evoik_last_error()).find("solver: expected a pointer"), std::string::npos) << evoik_last_error();
  CSolver ok = make("puma560", "{}");
  EXPECT_TRUE(ok);
  // numbers as Python's json writes floats: integral ones are integers
  CSolver floats = make("puma560", "{\"max-generations\": 1000.0, \"population\": 24.0, \"seed\": 5.0, \"tol-pos\": 1}");
  EXPECT_TRUE(floats);
  EXPECT_EQ(evoik_api_version(), EVOIK_C_API_VERSION);
  CSolver none = make("puma560", "{\"orientation\": \"none\", \"tol-pos\": 0.5}");
  ASSERT_TRUE(none);
  const double target[7] = {0.3, 0.2, 0.4, 0.3, 0.1, 0.2, 0.9};  // the rotation is not asked for
  double q[6];
  int status = -1;
  const double norm = std::sqrt(0.3 * 0.3 + 0.1 * 0.1 + 0.2 * 0.2 + 0.9 * 0.9);
  double unit[7];
  std::copy(target, target + 7, unit);
  for (int k = 3; k < 7; ++k) unit[k] /= norm;
  ASSERT_EQ(evoik_solve(none.get(), 1, unit, nullptr, 0, q, &status, nullptr, nullptr, nullptr), EVOIK_OK) << evoik_last_error();
  EXPECT_EQ(status, EVOIK_CONVERGED);
  const Eigen::Vector3d p = tool_pose(load_catalog_robot("puma560"), Eigen::Map<const Eigen::VectorXd>(q, 6)).translation();
  EXPECT_LE((p - Eigen::Vector3d(0.3, 0.2, 0.4)).norm() * 1000.0, 0.5 * 1.01);
}

TEST(CApi, BadTargetsAndStartsWriteNothing) {
  CSolver s = make("puma560", nullptr);
  ASSERT_TRUE(s);
  const RobotModel r = load_catalog_robot("puma560");
  Targets t = random_targets(r, 4, 0, 9);
  std::vector<double> q(4 * 6, 42.0);
  std::vector<int> status(4, 42);
  const auto untouched = [&] {
    for (double v : q) EXPECT_EQ(v, 42.0);
    for (int v : status) EXPECT_EQ(v, 42);
  };
  std::vector<double> bad = t.poses;
  bad[7 * 2 + 6] = 2.0;  // target 2: |q| far from 1
  EXPECT_TRUE(fails(evoik_solve(s.get(), 4, bad.data(), nullptr, 0, q.data(), status.data(), nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "target 2: expected a unit quaternion (qx,qy,qz,qw, norm 1 within 0.001), found norm"));
  untouched();
  bad = t.poses;
  bad[7 * 3 + 1] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(fails(evoik_solve(s.get(), 4, bad.data(), nullptr, 0, q.data(), status.data(), nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "target 3: expected finite numbers (x, y, z, qx, qy, qz, qw), found y = inf"));
  bad = t.poses;
  bad[7 * 1 + 0] = 2e6;  // 2,000 km
  EXPECT_TRUE(fails(evoik_solve(s.get(), 4, bad.data(), nullptr, 0, q.data(), status.data(), nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "target 1: expected a position within"));
  std::vector<double> starts(4 * 6, 0.0);
  starts[6 * 2 + 0] = 10.0;  // 10 rad on joint 1 (limits +-160 deg)
  EXPECT_TRUE(fails(evoik_solve(s.get(), 4, t.poses.data(), starts.data(), 0, q.data(), status.data(), nullptr, nullptr, nullptr),
                    EVOIK_BAD_INPUT, "start 2: expected q1 within [-2.79253, 2.79253] rad, found 10"));
  starts[6 * 2 + 0] = std::nan("");
  EXPECT_TRUE(fails(evoik_solve(s.get(), 4, t.poses.data(), starts.data(), 0, q.data(), status.data(), nullptr, nullptr, nullptr),
                    EVOIK_BAD_INPUT, "start 2: expected q1 finite, found nan"));
  const std::size_t huge = std::numeric_limits<std::size_t>::max() / 7 + 2;  // 7 x huge wraps round
  EXPECT_TRUE(fails(evoik_solve(s.get(), huge, t.poses.data(), nullptr, 0, q.data(), nullptr, nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "count: expected at most"));
  EXPECT_TRUE(fails(evoik_fk(s.get(), huge, q.data(), q.data()), EVOIK_BAD_INPUT, "count: expected at most"));
  EXPECT_TRUE(fails(evoik_solve(s.get(), 2, t.poses.data(), nullptr, 0xFFFFFFFFu, q.data(), nullptr, nullptr, nullptr, nullptr),
                    EVOIK_BAD_INPUT, "first_id: expected first_id + count within 2^32"));
  EXPECT_TRUE(fails(evoik_solve(s.get(), 4, t.poses.data(), nullptr, 0, nullptr, nullptr, nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "joints: expected a pointer"));
  EXPECT_TRUE(fails(evoik_solve(nullptr, 4, t.poses.data(), nullptr, 0, q.data(), nullptr, nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "solver: expected a pointer"));
  untouched();
  // the last id a problem may have
  ASSERT_EQ(evoik_solve(s.get(), 1, t.poses.data(), nullptr, 0xFFFFFFFFu, q.data(), status.data(), nullptr, nullptr, nullptr), EVOIK_OK)
      << evoik_last_error();
  EXPECT_EQ(status[0], EVOIK_CONVERGED);
}

// A start a hair past a limit: the C interface (and the command line, through
// the same check) takes what the solver takes and refuses what it refuses,
// kLimitSlack either way (they refused 5e-10 rad past that the solver took).
TEST(CApi, AStartJustPastALimitIsTakenAsTheSolverTakesIt) {
  CSolver s = make("puma560", nullptr);
  ASSERT_TRUE(s);
  const RobotModel r = load_catalog_robot("puma560");
  const Targets t = random_targets(r, 1, 0, 9);
  std::vector<double> q(6);
  int status = 42;
  for (const double past : {0.5 * kLimitSlack, 2 * kLimitSlack}) {
    Eigen::VectorXd start = r.home();
    start[0] = r.joint(0).max + past;
    const bool taken = start_problem(r, start).empty();
    EXPECT_EQ(taken, past < kLimitSlack) << past << " rad past: " << start_problem(r, start);
    const int rc = evoik_solve(s.get(), 1, t.poses.data(), start.data(), 0, q.data(), &status, nullptr, nullptr, nullptr);
    EXPECT_EQ(rc, taken ? EVOIK_OK : EVOIK_BAD_INPUT) << past << " rad past: " << evoik_last_error();
  }
}

// A host with a decimal comma (a GUI, setlocale(LC_ALL, "") in Python) once
// made every robot file and numeric option a bad number.
TEST(CApi, NumbersReadTheSameInACommaLocale) {
  const std::string comma = test::comma_locale();
  if (comma.empty()) GTEST_SKIP() << "no de_DE.UTF-8 locale and no localedef to make one";
  const std::string previous = std::setlocale(LC_ALL, nullptr);
  ASSERT_NE(std::setlocale(LC_ALL, comma.c_str()), nullptr);
  evoik_solver* s = nullptr;
  const int rc = evoik_solver_create(&s, "puma560", "{\"tol-pos\": 0.01, \"tol-ori\": 0.25}");
  const std::string message = evoik_last_error();
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.1f", 0.5);
  const std::string after = buf;
  std::setlocale(LC_ALL, previous.c_str());
  CSolver owned(s);
  EXPECT_EQ(rc, EVOIK_OK) << message;
  EXPECT_EQ(after, "0,5") << "the host's locale is back after the call";
}

TEST(CApi, TheLastErrorIsPerThread) {
  EXPECT_TRUE(create_fails("puma560", "{\"bogus\": 1}", "bogus"));
  std::string other = "unset";
  std::thread([&] { other = evoik_last_error(); }).join();
  EXPECT_EQ(other, "") << "a thread without a failed call";
  EXPECT_NE(std::string(evoik_last_error()).find("bogus"), std::string::npos);
  // the pointer stays valid: the next failed call writes over its text
  const char* before = evoik_last_error();
  EXPECT_TRUE(create_fails("puma560", "{\"other\": 1}", "other"));
  EXPECT_EQ(before, evoik_last_error());
  EXPECT_NE(std::string(before).find("other"), std::string::npos);
}

#if EVOIK_HAS_OPENCL
// On a float backend, a robot without a reach bound: a target whose
// tolerance float cannot resolve is bad input before any chunk is solved,
// named by its index (it failed after 4096 rows, as "problem 903"; review).
TEST(CApi, AFloatToleranceTooFineFarOutWritesNothing) {
  EVOIK_NEED_OPENCL();
  const std::string path = ::testing::TempDir() + "/evoik-c-api-lin-" + std::to_string(::getpid()) + ".yaml";
  {
    std::ofstream f(path);
    f << test::kRailRobot;
  }
  CSolver s = make(path.c_str(), "{\"backend\": \"opencl\", \"orientation\": \"none\", \"tol-pos\": 0.01}");
  std::filesystem::remove(path);
  ASSERT_TRUE(s);
  const std::size_t count = 5000;
  std::vector<double> poses;
  for (std::size_t i = 0; i < count; ++i) {
    const double z = i + 1 == count ? 8000.0 : 0.3;  // the last one 8 km up the rail
    poses.insert(poses.end(), {0.5, 0.0, z, 0.0, 0.0, 0.0, 1.0});
  }
  std::vector<double> q(2 * count, -99);
  EXPECT_TRUE(fails(evoik_solve(s.get(), count, poses.data(), nullptr, 0, q.data(), nullptr, nullptr, nullptr, nullptr), EVOIK_BAD_INPUT,
                    "target 4999: tol-pos: 0.01 mm is finer than a float backend resolves on lin"));
  EXPECT_EQ(std::count(q.begin(), q.end(), -99.0), static_cast<std::ptrdiff_t>(q.size())) << "bad input writes nothing";
  ASSERT_EQ(evoik_solve(s.get(), count - 1, poses.data(), nullptr, 0, q.data(), nullptr, nullptr, nullptr, nullptr), EVOIK_OK)
      << evoik_last_error();
  // a path likewise, before any waypoint is written (waypoint 0 was, then 1 failed)
  std::vector<double> pq(2 * 3, -99);
  std::vector<int> st(3, -99);
  const std::vector<double> waypoints = {0.5, 0, 0.3, 0, 0, 0, 1, 0.5, 0, 8000, 0, 0, 0, 1, 0.5, 0, 0.4, 0, 0, 0, 1};
  EXPECT_TRUE(fails(evoik_path(s.get(), 3, waypoints.data(), nullptr, pq.data(), st.data(), nullptr, nullptr, nullptr, nullptr, nullptr),
                    EVOIK_BAD_INPUT, "waypoint 1: tol-pos: 0.01 mm is finer than a float backend resolves on lin"));
  EXPECT_EQ(std::count(pq.begin(), pq.end(), -99.0), 6) << "bad input writes nothing";
  EXPECT_EQ(std::count(st.begin(), st.end(), -99), 3) << "bad input writes nothing";
}

TEST(CApi, OpenClBackend) {
  EVOIK_NEED_OPENCL();
  CSolver s = make("panda", "{\"backend\": \"opencl\"}");
  ASSERT_TRUE(s);
  EXPECT_NE(std::string(evoik_backend_description(s.get())).find("opencl"), std::string::npos) << evoik_backend_description(s.get());
  const RobotModel r = load_catalog_robot("panda");
  const Targets t = random_targets(r, 50, 0, 21);
  std::vector<double> q(50 * 7), ep(50), eo(50);
  std::vector<int> status(50);
  ASSERT_EQ(evoik_solve(s.get(), 50, t.poses.data(), nullptr, 0, q.data(), status.data(), nullptr, ep.data(), eo.data()), EVOIK_OK)
      << evoik_last_error();
  SolverOptions o;
  o.precision = Precision::Float;  // the OpenCL backend's default
  for (int i = 0; i < 50; ++i) {
    Result res;
    res.status = status[static_cast<size_t>(i)] == EVOIK_CONVERGED ? Status::Converged : Status::GenerationCap;
    res.joints = Eigen::Map<const Eigen::VectorXd>(q.data() + 7 * i, 7);
    res.position_error_mm = ep[static_cast<size_t>(i)];
    res.orientation_error_deg = eo[static_cast<size_t>(i)];
    EXPECT_TRUE(test::solved(r, res, t.problems[static_cast<size_t>(i)].target, o, 1e-6)) << "target " << i;
  }
  EXPECT_TRUE(create_fails("panda", "{\"backend\": \"opencl\", \"device\": \"no-such-device\"}", "no-such-device", EVOIK_NO_DEVICE));
  // the device by its index, a JSON number as device 0 (it had to be the string "0")
  CSolver first = make("panda", "{\"backend\": \"opencl\", \"device\": 0}");
  EXPECT_TRUE(first) << evoik_last_error();
  CSolver as_float = make("panda", "{\"backend\": \"opencl\", \"device\": 0.0}");  // (Python's json writes floats so)
  EXPECT_TRUE(as_float) << evoik_last_error();
  // a name with a newline: the message stays one line (it held the newline)
  EXPECT_TRUE(create_fails("panda", "{\"backend\": \"opencl\", \"device\": \"a\\nb\"}", "'a\\x0ab': no OpenCL device name contains it",
                           EVOIK_NO_DEVICE));
  EXPECT_TRUE(create_fails("panda", "{\"backend\": \"opencl\", \"device\": 99}", "device", EVOIK_NO_DEVICE));
  for (const char* bad : {"-1", "0.5", "true", "[0]", "-1.0", "1e300"})
    EXPECT_TRUE(create_fails("panda", (std::string("{\"backend\": \"opencl\", \"device\": ") + bad + "}").c_str(),
                             "options: device: expected a device index (an integer from 0, as evoik devices lists them) or a name substring"))
        << bad;
}

// evoik_path on an OpenCL solver: the path solver's backends, its search's
// too, are OpenCL's on the solver's device: PathSolver's answers on OpenCL bit
// for bit (float kernels; the threads backend's double answers differ).
TEST(CApi, PathOnOpenCl) {
  EVOIK_NEED_OPENCL();
  CSolver s = make("puma560", "{\"backend\": \"opencl\", \"max-step-angle\": 0.2, \"search-solutions\": 3, \"solution-generations\": 20}");
  ASSERT_TRUE(s);
  const RobotModel r = load_catalog_robot("puma560");
  Eigen::VectorXd first;
  const auto [poses, back] = segment_waypoints(r, 8, 3, &first);
  std::vector<double> q(8 * 6);
  std::vector<int> status(8), cont(8), searched(8), gens(8);
  ASSERT_EQ(evoik_path(s.get(), 8, poses.data(), first.data(), q.data(), status.data(), cont.data(), searched.data(), gens.data(), nullptr,
                       nullptr),
            EVOIK_OK)
      << evoik_last_error();
  SolverOptions o;
  o.precision = Precision::Float;  // the OpenCL backend's default
  PathOptions po;
  po.max_step_rad = 0.2 * M_PI / 180;
  po.search_solutions = 3;
  po.search_generations = 20;
  const OpenClOptions device{std::to_string(test::opencl_device()->index)};
  PathSolver cl(r, o, [&] { return make_opencl_backend(device); }, po);
  const std::vector<PathPoint> want = cl.solve(back, first);
  int searches = 0;
  for (int i = 0; i < 8; ++i) {
    const auto k = static_cast<size_t>(i);
    EXPECT_EQ(status[k], EVOIK_CONVERGED) << i;
    EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(q.data() + 6 * i, 6), want[k].result.joints) << "waypoint " << i;
    EXPECT_EQ(searched[k], want[k].searched ? 1 : 0) << i;
    EXPECT_EQ(gens[k], want[k].result.generations) << i;
    searches += searched[k];
    Result res = want[k].result;  // (its errors: those of the same joints)
    res.joints = Eigen::Map<const Eigen::VectorXd>(q.data() + 6 * i, 6);
    EXPECT_TRUE(test::solved(r, res, back[k], o, 1e-6)) << "reference FK, waypoint " << i;
  }
  EXPECT_GT(searches, 0) << "steps of 0.2 deg: the search ran, on its own OpenCL backend";
}

// A message past 16 KiB (a kernel's build log: values in messages are cut at
// 40 characters) is cut before a whole character, not inside one, so what is
// left is UTF-8: an undeclared identifier of 9,000 'é' quoted by the compiler,
// with one byte more before it the second time.
TEST(CApi, ALongMessageIsCutOnAWholeCharacter) {
  EVOIK_NEED_OPENCL();
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / ("evoik-c-api-kernels-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(fs::path(EVOIK_SOURCE_DIR) / "kernels"))
    fs::copy(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
  std::string e_acute;
  for (int i = 0; i < 9000; ++i) e_acute += "\xc3\xa9";
  test::ScopedEnv env("EVOIK_KERNEL_DIR", dir.string());
  for (const std::string& pad : {std::string("x"), std::string("xy")}) {  // the cut at either byte of a character
    std::ofstream(dir / "generation.cl") << "__kernel void evk_generation(__global float* x) { x[0] = " << pad << e_acute << "; }\n";
    EXPECT_TRUE(create_fails("puma560", "{\"backend\": \"opencl\"}", "build log", EVOIK_NO_DEVICE));
    std::string cut = evoik_last_error();
    EXPECT_GE(cut.size(), 16000u);
    EXPECT_LE(cut.size(), 16383u);
    ASSERT_EQ(cut.substr(cut.size() - 4), " ...");
    EXPECT_EQ(cut.substr(cut.size() - 6, 2), "\xc3\xa9") << "the cut falls within the identifier";
    std::replace(cut.begin(), cut.end(), '\n', ' ');  // (the build log's lines: the one exception to one line)
    EXPECT_TRUE(utf8_without_controls(cut)) << cut.substr(cut.size() - 12);
  }
  fs::remove_all(dir);
}

// One solver per thread, as the header says: two threads building the same
// program into an empty cache and solving give the answers of one thread.
TEST(CApi, OneSolverPerThread) {
  EVOIK_NEED_OPENCL();
  const std::string cache = ::testing::TempDir() + "/evoik-c-api-cache-" + std::to_string(::getpid());
  test::ScopedEnv env("EVOIK_CACHE_DIR", cache);
  const RobotModel r = load_catalog_robot("kuka");
  const Targets t = random_targets(r, 64, 0, 23);
  const auto solve_all = [&](const char* options, std::vector<double>& q, int& rc) {
    CSolver s = make("kuka", options);
    q.assign(64 * 6, 0.0);
    rc = s ? evoik_solve(s.get(), 64, t.poses.data(), nullptr, 0, q.data(), nullptr, nullptr, nullptr, nullptr) : -1;
  };
  // the two stores of one program leave one cache file, whole (a new solver loads it), and no temporary
  const auto check_cache = [&] {
    int programs = 0;
    for (const auto& e : std::filesystem::directory_iterator(cache)) {
      EXPECT_EQ(e.path().extension(), ".bin") << e.path();
      programs += e.path().extension() == ".bin";
    }
    EXPECT_EQ(programs, 1);
    std::vector<double> q;
    int rc = -1;
    solve_all("{\"backend\": \"opencl\"}", q, rc);
    EXPECT_EQ(rc, EVOIK_OK);
  };
  for (const char* options : {"{\"backend\": \"opencl\"}", "{\"threads\": 1}"}) {
    std::vector<double> alone, a, b;
    int rc = -1, rca = -1, rcb = -1;
    solve_all(options, alone, rc);
    ASSERT_EQ(rc, EVOIK_OK) << options;
    std::filesystem::remove_all(cache);
    std::thread ta([&] { solve_all(options, a, rca); }), tb([&] { solve_all(options, b, rcb); });
    ta.join();
    tb.join();
    EXPECT_EQ(rca, EVOIK_OK) << options;
    EXPECT_EQ(rcb, EVOIK_OK) << options;
    EXPECT_EQ(a, alone) << options;
    EXPECT_EQ(b, alone) << options;
    if (std::string(options).find("opencl") != std::string::npos) check_cache();
  }
  std::filesystem::remove_all(cache);
}

// A C++ host's global locale (std::locale::global) with a decimal comma once
// wrote the kernels' build options as -DEVK_M=1.024.
TEST(CApi, OpenClUnderAHostsGlobalCppLocale) {
  EVOIK_NEED_OPENCL();
  const std::string comma = test::comma_locale();
  if (comma.empty()) GTEST_SKIP() << "no de_DE.UTF-8 locale and no localedef to make one";
  const std::locale previous = std::locale::global(std::locale(comma));
  evoik_solver* s = nullptr;
  const int rc = evoik_solver_create(&s, "puma560", "{\"backend\": \"opencl\", \"population\": 1024, \"max-generations\": 20}");
  const std::string message = evoik_last_error();
  CSolver owned(s);
  double q[6];
  const double target[7] = {0.5, 0.2, 0.4, 0, 0, 0, 1};
  const int solved = s ? evoik_solve(s, 1, target, nullptr, 0, q, nullptr, nullptr, nullptr, nullptr) : -1;
  double bad[6] = {10, 0, 0, 0, 0, 0};
  const int fk = s ? evoik_fk(s, 1, bad, q) : -1;
  const std::string fk_message = evoik_last_error();
  std::locale::global(previous);
  EXPECT_EQ(rc, EVOIK_OK) << message;
  EXPECT_EQ(solved, EVOIK_OK);
  EXPECT_EQ(fk, EVOIK_BAD_INPUT);
  EXPECT_NE(fk_message.find("within [-2.79253, 2.79253] rad, found 10"), std::string::npos) << fk_message;
}
#endif

}  // namespace
}  // namespace evoik
