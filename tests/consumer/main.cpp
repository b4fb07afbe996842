// Uses only the installed headers and library: a catalog robot, its FK, and a
// solve back to the same pose with the threads backend. Prints "ok".
#include <evoik/kinematics.hpp>
#include <evoik/robot_file.hpp>
#include <evoik/solver.hpp>
#include <evoik/version.hpp>

#include <cstdio>
#include <vector>

// the headers are C++17: evoik::evoik says so (cxx_std_17), over this project's CMAKE_CXX_STANDARD 14
static_assert(__cplusplus >= 201703L, "evoik::evoik did not give its C++17 to a C++14 consumer");

// the installed version header (configured, not in the source tree's include folder)
static_assert(EVOIK_VERSION == EVOIK_VERSION_MAJOR * 10000 + EVOIK_VERSION_MINOR * 100 + EVOIK_VERSION_PATCH && EVOIK_VERSION >= 100,
              "evoik/version.hpp");

int main() {
  const evoik::RobotModel robot = evoik::load_robot("puma560");
  Eigen::VectorXd q(6);
  q << 0.3, -0.8, 0.9, 0.2, 0.7, -0.4;
  const Eigen::Isometry3d target = evoik::tool_pose(robot, q);

  evoik::SolverOptions options;
  options.seed = 1;
  evoik::Solver solver(robot, options, evoik::make_threads_backend(1));
  const evoik::Result result = solver.solve(target);
  if (!result.converged()) {
    std::printf("not converged: %.3f mm, %.3f deg after %d generations\n", result.position_error_mm,
                result.orientation_error_deg, result.generations);
    return 1;
  }
  const double error_mm = (evoik::tool_pose(robot, result.joints).translation() - target.translation()).norm() * 1000.0;
  if (!(error_mm <= 1.0 * 1.01)) {
    std::printf("solution misses the target by %.3f mm\n", error_mm);
    return 1;
  }
  // a batch: ProblemSetup crosses into the library by value (built with AVX, Eigen once laid it out otherwise)
  const std::vector<evoik::ProblemSetup> batch = {{7, target, robot.home()}, {8, target, q}};
  const std::vector<evoik::Result> results = solver.solve_batch(batch);
  if (results.size() != 2 || !results[0].converged() || !results[1].converged() || results[1].generations != 0) {
    std::printf("the batch of two: %zu results\n", results.size());
    return 1;
  }
  std::printf("ok\n");
  return 0;
}
