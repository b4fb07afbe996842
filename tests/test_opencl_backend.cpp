// The OpenCL backend against the threads backend (parity), and its device,
// program cache, memory and error handling. Runs on PoCL without a GPU.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>

#include <unistd.h>

#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/opencl_backend.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
#include "evoik/threads_backend.hpp"
#include "opencl_test_support.hpp"
#include "test_helpers.hpp"

namespace evoik {
namespace {

namespace fs = std::filesystem;
using test::ScopedEnv;

using test::joint_distance;
using test::random_joints;

using test::random_problems;

/// A converged answer checked with the reference FK (float joints: within the
/// limits to 1e-6).
::testing::AssertionResult reaches(const RobotModel& r, const Result& res, const Eigen::Isometry3d& target, const SolverOptions& o) {
  return test::solved(r, res, target, o, 1e-6);
}

/// (slot, child) of every child of the active problems, in the order of the errors.
std::vector<std::pair<int, int>> every_child(const std::vector<int>& active, int population) {
  std::vector<std::pair<int, int>> all;
  for (int slot : active)
    for (int k = 0; k < population; ++k) all.push_back({slot, k});
  return all;
}

/// A chain of at most 6 joints whose Jacobian has rank below its joint count
/// everywhere (coaxial revolute joints, parallel prismatic ones: random
/// chains draw such), so that every answer lies on a continuum of them, as
/// with a free rotation (checked at one generic configuration).
bool self_motion(const RobotModel& r) {
  if (r.dof() > 6) return false;
  Eigen::VectorXd q(r.dof());
  for (int j = 0; j < r.dof(); ++j) q[j] = 0.3 + 0.1 * j;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(geometric_jacobian(r, r.normalized(q)));
  return svd.singularValues()[r.dof() - 1] < 1e-9 * svd.singularValues()[0];
}

struct ParityCase {
  std::string robot;
  Method method;
  Precision precision;
  Orientation orientation = Orientation::Full;
};

std::string case_name(const ParityCase& c) {
  return test::test_name(c.robot + "_" + to_string(c.method) + (c.precision == Precision::Double ? "_double" : "_float") +
                         (c.orientation == Orientation::ZAxis ? "_z_axis" : c.orientation == Orientation::None ? "_position" : ""));
}

void PrintTo(const ParityCase& c, std::ostream* os) { *os << case_name(c); }

class OpenClParity : public ::testing::TestWithParam<ParityCase> {};

// Whole solves, threads (double) against OpenCL, 120 random reachable targets
// from the home pose, every converged answer checked with the reference FK.
// The evolutionary loop amplifies rounding differences wherever a selection is
// a near tie, so how close the two runs stay depends on the method:
//  - evoik in float (damped steps): the same status for every target, the same
//    generation count for >= 90 %, joints within 1e-3 for >= 90 % of the
//    targets that converged after the same generation count (the others are
//    different answers among children that met the tolerance in the same
//    generation: 2 pi turns of wide joints, wrist flips, self-motion of 7-DoF
//    arms);
//  - evoik in double: the same three checks (the runs are expected to agree
//    on every target, as the two backends then do the same arithmetic);
//  - evoik with a free orientation (z axis only, position only): the answers
//    form a continuum (turns about the free axis), and nothing holds the
//    steps to one point of it. Position only on 6- and 7-joint arms: the same
//    three checks. z-axis: a chord step's secant-updated Jacobian turns the
//    free direction, and its float and double steps differ by ~3e-3 (a
//    review's measurement), so the free joint drifts apart (within 1e-3 for
//    10 of 103 Puma targets, the other joints agreeing; projecting the
//    updated Jacobian normal to the child's z again gave 91 of 114, for 0.1-0.15
//    more mean generations, 7.2 against 5.35 on the UR5's edge targets: not
//    taken); the Scara's joint 4
//    is free altogether with position only (78 of 117). There: the same
//    status for every target, the same generation count for >= 80 % (86-98 %
//    measured), joints not compared; every answer checked with the reference FK;
//  - the paper's method (undamped steps of noisy Jacobians) is chaotic in float;
//    in double the same three checks hold for >= 90 % of the targets; in float
//    only the success rates are compared.
TEST_P(OpenClParity, SameAnswersAsThreads) {
  EVOIK_NEED_OPENCL();
  const ParityCase& pc = GetParam();
  if (pc.precision == Precision::Double && !test::opencl_device()->fp64) GTEST_SKIP() << "the device has no fp64";
  const RobotModel r = test::robot_named(pc.robot);
  SolverOptions o;
  o.method = pc.method;
  o.seed = 20261212;
  o.precision = pc.precision;
  o.orientation = pc.orientation;
  if (o.method == Method::Paper) o.max_generations = 400;
  o.joint_limits = o.method == Method::Evoik;  // the paper's method as the bench runs it
  std::vector<ProblemSetup> problems = random_problems(r, 120, 4242);
  std::mt19937_64 rng(99);  // the rest of the rotation at random: free
  for (ProblemSetup& p : problems) p.target = test::with_free_rotation_drawn(p.target, o.orientation, rng);
  SolverOptions reference = o;  // the threads backend's reference arithmetic, whatever the OpenCL precision
  reference.precision = Precision::Double;
  const std::vector<Result> ref = Solver(r, reference, make_threads_backend(2)).solve_batch(problems);
  Solver cl(r, o, make_opencl_backend());
  const std::vector<Result> got = cl.solve_batch(problems);
  ASSERT_EQ(ref.size(), got.size());
  const bool strict = pc.method == Method::Evoik;
  const bool close = strict || pc.precision == Precision::Double;
  int same_status = 0, same_generations = 0, both_converged = 0, same_joints = 0, converged_ref = 0, converged_cl = 0;
  for (size_t i = 0; i < problems.size(); ++i) {
    converged_ref += ref[i].converged();
    converged_cl += got[i].converged();
    if (got[i].converged()) {
      EXPECT_TRUE(reaches(r, got[i], problems[i].target, o)) << "opencl, target " << i;
    }
    if (ref[i].converged()) {
      EXPECT_TRUE(reaches(r, ref[i], problems[i].target, o)) << "threads, target " << i;
    }
    if (o.joint_limits) {
      EXPECT_TRUE(r.within_limits(got[i].joints, 1e-6)) << "opencl, target " << i << ": " << got[i].joints.transpose();
    }
    if (ref[i].converged() == got[i].converged()) {
      ++same_status;
    } else if (strict) {
      ADD_FAILURE() << "target " << i << ": threads " << to_string(ref[i].status) << " after " << ref[i].generations << ", opencl "
                    << to_string(got[i].status) << " after " << got[i].generations;
    }
    if (ref[i].generations != got[i].generations) continue;
    ++same_generations;
    if (!ref[i].converged() || !got[i].converged()) continue;
    ++both_converged;
    if (joint_distance(r, ref[i].joints, got[i].joints) <= 1e-3) ++same_joints;
    else if (o.orientation == Orientation::Full || (o.orientation == Orientation::None && r.dof() >= 6))
      // a different answer: print both sides (the assertion below decides)
      std::cout << "[ differs  ] target " << i << " after " << ref[i].generations << " generations, distance "
                << joint_distance(r, ref[i].joints, got[i].joints) << ": threads " << ref[i].joints.transpose() << " ("
                << ref[i].position_error_mm << " mm), opencl " << got[i].joints.transpose() << " (" << got[i].position_error_mm
                << " mm)" << std::endl;
  }
  const int n = static_cast<int>(problems.size());
  std::cout << "[ parity   ] " << r.name() << "/" << to_string(o.method) << " on " << cl.backend().description() << ": status "
            << same_status << "/" << n << ", generations " << same_generations << "/" << n << ", joints within 1e-3 "
            << same_joints << "/" << both_converged << ", converged threads " << converged_ref << " opencl " << converged_cl
            << std::endl;
  const auto ninety = [](int of) { return (9 * of + 9) / 10; };
  if (close) {
    // joints compared where one point of the answers' continuum is reached the same way (see above)
    const bool free_rotation = o.orientation == Orientation::ZAxis || (o.orientation == Orientation::None && r.dof() < 6) ||
                               self_motion(r);
    EXPECT_GE(same_status, ninety(n));
    EXPECT_GE(same_generations, free_rotation ? (8 * n + 9) / 10 : ninety(n))
        << "generation counts agree for " << same_generations << " of " << n;
    if (!free_rotation) {
      EXPECT_GE(same_joints, ninety(both_converged))
          << "joints within 1e-3 for " << same_joints << " of the " << both_converged
          << " targets that converged after the same generation count";
    }
  } else {
    EXPECT_LE(std::abs(converged_ref - converged_cl), n / 4) << "success rates differ: threads " << converged_ref << ", opencl " << converged_cl;
  }
}

std::vector<ParityCase> parity_cases() {
  std::vector<ParityCase> c;
  for (const char* robot : {"puma560", "kuka", "pa10-7c", "scara", "panda"}) {
    c.push_back({robot, Method::Evoik, Precision::Float});
    c.push_back({robot, Method::Evoik, Precision::Double});
    c.push_back({robot, Method::Paper, Precision::Float});
    c.push_back({robot, Method::Paper, Precision::Double});
  }
  for (const char* robot : {"puma560", "panda", "scara"}) {
    c.push_back({robot, Method::Evoik, Precision::Float, Orientation::ZAxis});
    c.push_back({robot, Method::Evoik, Precision::Float, Orientation::None});
  }
  // random chains (bench/random_chains.hpp): prismatic joints anywhere, skew axes, both conventions
  for (const char* robot : {"random2-0", "random3-1", "random4-2", "random5-3", "random6-4", "random6-5", "random7-6", "random9-7", "random12-8"}) {
    c.push_back({robot, Method::Evoik, Precision::Float});
    c.push_back({robot, Method::Evoik, Precision::Double});
  }
  return c;
}

INSTANTIATE_TEST_SUITE_P(Catalog, OpenClParity, ::testing::ValuesIn(parity_cases()),
                         [](const auto& info) { return case_name(info.param); });

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

class OpenClEquivalence : public ::testing::TestWithParam<std::string> {};

// Three generations on both backends from the same population, with the same
// parents (restarts among them) and child parameters (no selection, so no amplification by
// the loop): every kernel path (analytic and eq. (4) Jacobians, noise, the
// damping ladder, the limit re-solve, restarts of a whole problem and of one
// family, an inactive problem, the ping-pong buffers) agrees with the threads
// backend, in double and in float, to float accuracy. A few children take steps near a singularity or
// into a limit, where float and double part ways; the quantiles bound the rest.
TEST_P(OpenClEquivalence, SameChildrenFromTheSameParents) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot(GetParam());
  // threads in double (its reference arithmetic), then in float (its packs of floats, the OpenCL float kernels'
  // arithmetic but for contraction and the library's log), each with both Jacobians
  for (int pass = 0; pass < 4; ++pass) {
    const Precision threads_precision = pass < 2 ? Precision::Double : Precision::Float;
    const bool numeric = pass % 2 == 1;
    KernelConfig c;
    c.population = 24;
    c.parents = 4;
    c.numeric_jacobian = numeric;
    c.precision = Precision::Float;
    c.seed = 0x123456789abcdefull;
    auto ref = make_threads_backend(1);
    auto cl = make_opencl_backend();
    KernelConfig reference = c;
    reference.precision = threads_precision;
    ref->configure(r, reference);
    cl->configure(r, c);
    std::mt19937_64 rng(99);
    std::vector<ProblemSetup> problems;
    for (int i = 0; i < 16; ++i) {
      // starts near an answer: the regime the solver spends its generations in
      const Eigen::VectorXd q = random_joints(r, rng);
      Eigen::VectorXd start = q;
      for (int j = 0; j < r.dof(); ++j)
        start[j] += std::normal_distribution<double>(0.0, r.joint(j).type == JointType::Prismatic ? 0.01 : 0.1)(rng);
      problems.push_back({static_cast<std::uint32_t>(1000 + 7 * i), tool_pose(r, q), r.normalized(start)});
    }
    ref->load(problems);
    cl->load(problems);
    GenerationRequest rq;
    static const double gain[] = {0.0, 1.0, 1.0, 0.7, 0.6, 1.0};
    static const double damping[] = {0.0, 1e-4, 1e-2, 1e-3, 1e-1, 1e-5};
    for (int k = 0; k < c.population; ++k)  // children 2 and 3: chord steps
      rq.children.push_back({gain[k % 6], damping[k % 6], k % 6 == 5 ? 0.5 : 0.0, k % 6 == 2 || k % 6 == 3});
    for (int i = 0; i < 16; ++i)
      if (i != 2) rq.active.push_back(i);  // one problem sits out
    std::vector<ChildError> ea, eb;
    std::vector<double> dpos, dori, dq;
    int restarts_compared = 0;
    for (int g = 0; g < 3; ++g) {
      rq.generation = 5 + g;
      rq.parents.clear();
      for (size_t i = 0; i < rq.active.size(); ++i) {
        for (int l = 0; l < c.parents; ++l) {
          int p = g == 0 ? 0 : (static_cast<int>(i) * 5 + l * 7 + g) % c.population;
          if (i == 3 && l == 2) p = -1;  // this family restarts from random joints
          if (i == 5 && g == 1) p = -1;  // and every family of this problem
          rq.parents.push_back(p);
        }
      }
      ref->evaluate(rq, ea);
      cl->evaluate(rq, eb);
      ASSERT_EQ(ea.size(), rq.active.size() * 24);
      ASSERT_EQ(ea.size(), eb.size());
      const auto all = every_child(rq.active, c.population);
      const auto qa = ref->gather_joints(all), qb = cl->gather_joints(all);
      ASSERT_EQ(qa.size(), qb.size());
      for (size_t i = 0; i < ea.size(); ++i) {
        const int slot_index = static_cast<int>(i) / c.population, k = static_cast<int>(i) % c.population;
        dpos.push_back(std::abs(ea[i].position_mm - eb[i].position_mm) / (1.0 + ea[i].position_mm));
        dori.push_back(std::abs(ea[i].orientation_deg - eb[i].orientation_deg) / (1.0 + ea[i].orientation_deg));
        dq.push_back(joint_distance(r, qa[i], qb[i]));
        // random restarts use the same Philox words on both: the same joints to float rounding
        if ((slot_index == 5 && g == 1) || (slot_index == 3 && k * c.parents / c.population == 2)) {
          EXPECT_LT(joint_distance(r, qa[i], qb[i]), 1e-5) << "restart child " << k << " of problem " << rq.active[static_cast<size_t>(slot_index)];
          ++restarts_compared;
        }
      }
    }
    EXPECT_EQ(restarts_compared, 6 * 3 + 24);
    const double scale = numeric ? 100.0 : 1.0;  // eq. (4) differences in float carry ~1e-3 relative error
    std::cout << "[ equiv    ] " << r.name() << (numeric ? " numeric" : " analytic") << " Jacobian, threads in "
              << (threads_precision == Precision::Float ? "float" : "double") << ": relative error difference median "
              << quantile(dpos, 0.5) << " / " << quantile(dori, 0.5) << ", 90% " << quantile(dpos, 0.9) << " / " << quantile(dori, 0.9)
              << "; joints median " << quantile(dq, 0.5) << ", 90% " << quantile(dq, 0.9) << std::endl;
    EXPECT_LT(quantile(dpos, 0.5), 5e-5 * scale);
    EXPECT_LT(quantile(dori, 0.5), 5e-5 * scale);
    EXPECT_LT(quantile(dpos, 0.9), 1e-3 * scale);
    EXPECT_LT(quantile(dori, 0.9), 1e-3 * scale);
    EXPECT_LT(quantile(dq, 0.5), 2e-6 * scale);
    EXPECT_LT(quantile(dq, 0.9), 1e-4 * scale);
  }
}

INSTANTIATE_TEST_SUITE_P(Catalog, OpenClEquivalence, ::testing::ValuesIn(catalog_names()), test::StringParamName());

class OpenClChildren : public ::testing::TestWithParam<std::string> {};

// One generation in double on both backends, from the same parents: every
// child's joints agree to 1e-5 (rad or mm) and its errors to 1e-6 relative, so
// the kernel's chord bookkeeping (which Jacobian, damping and cap a chord
// takes, what a copy resets) cannot drift from the threads backend's. Two
// schedules: the solver's own (child_schedule: secant chords on up to 6
// joints, the parent's Jacobian with the previous step's damping on longer
// chains), and one with a chord right after a copy, a short step followed by
// a chord that the cap shortens, a chord with noise and a chord after it
// (the secant update of the mutated Jacobian). Far and near starts,
// one family restarting, one problem inactive. Most children agree to 1e-14;
// steps from starts at a singularity or at limits reach 2e-6, where PoCL's
// double sincos and the C++ one differ in the last bit and the nearly
// singular solve amplifies it (a wrong chord rule moves joints by 1e-3 or
// more).
TEST_P(OpenClChildren, FirstGenerationEqualsThreadsInDouble) {
  EVOIK_NEED_OPENCL();
  if (!test::opencl_device()->fp64) GTEST_SKIP() << "the device has no fp64";
  const RobotModel r = load_catalog_robot(GetParam());
  const int m = 24, u = 4;
  SolverOptions evoik_options;
  evoik_options.population = m;
  evoik_options.parents = u;
  std::vector<std::vector<ChildParams>> schedules{child_schedule(evoik_options, 0, r.dof()), {}};
  static const ChildParams odd[] = {{0.0, 0.0, 0.0, false}, {1.0, 1e-4, 0.0, true}, {0.1, 1e-2, 0.0, false},
                                    {1.0, 1e-4, 0.0, true}, {1.0, 1e-4, 0.5, true}, {1.0, 1e-4, 0.0, true}};
  for (int k = 0; k < m; ++k) schedules[1].push_back(odd[k % 6]);
  std::mt19937_64 rng(31);
  std::vector<ProblemSetup> problems;
  for (int i = 0; i < 13; ++i) {  // not a multiple of the lane counts
    const Eigen::VectorXd q = random_joints(r, rng);
    Eigen::VectorXd start = i % 3 == 0 ? r.home() : q;
    if (i % 3 != 0)
      for (int j = 0; j < r.dof(); ++j) start[j] += std::normal_distribution<double>(0.0, i % 3 == 1 ? 0.05 : 0.4)(rng);
    problems.push_back({static_cast<std::uint32_t>(300 + i), tool_pose(r, q), r.normalized(start)});
  }
  for (size_t sch = 0; sch < schedules.size(); ++sch) {
    KernelConfig c;
    c.population = m;
    c.parents = u;
    c.precision = Precision::Double;
    c.seed = 77;
    auto ref = make_threads_backend(2);
    auto cl = make_opencl_backend();
    ref->configure(r, c);
    cl->configure(r, c);
    ref->load(problems);
    cl->load(problems);
    GenerationRequest rq;
    rq.generation = 3;
    rq.children = schedules[sch];
    for (int i = 0; i < 13; ++i)
      if (i != 4) rq.active.push_back(i);
    for (size_t i = 0; i < rq.active.size(); ++i) {
      for (int l = 0; l < u; ++l) rq.parents.push_back(i == 2 && l == 3 ? -1 : 0);  // one family restarts
    }
    std::vector<ChildError> ea, eb;
    ref->evaluate(rq, ea);
    cl->evaluate(rq, eb);
    ASSERT_EQ(ea.size(), eb.size());
    const auto all = every_child(rq.active, m);
    const auto qa = ref->gather_joints(all), qb = cl->gather_joints(all);
    ASSERT_EQ(qa.size(), qb.size());
    double worst = 0;
    for (size_t i = 0; i < qa.size(); ++i) {
      const int k = static_cast<int>(i) % m;
      const double d = joint_distance(r, qa[i], qb[i]);
      worst = std::max(worst, d);
      EXPECT_LT(d, 1e-5) << "schedule " << sch << ", problem " << all[i].first << ", child " << k << ": threads "
                         << qa[i].transpose() << ", opencl " << qb[i].transpose();
      EXPECT_NEAR(ea[i].position_mm, eb[i].position_mm, 1e-6 * (1.0 + ea[i].position_mm)) << "schedule " << sch << ", child " << k;
      EXPECT_NEAR(ea[i].orientation_deg, eb[i].orientation_deg, 1e-6 * (1.0 + ea[i].orientation_deg))
          << "schedule " << sch << ", child " << k;
    }
    std::cout << "[ children ] " << r.name() << " schedule " << sch << ": largest joint difference " << worst << std::endl;
  }
}

INSTANTIATE_TEST_SUITE_P(Catalog, OpenClChildren, ::testing::ValuesIn(catalog_names()), test::StringParamName());

/// Three generations of one backend from a fixed population and fixed
/// parents (restarts among them) and child parameters (as above): every child's errors and
/// joints, in order.
struct GenerationsOut {
  std::vector<ChildError> errors;
  std::vector<Eigen::VectorXd> joints;
};
GenerationsOut three_generations(Backend& b, const RobotModel& r, const KernelConfig& c) {
  b.configure(r, c);
  std::mt19937_64 rng(7);
  std::vector<ProblemSetup> problems;
  for (int i = 0; i < 37; ++i) {  // not a multiple of any lane count
    const Eigen::VectorXd q = random_joints(r, rng);
    Eigen::VectorXd start = q;
    for (int j = 0; j < r.dof(); ++j) start[j] += std::normal_distribution<double>(0.0, 0.3)(rng);
    problems.push_back({static_cast<std::uint32_t>(50 + i), tool_pose(r, q), r.normalized(start)});
  }
  b.load(problems);
  GenerationRequest rq;
  static const double gain[] = {0.0, 1.0, 1.0, 0.7, 0.6, 1.0};
  static const double damping[] = {0.0, 1e-4, 1e-2, 1e-3, 1e-1, 1e-5};
  for (int k = 0; k < c.population; ++k)
    rq.children.push_back({gain[k % 6], damping[k % 6], k % 6 == 5 ? 0.5 : 0.0, k % 6 == 2 || k % 6 == 3});
  for (int i = 0; i < 37; ++i)
    if (i % 9 != 4) rq.active.push_back(i);
  GenerationsOut out;
  std::vector<ChildError> e;
  for (int g = 0; g < 3; ++g) {
    rq.generation = 11 + g;
    rq.parents.clear();
    for (size_t i = 0; i < rq.active.size(); ++i) {
      const bool restart = static_cast<int>(i % 11) == g;  // every family of this problem restarts
      for (int l = 0; l < c.parents; ++l)
        rq.parents.push_back(restart || (i + static_cast<size_t>(l)) % 5 == 0
                                 ? -1
                                 : (g == 0 ? 0 : static_cast<int>((i * 3 + static_cast<size_t>(l) * 7 + static_cast<size_t>(g)) % 24)));
    }
    b.evaluate(rq, e);
    out.errors.insert(out.errors.end(), e.begin(), e.end());
    const auto q = b.gather_joints(every_child(rq.active, c.population));
    out.joints.insert(out.joints.end(), q.begin(), q.end());
  }
  return out;
}

// The OpenCL driver's context and threads stay in the parent of a fork():
// a solver made before it is refused in the child (a DeviceError naming the
// fork; it hung before), and is freed there without waiting for the driver.
TEST(OpenClSolver, ASolverMadeBeforeAForkIsRefusedInTheChild) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("puma560");
  const std::vector<ProblemSetup> batch = random_problems(r, 50, 77);
  std::optional<Solver> solver(std::in_place, r, SolverOptions{}, make_opencl_backend());
  const std::vector<Result> want = solver->solve_batch(batch);
  EXPECT_EQ(test::in_forked_child([&] {
              try {
                solver->solve_batch(batch);
              } catch (const DeviceError& e) {
                const std::string what = e.what();
                if (what.find("fork()'s child") == std::string::npos || what.find("\"spawn\" or \"forkserver\"") == std::string::npos) {
                  std::cerr << "unexpected message: " << what << "\n";
                  return 2;
                }
                solver.reset();
                return 0;
              }
              return 1;
            }),
            0);
  const std::vector<Result> again = solver->solve_batch(batch);
  for (size_t i = 0; i < batch.size(); ++i) EXPECT_EQ(again[i].joints, want[i].joints) << i;
}

