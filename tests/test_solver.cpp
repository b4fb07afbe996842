// Solver: round trips q -> FK -> IK -> FK on every catalog robot, both methods;
// singular starts, workspace edges, limits, unreachable targets, determinism.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <optional>
#include <iostream>
#include <random>
#include <tuple>

#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
#include "evoik/threads_backend.hpp"
#include "test_helpers.hpp"

namespace evoik {
namespace {

using test::random_joints;

using test::solved;

struct Case {
  std::string robot;
  Method method;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.robot << "/" << to_string(c.method); }

class RoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(RoundTrip, RandomTargetsFromHome) {
  const RobotModel r = load_catalog_robot(GetParam().robot);
  SolverOptions o;
  o.method = GetParam().method;
  o.seed = 7;
  // The paper's method has no answer to joint limits (it was measured without
  // them; see README): run it on the relaxed chain, as the bench does.
  o.joint_limits = o.method == Method::Evoik;
  Solver solver(r, o, make_threads_backend(1));
  const std::vector<ProblemSetup> batch = test::random_problems(r, 12, 1234);
  const std::vector<Result> results = solver.solve_batch(batch);
  for (size_t i = 0; i < batch.size(); ++i) EXPECT_TRUE(solved(r, results[i], batch[i].target, o)) << "target " << i;
}

// Orientation targets on every catalog robot. The tool's z axis only: the FK
// of random joints turned about its own z axis at random. Position only: the position of the
// FK of random joints with a random orientation. Each answer is checked with
// the reference FK: position, limits, and the angle between the z axes.
class OrientationTargets : public ::testing::TestWithParam<std::string> {};

TEST_P(OrientationTargets, ZAxisOnlyAndPositionOnly) {
  const RobotModel r = load_catalog_robot(GetParam());
  for (const Orientation orientation : {Orientation::ZAxis, Orientation::None}) {
    SolverOptions o;
    o.orientation = orientation;
    o.seed = 3;
    Solver solver(r, o, make_threads_backend(1));
    std::mt19937_64 rng(77);
    std::vector<ProblemSetup> batch;
    for (int i = 0; i < 16; ++i) {
      ProblemSetup p;
      p.id = static_cast<std::uint32_t>(i);
      p.target = test::with_free_rotation_drawn(tool_pose(r, random_joints(r, rng)), orientation, rng);
      p.start = r.home();
      batch.push_back(p);
    }
    const std::vector<Result> results = solver.solve_batch(batch);
    int whole_rotation_missed = 0;
    for (size_t i = 0; i < batch.size(); ++i) {
      EXPECT_TRUE(solved(r, results[i], batch[i].target, o)) << (orientation == Orientation::ZAxis ? "z axis" : "position only")
                                                             << ", target " << i;
      if (orientation == Orientation::None) {
        EXPECT_EQ(results[i].orientation_error_deg, 0.0);
      }
      const Eigen::Isometry3d T = tool_pose(r, results[i].joints);
      if (rotation_distance(T.linear(), batch[i].target.linear()) * 180.0 / M_PI > 1.0) ++whole_rotation_missed;
    }
    // the rest of the rotation is free indeed: most answers do not reach the whole target rotation
    EXPECT_GE(whole_rotation_missed, 12) << (orientation == Orientation::ZAxis ? "z axis" : "position only");
  }
}

INSTANTIATE_TEST_SUITE_P(Catalog, OrientationTargets, ::testing::ValuesIn(catalog_names()),
                         [](const auto& info) { return test::test_name(info.param); });

/// The robot with its tool turned 60 deg about the flange's y axis (a tool set
/// at an angle to the last joint: turns about its z axis move the wrist).
RobotModel with_tilted_tool(const RobotModel& r) {
  Eigen::Isometry3d tool = r.T_flange_tool();
  tool.linear() = tool.linear() * Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return RobotModel(r.name() + "-tilted", r.convention(), r.declared_units(), r.joints(), r.home(), tool);
}

// Targets at the edge of the workspace (the farthest of 2000 random
// configurations along a random direction), by position (random orientation)
// and by the z axis (turned about it), also with a tilted tool: the free
// rotation must not be held by the steps. With the whole Jacobian (each step
// asking for no rotation, or no turn about z) position-only targets took
// 6.5-16.6 mean generations here, and z-axis ones of the tilted UR5 15.8; with
// its rotation rows reduced to what is asked (evk_free_rotation), 3.0-4.9.
TEST(OrientationTargets, FreeRotationIsNotHeldNearTheWorkspaceBoundary) {
  std::vector<RobotModel> robots;
  for (const char* name : {"puma560", "ur5", "kuka", "panda"}) robots.push_back(load_catalog_robot(name));
  for (const char* name : {"puma560", "ur5"}) robots.push_back(with_tilted_tool(load_catalog_robot(name)));
  for (const RobotModel& r : robots) {
    const std::string name = r.name();
    std::mt19937_64 rng(91);
    std::normal_distribution<double> g;
    std::vector<Eigen::Isometry3d> edge;
    for (int t = 0; t < 20; ++t) {
      Eigen::Vector3d d;
      for (int i = 0; i < 3; ++i) d[i] = g(rng);  // sequenced draws
      d.normalize();
      Eigen::Isometry3d best = Eigen::Isometry3d::Identity();
      double far = -1e300;
      for (int k = 0; k < 2000; ++k) {
        const Eigen::Isometry3d T = tool_pose(r, random_joints(r, rng));
        if (d.dot(T.translation()) > far) {
          far = d.dot(T.translation());
          best = T;
        }
      }
      edge.push_back(best);
    }
    for (const Orientation orientation : {Orientation::None, Orientation::ZAxis})
    for (const int m : {24, 0}) {
      SolverOptions o;
      o.orientation = orientation;
      o.population = m;
      o.seed = 4;
      Solver solver(r, o, make_threads_backend(1));
      std::vector<ProblemSetup> batch;
      for (size_t t = 0; t < edge.size(); ++t) {
        batch.push_back({static_cast<std::uint32_t>(t), test::with_free_rotation_drawn(edge[t], orientation, rng), r.home()});
      }
      const std::vector<Result> results = solver.solve_batch(batch);
      double generations = 0;
      for (size_t t = 0; t < batch.size(); ++t) {
        EXPECT_TRUE(solved(r, results[t], batch[t].target, o)) << name << ", target " << t;
        generations += results[t].generations;
      }
      generations /= static_cast<double>(batch.size());
      std::cout << "[ edge     ] " << name << (orientation == Orientation::None ? " position only" : " z axis") << ", m = "
                << solver.options().population << ": mean " << generations << " generations" << std::endl;
      // m = 24, position only: 3.0-3.45 measured (6.5-16.6 with the whole
      // Jacobian); z axis: 3.7-4.9 (the tilted UR5: 15.8). The default m = 16
      // (families of 4, without the step of damping 1) takes more at the
      // edge: position only 3.35-5.45, z axis 4.5-6.6.
      if (m == 24)
        EXPECT_LE(generations, orientation == Orientation::None ? 4.5 : 6.0) << name;
      else
        EXPECT_LE(generations, orientation == Orientation::None ? 6.5 : 7.5) << name;
    }
  }
}

// The Scara's tool z axis is vertical at any joints: a tilted target is out of
// reach as a whole rotation and by its z axis, and reached by position.
TEST(OrientationTargets, TiltedTargetOfTheScaraByPositionOnly) {
  const RobotModel r = load_catalog_robot("scara");
  std::mt19937_64 rng(5);
  Eigen::Isometry3d target = tool_pose(r, random_joints(r, rng));
  target.linear() = target.linear() * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (const Orientation orientation : {Orientation::Full, Orientation::ZAxis, Orientation::None}) {
    SolverOptions o;
    o.orientation = orientation;
    o.max_generations = 100;
    Solver solver(r, o, make_threads_backend(1));
    const Result res = solver.solve(target);
    if (orientation == Orientation::None) {
      EXPECT_TRUE(solved(r, res, target, o));
    } else {
      EXPECT_FALSE(res.converged()) << "tilted by 11.5 deg";
      EXPECT_NEAR(res.orientation_error_deg, 0.2 * 180.0 / M_PI, 0.05);
    }
  }
  SolverOptions bad;
  bad.orientation = Orientation::None;
  bad.weight_position = 0;
  EXPECT_THROW(bad.validate(), InputError);
  SolverOptions unknown;
  unknown.orientation = static_cast<Orientation>(7);
  EXPECT_THROW(unknown.validate(), InputError);
}

// population 0, the default, is the method's m: evoik 16, the paper's 24, as
// Solver::options() then says; an explicit m is kept. The default solve is an
// m = 16 solve, bit for bit.
TEST(SolverOptions, PopulationZeroIsTheMethodsDefault) {
  const RobotModel r = load_catalog_robot("puma560");
  SolverOptions o;
  EXPECT_EQ(o.population, 0);
  EXPECT_EQ(o.resolved_population(), kEvoikPopulation);
  EXPECT_EQ(kEvoikPopulation, 16);
  EXPECT_EQ(kPaperPopulation, 24);
  const Solver evoik(r, o, make_threads_backend(1));
  EXPECT_EQ(evoik.options().population, 16);
  o.method = Method::Paper;
  EXPECT_EQ(Solver(r, o, make_threads_backend(1)).options().population, 24);
  o.population = 12;
  EXPECT_EQ(Solver(r, o, make_threads_backend(1)).options().population, 12);

  SolverOptions by_default, explicit16;
  explicit16.population = 16;
  std::mt19937_64 rng(8);
  std::vector<ProblemSetup> batch;
  for (std::uint32_t i = 0; i < 40; ++i) batch.push_back({i, tool_pose(r, random_joints(r, rng)), r.home()});
  const std::vector<Result> a = Solver(r, by_default, make_threads_backend(2)).solve_batch(batch);
  const std::vector<Result> b = Solver(r, explicit16, make_threads_backend(2)).solve_batch(batch);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    EXPECT_EQ(a[i].generations, b[i].generations) << "target " << i;
    EXPECT_EQ(a[i].joints, b[i].joints) << "target " << i << ": " << a[i].joints.transpose() << " against " << b[i].joints.transpose();
  }

