// Harness csv: the input is a CSV file read as one of the commands
// that take one reads it; its first byte says which, and for what:
//   bits 0-1: the robot (fuzz_checks.hpp: robot_for)
//   bits 2-3: --rotation (zyx, quat-xyzw, quat-wxyz; 3 is zyx)
//   bits 4-5: the command: 0, 3 batch --targets (header, then rows that are
//             bad each alone); 1 path --targets (header, rows, the first bad
//             one an error); 2 fk --joints-file (header, rows of joints)
//   bit 6:    --ignore-limits
// A bad row or header is an InputError "targets.csv:LINE: expected ..." (batch:
// a message per bad row, the row written as invalid). What is accepted must be
// a target evoik can take (finite, a rotation, within 1e6 m) and start joints
// within the limits; a target written back as the commands write poses
// (pose_values, shortest digits) must read back as the same pose.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "cli/batch_command.hpp"
#include "cli/cli_common.hpp"
#include "cli/csv_rows.hpp"
#include "fuzz_checks.hpp"

namespace {

using namespace evoik;
using namespace evoik::cli;
using namespace evoik::fuzz;

const std::string kPath = "targets.csv";

/// "targets.csv:LINE: expected ..." (or "targets.csv: ..." for the whole file).
void check_row_message(const std::string& message) {
  check_message(message);
  check(message.rfind(kPath + ":", 0) == 0, "a CSV message without the file: " + printable(message, 400));
}

/// Checks an accepted target, and that it reads back from the values the CLI writes for it.
void check_target(const RobotModel& robot, const Eigen::Isometry3d& T, const PoseColumns& columns, const std::string& what) {
  check_pose(T, what);
  check(target_problem(T).empty(), what + ": accepted, but " + target_problem(T));
  std::ostringstream line;
  const std::vector<double> v = pose_values(robot, T, columns);
  for (size_t i = 0; i < v.size(); ++i) line << (i ? "," : "") << Exact{v[i]};
  ProblemSetup again;
  const std::string why = batch_row(robot, columns, line.str(), robot.home(), false, nullptr, again);
  check(why.empty(), what + ": written as '" + line.str() + "', read back as bad: " + why);
  const double dp = (again.target.translation() - T.translation()).norm();
  check(dp <= 1e-12 * std::max(1.0, T.translation().norm()), what + ": written as '" + line.str() + "', read back " + text(dp) + " m away");
  const double dr = rotation_distance(again.target.linear(), T.linear());
  check(dr <= 1e-9, what + ": written as '" + line.str() + "', read back turned by " + text(dr) + " rad");
}

void batch(std::istream& in, const RobotModel& robot, const PoseColumns& columns, bool ignore_limits) {
  const int n = robot.dof();
  const std::size_t k = columns.count();
  read_targets_header(in, kPath, {k, k + static_cast<std::size_t>(n)}, "a header line", &columns);
  // as BatchCommand::read_chunk: line numbers from 2, blank lines skipped, a long line one bad row
  std::string line;
  bool too_long = false;
  for (std::uint64_t number = 2; read_line(in, line, too_long); ++number) {
    if (too_long || trim(line).empty()) continue;
    ProblemSetup p;
    const std::string why = batch_row(robot, columns, line, robot.home(), ignore_limits, nullptr, p);
    const std::string at = kPath + ":" + std::to_string(number) + ": ";
    if (!why.empty()) {
      check_row_message(at + why);
      check(why.rfind("expected ", 0) == 0, "a batch row message that does not say what was expected: " + printable(why, 400));
      continue;
    }
    check_target(robot, p.target, columns, at + "target");
    check_joints(robot, p.start, ignore_limits, at + "start");
  }
}

void path(std::istream& in, const RobotModel& robot, const PoseColumns& columns) {
  const std::size_t k = columns.count();
  read_targets_header(in, kPath, {k}, "a header line", &columns);
  StrictRows rows(in, kPath, k, columns.list());
  std::vector<std::string> fields;
  std::vector<double> v;
  while (rows.next(fields)) {  // as PathCommand::read_rows
    if (const std::string why = row_numbers(fields, v, columns); !why.empty()) throw InputError(rows.at() + why);
    Eigen::Isometry3d T;
    if (const std::string why = row_pose(robot, v, T, columns); !why.empty()) throw InputError(rows.at() + why);
    check_target(robot, T, columns, rows.at() + "waypoint");
  }
}

void joints_file(std::istream& in, const RobotModel& robot, const PoseColumns& columns, bool ignore_limits) {
  const auto n = static_cast<std::size_t>(robot.dof());
  std::vector<std::string> fields;
  read_targets_header(in, kPath, {n}, "a header line", nullptr, &fields);
  if (names_pose_columns(fields)) return;  // (refused by fk)
  StrictRows rows(in, kPath, n, "q1..qn");
  std::vector<double> v;
  Eigen::VectorXd q;
  while (rows.next(fields)) {  // as the fk command's run_file
    std::string why = row_numbers(fields, v, std::vector<std::string>{});
    if (why.empty()) why = joints_from_values(robot, v, ignore_limits, q);
    if (!why.empty()) throw InputError(rows.at() + why);
    check_joints(robot, q, ignore_limits, rows.at() + "joints");
    const Eigen::Isometry3d T = tool_pose(robot, q);
    check_pose(T, rows.at() + "the joints' pose");
    // fk writes the pose in 12 digits (a file of targets for batch): it must read back as one
    std::ostringstream line;
    line.precision(12);
    const std::vector<double> pose = pose_values(robot, T, columns);
    for (size_t i = 0; i < pose.size(); ++i) line << (i ? "," : "") << pose[i];
    ProblemSetup p;
    if (target_problem(T).empty()) {
      const std::string bad = batch_row(robot, columns, line.str(), robot.home(), false, nullptr, p);
      check(bad.empty(), rows.at() + "fk's pose '" + line.str() + "' read back as bad: " + bad);
    }
  }
}

}  // namespace

EVOIK_FUZZ_TARGET(csv) {
  if (size == 0) return 0;
  const unsigned mode = data[0];
  const RobotModel& robot = robot_for(mode & 3);
  const PoseColumns columns{(mode >> 2 & 3) == 1 ? Rotation::QuatXyzw : (mode >> 2 & 3) == 2 ? Rotation::QuatWxyz : Rotation::Zyx};
  const unsigned command = mode >> 4 & 3;
  const bool ignore_limits = mode >> 6 & 1;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  expect_input_error(
      [&] {
        if (command == 1) path(in, robot, columns);
        else if (command == 2) joints_file(in, robot, columns, ignore_limits);
        else batch(in, robot, columns, ignore_limits);
      },
      kPath + ":");
  return 0;
}