// The kernel runs one problem per work-item in scalar types (GPUs) or several
// in OpenCL vector types (CPU devices, PoCL), from one source: the same
// arithmetic per lane, so the same bits, with lanes mixing restarts and steps
// and the last group part empty.
// A start that meets its target is the answer on OpenCL too (checked on the host, in double), beside evolved problems.
TEST(OpenClSolver, AStartAtItsTargetIsTheAnswer) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("panda");
  std::mt19937_64 rng(43);
  std::vector<ProblemSetup> batch;
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd q = test::random_joints(r, rng);
    batch.push_back({static_cast<std::uint32_t>(i), tool_pose(r, q), i < 2 ? q : r.home()});
  }
  SolverOptions o;
  o.precision = Precision::Float;
  const std::vector<Result> cl = Solver(r, o, make_opencl_backend()).solve_batch(batch);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(cl[static_cast<size_t>(i)].generations, 0) << i;
    EXPECT_EQ(cl[static_cast<size_t>(i)].joints, r.normalized(batch[static_cast<size_t>(i)].start)) << i;
  }
  for (int i = 2; i < 4; ++i) EXPECT_TRUE(test::solved(r, cl[static_cast<size_t>(i)], batch[static_cast<size_t>(i)].target, o)) << i;
}

// At the finest tolerances float takes (twice float_margins), every answer
// that converges on the float kernel is within them by the reference FK, on
// every catalog robot in each orientation mode; a finer tolerance is refused
// on float and taken in double. (Before the margins, answers 28 times the
// tolerance off came back converged, their errors reported as 0.)
TEST(OpenClSolver, FloatAnswersMeetTheFinestToleranceItTakes) {
  EVOIK_NEED_OPENCL();
  test::expect_float_answers_meet_the_finest_tolerance([] { return make_opencl_backend(); });
  if (test::opencl_device()->fp64) {  // finer in double
    SolverOptions o;
    o.precision = Precision::Double;
    o.tolerance_position_mm = 1e-5;
    EXPECT_NO_THROW(Solver(load_catalog_robot("kuka"), o, make_opencl_backend()));
  }
}