  const auto message = [](const SolverOptions& bad) {
    try {
      bad.validate();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  SolverOptions negative;
  negative.population = -1;
  EXPECT_EQ(message(negative), "population: expected 0 (the method's default) or 1 to 4096, found -1");
  SolverOptions parents;
  parents.parents = 20;
  EXPECT_EQ(message(parents), "parents: expected 1 to population (16, the method's default), found 20");
  // noise is the paper method's: evoik's refuses another value, as the CLI refuses --noise (the library took 0.9
  // and ignored it: a review)
  SolverOptions noisy;
  noisy.noise = 0.9;
  EXPECT_EQ(message(noisy), "noise: applies to Method::Paper (the evoik method adds no Jacobian noise), found 0.9 with "
                            "Method::Evoik: leave it at kDefaultNoise (0.5)");
  EXPECT_THROW(Solver(r, noisy, make_threads_backend(1)), InputError);
  noisy.method = Method::Paper;
  EXPECT_EQ(message(noisy), "(no error)");
  parents.population = 12;
  EXPECT_EQ(message(parents), "parents: expected 1 to population (12), found 20");
  parents.population = 0;
  parents.method = Method::Paper;
  EXPECT_EQ(message(parents), "(no error)");
  SolverOptions unknown;
  unknown.method = static_cast<Method>(5);
  EXPECT_EQ(message(unknown), "method: expected Evoik or Paper, found 5");
}

std::vector<Case> all_cases() {
  std::vector<Case> c;
  for (const auto& n : catalog_names())
    for (Method m : {Method::Evoik, Method::Paper}) c.push_back({n, m});
  return c;
}

INSTANTIATE_TEST_SUITE_P(Catalog, RoundTrip, ::testing::ValuesIn(all_cases()), [](const auto& info) { return test::test_name(info.param.robot + "_" + to_string(info.param.method)); });

}  // namespace
}  // namespace evoik

namespace evoik {
namespace {

Eigen::Isometry3d random_target(const RobotModel& r, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return tool_pose(r, random_joints(r, rng));
}

// evoik's ladder per family of 6 (m = 24): copy, a 5e-2 step, three chords, a
// step of 1; the chords of chains of up to 6 joints carry their own damping
// (1e-4, for the secant-updated Jacobian), those of longer chains the previous
// step's (they share its factorisation). Its default m = 16 makes families of
// 4: the same ladder's first four rungs (measured against a step of 1, 1e-5 or
// 5e-2 in the last place: the fewest instructions per solve on the Puma, Kuka,
// Panda and UR5). The paper's method: alpha_t and the noise, m = 24.
TEST(ChildSchedule, EvoikLadderAndThePapersAttenuation) {
  SolverOptions o;
  for (const int m : {0, 24}) {  // the default (16) and 24
    o.population = m;
    const int size = o.resolved_population() / 4;
    for (int dof : {4, 6, 7}) {
      const std::vector<ChildParams> c = child_schedule(o, 0, dof);
      ASSERT_EQ(c.size(), m == 0 ? 16u : 24u);
      for (int l = 0; l < 4; ++l) {
        const ChildParams* f = c.data() + size * l;
        EXPECT_EQ(f[0].gain, 0.0) << "dof " << dof;
        EXPECT_FALSE(f[1].chain);
        EXPECT_EQ(f[1].damping, 5e-2);
        for (int r = 2; r <= std::min(size - 1, 4); ++r) {
          EXPECT_TRUE(f[r].chain) << "m " << m << ", dof " << dof << ", rank " << r;
          EXPECT_EQ(f[r].damping, dof <= 6 ? 1e-4 : 5e-2) << "m " << m << ", dof " << dof << ", rank " << r;
          EXPECT_EQ(f[r].noise, 0.0);
        }
        if (size == 6) {
          EXPECT_FALSE(f[5].chain);
          EXPECT_EQ(f[5].damping, 1.0);
        }
      }
    }
  }
  o.method = Method::Paper;
  o.population = 0;
  const std::vector<ChildParams> p0 = child_schedule(o, 0, 6), p5 = child_schedule(o, 5, 6);
  ASSERT_EQ(p0.size(), 24u);
  for (const ChildParams& c : p0) {
    EXPECT_EQ(c.gain, 1.0);
    EXPECT_EQ(c.noise, 0.5);
    EXPECT_FALSE(c.chain);
  }
  EXPECT_NEAR(p5[0].gain, 0.6, 1e-12);  // max(0.6, 0.8^5 = 0.328)
  // the attenuation as given (the paper does not give it: the review's schedules were a rebuild)
  o.alpha_floor = 0.3;
  o.alpha_decay = 0.9;
  EXPECT_NEAR(child_schedule(o, 5, 6)[0].gain, std::pow(0.9, 5), 1e-12);
  EXPECT_NEAR(child_schedule(o, 20, 6)[0].gain, 0.3, 1e-12);
  o.alpha_floor = 1;  // alpha 1 throughout
  EXPECT_EQ(child_schedule(o, 9, 6)[0].gain, 1.0);
  for (const double bad : {0.0, 1.5, std::nan("")}) {
    SolverOptions a = o;
    a.alpha_decay = bad;
    EXPECT_THROW(child_schedule(a, 0, 6), InputError) << bad;
  }
  SolverOptions evoik;  // the evoik method has no attenuation: refused as noise is
  evoik.alpha_floor = 0.3;
  try {
    evoik.validate();
    ADD_FAILURE() << "alpha_floor with Method::Evoik: taken";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "alpha-floor: applies to Method::Paper (the evoik method has no step attenuation), found 0.3 with "
                           "Method::Evoik: leave it at kPaperAlphaFloor (0.6)");
  }
  o.population = -1;
  EXPECT_THROW(child_schedule(o, 0, 6), InputError);
}

// 300 problems: large enough that the host loop's selection also runs on the
// workers (and the threads backend packs four problems per lane group); the
// same answers, bit for bit, at any thread count and in batches of 100, where
// the host loop runs on the caller alone.
TEST(Solver, SameSeedSameJointsAtAnyThreadCount) {
  const RobotModel r = load_catalog_robot("kuka");
  std::vector<ProblemSetup> batch;
  for (int i = 0; i < 300; ++i) batch.push_back({static_cast<std::uint32_t>(i), random_target(r, 100 + i), r.home()});
  SolverOptions o;
  o.seed = 99;
  std::vector<std::vector<Result>> runs;
  for (int threads : {1, 2, 4}) runs.push_back(Solver(r, o, make_threads_backend(threads)).solve_batch(batch));
  {
    Solver small(r, o, make_threads_backend(2));
    std::vector<Result> chunked;
    for (size_t b = 0; b < batch.size(); b += 100) {
      const std::vector<Result> part = small.solve_batch(std::vector<ProblemSetup>(batch.begin() + b, batch.begin() + b + 100));
      chunked.insert(chunked.end(), part.begin(), part.end());
    }
    runs.push_back(chunked);
  }
  for (size_t t = 1; t < runs.size(); ++t)
    for (size_t i = 0; i < batch.size(); ++i) {
      EXPECT_EQ(runs[0][i].generations, runs[t][i].generations) << "target " << i;
      EXPECT_EQ(runs[0][i].joints, runs[t][i].joints) << "target " << i << " (bit-identical joints expected)";
    }
}

// fork() copies the calling thread only: a solver made before it (at a
// Python module's top level, used by multiprocessing's forked workers) once
// waited for the parent's workers forever in the child. Now the child's
// first call starts workers of its own, and the answers are the parent's.
TEST(Solver, AForksChildSolvesOnWorkersOfItsOwn) {
  const RobotModel r = load_catalog_robot("puma560");
  std::vector<ProblemSetup> batch;
  for (int i = 0; i < 300; ++i) batch.push_back({static_cast<std::uint32_t>(i), random_target(r, 500 + i), r.home()});
  Solver solver(r, SolverOptions{}, make_threads_backend(2));
  const std::vector<Result> want = solver.solve_batch(batch);
  const auto same = [&](const std::vector<Result>& got) {
    for (size_t i = 0; i < batch.size(); ++i)
      if (got[i].joints != want[i].joints || got[i].generations != want[i].generations) return false;
    return true;
  };
  // a child's first call; two calls in a child (its own workers, used again); a child of that child
  EXPECT_EQ(test::in_forked_child([&] { return same(solver.solve_batch(batch)) ? 0 : 1; }), 0);
  EXPECT_EQ(test::in_forked_child([&] { return same(solver.solve_batch(batch)) && same(solver.solve_batch(batch)) ? 0 : 1; }), 0);
  EXPECT_EQ(test::in_forked_child([&] {
              if (!same(solver.solve_batch(batch))) return 1;
              return test::in_forked_child([&] { return same(solver.solve_batch(batch)) ? 0 : 1; });
            }),
            0);
  // a child that only destroys a solver (a Python child's exit): no wait for the parent's workers
  {
    std::optional<Solver> doomed(std::in_place, r, SolverOptions{}, make_threads_backend(2));
    EXPECT_EQ(test::in_forked_child([&] {
                doomed.reset();
                return 0;
              }),
              0);
  }
  EXPECT_TRUE(same(solver.solve_batch(batch)));  // and the parent's workers are as they were
}

TEST(Solver, SameProblemIdSameAnswerInAnyBatch) {
  const RobotModel r = load_catalog_robot("puma560");
  SolverOptions o;
  const ProblemSetup p{7, random_target(r, 5), r.home()};
  Solver solver(r, o, make_threads_backend(2));
  const Result alone = solver.solve_batch({p})[0];
  std::vector<ProblemSetup> batch{{3, random_target(r, 6), r.home()}, p, {9, random_target(r, 8), r.home()}};
  const Result inside = solver.solve_batch(batch)[1];
  EXPECT_EQ(alone.generations, inside.generations);
  EXPECT_EQ(alone.joints, inside.joints);
}

// set_options changes what the host loop reads: a solver switched to other
// tolerances and budget answers as one made with them, and back; what its
// backend was configured with is refused by name, the solver left as it was.
TEST(Solver, SetOptionsAnswersAsASolverMadeWithThem) {
  const RobotModel r = load_catalog_robot("puma560");
  SolverOptions o;
  SolverOptions fine = o;
  fine.tolerance_position_mm = 1e-4;
  fine.tolerance_orientation_deg = 1e-4;
  fine.max_generations = 300;
  fine.stall_generations = 40;
  fine.weight_orientation = 2;
  Solver made_fine(r, fine, make_threads_backend(1));
  Solver solver(r, o, make_threads_backend(1));
  Solver made(r, o, make_threads_backend(1));
  for (int k = 0; k < 6; ++k) {
    const Eigen::Isometry3d target = random_target(r, 40 + k);
    solver.set_options(fine);
    const Result a = solver.solve(target, {}, static_cast<std::uint32_t>(k));
    const Result b = made_fine.solve(target, {}, static_cast<std::uint32_t>(k));
    EXPECT_EQ(a.joints, b.joints) << "target " << k;
    EXPECT_EQ(a.generations, b.generations) << "target " << k;
    solver.set_options(o);
    const Result c = solver.solve(target, {}, static_cast<std::uint32_t>(k));
    const Result d = made.solve(target, {}, static_cast<std::uint32_t>(k));
    EXPECT_EQ(c.joints, d.joints) << "target " << k;
  }
  EXPECT_EQ(solver.options().tolerance_position_mm, o.tolerance_position_mm);
  EXPECT_EQ(solver.options().population, kEvoikPopulation) << "resolved, as made";
  const auto refused = [&](const SolverOptions& bad, const std::string& field) {
    try {
      solver.set_options(bad);
      ADD_FAILURE() << field << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(field + ": expected the value this Solver was made with", 0), 0u) << e.what();
    }
    EXPECT_EQ(solver.options().tolerance_position_mm, o.tolerance_position_mm) << field << ": the solver as it was";
  };
  SolverOptions bad = fine;
  bad.seed = 5;
  refused(bad, "seed");
  bad = fine;
  bad.population = 24;
  refused(bad, "population");
  bad = fine;
  bad.method = Method::Paper;
  refused(bad, "method");
  bad = fine;
  bad.orientation = Orientation::ZAxis;
  refused(bad, "orientation");
  bad = fine;
  bad.joint_limits = false;
  refused(bad, "joint_limits");
  bad = fine;
  bad.tolerance_position_mm = -1;
  EXPECT_THROW(solver.set_options(bad), InputError);
  // a float backend refuses a tolerance finer than it resolves, as when made
  SolverOptions f = o;
  f.precision = Precision::Float;
  Solver in_float(r, f, make_threads_backend(1));
  f.tolerance_position_mm = 1e-6;
  EXPECT_THROW(in_float.set_options(f), InputError);
  EXPECT_EQ(in_float.options().tolerance_position_mm, 1.0);
}

// A start that already meets its target is the answer, in generation 0: the
// start's own joints (continuous ones in -pi..pi), its reference errors, on
// every robot; the other problems of the batch as they are alone; several
// solutions are still searched for.
TEST(Solver, AStartAtItsTargetIsTheAnswer) {
  for (const std::string& name : catalog_names()) {
    const RobotModel r = load_catalog_robot(name);
    std::mt19937_64 rng(41);
    SolverOptions o;
    Solver solver(r, o, make_threads_backend(2));
    std::vector<ProblemSetup> batch;
    for (int i = 0; i < 6; ++i) {
      const Eigen::VectorXd q = random_joints(r, rng);
      Eigen::Isometry3d target = tool_pose(r, q);
      if (i % 2) target.translation() += Eigen::Vector3d(0.0004, 0, 0);  // 0.4 mm off: within the 1 mm tolerance
      batch.push_back({static_cast<std::uint32_t>(i), target, i < 4 ? q : r.home()});
    }
    const std::vector<Result> got = solver.solve_batch(batch);
    for (int i = 0; i < 4; ++i) {
      const Result& x = got[static_cast<size_t>(i)];
      EXPECT_TRUE(x.converged()) << name << " " << i;
      EXPECT_EQ(x.generations, 0) << name << " " << i;
      EXPECT_EQ(x.joints, r.normalized(batch[static_cast<size_t>(i)].start)) << name << " " << i << ": the start itself";
      const Eigen::Isometry3d T = tool_pose(r, x.joints);
      EXPECT_NEAR(x.position_error_mm, (T.translation() - batch[static_cast<size_t>(i)].target.translation()).norm() * 1000, 1e-9);
      EXPECT_NEAR(x.orientation_error_deg, rotation_distance(T.linear(), batch[static_cast<size_t>(i)].target.linear()) * 180 / M_PI, 1e-9);
      ASSERT_EQ(x.solutions.size(), 1u);
      EXPECT_EQ(x.solutions[0].generation, 0);
    }
    for (int i = 4; i < 6; ++i) {  // from home: evolved, as alone
      const Result alone = solver.solve_batch({batch[static_cast<size_t>(i)]})[0];
      EXPECT_GE(got[static_cast<size_t>(i)].generations, 1) << name << " " << i;
      EXPECT_EQ(got[static_cast<size_t>(i)].joints, alone.joints) << name << " " << i;
      EXPECT_EQ(got[static_cast<size_t>(i)].generations, alone.generations) << name << " " << i;
    }
    SolverOptions several = o;
    several.solutions = 3;
    const Result many = Solver(r, several, make_threads_backend(1)).solve_batch({batch[0]})[0];
    EXPECT_TRUE(many.converged()) << name;
    EXPECT_GE(many.generations, 1) << name << ": several solutions are searched for";
  }
}

TEST(Solver, DifferentSeedsExploreDifferently) {
  const RobotModel r = load_catalog_robot("kuka");
  std::vector<ProblemSetup> batch;
  for (int i = 0; i < 20; ++i) batch.push_back({static_cast<std::uint32_t>(i), random_target(r, 300 + i), r.home()});
  SolverOptions a, b;
  a.seed = 1;
  b.seed = 2;
  const auto ra = Solver(r, a, make_threads_backend(1)).solve_batch(batch);
  const auto rb = Solver(r, b, make_threads_backend(1)).solve_batch(batch);
  int differ = 0;
  for (size_t i = 0; i < batch.size(); ++i) differ += ra[i].joints != rb[i].joints;
  EXPECT_GT(differ, 0) << "the seed must key the random streams";
}

TEST(Solver, StartExactlyAtSingularities) {
  // Puma 560 at zero has its wrist axes 4 and 6 aligned; the Panda's and the
  // iiwa's zero configurations are singular too. Both methods must leave them.
  for (const std::string name : {"puma560", "iiwa14", "ur5"}) {
    const RobotModel r = load_catalog_robot(name);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(r.dof());
    ASSERT_TRUE(r.within_limits(zero));
    for (Method m : {Method::Evoik, Method::Paper}) {
      SolverOptions o;
      o.method = m;
      o.joint_limits = m == Method::Evoik;
      Solver solver(r, o, make_threads_backend(1));
      for (int i = 0; i < 5; ++i) {
        const Eigen::Isometry3d target = random_target(r, 700 + i);
        const Result res = solver.solve(target, zero);
        EXPECT_TRUE(solved(r, res, target, o)) << name << " " << to_string(m) << " target " << i;
        EXPECT_TRUE(res.joints.allFinite());
      }
    }
  }
}

TEST(Solver, TargetsAtTheEdgeOfTheWorkspace) {
  // Fully stretched arms: the UR5 at zero (shoulder-elbow-wrist in a line) and
  // a Puma pose with the elbow straight; targets reached with the arm extended.
  struct Edge {
    std::string robot;
    std::vector<double> q_deg;
  };
  for (const Edge& e : {Edge{"ur5", {10, 0, 0, 30, 40, 50}}, Edge{"puma560", {20, 0, 86, 10, 30, 40}},
                        Edge{"ur5", {-40, -90, 0, 0, 70, 10}}}) {
    const RobotModel r = load_catalog_robot(e.robot);
    Eigen::VectorXd q(r.dof());
    for (int i = 0; i < r.dof(); ++i) q[i] = e.q_deg[static_cast<size_t>(i)] * M_PI / 180;
    const Eigen::Isometry3d target = tool_pose(r, q);
    SolverOptions o;
    Solver solver(r, o, make_threads_backend(1));
    EXPECT_TRUE(solved(r, solver.solve(target), target, o)) << e.robot;
  }
}

TEST(Solver, JointLimitsRespectedByEveryAnswer) {
  // Narrow limits: the solver must find answers inside them, never outside.
  const RobotModel base = load_catalog_robot("kuka");
  std::vector<Joint> joints = base.joints();
  for (Joint& j : joints) {
    j.limited = true;
    j.min = -100 * M_PI / 180;
    j.max = 100 * M_PI / 180;
  }
  const RobotModel r(base.name(), base.convention(), base.declared_units(), joints, base.home(), base.T_flange_tool());
  SolverOptions o;
  o.max_generations = 300;
  Solver solver(r, o, make_threads_backend(1));
  for (int i = 0; i < 10; ++i) {
    const Eigen::Isometry3d target = random_target(r, 900 + i);
    const Result res = solver.solve(target);
    EXPECT_TRUE(r.within_limits(res.joints, 1e-12)) << res.joints.transpose();
    EXPECT_TRUE(solved(r, res, target, o)) << "target " << i;
  }
}

TEST(Solver, UnreachableTargetEndsWithBestPoseWithinTheCap) {
  const RobotModel r = load_catalog_robot("puma560");
  for (Method m : {Method::Evoik, Method::Paper}) {
    SolverOptions o;
    o.method = m;
    o.max_generations = 200;
    Solver solver(r, o, make_threads_backend(1));
    // 3 m away: beyond the reach bound, ends early as out-of-reach
    Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
    far.translation() = Eigen::Vector3d(3.0, 0, 0);
    const Result a = solver.solve(far);
    EXPECT_EQ(a.status, Status::OutOfReach);
    EXPECT_LT(a.generations, o.max_generations);
    EXPECT_TRUE(a.joints.allFinite());
    EXPECT_TRUE(std::isfinite(a.position_error_mm));
    // the best pose is a real pose: its reference FK error matches what is reported
    const double err = (tool_pose(r, a.joints).translation() - far.translation()).norm() * 1000;
    EXPECT_NEAR(err, a.position_error_mm, 1e-3 * err);
    EXPECT_GT(a.position_error_mm, 1000.0);
    // inside the reach sphere but an orientation the wrist cannot take with
    // this position: a generation-cap result
    Eigen::Isometry3d inside = Eigen::Isometry3d::Identity();
    inside.translation() = Eigen::Vector3d(0.0, 0.0, 0.0);
    const Result b = solver.solve(inside);
    EXPECT_FALSE(b.converged());
    EXPECT_LE(b.generations, o.max_generations);
    EXPECT_TRUE(b.joints.allFinite());
  }
}

// SolverOptions::stall_generations: a target that makes no progress for that
// many generations ends as Stalled with the best pose found, which is the
// answer a generation cap at that generation gives; every other answer is the
// one found without it (the stall only stops a search, it steers none).
TEST(Solver, AStallGivesUpOnTargetsThatMakeNoProgressAndChangesNoOtherAnswer) {
  const RobotModel r = load_catalog_robot("puma560");
  // targets past the limits, some of which no branch within them reaches; and
  // one no joints reach (the origin, inside the reach bound, in an orientation
  // the wrist cannot take there)
  std::vector<ProblemSetup> batch = test::targets_past_limits(r, 40, 99);
  batch.push_back({40, Eigen::Isometry3d::Identity(), r.home()});
  for (Precision precision : {Precision::Double, Precision::Float}) {
    const std::string name = precision == Precision::Double ? "double" : "float";
    SolverOptions o;
    o.precision = precision;
    o.max_generations = 300;
    const std::vector<Result> plain = Solver(r, o, make_threads_backend(2)).solve_batch(batch);
    SolverOptions stall = o;
    stall.stall_generations = 25;
    const std::vector<Result> cut = Solver(r, stall, make_threads_backend(2)).solve_batch(batch);
    int stalled = 0;
    for (size_t i = 0; i < batch.size(); ++i) {
      const std::string what = name + " target " + std::to_string(i);
      if (plain[i].converged()) {  // (these converge within 40 generations: none of them is given up on)
        ASSERT_EQ(cut[i].status, Status::Converged) << what << ": " << to_string(cut[i].status);
        EXPECT_EQ(cut[i].generations, plain[i].generations) << what;
        EXPECT_EQ(cut[i].joints, plain[i].joints) << what << "\n" << cut[i].joints.transpose() << "\n" << plain[i].joints.transpose();
        continue;
      }
      EXPECT_EQ(plain[i].status, Status::GenerationCap) << what;
      EXPECT_EQ(plain[i].generations, o.max_generations) << what;
      ASSERT_EQ(cut[i].status, Status::Stalled) << what << ": " << to_string(cut[i].status);
      ++stalled;
      // no fall of 0.1 % in 25 generations: the first generation sets the mark, 25 more at least
      EXPECT_GE(cut[i].generations, 26) << what;
      EXPECT_LT(cut[i].generations, o.max_generations) << what;
      // the best pose found by then: what a cap at that generation returns
      SolverOptions capped = o;
      capped.max_generations = cut[i].generations;
      const Result same = Solver(r, capped, make_threads_backend(1)).solve_batch({batch[i]})[0];
      EXPECT_EQ(same.status, Status::GenerationCap) << what;
      EXPECT_EQ(cut[i].joints, same.joints) << what << "\n" << cut[i].joints.transpose() << "\n" << same.joints.transpose();
      EXPECT_EQ(cut[i].position_error_mm, same.position_error_mm) << what;
      EXPECT_EQ(cut[i].orientation_error_deg, same.orientation_error_deg) << what;
      // and a real pose: its reference FK errors are the ones reported
      const Eigen::Isometry3d T = tool_pose(r, cut[i].joints);
      const double mm = (T.translation() - batch[i].target.translation()).norm() * 1000;
      EXPECT_NEAR(mm, cut[i].position_error_mm, 1e-6 * mm + 1e-6) << what;
      EXPECT_TRUE(r.within_limits(cut[i].joints, 1e-12)) << what << ": " << cut[i].joints.transpose();
    }
    EXPECT_EQ(cut.back().status, Status::Stalled) << name;
    EXPECT_GE(stalled, 8) << name << ": fewer targets out of reach of the limits than drawn for";
  }
  // several solutions: the stall ends only the search for the first; after it, solution_generations bounds it
  // (the same solutions as without a stall); a start that meets its target is the answer, no generation run
  {
    SolverOptions o;
    o.max_generations = 300;
    o.solutions = 4;
    o.solution_generations = 60;
    std::vector<ProblemSetup> some(batch.begin(), batch.begin() + 12);
    Eigen::VectorXd q = r.home();
    q[1] += 0.3;
    some.push_back({50, tool_pose(r, q), q});
    const std::vector<Result> plain = Solver(r, o, make_threads_backend(2)).solve_batch(some);
    o.stall_generations = 25;
    const std::vector<Result> cut = Solver(r, o, make_threads_backend(2)).solve_batch(some);
    int several = 0;
    for (size_t i = 0; i < some.size(); ++i) {
      if (!plain[i].converged()) continue;
      ASSERT_TRUE(cut[i].converged()) << "target " << i;
      ASSERT_EQ(cut[i].solutions.size(), plain[i].solutions.size()) << "target " << i;
      several += plain[i].solutions.size() > 1;
      for (size_t k = 0; k < plain[i].solutions.size(); ++k)
        EXPECT_EQ(cut[i].solutions[k].joints, plain[i].solutions[k].joints) << "target " << i << " solution " << k;
      EXPECT_EQ(cut[i].generations, plain[i].generations) << "target " << i;
    }
    EXPECT_GT(several, 3);
    SolverOptions one = o;
    one.solutions = 1;
    const Result met = Solver(r, one, make_threads_backend(1)).solve(some.back().target, q);
    EXPECT_TRUE(met.converged());
    EXPECT_EQ(met.generations, 0);
    EXPECT_EQ(met.joints, q);
  }
  // beyond the reach bound a target still ends as out-of-reach: after 20 generations without progress, or the
  // stall's where given
  SolverOptions o;
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0, 0);
  const Result b = Solver(r, o, make_threads_backend(1)).solve(far);
  o.stall_generations = 5;
  const Result a = Solver(r, o, make_threads_backend(1)).solve(far);
  EXPECT_EQ(a.status, Status::OutOfReach);
  EXPECT_EQ(b.status, Status::OutOfReach);
  EXPECT_GE(a.generations, 6);
  EXPECT_LT(a.generations, b.generations);
  EXPECT_GE(b.generations, 21);
  EXPECT_EQ(to_string(Status::Stalled), "stalled");
  o.stall_generations = -1;
  try {
    o.validate();
    ADD_FAILURE() << "stall -1: no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "stall: expected >= 0 generations (0: never), found -1");
  }
}

