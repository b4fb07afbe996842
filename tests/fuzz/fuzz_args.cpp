// Harness args: the input is one command-line value after its first
// byte, which says what it is given as:
//   bits 0-1: the robot (fuzz_checks.hpp: robot_for)
//   bits 2-3: the flag: 0 --target (solve), 1 --target of a position only
//             (solve --orientation none: x,y,z taken too), 2 --joints / --start
//             (parse_joints), 3 --box (reach: parse_list of 6)
//   bits 4-5: --rotation (zyx, quat-xyzw, quat-wxyz; 3 is zyx)
//   bit 6:    --ignore-limits
// The value ends at a NUL byte, as an argument does. Bad input is an
// InputError "--FLAG: expected ..."; an accepted target must be one the solver
// takes (finite, a rotation, within 1e6 m) and read back from the values the
// CLI prints for it; accepted joints must lie within the limits.
#include <sstream>
#include <string>

#include "cli/cli_common.hpp"
#include "cli/csv_rows.hpp"
#include "fuzz_checks.hpp"

namespace {

using namespace evoik;
using namespace evoik::cli;
using namespace evoik::fuzz;

}  // namespace

EVOIK_FUZZ_TARGET(args) {
  if (size == 0) return 0;
  const unsigned mode = data[0];
  const RobotModel& robot = robot_for(mode & 3);
  const unsigned flag = mode >> 2 & 3;
  const PoseColumns columns{(mode >> 4 & 3) == 1 ? Rotation::QuatXyzw : (mode >> 4 & 3) == 2 ? Rotation::QuatWxyz : Rotation::Zyx};
  const bool ignore_limits = mode >> 6 & 1;
  std::string value(reinterpret_cast<const char*>(data) + 1, size - 1);
  value = value.substr(0, value.find('\0'));
  if (flag <= 1) {
    Eigen::Isometry3d T;
    if (!expect_input_error([&] { T = parse_target(robot, "--target", value, flag == 1, columns); }, "--target: ")) return 0;
    check_pose(T, "--target");
    check(target_problem(T).empty(), "--target accepted, but " + target_problem(T));
    // printed as solve --json prints the pose (pose_values, shortest digits) and given again
    std::ostringstream again;
    const std::vector<double> v = pose_values(robot, T, columns);
    for (size_t i = 0; i < v.size(); ++i) again << (i ? "," : "") << Exact{v[i]};
    Eigen::Isometry3d U;
    if (!expect_input_error([&] { U = parse_target(robot, "--target", again.str(), false, columns); }))
      finding("--target '" + printable(value) + "' printed as '" + again.str() + "' is refused");
    check((U.translation() - T.translation()).norm() <= 1e-12 * std::max(1.0, T.translation().norm()),
          "--target '" + printable(value) + "' printed as '" + again.str() + "' reads back elsewhere");
    check(rotation_distance(U.linear(), T.linear()) <= 1e-9, "--target '" + printable(value) + "' printed as '" + again.str() + "' reads back turned");
  } else if (flag == 2) {
    Eigen::VectorXd q;
    if (!expect_input_error([&] { q = parse_joints(robot, "--joints", value, ignore_limits); }, "--joints: ")) return 0;
    check_joints(robot, q, ignore_limits, "--joints '" + printable(value) + "'");
    check_pose(tool_pose(robot, q), "the pose of --joints");
  } else {
    std::vector<double> b;
    if (!expect_input_error([&] { b = parse_list("--box", value, 6, "x0,y0,z0,x1,y1,z1"); }, "--box: ")) return 0;
    check(b.size() == 6, "--box: " + std::to_string(b.size()) + " values");
    for (double x : b) check(std::isfinite(x), "--box: a value that is not finite");
  }
  return 0;
}