// Robots of kilometres and of micrometres on OpenCL: the kernels' length unit
// is the robot's (kern::kernel_length_mm: a tenth of a 10 m reach, or of a
// 10 mm one), and the errors come back in mm (float, at the finest tolerance
// float takes on the large one and at 1 % of the small one's reach; double
// where the device has fp64).
void expect_robots_of_any_size_solve(double scale, double tolerance_mm, std::uint64_t seed) {
  const RobotModel r = test::scaled(load_catalog_robot("puma560"), scale);
  std::vector<Precision> precisions = {Precision::Float};
  if (test::opencl_device()->fp64) precisions.push_back(Precision::Double);
  for (Precision precision : precisions) {
    SolverOptions o;
    o.precision = precision;
    o.max_generations = 300;
    if (tolerance_mm > 0) o.tolerance_position_mm = tolerance_mm;
    else if (precision == Precision::Float) o.tolerance_position_mm = 2 * float_margins(r, Eigen::Isometry3d::Identity()).position_mm;
    const std::vector<ProblemSetup> batch = random_problems(r, 30, seed);
    const std::vector<Result> res = Solver(r, o, make_opencl_backend()).solve_batch(batch);
    for (size_t i = 0; i < res.size(); ++i) {
      EXPECT_TRUE(reaches(r, res[i], batch[i].target, o)) << (precision == Precision::Float ? "float" : "double") << " target " << i;
      EXPECT_LE(res[i].position_error_mm, o.tolerance_position_mm) << "errors in mm, target " << i;
    }
  }
}