// The best pose of a target out of reach is as near as the arm gets, against
// the nearest of 200,000 random configurations (an independent upper bound of
// the closest approach), on 40 targets 1.3 to 3 times the reach away, position
// only: 6 in 10 within 5 % of it and none 15 % off (a median 2.3 %). Islands
// out of reach once never restarted and sat in the local minima of the
// distance (a median 10.9 %, up to 37.5 %), as they still do where
// out_of_reach_restarts is off (PathSolver).
TEST(Solver, ATargetOutOfReachGetsTheClosestApproach) {
  const RobotModel r = load_catalog_robot("puma560");
  std::mt19937_64 rng(11);
  std::vector<Eigen::Vector3d> reached;
  for (int k = 0; k < 200000; ++k) reached.push_back(tool_pose(r, random_joints(r, rng)).translation());
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> scale(1.3, 3.0);
  std::vector<ProblemSetup> batch;
  std::vector<double> sampled;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d direction = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    ProblemSetup p;
    p.id = static_cast<std::uint32_t>(i);
    p.target = Eigen::Isometry3d::Identity();
    p.target.translation() = direction * scale(rng) * r.reach_bound();
    p.start = r.home();
    batch.push_back(p);
    double nearest = INFINITY;
    for (const Eigen::Vector3d& x : reached) nearest = std::min(nearest, (x - p.target.translation()).norm() * 1000);
    sampled.push_back(nearest);
  }
  for (const bool restarts : {true, false}) {
    SolverOptions o;
    o.orientation = Orientation::None;
    o.out_of_reach_restarts = restarts;
    const std::vector<Result> res = Solver(r, o, make_threads_backend(2)).solve_batch(batch);
    int near = 0, worst = 0;
    for (size_t i = 0; i < batch.size(); ++i) {
      ASSERT_EQ(res[i].status, Status::OutOfReach) << "target " << i;
      const double mm = (tool_pose(r, res[i].joints).translation() - batch[i].target.translation()).norm() * 1000;
      EXPECT_NEAR(res[i].position_error_mm, mm, 1e-6 * mm) << "target " << i;
      near += mm < 1.05 * sampled[i];
      worst += mm >= 1.15 * sampled[i];
    }
    if (restarts) {
      EXPECT_GE(near, 24) << "best poses within 5 % of the sampled closest approach";
      EXPECT_EQ(worst, 0) << "best poses 15 % or more off it";
    } else {  // (PathSolver's: the old search, which this test failed)
      EXPECT_LT(near, 24);
      EXPECT_GT(worst, 0);
    }
  }
}

// As far as a target may be (kMaxTargetDistance), still a best pose with
// finite errors; farther, bad input (a target 1e36 m away once came back
// "out of reach" with no joints and zero error).
TEST(Solver, FarthestTargetsGiveABestPoseFartherOnesAreBadInput) {
  const RobotModel r = load_catalog_robot("puma560");
  Solver solver(r, SolverOptions{}, make_threads_backend(1));
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0.6, -0.8, 0.0) * kMaxTargetDistance;
  const Result a = solver.solve(far);
  EXPECT_EQ(a.status, Status::OutOfReach);
  ASSERT_EQ(a.joints.size(), r.dof());
  EXPECT_TRUE(a.joints.allFinite()) << a.joints.transpose();
  EXPECT_NEAR(a.position_error_mm, kMaxTargetDistance * 1000.0, 1e3 * 1000.0) << a.position_error_mm;
  EXPECT_TRUE(std::isfinite(a.orientation_error_deg));
  for (double d : {kMaxTargetDistance * 1.001, 1e36}) {
    far.translation() = Eigen::Vector3d(d, 0, 0);
    try {
      solver.solve(far);
      ADD_FAILURE() << d << " m: no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("target: expected a position within 1e+06 m of the base, found"), std::string::npos)
          << e.what();
    }
  }
}

// A target at the reach bound plus the tolerance is nearest at the tolerance itself, which converges only by
// rounding: it ran to the cap (1,000 generations, a review); it is out of reach, stopped as those are. Within
// it converges, beyond it stops as before.
TEST(Solver, ATargetAtTheReachBoundPlusTheToleranceIsOutOfReach) {
  const RobotModel r = parse_robot_yaml(R"(
name: two
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 300, alpha: 0, d: 0, theta: 0, min: -170, max: 170}
  - {type: revolute, a: 200, alpha: 0, d: 0, theta: 0, min: -170, max: 170}
)", "test:two");
  ASSERT_DOUBLE_EQ(r.reach_bound(), 0.5);
  SolverOptions o;
  o.orientation = Orientation::None;
  for (const double tol : {1.0, 0.01}) {
    o.tolerance_position_mm = tol;
    Solver solver(r, o, make_threads_backend(1));
    const auto at = [&](double mm) {
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.translation() = Eigen::Vector3d(mm / 1000, 0, 0);
      Eigen::VectorXd start(2);
      start << 0.5, 0.5;  // (not home: the arm stretched along x is the edge's nearest pose, at the tolerance by rounding)
      return solver.solve(t, start);
    };
    const Result within = at(500 + tol / 2), edge = at(500 + tol), beyond = at(500 + 2 * tol);
    EXPECT_EQ(within.status, Status::Converged) << "tol " << tol;
    for (const Result* x : {&edge, &beyond}) {
      EXPECT_EQ(x->status, Status::OutOfReach) << "tol " << tol << ", " << to_string(x->status) << " after " << x->generations;
      EXPECT_LE(x->generations, 100) << "tol " << tol << ": stopped as out of reach, not at the cap (1,000)";
    }
    EXPECT_NEAR(edge.position_error_mm, tol, 1e-3) << "the best pose: the arm about stretched";
  }
}

TEST(Solver, ContinuousJointsReportedInMinusPiToPi) {
  const RobotModel r = parse_robot_yaml(R"(
name: planar3
convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: revolute, a: 300, alpha: 0, d: 0, theta: 0}
  - {type: revolute, a: 250, alpha: 0, d: 0, theta: 0}
  - {type: revolute, a: 100, alpha: 0, d: 0, theta: 0}
)", "test:planar3");
  SolverOptions o;
  Solver solver(r, o, make_threads_backend(1));
  for (int i = 0; i < 10; ++i) {
    const Eigen::Isometry3d target = random_target(r, 40 + i);
    const Result res = solver.solve(target);
    EXPECT_TRUE(solved(r, res, target, o)) << "target " << i;
    for (int j = 0; j < r.dof(); ++j) {
      EXPECT_GT(res.joints[j], -M_PI);
      EXPECT_LE(res.joints[j], M_PI);
    }
  }
}

