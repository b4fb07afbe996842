// Harness robot: the input is the text of a robot file (YAML), read as
// --robot FILE reads it (evoik::parse_robot_yaml: YAML, units, D-H values,
// limits, home, tool, base). Bad input: an InputError
// "robot.yaml:LINE: expected ..." with LINE within the text. A model that
// loads must keep its invariants (fuzz_checks.hpp: check_model) and solve:
// its home pose from home at once, another pose a few generations without
// non-finite or out-of-limits joints.
#include <algorithm>
#include <cctype>
#include <optional>
#include <string>

#include "evoik/robot_file.hpp"
#include "evoik/solver.hpp"
#include "fuzz_checks.hpp"

namespace {

using namespace evoik;
using namespace evoik::fuzz;

/// "robot.yaml:LINE: expected ...", LINE from 1 to the text's lines (and one more: the end of a last line).
void check_where(const std::string& message, const std::string& text) {
  const std::string origin = "robot.yaml:";
  check(message.rfind(origin, 0) == 0, "a robot file message without the file: " + printable(message, 400));
  size_t at = origin.size(), end = at;
  while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end]))) ++end;
  check(end > at && end - at < 9 && message.compare(end, 2, ": ") == 0, "a robot file message without a line: " + printable(message, 400));
  const long line = std::stol(message.substr(at, end - at));
  const long lines = 1 + static_cast<long>(std::count(text.begin(), text.end(), '\n'));
  check(line >= 1 && line <= lines + 1, "a robot file message naming line " + std::to_string(line) + " of " + std::to_string(lines));
  check(message.compare(end + 2, 9, "expected ") == 0, "a robot file message that does not say what was expected: " + printable(message, 400));
}

}  // namespace

EVOIK_FUZZ_TARGET(robot) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::optional<RobotModel> robot;
  try {
    robot.emplace(parse_robot_yaml(text, "robot.yaml"));
  } catch (const InputError& e) {
    check_message(e.what());
    check_where(e.what(), text);
    return 0;
  } catch (const std::exception& e) {
    finding(std::string("an exception other than evoik::InputError (") + typeid(e).name() + "): " + printable(e.what(), 400));
  }
  const RobotModel& r = *robot;
  check_model(r);
  const SolverOptions o = small_options();
  Solver solver(r, o, make_threads_backend(1));
  const Eigen::Isometry3d home = tool_pose(r, r.home());
  // (a target more than 1e6 m out is refused, as the CLI's)
  if (!target_problem(home).empty()) return 0;
  const Result at_home = solver.solve(home, r.home());
  check_result(r, o, at_home, "home's pose from home");
  check(at_home.converged() && at_home.generations == 0, "home's pose from home: not converged at once (" + to_string(at_home.status) + ")");
  const Eigen::Isometry3d mid = tool_pose(r, sample_joints(r)[3]);
  if (target_problem(mid).empty()) check_result(r, o, solver.solve(mid, r.home()), "the middle's pose from home");
  return 0;
}