TEST(OpenClSolver, RobotsOfKilometresSolveAsArmsDo) {
  EVOIK_NEED_OPENCL();
  expect_robots_of_any_size_solve(1e5, 0, 17);
}

TEST(OpenClSolver, RobotsOfMicrometresSolveAsArmsDo) {
  EVOIK_NEED_OPENCL();
  expect_robots_of_any_size_solve(1e-6, 1e-5, 19);
}

TEST(OpenClLanes, VectorKernelGivesTheScalarKernelsBits) {
  EVOIK_NEED_OPENCL();
  struct Case {
    const char* robot;
    bool numeric;
    Precision precision;
    std::vector<int> lanes;
  };
  const Case cases[] = {{"puma560", false, Precision::Float, {2, 8, 16}},
                        {"puma560", true, Precision::Float, {8}},
                        {"scara", false, Precision::Float, {4, 16}},
                        {"panda", false, Precision::Float, {8}},
                        {"kuka", false, Precision::Double, {4, 8}}};
  for (const Case& cs : cases) {
    if (cs.precision == Precision::Double && !test::opencl_device()->fp64) continue;
    const RobotModel r = load_catalog_robot(cs.robot);
    KernelConfig c;
    c.numeric_jacobian = cs.numeric;
    c.precision = cs.precision;
    c.seed = 0xfeedbeefull;
    OpenClOptions one;
    one.lanes = 1;
    OpenClBackend scalar(one);
    const GenerationsOut want = three_generations(scalar, r, c);
    for (int w : cs.lanes) {
      OpenClOptions o;
      o.lanes = w;
      OpenClBackend vec(o);
      const GenerationsOut got = three_generations(vec, r, c);
      ASSERT_EQ(got.errors.size(), want.errors.size());
      int differ = 0;
      for (size_t i = 0; i < want.errors.size(); ++i) {
        // float: bit for bit. double: the device's sincos (a library call
        // there) may round its vector and scalar versions differently in
        // the last bit, which the next steps carry on.
        const bool dbl = cs.precision == Precision::Double;
        const auto near = [&](double a, double b) { return dbl ? std::abs(a - b) <= 1e-9 * (1.0 + std::abs(b)) : a == b; };
        const bool same = near(got.errors[i].position_mm, want.errors[i].position_mm) &&
                          near(got.errors[i].orientation_deg, want.errors[i].orientation_deg) &&
                          (dbl ? (got.joints[i] - want.joints[i]).lpNorm<Eigen::Infinity>() <= 1e-8 : got.joints[i] == want.joints[i]);
        if (!same && ++differ <= 3)
          ADD_FAILURE() << cs.robot << (cs.numeric ? " numeric" : "") << ", " << w << " lanes, child " << i << ": lanes "
                        << got.errors[i].position_mm << " mm " << got.errors[i].orientation_deg << " deg, joints "
                        << got.joints[i].transpose() << "; one lane " << want.errors[i].position_mm << " mm "
                        << want.errors[i].orientation_deg << " deg, joints " << want.joints[i].transpose();
      }
      EXPECT_EQ(differ, 0) << cs.robot << ", " << w << " lanes: children that differ from the scalar kernel's";
    }
  }
}