// A limited joint that spans more than a turn (the UR5's +-360 deg): of the
// answer's values a whole turn apart within the limits, the one nearest the
// start (157 of 200 UR5 answers from home had a joint beyond +-180 deg where
// its value a turn the other way lay nearer; a walk-through); the same pose,
// measured again. Several solutions too, which are distinct modulo a turn.
TEST(Solver, AJointOfMoreThanATurnTakesTheTurnNearestTheStart) {
  const RobotModel r = load_catalog_robot("ur5");
  std::mt19937_64 rng(8);
  std::vector<ProblemSetup> problems;
  for (std::uint32_t i = 0; i < 120; ++i) {
    ProblemSetup p;
    p.id = i;
    p.target = tool_pose(r, test::random_joints(r, rng));
    p.start = i % 2 ? test::random_joints(r, rng) : r.home();
    problems.push_back(p);
  }
  SolverOptions o;
  {  // (the host loop's, so on OpenCL too)
    Solver solver(r, o, make_threads_backend(2));
    const bool opencl = false;
    const std::vector<Result> results = solver.solve_batch(problems);
    for (size_t i = 0; i < problems.size(); ++i) {
      const Result& res = results[i];
      ASSERT_TRUE(solved(r, res, problems[i].target, o)) << (opencl ? "opencl" : "threads") << " target " << i;
      for (int j = 0; j < r.dof(); ++j) {
        const Joint& jt = r.joint(j);
        for (double other : {res.joints[j] - 2 * M_PI, res.joints[j] + 2 * M_PI})
          if (other >= jt.min && other <= jt.max) {
            EXPECT_LE(std::abs(res.joints[j] - problems[i].start[j]), std::abs(other - problems[i].start[j]))
                << (opencl ? "opencl" : "threads") << " target " << i << " joint " << j + 1 << ": " << res.joints[j] << " rad, start "
                << problems[i].start[j] << " rad, where " << other << " rad is nearer";
          }
      }
      EXPECT_EQ(res.solutions.front().joints, res.joints);
    }
  }
  // several solutions: each nearest the start, and no two the same modulo a turn
  o.solutions = 4;
  Solver several(r, o, make_threads_backend(2));
  const std::vector<ProblemSetup> some(problems.begin(), problems.begin() + 20);
  const std::vector<Result> all = several.solve_batch(some);
  int listed = 0;
  for (size_t i = 0; i < some.size(); ++i)
    for (size_t k = 0; k < all[i].solutions.size(); ++k) {
      const Solution& x = all[i].solutions[k];
      ++listed;
      for (int j = 0; j < r.dof(); ++j)
        for (double other : {x.joints[j] - 2 * M_PI, x.joints[j] + 2 * M_PI})
          if (other >= r.joint(j).min && other <= r.joint(j).max) {
            EXPECT_LE(std::abs(x.joints[j] - some[i].start[j]), std::abs(other - some[i].start[j])) << "target " << i << " solution " << k;
          }
      for (size_t m = 0; m < k; ++m) {
        Eigen::ArrayXd d = (x.joints - all[i].solutions[m].joints).array() * 180 / M_PI;
        for (int j = 0; j < r.dof(); ++j) d[j] = std::remainder(d[j], 360.0);
        EXPECT_GE(d.abs().maxCoeff(), o.solution_separation) << "target " << i << ": solutions " << m << " and " << k << " a turn apart";
      }
    }
  EXPECT_GT(listed, 40);
  // limits of many turns (up to the 1e6 rad any value may take): the turn nearest a start far out, within them
  const RobotModel wide = parse_robot_yaml(R"(
name: wide
convention: standard
units: {length: m, angle: rad}
joints:
  - {type: revolute, a: 0.4, alpha: 0, d: 0, theta: 0, min: -1000000, max: 1000000}
  - {type: revolute, a: 0.3, alpha: 0, d: 0, theta: 0, min: -3, max: 3}
)", "test:wide");
  SolverOptions po;
  po.orientation = Orientation::None;
  Solver far(wide, po, make_threads_backend(1));
  for (const double s0 : {-999990.0, -12.0, 0.0, 31.4, 999990.0}) {
    const Eigen::Vector2d start(s0, 0.2);
    const Eigen::Isometry3d target = tool_pose(wide, Eigen::Vector2d(2.0, -1.0));
    const Result res = far.solve(target, start);
    ASSERT_TRUE(solved(wide, res, target, po)) << "start " << s0;
    EXPECT_LE(std::abs(res.joints[0] - s0), M_PI + 1e-9) << "start " << s0 << ": " << res.joints[0] << " rad";
  }
}

// The best pose of a target not reached takes the turns nearest the start
// too, the same pose measured again (333 of 399 UR5 rows capped at 2
// generations had a joint a turn from the value nearer home: -184.5 deg
// where 175.5 deg lay within the limits; a review). Single solves and batches.
TEST(Solver, ABestPoseNotReachedTakesTheTurnsNearestTheStart) {
  const RobotModel r = load_catalog_robot("ur5");
  SolverOptions o;
  o.max_generations = 2;
  Solver solver(r, o, make_threads_backend(2));
  std::vector<ProblemSetup> problems = test::random_problems(r, 150, 21);
  problems.push_back({150, Eigen::Translation3d(1.3, 0, 0.1) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()), r.home()});
  std::vector<Result> results = solver.solve_batch(problems);
  results.push_back(solver.solve(problems.back().target));  // out of reach, alone
  int unreached = 0;
  for (size_t i = 0; i < results.size(); ++i) {
    const Result& res = results[i];
    const ProblemSetup& p = problems[std::min(i, problems.size() - 1)];
    if (res.converged()) continue;
    ++unreached;
    for (int j = 0; j < r.dof(); ++j)
      for (double other : {res.joints[j] - 2 * M_PI, res.joints[j] + 2 * M_PI})
        if (other >= r.joint(j).min && other <= r.joint(j).max) {
          EXPECT_LE(std::abs(res.joints[j] - p.start[j]), std::abs(other - p.start[j]))
              << "target " << i << " joint " << j + 1 << ": " << res.joints[j] << " rad, where " << other << " rad is nearer the start";
        }
    const auto [mm, deg] = pose_errors(tool_pose(r, res.joints), p.target, o.orientation);
    EXPECT_NEAR(res.position_error_mm, mm, 1e-6 * std::max(1.0, mm)) << "target " << i << ": the errors of the joints given";
    EXPECT_NEAR(res.orientation_error_deg, deg, 1e-5) << "target " << i;
  }
  EXPECT_GT(unreached, 50);
}

TEST(Solver, TightToleranceOfTracIk) {
  const RobotModel r = load_catalog_robot("pa10-7c");
  SolverOptions o;
  o.tolerance_position_mm = 0.01;                 // 1e-5 m
  o.tolerance_orientation_deg = 1e-5 * 180 / M_PI;  // 1e-5 rad
  Solver solver(r, o, make_threads_backend(1));
  for (int i = 0; i < 10; ++i) {
    const Eigen::Isometry3d target = random_target(r, 60 + i);
    EXPECT_TRUE(solved(r, solver.solve(target), target, o)) << "target " << i;
  }
}

TEST(Solver, BadInputIsAnInputError) {
  const RobotModel r = load_catalog_robot("puma560");
  SolverOptions o;
  Solver solver(r, o, make_threads_backend(1));
  EXPECT_THROW(solver.solve(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(5)), InputError);
  Eigen::VectorXd outside = Eigen::VectorXd::Zero(6);
  outside[0] = 10.0;
  EXPECT_THROW(solver.solve(Eigen::Isometry3d::Identity(), outside), InputError);
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = std::nan("");
  EXPECT_THROW(solver.solve(nan), InputError);
  SolverOptions bad;
  bad.parents = 30;
  EXPECT_THROW(Solver(r, bad, make_threads_backend(1)), InputError);
}

/// A float backend whose every child reports the same errors, and whose
/// joints are home's: what the Solver makes of a float backend's errors.
class FloatErrorsBackend : public Backend {
 public:
  explicit FloatErrorsBackend(ChildError e) : e_(e) {}
  std::string name() const override { return "opencl"; }
  std::string description() const override { return "float errors"; }
  void configure(const RobotModel& robot, const KernelConfig&) override { robot_.emplace(robot); }
  void load(const std::vector<ProblemSetup>&) override {}
  void evaluate(const GenerationRequest& rq, std::vector<ChildError>& errors) override {
    errors.assign(rq.active.size() * rq.children.size(), e_);
  }
  std::vector<Eigen::VectorXd> gather_joints(const std::vector<std::pair<int, int>>& which) override {
    return std::vector<Eigen::VectorXd>(which.size(), robot_->home());
  }
  Precision precision() const override { return Precision::Float; }

 private:
  ChildError e_;
  std::optional<RobotModel> robot_;
};

// A float backend's errors are within a few float roundings of the double
// truth: a child converges within the tolerances less float_margins, and a
// tolerance below twice the margin is refused as finer than float resolves.
TEST(Solver, AFloatBackendConvergesWithinTheTolerancesLessItsMargins) {
  const RobotModel r = load_catalog_robot("puma560");
  const Eigen::Isometry3d target = random_target(r, 3);
  const FloatMargins f = float_margins(r, target);
  EXPECT_NEAR(f.position_mm, 4 * FLT_EPSILON * r.reach_bound() * 1000, 1e-15);
  EXPECT_NEAR(f.orientation_deg, 4 * FLT_EPSILON * 180 / M_PI, 1e-15);
  SolverOptions o;
  o.tolerance_position_mm = 0.01;
  o.tolerance_orientation_deg = 0.001;
  o.max_generations = 5;
  const auto solve = [&](double mm, double deg) {
    Solver s(r, o, std::make_unique<FloatErrorsBackend>(ChildError{static_cast<float>(mm), static_cast<float>(deg)}));
    return s.solve(target).status;
  };
  const double mm = o.tolerance_position_mm, deg = o.tolerance_orientation_deg;
  EXPECT_EQ(solve(mm - 1.5 * f.position_mm, deg - 1.5 * f.orientation_deg), Status::Converged);
  EXPECT_EQ(solve(mm - 0.5 * f.position_mm, deg - 1.5 * f.orientation_deg), Status::GenerationCap);
  EXPECT_EQ(solve(mm - 1.5 * f.position_mm, deg - 0.5 * f.orientation_deg), Status::GenerationCap);
  o.orientation = Orientation::None;  // no orientation margin where orientation is not asked for
  EXPECT_EQ(solve(mm - 1.5 * f.position_mm, 0), Status::Converged);
  // below twice the margin: refused on a float backend, taken on the (double) threads backend
  o.orientation = Orientation::Full;
  o.tolerance_position_mm = 2 * f.position_mm * 0.99;
  try {
    Solver(r, o, std::make_unique<FloatErrorsBackend>(ChildError{0, 0}));
    ADD_FAILURE() << "a position tolerance below twice the float margin was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tol-pos: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("finer than a float backend resolves on puma560"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(Solver(r, o, make_threads_backend(1)));
  o.tolerance_position_mm = 2 * f.position_mm * 1.01;
  EXPECT_NO_THROW(Solver(r, o, std::make_unique<FloatErrorsBackend>(ChildError{0, 0})));
  o.tolerance_orientation_deg = 2 * f.orientation_deg * 0.99;
  EXPECT_THROW(Solver(r, o, std::make_unique<FloatErrorsBackend>(ChildError{0, 0})), InputError);
  o.orientation = Orientation::None;
  EXPECT_NO_THROW(Solver(r, o, std::make_unique<FloatErrorsBackend>(ChildError{0, 0})));
}

// What a float kernel holds beyond the chain's scale rounds as coarsely, and
// the margins say so: revolute limits past a turn (+-1e7 deg: a UR5 solved in
// float came back "converged" 1.5 mm off at 1 mm), and lengths past the reach
// (a prismatic joint at 1e4 m against an offset of -1e4 m: a 0.01 mm
// tolerance was taken and 3 of 100 converged). Limits within a turn, as the
// catalog's, keep the margins of the reach.
TEST(Solver, FloatMarginsAllowForLimitsPastATurnAndLengthsPastTheReach) {
  const auto arm = [](double limit_rad, double offset_m, double prismatic_at_m) {
    std::vector<Joint> joints(3);
    for (Joint& J : joints) {
      J.a = 0.3;
      J.limited = true;
      J.min = -limit_rad;
      J.max = limit_rad;
    }
    joints[1].type = JointType::Prismatic;
    joints[1].a = 0;
    joints[1].d = offset_m;
    joints[1].min = prismatic_at_m;
    joints[1].max = prismatic_at_m + 0.5;
    Eigen::VectorXd home = Eigen::VectorXd::Zero(3);
    home[1] = prismatic_at_m;
    return RobotModel("far", DhConvention::Standard, Units{}, joints, home);
  };
  const Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  const RobotModel plain = arm(2 * M_PI, 0, 0), turns = arm(1e7 * M_PI / 180, 0, 0), far = arm(M_PI, -1e4, 1e4);
  const FloatMargins p = float_margins(plain, target), t = float_margins(turns, target), f = float_margins(far, target);
  EXPECT_NEAR(p.position_mm, 4 * FLT_EPSILON * plain.reach_bound() * 1000, 1e-15);
  EXPECT_NEAR(p.orientation_deg, 4 * FLT_EPSILON * 180 / M_PI, 1e-15);
  EXPECT_NEAR(t.orientation_deg, p.orientation_deg * 1e7 / 360, 1e-9);
  EXPECT_NEAR(t.position_mm, 4 * FLT_EPSILON * turns.reach_bound() * 1000 * 1e7 / 360, 1e-9);
  EXPECT_NEAR(f.position_mm, 4 * FLT_EPSILON * (1e4 + 1e4 + 0.5) * 1000, 1e-9);
  EXPECT_NEAR(f.orientation_deg, p.orientation_deg, 1e-15);
  SolverOptions o;  // 1 mm, 0.5 deg
  EXPECT_EQ(float_tolerance_problem(plain, o, target), "");
  const std::string why = float_tolerance_problem(turns, o, target);
  EXPECT_NE(why.find("tol-pos: 1 mm is finer than a float backend resolves on far"), std::string::npos) << why;
  EXPECT_NE(why.find("run to 2.78e+04 turns"), std::string::npos) << why;
  o.tolerance_position_mm = 0.01;
  EXPECT_NE(float_tolerance_problem(far, o, target).find("tol-pos: 0.01 mm is finer"), std::string::npos);
  EXPECT_THROW(Solver(far, o, std::make_unique<FloatErrorsBackend>(ChildError{0, 0})), InputError);
  EXPECT_NO_THROW(Solver(far, o, make_threads_backend(1)));
}

// Double has margins of its own, 2^29 times finer than float's: a double
// child converges within the tolerances less them, and a tolerance below
// twice them is refused. Before, 1e-320 mm was taken and came back converged
// with its error shown as 0 (the float the errors are handed over as rounds
// it to 0), where the reference FK put the answer 1e-14 mm off.
TEST(Solver, DoublePrecisionHasItsOwnMarginsAndRefusesAToleranceBelowThem) {
  const RobotModel r = load_catalog_robot("puma560");
  const Eigen::Isometry3d target = random_target(r, 3);
  const FloatMargins f = float_margins(r, target), d = precision_margins(r, target, Precision::Double);
  EXPECT_EQ(precision_margins(r, target, Precision::Float).position_mm, f.position_mm);
  EXPECT_DOUBLE_EQ(d.position_mm, f.position_mm * DBL_EPSILON / FLT_EPSILON);
  EXPECT_DOUBLE_EQ(d.orientation_deg, f.orientation_deg * DBL_EPSILON / FLT_EPSILON);
  SolverOptions o;
  const auto refused = [&](const char* what) {
    try {
      Solver(r, o, make_threads_backend(1));
      return ::testing::AssertionFailure() << o.tolerance_position_mm << " mm, " << o.tolerance_orientation_deg << " deg were taken";
    } catch (const InputError& e) {
      const std::string m = e.what();
      if (m.find(what) != 0 || m.find("is finer than double precision resolves") == std::string::npos ||
          m.find("give a coarser tolerance") == std::string::npos)
        return ::testing::AssertionFailure() << "message: " << m;
      return ::testing::AssertionSuccess();
    }
  };
  for (const double mm : {1e-320, 1e-13, 2 * d.position_mm * 0.99}) {
    o.tolerance_position_mm = mm;
    EXPECT_TRUE(refused("tol-pos: ")) << mm;
  }
  // the floor a message gives is taken (rounded up: it was printed rounded down, and refused as given)
  for (const Precision p : {Precision::Double, Precision::Float}) {
    SolverOptions fine;
    fine.tolerance_position_mm = 1e-14;
    const std::string why = precision_tolerance_problem(r, fine, target, p);
    const std::size_t at = why.find("at least ");
    ASSERT_NE(at, std::string::npos) << why;
    fine.tolerance_position_mm = std::stod(why.substr(at + 9));
    EXPECT_EQ(precision_tolerance_problem(r, fine, target, p), "") << why;
  }
  o.tolerance_position_mm = 2 * d.position_mm * 1.01;
  o.tolerance_orientation_deg = 2 * d.orientation_deg * 0.99;
  EXPECT_TRUE(refused("tol-ori: "));
  o.tolerance_orientation_deg = 2 * d.orientation_deg * 1.01;
  // at the finest tolerances taken, every converged answer meets them by the reference FK
  Solver s(r, o, make_threads_backend(1));
  std::mt19937_64 rng(7300);
  int converged = 0;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Isometry3d t = tool_pose(r, random_joints(r, rng));
    const Result a = s.solve(t);
    if (!a.converged()) continue;
    ++converged;
    EXPECT_TRUE(test::solved(r, a, t, o)) << "target " << i;
  }
  EXPECT_GT(converged, 50);
  // a base far out: poses round at its distance (the margins left it out: 1e-9 mm was taken for a Puma 1e5 m out,
  // and answers came back converged 1.5e-8 mm off by the reference FK)
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() << 1e5, 0, 0;
  const RobotModel far_out(r.name(), r.convention(), r.declared_units(), r.joints(), r.home(), r.T_flange_tool(), base);
  EXPECT_DOUBLE_EQ(precision_margins(far_out, target, Precision::Double).position_mm,
                   4 * DBL_EPSILON * (r.reach_bound() + 1e5) * 1000);
  // in double for a float backend too: its kernels work in frame 0 (a float base term refused 0.01 mm on a Puma
  // 10 m out, where answers met it: the diff's review)
  EXPECT_DOUBLE_EQ(float_margins(far_out, target).position_mm, 4 * (FLT_EPSILON * r.reach_bound() + DBL_EPSILON * 1e5) * 1000);
  SolverOptions nano;
  nano.tolerance_position_mm = 1e-9;
  EXPECT_THROW(Solver(far_out, nano, make_threads_backend(1)), InputError);
  nano.tolerance_position_mm = 2e-7;
  EXPECT_NO_THROW(Solver(far_out, nano, make_threads_backend(1)));
  // a robot without a reach bound (a rail): checked per target, by its distance
  const RobotModel rail = parse_robot_yaml(test::kRailRobot, "lin.yaml");
  SolverOptions fine;
  fine.tolerance_position_mm = 1e-7;
  const Solver on_rail(rail, fine, make_threads_backend(1));
  Eigen::Isometry3d near = Eigen::Isometry3d::Identity(), far = near;
  near.translation() << 0.3, 0.1, 0;
  far.translation() << 0.3, 0, 1e5;
  EXPECT_EQ(on_rail.target_tolerance_problem(near), "");
  EXPECT_NE(on_rail.target_tolerance_problem(far).find("tol-pos: 1e-07 mm is finer than double precision resolves on lin"),
            std::string::npos)
      << on_rail.target_tolerance_problem(far);
}

// Theta offsets far past a turn (a file's -1e5 rad, the same frame as its
// remainder) are taken within half a turn in the kernels: theta + q in float
// lost the joint's value, and 21 of 100 answers came back converged up to
// 2.2 mm off at 1 mm. Each converged float answer now meets the tolerances by
// the reference FK, as double's do.
TEST(Solver, ThetaOffsetsPastATurnKeepFloatAnswersWithinTheTolerances) {
  std::vector<Joint> joints(3);
  const double theta[3] = {-1e5, 3e4, 0}, a[3] = {0.3, 0.2, 0.1}, alpha[3] = {0, M_PI / 2, 0};
  for (int j = 0; j < 3; ++j) {
    joints[static_cast<size_t>(j)].a = a[j];
    joints[static_cast<size_t>(j)].alpha = alpha[j];
    joints[static_cast<size_t>(j)].theta = theta[j];
    joints[static_cast<size_t>(j)].limited = true;
    joints[static_cast<size_t>(j)].min = -3;
    joints[static_cast<size_t>(j)].max = 3;
  }
  const RobotModel r("offsets", DhConvention::Standard, Units{}, joints, Eigen::VectorXd::Zero(3));
  const std::vector<ProblemSetup> batch = test::random_problems(r, 60, 5);
  for (Precision precision : {Precision::Float, Precision::Double}) {
    SolverOptions o;
    o.precision = precision;
    Solver solver(r, o, make_threads_backend(1));
    const std::vector<Result> results = solver.solve_batch(batch);
    int converged = 0;
    for (size_t i = 0; i < batch.size(); ++i) {
      if (!results[i].converged()) continue;
      ++converged;
      EXPECT_TRUE(solved(r, results[i], batch[i].target, o)) << (precision == Precision::Float ? "float" : "double") << " target " << i;
    }
    EXPECT_GE(converged, 57) << (precision == Precision::Float ? "float" : "double");
  }
}