// The GPU tuning build options (evk_common.h: -DEVK_INLINE=1, -DEVK_UNROLL=1)
// only inline and unroll: the scalar kernel built with them gives the same
// bits, on a short chain (left pseudo-inverse, a prismatic joint, analytic
// Jacobian) and a redundant modified-D-H one (right pseudo-inverse, eq. (4)'s
// numeric Jacobian). Two builds of a kernel per case: some 10 s on PoCL.
TEST(OpenClTuning, InlineAndUnrollOptionsChangeNoBits) {
  EVOIK_NEED_OPENCL();
  struct Case {
    const char* robot;
    bool numeric;
  };
  for (const Case cs : {Case{"scara", false}, Case{"panda", true}}) {
    const RobotModel r = load_catalog_robot(cs.robot);
    KernelConfig c;
    c.numeric_jacobian = cs.numeric;
    c.precision = Precision::Float;
    c.seed = 0x5eedull;
    OpenClOptions one;
    one.lanes = 1;
    GenerationsOut want;
    {
      ScopedEnv env("EVOIK_OPENCL_OPTIONS", "");
      OpenClBackend plain(one);
      want = three_generations(plain, r, c);
    }
    ScopedEnv env("EVOIK_OPENCL_OPTIONS", "-DEVK_INLINE=1 -DEVK_UNROLL=1");
    OpenClBackend tuned(one);
    const GenerationsOut got = three_generations(tuned, r, c);
    ASSERT_EQ(got.errors.size(), want.errors.size());
    int differ = 0;
    for (size_t i = 0; i < want.errors.size(); ++i) {
      const bool same = got.errors[i].position_mm == want.errors[i].position_mm &&
                        got.errors[i].orientation_deg == want.errors[i].orientation_deg && got.joints[i] == want.joints[i];
      if (!same && ++differ <= 3)
        ADD_FAILURE() << cs.robot << (cs.numeric ? " numeric" : "") << ", child " << i << ": inlined and unrolled "
                      << got.errors[i].position_mm << " mm " << got.errors[i].orientation_deg << " deg, joints "
                      << got.joints[i].transpose() << "; default build " << want.errors[i].position_mm << " mm "
                      << want.errors[i].orientation_deg << " deg, joints " << want.joints[i].transpose();
    }
    EXPECT_EQ(differ, 0) << cs.robot << ": children that differ between the builds";
  }
}

}  // namespace
}  // namespace evoik

namespace evoik {
namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("evoik-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Result solve_one(std::unique_ptr<Backend> b, const RobotModel& r, const Eigen::Isometry3d& target) {
  SolverOptions o;
  o.precision = Precision::Float;
  return Solver(r, o, std::move(b)).solve(target);
}

TEST(OpenClBackend, LanesOutsideTheChoicesAreAnInputError) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("puma560");
  KernelConfig c;
  c.precision = Precision::Float;
  const auto message = [&](const OpenClOptions& o) {
    try {
      OpenClBackend b(o);
      b.configure(r, c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  {
    ScopedEnv env("EVOIK_OPENCL_LANES", "3");
    EXPECT_NE(message({}).find("EVOIK_OPENCL_LANES: expected 1, 2, 4, 8 or 16"), std::string::npos) << message({});
  }
  {
    ScopedEnv env("EVOIK_OPENCL_LANES", "eight");
    EXPECT_NE(message({}).find("EVOIK_OPENCL_LANES: expected 1, 2, 4, 8 or 16 problems per work-item in float, found 'eight'"),
              std::string::npos)
        << message({});
  }
  if (test::opencl_device()->fp64) {
    c.precision = Precision::Double;
    OpenClOptions o;
    o.lanes = 16;
    EXPECT_NE(message(o).find("OpenClOptions::lanes: expected 1, 2, 4 or 8 problems per work-item in double, found 16"), std::string::npos)
        << message(o);
  }
}

TEST(OpenClBackend, DeviceByIndexNameAndEnvironment) {
  EVOIK_NEED_OPENCL();
  const DeviceInfo& d = *test::opencl_device();
  EXPECT_EQ(select_opencl_device(std::to_string(d.index)).name, d.name);
  std::string part = d.name.substr(0, std::min<size_t>(6, d.name.size()));
  for (char& c : part) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  EXPECT_EQ(select_opencl_device(part).name, d.name) << "name substrings are case-insensitive";
  const int count = static_cast<int>(list_opencl_devices().size());
  try {
    select_opencl_device(std::to_string(count));
    ADD_FAILURE() << "an index past the last device must throw";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a device index"), std::string::npos) << e.what();
  }
  EXPECT_THROW(select_opencl_device("no-such-device-anywhere"), DeviceError);
  {
    ScopedEnv env("EVOIK_DEVICE", std::to_string(d.index));
    EXPECT_EQ(OpenClBackend().device().name, d.name);
  }
  // a backend made with EVOIK_DEVICE set to `value`: a DeviceError that says `says`
  const auto env_refused = [](const std::string& value, const std::string& says) {
    ScopedEnv env("EVOIK_DEVICE", value);
    try {
      OpenClBackend b;
      ADD_FAILURE() << "EVOIK_DEVICE '" << value << "' must throw";
    } catch (const DeviceError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  env_refused("no-such-device-anywhere", "EVOIK_DEVICE");
  // blank: refused as --device ' ' is (it matched the first device name with a space)
  env_refused(" ", "EVOIK_DEVICE ' ': expected a device index or a name substring");
  {
    ScopedEnv env("EVOIK_DEVICE", "no-such-device-anywhere");
    OpenClOptions o;
    o.device = std::to_string(d.index);  // an explicit device wins over the environment
    EXPECT_EQ(OpenClBackend(o).device().name, d.name);
  }
  const DeviceInfo listed = list_opencl_devices()[static_cast<size_t>(d.index)];
  EXPECT_GT(listed.compute_units, 0);
  EXPECT_GT(listed.global_memory, 0u);
  EXPECT_FALSE(listed.driver_version.empty());
}

TEST(OpenClBackend, ProgramCacheHitsMissesAndSurvivesCorruption) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("scara");
  const Eigen::Isometry3d target = tool_pose(r, (Eigen::VectorXd(4) << 0.3, -0.5, -0.1, 0.7).finished());
  const fs::path dir = fresh_dir("cache");
  ScopedEnv env("EVOIK_CACHE_DIR", dir.string());
  KernelConfig c;
  c.precision = Precision::Float;
  auto configure = [&]() {
    auto b = std::make_unique<OpenClBackend>();
    b->configure(r, c);
    return b;
  };
  EXPECT_FALSE(configure()->program_from_cache()) << "an empty cache folder";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u) << "one cached binary";
  EXPECT_TRUE(configure()->program_from_cache());
  const Result cached = solve_one(configure(), r, target);
  EXPECT_TRUE(cached.converged());

  // corrupt: flip bytes in the middle, then truncate
  {
    std::fstream f(files[0], std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(files[0]) / 2));
    f.write("garbage!", 8);
  }
  EXPECT_FALSE(configure()->program_from_cache()) << "a corrupt binary is rebuilt";
  EXPECT_TRUE(configure()->program_from_cache()) << "and stored again";
  fs::resize_file(files[0], 100);
  const Result rebuilt = solve_one(std::make_unique<OpenClBackend>(), r, target);
  EXPECT_EQ(rebuilt.generations, cached.generations);
  EXPECT_EQ(rebuilt.joints, cached.joints);

  // a cache "folder" that is a file: nothing can be stored, the build still works
  const fs::path not_a_dir = dir / "plain-file";
  std::ofstream(not_a_dir) << "x";
  ScopedEnv env2("EVOIK_CACHE_DIR", not_a_dir.string());
  EXPECT_FALSE(configure()->program_from_cache());
  EXPECT_TRUE(solve_one(std::make_unique<OpenClBackend>(), r, target).converged());
  fs::remove_all(dir);
}

TEST(OpenClBackend, KernelDirectoryReplacesEmbeddedKernels) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("puma560");
  KernelConfig c;
  c.precision = Precision::Float;
  const fs::path dir = fresh_dir("kernels");
  // a copy of the sources works like the embedded ones
  for (const auto& e : fs::directory_iterator(fs::path(EVOIK_SOURCE_DIR) / "kernels")) fs::copy(e.path(), dir / e.path().filename());
  {
    ScopedEnv env("EVOIK_KERNEL_DIR", dir.string());
    OpenClBackend b;
    EXPECT_NO_THROW(b.configure(r, c));
  }
  // a broken generation.cl: the error carries the compiler's build log
  std::ofstream(dir / "generation.cl") << "#include \"evk_math.h\"\n__kernel void evk_generation(__global float* x) { x[0] = undeclared_thing; }\n";
  {
    ScopedEnv env("EVOIK_KERNEL_DIR", dir.string());
    OpenClBackend b;
    try {
      b.configure(r, c);
      ADD_FAILURE() << "a broken kernel must not build";
    } catch (const DeviceError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("build log"), std::string::npos) << what;
      EXPECT_NE(what.find("undeclared_thing"), std::string::npos) << what;
    }
  }
  {
    // a folder that is not there is bad input (exit 2), not a missing device (exit 3)
    ScopedEnv env("EVOIK_KERNEL_DIR", (dir / "missing").string());
    OpenClBackend b;
    try {
      b.configure(r, c);
      ADD_FAILURE() << "kernels from a folder that is not there";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("missing: expected a folder of .cl/.h kernel files, found none"), std::string::npos) << e.what();
    }
  }
  {
    // a folder none of whose files is one of evoik's ran the embedded kernels, silently (a review): bad input too
    const fs::path other = fresh_dir("kernels-other");
    std::ofstream(other / "other.cl") << "// not one of evoik's\n";
    ScopedEnv env("EVOIK_KERNEL_DIR", other.string());
    OpenClBackend b;
    try {
      b.configure(r, c);
      ADD_FAILURE() << "kernels from a folder that replaces none";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(": expected a folder holding some of evoik's kernel files ("),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("generation.cl"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("), found none of them"), std::string::npos) << e.what();
    }
    fs::remove_all(other);
  }
  fs::remove_all(dir);
}