// Without a reach bound (an unlimited prismatic joint) the margin grows with
// the target's distance, and a target too far for the tolerance is refused.
TEST(Solver, AFloatBackendsMarginWithoutAReachBoundIsTheTargets) {
  std::vector<Joint> joints(2);
  joints[0].type = JointType::Revolute;
  joints[0].a = 0.5;
  joints[0].limited = true;
  joints[0].min = -3;
  joints[0].max = 3;
  joints[1].type = JointType::Prismatic;  // along z, without limits
  const RobotModel r("rp", DhConvention::Standard, Units{}, joints, Eigen::VectorXd::Zero(2));
  ASSERT_FALSE(std::isfinite(r.reach_bound()));
  Eigen::Isometry3d near = Eigen::Isometry3d::Identity(), far = near;
  near.translation() = Eigen::Vector3d(0.5, 0, 1);
  far.translation() = Eigen::Vector3d(0.5, 0, 1e5);
  EXPECT_NEAR(float_margins(r, near).position_mm, 4 * FLT_EPSILON * 2 * (std::hypot(0.5, 1.0) + 0.5) * 1000, 1e-12);
  SolverOptions o;
  o.orientation = Orientation::None;
  o.tolerance_position_mm = 1;
  o.max_generations = 3;
  Solver s(r, o, std::make_unique<FloatErrorsBackend>(ChildError{0.5f, 0}));
  EXPECT_EQ(s.solve(near).status, Status::Converged);
  try {
    s.solve(far);
    ADD_FAILURE() << "a target too far for float resolution at 1 mm was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tol-pos: 1 mm is finer than a float backend resolves on rp"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace evoik

namespace evoik {
namespace {

// The threads backend compiles its pack loop per instruction set (AVX-512,
// AVX2, the baseline) and promises the same bits on each. Every set this CPU
// has, on a chain of each compiled joint count (4, 6, 7) and a generic one (5);
// the backend's description names the set whose loop ran.
TEST(ThreadsBackend, SameBitsOnEveryInstructionSet) {
  std::string five = "name: five\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n";
  for (int i = 0; i < 5; ++i)
    five += std::string("  - {type: revolute, a: 120, alpha: ") + (i % 2 ? "90" : "-90") + ", d: 30, theta: 0, min: -170, max: 170}\n";
  std::vector<RobotModel> robots{parse_robot_yaml(five, "test:five")};
  for (const char* name : {"scara", "puma560", "pa10-7c", "panda"}) robots.push_back(load_catalog_robot(name));
  std::vector<std::string> sets;
  for (const char* set : {"avx512", "avx2", "baseline"}) {
    test::ScopedEnv env("EVOIK_THREADS_SIMD", set);
    try {
      ThreadsBackend probe(1);
      sets.push_back(set);
    } catch (const InputError& e) {
      std::cout << "[ skipped  ] " << set << ": " << e.what() << "\n";
    }
  }
  ASSERT_FALSE(sets.empty());
  ASSERT_EQ(sets.back(), "baseline") << "the baseline is compiled on every CPU";
#if defined(__x86_64__) && defined(__GNUC__)
  // with GCC or Clang on x86-64 every set the CPU has is compiled
  __builtin_cpu_init();
  EXPECT_EQ(std::count(sets.begin(), sets.end(), "avx2"), __builtin_cpu_supports("avx2") ? 1 : 0);
#ifdef __clang__
  const bool v4 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512cd") &&
                  __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
#else
  const bool v4 = __builtin_cpu_supports("x86-64-v4");
#endif
  EXPECT_EQ(std::count(sets.begin(), sets.end(), "avx512"), v4 ? 1 : 0);
#endif
  if (sets.size() == 1) GTEST_SKIP() << "only the baseline on this CPU or build";
  for (const Precision precision : {Precision::Double, Precision::Float})  // packs of 4 doubles, of 8 floats
    for (const RobotModel& r : robots)
      for (const Orientation orientation : {Orientation::Full, Orientation::ZAxis, Orientation::None}) {
        std::vector<ProblemSetup> batch;  // 42: packs of four (eight) problems and a ragged last pack
        for (int i = 0; i < 42; ++i) batch.push_back({static_cast<std::uint32_t>(i), random_target(r, 500 + i), r.home()});
        SolverOptions o;
        o.seed = 5;
        o.orientation = orientation;
        o.precision = precision;
        const std::string kind = precision == Precision::Float ? "float" : "double";
        std::vector<std::vector<Result>> runs;
        for (const std::string& set : sets) {
          test::ScopedEnv env("EVOIK_THREADS_SIMD", set);
          Solver many(r, o, make_threads_backend(2));
          runs.push_back(many.solve_batch(batch));
          EXPECT_NE(many.backend().description().find(", " + kind + ", " + set + ")"), std::string::npos) << many.backend().description();
          Solver one(r, o, make_threads_backend(1));
          runs.push_back(one.solve_batch({batch[3]}));  // one problem: lanes by family
          EXPECT_NE(one.backend().description().find(", " + kind + ", " + set + ")"), std::string::npos) << one.backend().description();
        }
        for (size_t t = 2; t < runs.size(); ++t)
          for (size_t i = 0; i < runs[t].size(); ++i) {
            const Result& a = runs[t % 2][i];
            const Result& b = runs[t][i];
            const std::string where = kind + " " + r.name() + " target " + std::to_string(i) + ", orientation " +
                                      std::to_string(static_cast<int>(orientation)) + ": " + sets[0] + " vs " + sets[t / 2];
            EXPECT_EQ(a.generations, b.generations) << where;
            EXPECT_EQ(a.joints, b.joints) << where << " [" << a.joints.transpose() << "] vs [" << b.joints.transpose() << "]";
          }
      }
}

// --precision float on the threads backend: packs of 8 floats with the float
// kernels' arithmetic, against the double reference on the same targets,
// seed and method. As the OpenCL float parity (test_opencl_backend.cpp): the
// same status for every target, the same generation count for >= 90 % of them
// and joints within 1e-3 for >= 90 % of those that converged after the same
// count (the others: another answer among children that met the tolerances
// in the same generation); every converged float answer checked with the
// reference FK. The free orientations (z axis, position only) and the
// self-motion of 7-joint arms form continua of answers: there the joints are
// not compared and >= 80 % of the generation counts agree (the z axis: below).
TEST(ThreadsBackend, FloatPacksAgreeWithTheDoubleReference) {
  struct Case {
    const char* robot;
    Orientation orientation;
  };
  const std::vector<Case> cases{{"puma560", Orientation::Full}, {"kuka", Orientation::Full},     {"ur5", Orientation::Full},
                                {"scara", Orientation::Full},   {"pa10-7c", Orientation::Full},  {"panda", Orientation::Full},
                                {"iiwa14", Orientation::Full},  {"puma560", Orientation::ZAxis}, {"panda", Orientation::None},
                                {"random6-4", Orientation::Full}, {"random9-7", Orientation::Full}};
  for (const Case& c : cases) {
    const RobotModel r = test::robot_named(c.robot);
    std::vector<ProblemSetup> batch;
    std::mt19937_64 rng(4243);
    for (int i = 0; i < 120; ++i)
      batch.push_back({static_cast<std::uint32_t>(i), test::with_free_rotation_drawn(tool_pose(r, test::random_joints(r, rng)), c.orientation, rng),
                       r.home()});
    SolverOptions o;
    o.seed = 20261217;
    o.orientation = c.orientation;
    const std::vector<Result> ref = Solver(r, o, make_threads_backend(2)).solve_batch(batch);
    o.precision = Precision::Float;
    Solver fl(r, o, make_threads_backend(2));
    const std::vector<Result> got = fl.solve_batch(batch);
    ASSERT_NE(fl.backend().description().find(", float, "), std::string::npos) << fl.backend().description();
    int same_generations = 0, both = 0, same_joints = 0;
    double generations_ref = 0, generations_got = 0;
    for (size_t i = 0; i < batch.size(); ++i) {
      generations_ref += ref[i].generations;
      generations_got += got[i].generations;
      EXPECT_EQ(ref[i].converged(), got[i].converged()) << c.robot << " target " << i << ": double " << to_string(ref[i].status) << " after "
                                                        << ref[i].generations << ", float " << to_string(got[i].status) << " after "
                                                        << got[i].generations;
      if (got[i].converged()) {
        EXPECT_TRUE(test::solved(r, got[i], batch[i].target, o, 1e-6)) << c.robot << " float, target " << i;
      }
      if (ref[i].generations != got[i].generations) continue;
      ++same_generations;
      if (!ref[i].converged() || !got[i].converged()) continue;
      ++both;
      same_joints += test::joint_distance(r, ref[i].joints, got[i].joints) <= 1e-3;
    }
    const int n = static_cast<int>(batch.size());
    const bool continuum = c.orientation != Orientation::Full || r.dof() > 6;
    // the z axis: a chord step's secant-updated Jacobian turns the free direction, and float and double part
    // there (89 of 120 generation counts agree on these targets, 98 on the OpenCL parity test's; OpenCL's float
    // kernels 103 on those). These floors are measurements less a margin, not derived bounds: >= 70 % there,
    // and float's mean generation count at most 10 % above double's (7 % measured with the z axis, under 1 %
    // elsewhere), so that a float path that works but converges worse shows
    const int at_least = c.orientation == Orientation::ZAxis ? (7 * n + 9) / 10 : continuum ? (8 * n + 9) / 10 : (9 * n + 9) / 10;
    std::cout << "[ float    ] " << c.robot << " orientation " << to_string(c.orientation) << ": generations " << same_generations << "/" << n
              << ", joints within 1e-3 " << same_joints << "/" << both << "; mean generations double "
              << generations_ref / n << ", float " << generations_got / n << std::endl;
    EXPECT_GE(same_generations, at_least) << c.robot;
    EXPECT_LE(generations_got, 1.1 * generations_ref) << c.robot;
    if (!continuum) {
      EXPECT_GE(same_joints, (9 * both + 9) / 10) << c.robot;
    }
  }
}

// The float margins (float_margins) on the threads backend's float packs, as
// OpenClSolver.FloatAnswersMeetTheFinestToleranceItTakes checks them on
// OpenCL: at the finest tolerances float takes, every converged answer is
// within them by the reference FK; finer ones are bad input in float and
// taken in double.
TEST(ThreadsBackend, FloatAnswersMeetTheFinestToleranceItTakes) {
  test::expect_float_answers_meet_the_finest_tolerance([] { return make_threads_backend(2); });
  SolverOptions o;
  o.precision = Precision::Double;
  o.tolerance_position_mm = 1e-5;
  EXPECT_NO_THROW(Solver(load_catalog_robot("kuka"), o, make_threads_backend(1)));
}

TEST(ThreadsBackend, UnknownInstructionSetIsAnInputError) {
  for (const char* bad : {"bogus", "AVX2", "sse"}) {
    test::ScopedEnv env("EVOIK_THREADS_SIMD", bad);
    EXPECT_THROW(ThreadsBackend(1), InputError) << bad;
  }
  test::ScopedEnv env("EVOIK_THREADS_SIMD", "auto");
  EXPECT_NO_THROW(ThreadsBackend(1));
}

// A configuration the kernels cannot run is refused, as the OpenCL backend
// refuses it (parents 8 of population 4 was taken and indexed past the arrays).
TEST(ThreadsBackend, AConfigurationOutsideTheKernelsIsAnInputError) {
  const RobotModel r = test::robot_named("puma560");
  ThreadsBackend b(1);
  for (const auto& [m, u] : std::vector<std::pair<int, int>>{{4, 8}, {0, 1}, {16, 0}}) {
    KernelConfig c;
    c.population = m;
    c.parents = u;
    EXPECT_THROW(b.configure(r, c), InputError) << "m " << m << ", u " << u;
  }
  KernelConfig c;
  c.population = 4;
  c.parents = 4;
  EXPECT_NO_THROW(b.configure(r, c));
}

TEST(ThreadsBackend, WorkerCountOutsideItsRangeIsAnInputError) {
  for (int bad : {-1, ThreadsBackend::kMaxThreads + 1, 100000}) {
    try {
      ThreadsBackend b(bad);
      ADD_FAILURE() << bad << " workers: no error, " << b.threads() << " workers";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("expected 0 (all cores) to 1024 worker threads, found " + std::to_string(bad)),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(ThreadsBackend(3).threads(), 3);
  EXPECT_GE(ThreadsBackend(0).threads(), 1);
}

// The profile of a solve_batch counts every problem-generation once (the sum
// of the results' generations) and its parts add up to no more than the call.
TEST(Solver, ProfileAccountsForEveryGeneration) {
  const RobotModel r = load_catalog_robot("puma560");
  SolverOptions o;
  o.max_generations = 30;
  Solver solver(r, o, make_threads_backend(2));
  std::vector<ProblemSetup> batch;
  for (int i = 0; i < 40; ++i) batch.push_back({static_cast<std::uint32_t>(i), random_target(r, 900 + i), r.home()});
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0, 0, 0);  // inside the reach sphere, unreachable orientation: to the cap
  batch.push_back({40, far, r.home()});
  const std::vector<Result> res = solver.solve_batch(batch);
  const SolveProfile& p = solver.last_profile();
  long long sum = 0;
  int longest = 0;
  for (const Result& x : res) {
    sum += x.generations;
    longest = std::max(longest, x.generations);
  }
  EXPECT_EQ(p.evaluated, sum);
  EXPECT_EQ(p.generations, longest);
  EXPECT_EQ(p.generations, o.max_generations);
  EXPECT_GT(p.evaluate_s, 0.0);
  EXPECT_GT(p.total_s, 0.0);
  EXPECT_LE(p.load_s + p.evaluate_s + p.select_s + p.gather_s, p.total_s * (1 + 1e-9)) << p.total_s;
  EXPECT_GE(p.load_s + p.evaluate_s + p.select_s + p.gather_s, p.total_s * 0.9) << "the parts cover the call";
  solver.solve(batch[0].target);
  EXPECT_EQ(solver.last_profile().evaluated, solver.last_profile().generations) << "one problem: one per generation";
}

// A time limit ends the problems not converged by then (after at least one
// generation) with their best pose, and leaves the answers of those that
// converge in time as they are without it.
TEST(Solver, TimeLimitEndsWhatHasNotConvergedAndKeepsTheRest) {
  const RobotModel r = load_catalog_robot("puma560");
  std::vector<ProblemSetup> problems;
  std::mt19937_64 rng(7000);
  for (int i = 0; i < 48; ++i) {
    // half from a start near the answer (most converge in one generation), half from home
    const Eigen::VectorXd q = random_joints(r, rng);
    ProblemSetup p;
    p.id = static_cast<std::uint32_t>(i);
    p.target = tool_pose(r, q);
    if (i % 2 == 0) p.start = r.normalized(q + Eigen::VectorXd::Constant(r.dof(), 0.3 * M_PI / 180));
    problems.push_back(p);
  }
  ProblemSetup inside;  // within the reach bound, an orientation the wrist cannot take there: never converges
  inside.id = 48;
  inside.target = Eigen::Isometry3d::Identity();
  problems.push_back(inside);
  ProblemSetup far = inside;  // beyond the reach bound
  far.id = 49;
  far.target.translation() = Eigen::Vector3d(3.0, 0, 0);
  problems.push_back(far);

  SolverOptions free;
  free.max_generations = 300;
  Solver unlimited(r, free, make_threads_backend(2));
  const std::vector<Result> a = unlimited.solve_batch(problems);
  ASSERT_FALSE(a[48].converged());

  // a limit long past: the very same results (1e300 s once overflowed the clock: a deadline already past)
  SolverOptions ample = free, endless_limit = free;
  ample.time_limit_s = 600;
  endless_limit.time_limit_s = 1e300;
  Solver patient(r, ample, make_threads_backend(2)), forever(r, endless_limit, make_threads_backend(2));
  const std::vector<Result> b = patient.solve_batch(problems);
  const std::vector<Result> b2 = forever.solve_batch(problems);
  for (size_t i = 0; i < problems.size(); ++i) EXPECT_EQ(b2[i].joints, a[i].joints) << "problem " << i;
  // a limit over before the first generation ends: exactly one generation
  SolverOptions tiny = free;
  tiny.time_limit_s = 1e-9;
  Solver hasty(r, tiny, make_threads_backend(2));
  const std::vector<Result> c = hasty.solve_batch(problems);
  int in_one = 0;
  for (size_t i = 0; i < problems.size(); ++i) {
    EXPECT_EQ(b[i].status, a[i].status) << "problem " << i;
    EXPECT_EQ(b[i].joints, a[i].joints) << "problem " << i;
    EXPECT_EQ(b[i].generations, a[i].generations) << "problem " << i;
    EXPECT_EQ(c[i].generations, 1) << "problem " << i;
    const bool first = a[i].converged() && a[i].generations == 1;
    in_one += first;
    EXPECT_EQ(c[i].converged(), first) << "problem " << i;
    if (first) {
      EXPECT_EQ(c[i].joints, a[i].joints) << "problem " << i;
      EXPECT_EQ(c[i].position_error_mm, a[i].position_error_mm) << "problem " << i;
    } else {
      EXPECT_EQ(c[i].status, i == 49 ? Status::OutOfReach : Status::TimeLimit) << "problem " << i << ": " << to_string(c[i].status);
      ASSERT_EQ(c[i].joints.size(), r.dof());
      EXPECT_TRUE(r.within_limits(c[i].joints, 1e-9)) << "problem " << i;
      // the best pose is a real pose: the reference FK's error is the one reported
      const double mm = (tool_pose(r, c[i].joints).translation() - problems[i].target.translation()).norm() * 1000;
      EXPECT_NEAR(mm, c[i].position_error_mm, 1e-6 * mm + 1e-6) << "problem " << i;
    }
  }
  std::cout << "[ limit    ] " << in_one << " of " << problems.size() << " converge in the first generation" << std::endl;
  EXPECT_GT(in_one, 0);
  EXPECT_LT(in_one, 48);

  // a target that never converges, a cap it would take minutes to reach: the limit ends it
  SolverOptions endless = free;
  endless.max_generations = 100000000;
  endless.time_limit_s = 0.05;
  Solver bounded(r, endless, make_threads_backend(1));
  const Result d = bounded.solve(inside.target);
  EXPECT_EQ(d.status, Status::TimeLimit);
  EXPECT_GT(d.generations, 1);
  EXPECT_LT(d.generations, endless.max_generations);
  EXPECT_EQ(to_string(d.status), "time-limit");

  // several solutions: those found in time, the answer first
  SolverOptions many = tiny;
  many.solutions = 8;
  Solver several(r, many, make_threads_backend(1));
  for (size_t i = 0; i < 48; ++i) {
    const Result e = several.solve_batch({problems[i]}).front();
    EXPECT_EQ(e.generations, 1);
    EXPECT_EQ(e.converged(), c[i].converged()) << "problem " << i;
    if (e.converged()) {
      ASSERT_EQ(e.solutions.size(), 1u) << "problem " << i << ": one island can converge in one generation here";
      EXPECT_EQ(e.joints, c[i].joints) << "problem " << i;
    }
  }

  // below 1 ns too, as the CLI's --time-limit-ms (the library took 1e-15 s, a deadline that rounds to now)
  for (double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity(), 1e-10, 1e-300}) {
    SolverOptions o;
    o.time_limit_s = bad;
    EXPECT_THROW(o.validate(), InputError) << bad;
    Solver s(load_robot("puma560"), SolverOptions{}, make_threads_backend(1));
    EXPECT_THROW(s.set_time_limit(bad), InputError) << bad;
    EXPECT_EQ(s.options().time_limit_s, 0) << "a refused limit leaves the solver as it was";
  }
}

// A child whose error lies a hair past the tolerance is not converged: the
// backend's errors are floats, and one once rounded onto the tolerance and
// counted. Each target is solved again with the tolerance just under its
// answer's error (the same children, generation for generation, until then):
// that child no longer converges, and whatever does meets the tolerance by
// the reference FK, which the errors reported are. Answers within 1e-5 mm
// are left out: there the kernel's double FK and the reference's, which round
// positions differently by about 1e-13 mm (1e-16 of the arm), disagree by more
// than the solver's float margin (FLT_EPSILON of the tolerance) on which side
// of a tolerance 1e-12 under the error the answer lies.
TEST(Solver, AnErrorAHairPastTheToleranceDoesNotConverge) {
  const RobotModel r = load_catalog_robot("puma560");
  std::mt19937_64 rng(7200);
  SolverOptions o;
  Solver loose(r, o, make_threads_backend(1));
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d target = tool_pose(r, random_joints(r, rng));
    const Result a = loose.solve(target);
    ASSERT_TRUE(test::solved(r, a, target, o)) << "target " << i;
    if (a.generations == 0 || a.position_error_mm < 1e-5) continue;
    // just under the answer's true error (its double, reference FK's): the float it is handed over as may round
    // onto or below that tolerance
    const double truth = pose_errors(tool_pose(r, a.joints), target, o.orientation).first;
    SolverOptions tight = o;
    tight.tolerance_position_mm = truth * (1 - 1e-12);
    const Result b = Solver(r, tight, make_threads_backend(1)).solve(target);
    ++checked;
    if (b.converged()) {
      EXPECT_TRUE(test::solved(r, b, target, tight)) << "target " << i << ", tolerance " << tight.tolerance_position_mm;
    }
  }
  EXPECT_GT(checked, 150);  // (196 of the 200)
}

// A stop check ends a call where it says stop: after the generation in
// progress (problems that converged first keep their very answers; the
// others end Stopped with their best pose, a real pose), or before anything
// is evaluated (every problem its start, generations 0, its errors by the
// reference FK). It is asked once before the problems go to the backend and
// once after each generation, in the calling thread.
TEST(Solver, AStopCheckEndsTheCallWhereItSaysStop) {
  const RobotModel r = load_catalog_robot("puma560");
  std::vector<ProblemSetup> problems;
  std::mt19937_64 rng(7100);
  for (int i = 0; i < 40; ++i) {
    ProblemSetup p;
    p.id = static_cast<std::uint32_t>(i);
    p.target = tool_pose(r, random_joints(r, rng));
    problems.push_back(p);
  }
  ProblemSetup far;  // beyond the reach bound: OutOfReach, stopped or not
  far.id = 40;
  far.target.setIdentity();
  far.target.translation() = Eigen::Vector3d(3.0, 0, 0);
  problems.push_back(far);
  ProblemSetup there;  // a start that meets its target: its answer in generation 0, stop or not
  there.id = 41;
  there.start = random_joints(r, rng);
  there.target = tool_pose(r, there.start);
  problems.push_back(there);
  SolverOptions o;
  o.max_generations = 300;
  Solver plain(r, o, make_threads_backend(2));
  const std::vector<Result> a = plain.solve_batch(problems);
  int longest = 0;
  for (size_t i = 0; i + 2 < problems.size(); ++i) longest = std::max(longest, a[i].generations);
  ASSERT_GE(longest, 3) << "some problem needs a few generations";
  ASSERT_EQ(a.back().generations, 0);

  for (int after : {0, 1, 2}) {
    // the check's first call is before anything is evaluated; call k + 1 comes after generation k
    int asked = 0;
    Solver stopping(r, o, make_threads_backend(2));
    stopping.set_stop_check([&] { return asked++ >= after; });
    const std::vector<Result> b = stopping.solve_batch(problems);
    EXPECT_EQ(asked, after + 1) << "stop after " << after << " generations: asked once per generation and once before";
    for (size_t i = 0; i < problems.size(); ++i) {
      const std::string what = "stop after " + std::to_string(after) + " generations, problem " + std::to_string(i);
      if (a[i].converged() && a[i].generations <= after) {
        EXPECT_EQ(b[i].status, Status::Converged) << what;
        EXPECT_EQ(b[i].joints, a[i].joints) << what;
        EXPECT_EQ(b[i].generations, a[i].generations) << what;
        EXPECT_EQ(b[i].position_error_mm, a[i].position_error_mm) << what;
        continue;
      }
      EXPECT_EQ(b[i].status, i == 40 ? Status::OutOfReach : Status::Stopped) << what << ": " << to_string(b[i].status);
      EXPECT_EQ(b[i].generations, after) << what;
      ASSERT_EQ(b[i].joints.size(), r.dof()) << what;
      EXPECT_TRUE(r.within_limits(b[i].joints, 1e-9)) << what;
      if (after == 0) {
        EXPECT_EQ(b[i].joints, r.normalized(problems[i].start.size() ? problems[i].start : r.home())) << what;
      }
      // the best pose is a real pose: the reference FK's errors are the ones reported
      const Eigen::Isometry3d T = tool_pose(r, b[i].joints);
      const double mm = (T.translation() - problems[i].target.translation()).norm() * 1000;
      EXPECT_NEAR(mm, b[i].position_error_mm, 1e-6 * mm + 1e-6) << what;
      const double deg = test::reference_orientation_error_deg(T, problems[i].target, Orientation::Full);
      EXPECT_NEAR(deg, b[i].orientation_error_deg, 1e-6 * deg + 1e-6) << what;
    }
  }
  EXPECT_EQ(to_string(Status::Stopped), "stopped");

  // several solutions: a stop keeps the ones found, the answer first
  SolverOptions many = o;
  many.solutions = 8;
  Solver several(r, many, make_threads_backend(1));
  const Result full = several.solve(problems[1].target);
  ASSERT_TRUE(full.converged());
  ASSERT_GT(full.solutions.size(), 1u);
  // stopped the generation before the second solution was found: the first alone
  const int stop_at = full.solutions[1].generation - 1;
  ASSERT_GE(stop_at, full.solutions[0].generation);
  int asked = 0;
  several.set_stop_check([&] { return asked++ >= stop_at; });
  const Result cut = several.solve(problems[1].target);
  ASSERT_TRUE(cut.converged());
  EXPECT_EQ(cut.generations, stop_at);
  ASSERT_EQ(cut.solutions.size(), 1u);
  EXPECT_EQ(cut.joints, full.joints);
  several.set_stop_check({});  // none: the full search again
  EXPECT_EQ(several.solve(problems[1].target).solutions.size(), full.solutions.size());
}

// Several solutions: each meets the target by the reference FK and the
// limits, no two are within the separation of each other, the first is the
// single-solution answer, and the same seed gives the same list on any
// thread count. A Puma 560 has 8 arm and wrist branches (more with its
// joint 6 range of more than a turn).
TEST(Solver, SeveralDistinctSolutions) {
  for (const char* name : {"puma560", "kuka", "pa10-7c", "scara"}) {
    const RobotModel r = load_catalog_robot(name);
    SolverOptions one;
    SolverOptions many;
    many.solutions = 8;
    Solver single(r, one, make_threads_backend(1));
    Solver multi(r, many, make_threads_backend(1));
    Solver multi2(r, many, make_threads_backend(2));
    int total = 0;
    for (int i = 0; i < 6; ++i) {
      const Eigen::Isometry3d target = random_target(r, 4000 + i);
      const Result a = single.solve(target);
      const Result b = multi.solve(target);
      ASSERT_TRUE(solved(r, b, target, many)) << name << " target " << i;
      ASSERT_FALSE(b.solutions.empty());
      EXPECT_LE(b.solutions.size(), 8u);
      EXPECT_EQ(b.solutions.front().joints, b.joints);
      EXPECT_EQ(b.joints, a.joints) << name << " target " << i << ": the first is the single answer";
      ASSERT_EQ(a.solutions.size(), 1u);
      EXPECT_EQ(a.solutions.front().joints, a.joints);
      for (size_t k = 0; k < b.solutions.size(); ++k) {
        Result one_of = b;
        one_of.joints = b.solutions[k].joints;
        one_of.position_error_mm = b.solutions[k].position_error_mm;
        one_of.orientation_error_deg = b.solutions[k].orientation_error_deg;
        EXPECT_TRUE(solved(r, one_of, target, many)) << name << " target " << i << " solution " << k;
        EXPECT_LE(b.solutions[k].generation, b.generations);
        for (size_t l = 0; l < k; ++l) {
          double far = 0;
          for (int j = 0; j < r.dof(); ++j) {
            double d = b.solutions[k].joints[j] - b.solutions[l].joints[j];
            if (r.joint(j).type == JointType::Revolute) {
              if (!r.joint(j).limited) d = std::remainder(d, 2 * M_PI);
              d *= 180 / M_PI;
            } else {
              d *= 1000;
            }
            far = std::max(far, std::abs(d));
          }
          EXPECT_GE(far, many.solution_separation) << name << " target " << i << ": solutions " << l << " and " << k;
        }
      }
      const Result c = multi2.solve(target);
      ASSERT_EQ(c.solutions.size(), b.solutions.size()) << name << " target " << i;
      for (size_t k = 0; k < b.solutions.size(); ++k) EXPECT_EQ(c.solutions[k].joints, b.solutions[k].joints);
      total += static_cast<int>(b.solutions.size());
    }
    EXPECT_GE(total, 6 * 2) << name << ": at least two branches per target on average";
  }
  // unreachable: no solutions
  SolverOptions many;
  many.solutions = 4;
  many.max_generations = 60;
  const RobotModel r = load_catalog_robot("puma560");
  Solver multi(r, many, make_threads_backend(1));
  Eigen::Isometry3d inside = Eigen::Isometry3d::Identity();
  const Result u = multi.solve(inside);
  EXPECT_FALSE(u.converged());
  EXPECT_TRUE(u.solutions.empty());
  EXPECT_EQ(u.joints.size(), r.dof());
  many.solutions = 65;
  EXPECT_THROW(many.validate(), InputError);
}

// However many are asked, no more solutions than the arm has branches: a Puma
// (and a UR5) has at most 8 (shoulder, elbow, wrist; turns of a joint are one
// solution), a Scara 2 (its elbow). Near a singularity the answers within the
// tolerances spread over degrees along one configuration: a review's Puma
// target, whose wrist sits at q5 = 3.5 deg, listed 18 "distinct" solutions
// (eleven with q4 from 44 to 57 deg), and Scara targets up to 7.
TEST(Solver, NoMoreSolutionsThanTheArmHasBranches) {
  const Eigen::Isometry3d near_wrist_singularity =
      pose_from_xyz_zyx(Eigen::Vector3d(-0.280, 0.360, 0.700), Eigen::Vector3d(30, 15, -60) * (M_PI / 180));
  for (const auto& [name, branches] : {std::pair<const char*, std::size_t>{"puma560", 8}, {"ur5", 8}, {"scara", 2}}) {
    const RobotModel r = load_catalog_robot(name);
    SolverOptions many;
    many.solutions = 64;
    many.solution_generations = 300;
    Solver solver(r, many, make_threads_backend(1));
    std::vector<Eigen::Isometry3d> targets;
    for (int i = 0; i < 5; ++i) targets.push_back(random_target(r, 7100 + i));
    if (std::string(name) == "puma560") targets.push_back(near_wrist_singularity);
    std::size_t most = 0;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const Result res = solver.solve(targets[i], {}, static_cast<std::uint32_t>(i));
      ASSERT_TRUE(res.converged()) << name << " target " << i;
      EXPECT_LE(res.solutions.size(), branches) << name << " target " << i << ": " << res.solutions.size() << " solutions";
      most = std::max(most, res.solutions.size());
    }
    EXPECT_GE(most, std::min<std::size_t>(branches, 4)) << name << ": the search still finds the branches";
  }
}

// SolutionOrder::Nearest: the same solutions, ordered by distance to the start, and
// the answer is the nearest of them.
TEST(Solver, NearestSolutionFirst) {
  const RobotModel r = load_catalog_robot("kuka");
  SolverOptions found, nearest;
  found.solutions = nearest.solutions = 8;
  nearest.order = SolutionOrder::Nearest;
  Solver a(r, found, make_threads_backend(1));
  Solver b(r, nearest, make_threads_backend(1));
  std::mt19937_64 rng(31);
  int ran = 0;
  for (int i = 0; i < 5; ++i) {
    const Eigen::VectorXd q = random_joints(r, rng);
    const Eigen::Isometry3d target = tool_pose(r, q);
    Eigen::VectorXd start = q;  // near one of the solutions
    for (int j = 0; j < r.dof(); ++j) start[j] += 0.05;
    start = r.normalized(start);
    if (!r.within_limits(start, 0)) continue;
    ++ran;
    const Result x = a.solve(target, start), y = b.solve(target, start);
    ASSERT_TRUE(y.converged()) << i;
    ASSERT_EQ(x.solutions.size(), y.solutions.size()) << i;
    const auto distance = [&](const Eigen::VectorXd& s) {
      Eigen::VectorXd d = s - start;
      for (int j = 0; j < r.dof(); ++j) d[j] *= 180 / M_PI;  // all revolute, limited
      return d.norm();
    };
    for (size_t k = 1; k < y.solutions.size(); ++k)
      EXPECT_LE(distance(y.solutions[k - 1].joints), distance(y.solutions[k].joints)) << i << ": " << k;
    for (const Solution& s : x.solutions) EXPECT_LE(distance(y.joints), distance(s.joints)) << i;
    EXPECT_EQ(y.joints, y.solutions.front().joints);
    EXPECT_EQ(y.position_error_mm, y.solutions.front().position_error_mm);
    // every solution of one order is in the other: the same, or (Nearest) an answer of the same configuration, a
    // spread of the tolerances apart, no farther from the start
    for (const Solution& s : x.solutions) {
      bool in = false;
      for (const Solution& t : y.solutions) {
        double far = 0;
        for (int j = 0; j < r.dof(); ++j) far = std::max(far, std::abs(std::remainder(t.joints[j] - s.joints[j], 2 * M_PI)) * 180 / M_PI);
        in = in || s.joints == t.joints || (far < 10 && distance(t.joints) <= distance(s.joints));
      }
      EXPECT_TRUE(in) << i << ": " << s.joints.transpose() * 180 / M_PI << " at " << distance(s.joints) << [&] {
        std::ostringstream o;
        for (const Solution& t : y.solutions) o << "\n  " << t.joints.transpose() * 180 / M_PI << " at " << distance(t.joints);
        return o.str();
      }();
    }
    EXPECT_LT(distance(y.joints), 20.0) << i << ": the branch the start is on";
  }
  EXPECT_GE(ran, 3);
}

// Nearest keeps, of the answers along one configuration, one nearer the start only by more than the separation:
// nearer by less is the tolerances' noise, and keeping it traded accuracy for nothing (a review: these Scara answers
// came 0.12-0.93 mm off, where the first found was 0.000 mm off).
TEST(Solver, NearestKeepsNoLessAccurateAnswerForNoise) {
  const RobotModel r = load_catalog_robot("scara");
  SolverOptions o;
  o.solutions = 16;
  o.order = SolutionOrder::Nearest;
  Solver solver(r, o, make_threads_backend(1));
  const Eigen::Isometry3d target =
      pose_from_xyz_zyx(Eigen::Vector3d(0.3362134, 0.4538924, -0.0645), Eigen::Vector3d(60, 0, 180) * (M_PI / 180));
  Eigen::VectorXd start(4);
  start << 100 * M_PI / 180, -100 * M_PI / 180, -0.3, 300 * M_PI / 180;
  for (std::uint32_t id = 0; id < 8; ++id) {
    const Result res = solver.solve(target, start, id);
    ASSERT_TRUE(res.converged()) << id;
    EXPECT_LT(res.position_error_mm, 0.05) << "problem " << id;
  }
}

// SolutionOrder::Manipulability and ::Isotropy: the solutions found, listed
// by the measure (recomputed here from det(J J^T) and the eigenvalues of
// J J^T), largest first; the answer is the first.
TEST(Solver, SolutionsByManipulabilityAndIsotropy) {
  const RobotModel r = load_catalog_robot("puma560");
  SolverOptions found;
  found.solutions = 8;
  SolverOptions manip = found, iso = found;
  manip.order = SolutionOrder::Manipulability;
  iso.order = SolutionOrder::Isotropy;
  Solver a(r, found, make_threads_backend(1)), b(r, manip, make_threads_backend(1)), c(r, iso, make_threads_backend(1));
  const auto gram = [&](const Eigen::VectorXd& q) {
    const Eigen::MatrixXd J = geometric_jacobian(r, q);
    return Eigen::MatrixXd(J * J.transpose());
  };
  const auto yoshikawa = [&](const Eigen::VectorXd& q) { return std::sqrt(std::max(0.0, gram(q).determinant())); };
  const auto inverse_condition = [&](const Eigen::VectorXd& q) {
    const Eigen::VectorXd l = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram(q)).eigenvalues();
    return std::sqrt(std::max(0.0, l[0]) / l[5]);
  };
  std::mt19937_64 rng(61);
  int reordered = 0;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Isometry3d target = tool_pose(r, random_joints(r, rng));
    const Result x = a.solve(target), y = b.solve(target), z = c.solve(target);
    ASSERT_TRUE(x.converged() && y.converged() && z.converged()) << i;
    ASSERT_EQ(x.solutions.size(), y.solutions.size()) << i;
    ASSERT_EQ(x.solutions.size(), z.solutions.size()) << i;
    for (size_t k = 1; k < y.solutions.size(); ++k) {
      // (measures within 0.1 % of a run's largest tie: listed in the order found)
      EXPECT_GE(yoshikawa(y.solutions[k - 1].joints), yoshikawa(y.solutions[k].joints) * (1 - 2e-3)) << i << ": " << k;
      EXPECT_GE(inverse_condition(z.solutions[k - 1].joints), inverse_condition(z.solutions[k].joints) * (1 - 2e-3)) << i << ": " << k;
    }
    EXPECT_EQ(y.joints, y.solutions.front().joints);
    EXPECT_EQ(z.joints, z.solutions.front().joints);
    EXPECT_EQ(y.orientation_error_deg, y.solutions.front().orientation_error_deg);
    for (const Solution& s : x.solutions) {  // the same solutions, reordered
      bool in_y = false, in_z = false;
      for (const Solution& t : y.solutions) in_y = in_y || s.joints == t.joints;
      for (const Solution& t : z.solutions) in_z = in_z || s.joints == t.joints;
      EXPECT_TRUE(in_y && in_z) << i;
    }
    reordered += x.joints != y.joints;
  }
  EXPECT_GT(reordered, 0) << "the first found is not always the most manipulable";
  // ties: the Scara's measure depends on |sin q2| alone, the same for both elbows, so every solution ties
  // and the order found stays (rounding once ranked them); q4 a turn apart is no other solution
  const RobotModel scara = load_catalog_robot("scara");
  SolverOptions sf;
  sf.solutions = 8;
  SolverOptions sm = sf;
  sm.order = SolutionOrder::Manipulability;
  Solver fs(scara, sf, make_threads_backend(1)), ms(scara, sm, make_threads_backend(1));
  const Eigen::Isometry3d st =
      tool_pose(scara, (Eigen::VectorXd(4) << 30 * M_PI / 180, 40 * M_PI / 180, -0.05, 20 * M_PI / 180).finished());
  const Result f = fs.solve(st), g = ms.solve(st);
  ASSERT_EQ(f.solutions.size(), 2u);
  ASSERT_EQ(f.solutions.size(), g.solutions.size());
  for (size_t k = 0; k < f.solutions.size(); ++k) EXPECT_EQ(f.solutions[k].joints, g.solutions[k].joints) << k;
  EXPECT_EQ(to_string(SolutionOrder::Isotropy), "isotropy");
  EXPECT_EQ(solution_order_from_string("manipulability"), SolutionOrder::Manipulability);
  EXPECT_THROW(solution_order_from_string("best"), InputError);
}