TEST(OpenClBackend, BatchTooLargeForTheDeviceNamesOneThatFits) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("puma560");
  OpenClOptions opt;
  opt.memory_limit = 1 << 20;  // 1 MiB of "device memory"
  OpenClBackend b(opt);
  KernelConfig c;
  c.precision = Precision::Float;
  b.configure(r, c);
  const size_t fit = b.max_batch();
  ASSERT_GT(fit, 10u);
  ASSERT_LT(fit, 5000u);
  std::vector<ProblemSetup> problems = random_problems(r, static_cast<int>(fit) + 1, 1);
  try {
    b.load(problems);
    ADD_FAILURE() << "a batch over the memory limit must throw";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("at most " + std::to_string(fit)), std::string::npos) << e.what();
  }
  problems.pop_back();
  EXPECT_NO_THROW(b.load(problems));
  // a limit no problem fits in is said when the backend is configured, not as "a batch of at most 1"
  OpenClOptions tiny;
  tiny.memory_limit = 1;
  OpenClBackend t(tiny);
  try {
    t.configure(r, c);
    ADD_FAILURE() << "1 byte of device memory must throw";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("not one problem fits"), std::string::npos) << e.what();
  }
}

// Work-group sizes outside what the kernel and the device take are bad input:
// on PoCL, beyond about 1,600 problems per work-group (work-items x lanes)
// the kernel crashed (a thread's stack holds the group's private arrays).
TEST(OpenClBackend, WorkGroupSizeOutsideTheDevicesRangeIsAnInputError) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("puma560");
  KernelConfig c;
  c.precision = Precision::Float;
  for (int bad : {-1, 100000}) {
    OpenClOptions o;
    o.work_group_size = bad;
    OpenClBackend b(o);
    try {
      b.configure(r, c);
      ADD_FAILURE() << bad << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("OpenClOptions::work_group_size: expected 0 (chosen per device) or 1 to"), std::string::npos)
          << e.what();
    }
  }
  if (test::opencl_device()->type == "CPU") {  // the sizes that crashed PoCL: refused, and the largest allowed runs
    OpenClOptions o;
    o.lanes = 4;
    o.work_group_size = 512;
    OpenClBackend b(o);
    EXPECT_THROW(b.configure(r, c), InputError);
    o.work_group_size = 256;
    SolverOptions so;
    so.precision = Precision::Float;
    Solver solver(r, so, std::make_unique<OpenClBackend>(o));
    const std::vector<ProblemSetup> problems = random_problems(r, 1100, 3);
    const std::vector<Result> res = solver.solve_batch(problems);
    int converged = 0;
    for (const Result& x : res) converged += x.converged();
    EXPECT_EQ(converged, 1100);
  }
}

TEST(OpenClBackend, BuffersGrowAndAnswersDoNotDependOnTheBatch) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("kuka");
  SolverOptions o;
  o.precision = Precision::Float;
  Solver s(r, o, make_opencl_backend());
  EXPECT_NE(s.backend().description().find("float"), std::string::npos) << s.backend().description();
  const std::vector<ProblemSetup> big = random_problems(r, 300, 5);
  const std::vector<ProblemSetup> small(big.begin() + 100, big.begin() + 103);
  const auto a = s.solve_batch(small);
  const auto b = s.solve_batch(big);  // grows the buffers
  const auto c = s.solve_batch(small);  // reuses them
  const auto alone = s.solve_batch({big[101]});
  for (size_t i = 0; i < small.size(); ++i) {
    EXPECT_EQ(a[i].generations, b[100 + i].generations) << i;
    EXPECT_EQ(a[i].joints, b[100 + i].joints) << i;
    EXPECT_EQ(a[i].joints, c[i].joints) << i;
  }
  EXPECT_EQ(alone[0].joints, a[1].joints);
  EXPECT_TRUE(s.solve_batch({}).empty());
}

// A robot on a base: the solver hands the kernels frame-0 targets; the answers
// are checked with the reference FK in the base frame.
TEST(OpenClBackend, RobotOnABase) {
  EVOIK_NEED_OPENCL();
  const RobotModel plain = load_catalog_robot("puma560");
  const RobotModel r("puma-on-a-base", plain.convention(), plain.declared_units(), plain.joints(), plain.home(), plain.T_flange_tool(),
                     pose_from_xyz_zyx(Eigen::Vector3d(2.0, -1.0, 0.8), Eigen::Vector3d(0.3, M_PI, -0.2)));
  SolverOptions o;
  o.precision = Precision::Float;
  Solver s(r, o, make_opencl_backend());
  const std::vector<ProblemSetup> problems = random_problems(r, 40, 9);
  const std::vector<Result> results = s.solve_batch(problems);
  for (size_t i = 0; i < problems.size(); ++i) EXPECT_TRUE(reaches(r, results[i], problems[i].target, o)) << i;
}

// The time limit through the OpenCL backend: one generation for a limit over
// before the first ends, the answers of those converged in it unchanged, the
// others ended as time-limit with a real best pose.
TEST(OpenClBackend, TimeLimit) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("puma560");
  SolverOptions o;
  o.precision = Precision::Float;
  o.max_generations = 200;
  std::vector<ProblemSetup> problems = random_problems(r, 40, 9);
  std::mt19937_64 rng(9);
  for (size_t i = 0; i < problems.size(); i += 2) {  // half start beside a solution
    const Eigen::VectorXd q = random_joints(r, rng);
    problems[i].target = tool_pose(r, q);
    problems[i].start = r.normalized(q + Eigen::VectorXd::Constant(r.dof(), 0.3 * M_PI / 180));
  }
  Solver free(r, o, make_opencl_backend());
  o.time_limit_s = 1e-9;
  Solver hasty(r, o, make_opencl_backend());
  const auto a = free.solve_batch(problems), c = hasty.solve_batch(problems);
  int in_one = 0;
  for (size_t i = 0; i < problems.size(); ++i) {
    EXPECT_EQ(c[i].generations, 1) << i;
    const bool first = a[i].converged() && a[i].generations == 1;
    in_one += first;
    EXPECT_EQ(c[i].converged(), first) << i;
    if (first) EXPECT_EQ(c[i].joints, a[i].joints) << i;
    else {
      EXPECT_EQ(c[i].status, Status::TimeLimit) << i;
      const double mm = (tool_pose(r, c[i].joints).translation() - problems[i].target.translation()).norm() * 1000;
      EXPECT_NEAR(mm, c[i].position_error_mm, 1e-3 * mm + 1e-3) << i;  // float errors
    }
  }
  EXPECT_GT(in_one, 0);
  EXPECT_LT(in_one, static_cast<int>(problems.size()));
}

// The stall through the OpenCL backend: targets past the Puma's limits, some
// no branch within them reaches; the answers of those that converge unchanged,
// the others ended as stalled with a real best pose long before the cap.
TEST(OpenClBackend, Stall) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("puma560");
  SolverOptions o;
  o.precision = Precision::Float;
  o.max_generations = 300;
  const std::vector<ProblemSetup> problems = test::targets_past_limits(r, 40, 99);
  Solver full(r, o, make_opencl_backend());
  o.stall_generations = 25;
  Solver stalling(r, o, make_opencl_backend());
  const auto a = full.solve_batch(problems), c = stalling.solve_batch(problems);
  int stalled = 0;
  for (size_t i = 0; i < problems.size(); ++i) {
    if (a[i].converged()) {
      ASSERT_TRUE(c[i].converged()) << i << ": " << to_string(c[i].status);
      EXPECT_EQ(c[i].joints, a[i].joints) << i;
      EXPECT_EQ(c[i].generations, a[i].generations) << i;
      continue;
    }
    ASSERT_EQ(c[i].status, Status::Stalled) << i;
    ++stalled;
    EXPECT_GE(c[i].generations, 26) << i;
    EXPECT_LT(c[i].generations, o.max_generations) << i;
    const double mm = (tool_pose(r, c[i].joints).translation() - problems[i].target.translation()).norm() * 1000;
    EXPECT_NEAR(mm, c[i].position_error_mm, 1e-3 * mm + 1e-3) << i;  // float errors
  }
  EXPECT_GE(stalled, 8);
}

// Several solutions through the OpenCL backend (float): the same host loop,
// so the same rules; each solution meets the target by the reference FK.
TEST(OpenClBackend, SeveralSolutions) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("puma560");
  SolverOptions o;
  o.precision = Precision::Float;
  o.solutions = 8;
  Solver solver(r, o, make_opencl_backend());
  std::mt19937_64 rng(77);
  int total = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Isometry3d target = tool_pose(r, random_joints(r, rng));
    const Result res = solver.solve(target);
    ASSERT_TRUE(res.converged()) << i;
    ASSERT_FALSE(res.solutions.empty());
    EXPECT_EQ(res.solutions.front().joints, res.joints);
    for (const Solution& x : res.solutions) {
      Result one = res;
      one.joints = x.joints;
      one.position_error_mm = x.position_error_mm;
      one.orientation_error_deg = x.orientation_error_deg;
      EXPECT_TRUE(reaches(r, one, target, o)) << "target " << i;
    }
    total += static_cast<int>(res.solutions.size());
  }
  EXPECT_GE(total, 4 * 4) << "a Puma 560 has 8 branches: at least 4 found per target on average";
}

TEST(OpenClBackend, DoublePrecisionWhereTheDeviceHasFp64) {
  EVOIK_NEED_OPENCL();
  const RobotModel r = load_catalog_robot("panda");
  KernelConfig c;
  c.precision = Precision::Double;
  OpenClBackend b;
  if (!b.device().fp64) {
    try {
      b.configure(r, c);
      ADD_FAILURE() << "double without cl_khr_fp64 must throw";
    } catch (const DeviceError& e) {
      EXPECT_NE(std::string(e.what()).find("cl_khr_fp64"), std::string::npos) << e.what();
    }
    return;
  }
  b.configure(r, c);
  EXPECT_NE(b.description().find("double"), std::string::npos);
}

}  // namespace
}  // namespace evoik