// A large batch (4096 problems or more) is checked on the backend's threads
// (ranges of problems at once): the error still names the first problem at fault in the batch's
// order, with its first fault (start before target), whichever range a
// worker reaches first; and a failed batch leaves the solver usable.
TEST(Solver, ABatchCheckedOnSeveralThreadsNamesItsFirstFault) {
  const RobotModel r = load_catalog_robot("puma560");
  Solver solver(r, SolverOptions{}, make_threads_backend(2));
  const Eigen::Isometry3d good = random_target(r, 12);
  Eigen::Isometry3d sheared = good;
  sheared.matrix()(0, 1) += 0.7;
  std::vector<ProblemSetup> batch;
  for (int i = 0; i < 5000; ++i) batch.push_back({static_cast<std::uint32_t>(5000 + i), good, r.home()});
  batch[2700].start = Eigen::VectorXd::Zero(5);  // in the second worker's half
  batch[300].target = sheared;
  batch[300].start = Eigen::VectorXd::Zero(4);  // both wrong: the start is named
  batch[4999].target = sheared;
  for (int k = 0; k < 5; ++k) {
    try {
      solver.solve_batch(batch);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "problem 300 (id 5300): start: expected 6 joint values, got 4");
    }
  }
  batch[300].start = r.home();
  try {
    solver.solve_batch(batch);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("problem 300 (id 5300): target: expected a rotation"), std::string::npos) << e.what();
  }
  batch[300].target = batch[4999].target = good;
  batch[2700].start = r.home();
  const std::vector<Result> results = solver.solve_batch(batch);
  ASSERT_EQ(results.size(), batch.size());
  EXPECT_TRUE(test::solved(r, results[300], good, SolverOptions{}));
}

// Bad input through the API: a target that is no rigid pose, fitness weights
// that are not finite, a problem of a batch (named), a moved-from solver.
TEST(Solver, ApiMisuseIsAClearError) {
  const RobotModel r = load_catalog_robot("puma560");
  Solver solver(r, SolverOptions{}, make_threads_backend(1));
  const Eigen::Isometry3d good = random_target(r, 12);
  for (const char* kind : {"sheared", "scaled", "mirrored"}) {
    Eigen::Isometry3d t = good;
    if (kind == std::string("sheared")) t.matrix()(0, 1) += 0.7;
    if (kind == std::string("scaled")) t.linear() *= 2;
    if (kind == std::string("mirrored")) t.linear() *= -1;
    try {
      solver.solve(t);
      ADD_FAILURE() << kind << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("target: expected a rotation (orthonormal, determinant +1)"), std::string::npos) << e.what();
    }
  }
  // a 4x4 pose transposed (row-major storage read as column-major): R^T is a rotation, and the translation sits in
  // the bottom row, which nothing read (it was solved as a target at the origin, 292 mm off at the cap: a review)
  const Eigen::Isometry3d transposed(Eigen::Matrix4d(good.matrix().transpose()));
  EXPECT_NE(target_problem(transposed).find("expected a bottom row of (0, 0, 0, 1), found ("), std::string::npos)
      << target_problem(transposed);
  EXPECT_NE(target_problem(transposed).find("): a transposed matrix (row-major storage read as column-major)?"), std::string::npos)
      << target_problem(transposed);
  try {
    solver.solve(transposed);
    ADD_FAILURE() << "a transposed pose: no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("target: expected a bottom row of (0, 0, 0, 1)"), std::string::npos) << e.what();
  }
  Eigen::Isometry3d rounded = good;
  rounded.matrix()(3, 0) = 1e-12;  // rounding is no error
  EXPECT_EQ(target_problem(rounded), "");
  rounded.matrix()(3, 3) = 1 + 2e-9;  // past it: shown as it is (it read "found (0, 0, 0, 1)")
  EXPECT_EQ(target_problem(rounded), "expected a bottom row of (0, 0, 0, 1), found (1e-12, 0, 0, 1.000000002)");
  rounded.matrix()(3, 3) = 0;
  EXPECT_EQ(target_problem(rounded), "expected a bottom row of (0, 0, 0, 1), found (1e-12, 0, 0, 0)");
  std::vector<ProblemSetup> batch{{5, good, r.home()}, {9, good, Eigen::VectorXd::Zero(5)}};
  try {
    solver.solve_batch(batch);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("problem 1 (id 9): start: expected 6 joint values, got 5"), std::string::npos) << e.what();
  }
  batch[1].start = r.home();
  batch[1].start[2] = std::nan("");
  EXPECT_THROW(solver.solve_batch(batch), InputError);
  for (double w : {std::numeric_limits<double>::infinity(), 1e308}) {
    SolverOptions o;
    o.weight_position = w;
    EXPECT_THROW(o.validate(), InputError) << w;
  }
  Solver moved = std::move(solver);
  EXPECT_TRUE(moved.solve(good).converged());
  EXPECT_THROW(solver.solve(good), Error);
  EXPECT_THROW(solver.robot(), Error);
}

// A batch whose population the system will not allocate (bad_alloc) leaves
// the solver usable: the next batch gets buffers of its own (the size of the
// freed ones was kept, and the next solve wrote through a null pointer).
TEST(ThreadsBackend, AFailedAllocationLeavesTheSolverUsable) {
  if (test::kSanitizerRuntime) GTEST_SKIP() << "a sanitizer's operator new aborts where the system refuses, never throws bad_alloc";
  std::string snake = "name: snake32\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n";
  for (int i = 0; i < kMaxJoints; ++i) snake += "  - {type: revolute, a: 40, alpha: 90, d: 0, theta: 0, min: -120, max: 120}\n";
  const RobotModel r = parse_robot_yaml(snake, "test:snake32");
  SolverOptions o;
  o.population = 4096;
  o.max_generations = 2;
  Solver solver(r, o, make_threads_backend(1));
  const Eigen::Isometry3d target = random_target(r, 3);
  const std::vector<ProblemSetup> some(20, ProblemSetup{0, target, r.home()});
  EXPECT_EQ(solver.solve_batch(some).size(), 20u);  // buffers for 20 problems
  // 60,000 problems x 4096 children x 32 joints x 2 buffers: 126 GB of doubles, more than a machine here has
  const std::vector<ProblemSetup> huge(60000, ProblemSetup{0, target, r.home()});
  bool refused = false;
  try {
    solver.solve_batch(huge);
  } catch (const std::bad_alloc&) {
    refused = true;
  }
  if (!refused) GTEST_SKIP() << "the system allocated 126 GB (overcommit): nothing to test";
  EXPECT_EQ(solver.solve(target).joints.size(), kMaxJoints);  // fits the 20 problems' size, freed
  EXPECT_EQ(solver.solve_batch(some).size(), 20u);
}

// Robots far larger than an arm (the Puma's lengths times 10^5: 97 km of
// reach, within the files' bound) solve as the arm does: the kernels work in
// a length unit of a tenth of a 100 km reach there. In millimetres the damping
// floor, 1e-9 trace(A), outweighed the orientation rows, and 0 of 50 targets
// converged (18 of 50 at 10^4).
TEST(Solver, RobotsOfKilometresSolveAsArmsDo) {
  const RobotModel huge = test::scaled(load_catalog_robot("puma560"), 1e5);
  SolverOptions o;
  o.max_generations = 300;
  Solver solver(huge, o, make_threads_backend(2));
  std::vector<ProblemSetup> batch;
  for (int i = 0; i < 30; ++i) batch.push_back({static_cast<std::uint32_t>(i), random_target(huge, 4000 + i), huge.home()});
  const std::vector<Result> res = solver.solve_batch(batch);
  for (size_t i = 0; i < res.size(); ++i) EXPECT_TRUE(solved(huge, res[i], batch[i].target, o)) << "target " << i;
}

// Robots far smaller than an arm (the Puma's lengths times 10^-6: 1 um of
// reach) solve as the arm does too, at 1 % of their reach: the kernels work in
// a length unit of a tenth of a 10 mm reach there. In millimetres the
// orientation rows outweighed the position rows in the damping floor, and 0 of
// 30 targets converged (7 of 100 on three links of 1 um). Double and float.
TEST(Solver, RobotsOfMicrometresSolveAsArmsDo) {
  const RobotModel tiny = test::scaled(load_catalog_robot("puma560"), 1e-6);
  std::vector<ProblemSetup> batch;
  for (int i = 0; i < 30; ++i) batch.push_back({static_cast<std::uint32_t>(i), random_target(tiny, 5000 + i), tiny.home()});
  for (Precision precision : {Precision::Double, Precision::Float}) {
    SolverOptions o;
    o.precision = precision;
    o.max_generations = 300;
    o.tolerance_position_mm = 1e-5;
    Solver solver(tiny, o, make_threads_backend(2));
    const std::vector<Result> res = solver.solve_batch(batch);
    for (size_t i = 0; i < res.size(); ++i)
      EXPECT_TRUE(solved(tiny, res[i], batch[i].target, o)) << (precision == Precision::Float ? "float" : "double") << " target " << i;
  }
}

// A boom: a prismatic joint without limits between revolute joints, its
// targets tens of metres out. Marquardt's per-row damping once damped the
// steps only the prismatic joint can take (its column 1 mm per mm against
// the revolute ones' 870 mm per degree at 50 m) to nothing: from home, and
// even from 100 mm off the answer, targets stayed 6 mm off for 1000
// generations (15 of 60 converged), where limits of +-100 m (another kernel
// length unit) converged in 15. evk_prismatic_scale puts the prismatic
// columns at the revolute ones' scale.
TEST(Solver, AnUnlimitedPrismaticBoomReachesTargetsFarOut) {
  const RobotModel r = parse_robot_yaml(
      "name: boom\nconvention: modified\nunits: {length: m, angle: rad}\njoints:\n"
      "  - {type: revolute, a: 0, alpha: 0, d: 0.3, theta: 0.2}\n"
      "  - {type: prismatic, a: 0.1, alpha: -1.5707963267948966, d: 0.1, theta: 0.3}\n"
      "  - {type: revolute, a: 0.4, alpha: 0, d: 0, theta: 0, min: -2, max: 2.5}\n"
      "  - {type: revolute, a: 0.05, alpha: 1.5707963267948966, d: 0.3, theta: 0}\n"
      "  - {type: revolute, a: 0, alpha: -1.5707963267948966, d: 0, theta: 0, min: -3, max: 3}\n"
      "  - {type: revolute, a: 0, alpha: 1.5707963267948966, d: 0.1, theta: 0.1}\n",
      "boom");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ProblemSetup> batch;
  for (int i = 0; i < 60; ++i) {
    Eigen::VectorXd q = test::random_joints(r, rng);
    q[1] = (unit(rng) < 0.5 ? -1.0 : 1.0) * (1.0 + 99.0 * unit(rng));  // 1 to 100 m out, either way
    batch.push_back({static_cast<std::uint32_t>(i), tool_pose(r, q), r.home()});
  }
  Eigen::VectorXd near = r.home();  // 100 mm off the answer of the helper's target
  near << 0.5, 49.9, 0.5, 0.5, 0.5, 0.5;
  Eigen::VectorXd answer = near;
  answer[1] = 50.0;
  batch.push_back({60, tool_pose(r, answer), near});
  for (Precision precision : {Precision::Double, Precision::Float}) {
    SolverOptions o;
    o.precision = precision;
    const std::vector<Result> res = Solver(r, o, make_threads_backend(2)).solve_batch(batch);
    double generations = 0;
    for (size_t i = 0; i < batch.size(); ++i) {
      if (res[i].status == Status::Converged) {
        EXPECT_TRUE(test::solved(r, res[i], batch[i].target, o, 1e-6)) << "target " << i;
      }
      EXPECT_EQ(res[i].status, Status::Converged) << "target " << i << " (" << (precision == Precision::Float ? "float" : "double")
                                                  << "): " << res[i].position_error_mm << " mm off";
      generations += res[i].generations;
    }
    EXPECT_EQ(res.back().status, Status::Converged);
    EXPECT_LE(res.back().generations, 5) << "100 mm off the answer";
    EXPECT_LE(generations / static_cast<double>(batch.size()), 20.0);
  }
}

TEST(Solver, ChainsOfOneAndThirtyTwoJoints) {
  // The smallest and the largest chains a robot file may describe.
  std::string snake = "name: snake32\nconvention: standard\nunits: {length: mm, angle: deg}\njoints:\n";
  for (int i = 0; i < kMaxJoints; ++i)
    snake += std::string("  - {type: revolute, a: 40, alpha: ") + (i % 2 ? "90" : "-90") + ", d: 0, theta: 0, min: -120, max: 120}\n";
  const RobotModel r32 = parse_robot_yaml(snake, "test:snake32");
  const RobotModel r1 = parse_robot_yaml(
      "name: one\nconvention: modified\nunits: {length: m, angle: rad}\n"
      "joints:\n  - {type: prismatic, a: 0.1, alpha: 0.3, d: 0, theta: 0, min: 0, max: 1}\n",
      "test:one");
  SolverOptions o;
  for (const RobotModel* r : {&r32, &r1}) {
    Solver solver(*r, o, make_threads_backend(2));
    for (int i = 0; i < 5; ++i) {
      const Eigen::Isometry3d target = random_target(*r, 1000 + i);
      EXPECT_TRUE(solved(*r, solver.solve(target), target, o)) << r->name() << " target " << i;
    }
  }
}

}  // namespace
}  // namespace evoik
