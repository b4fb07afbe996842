// Harness serve: the input is what `evoik serve` reads on standard
// input after its first byte, which says for what:
//   bits 0-1: the robot (fuzz_checks.hpp: robot_for)
//   bits 2-3: --orientation (full, z-axis, none; 3 is full)
//   bit 4:    --ignore-limits
//   bit 5:    --solutions 2
// Each line (as serve reads them: at most 65536 characters, blank lines
// skipped; the first 8 here) is answered as serve answers it
// (cli::serve_answer), by a solver of a few generations. The answer must be
// an object that dumps as serve writes it, with either "error", a one-line
// "stdin:LINE: expected ...", or a solve's fields: dof finite joints within
// the limits (robot units), finite errors.
#include <memory>
#include <sstream>
#include <typeinfo>
#include <string>

#include "cli/csv_rows.hpp"
#include "cli/serve_command.hpp"
#include "evoik/threads_backend.hpp"
#include "fuzz_checks.hpp"

namespace {

using namespace evoik;
using namespace evoik::cli;
using namespace evoik::fuzz;
using json = nlohmann::json;

void check_answer(const RobotModel& robot, const SolverOptions& o, const json& out, const std::string& at) {
  check(out.is_object(), at + "an answer that is no object");
  (void)out.dump(-1, ' ', false, json::error_handler_t::replace);  // as serve writes it (a throw is a finding)
  if (out.contains("error")) {
    check(out["error"].is_string(), at + "an error that is no string");
    const std::string e = out["error"].get<std::string>();
    check_message(e);
    check(e.rfind(at, 0) == 0, "an error that does not begin with '" + at + "': " + printable(e, 400));
    check(out.size() <= 2, at + "an error with other fields than id");
    return;
  }
  for (const char* key : {"converged", "status", "generations", "joints", "position_error_mm", "orientation_error_deg", "time_us"})
    check(out.contains(key), at + "an answer without " + key);
  check(out["joints"].is_array() && out["joints"].size() == static_cast<size_t>(robot.dof()), at + "an answer without dof joints");
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    check(out["joints"][static_cast<size_t>(i)].is_number(), at + "a joint that is no number");
    q[i] = out["joints"][static_cast<size_t>(i)].get<double>();
  }
  check_joints(robot, robot.joints_from_declared(q), !o.joint_limits, at + "answer", 1e-7);
  for (const char* key : {"position_error_mm", "orientation_error_deg"})
    check(out[key].is_number() && std::isfinite(out[key].get<double>()) && out[key].get<double>() >= 0, at + key + " not a finite number >= 0");
}

}  // namespace

EVOIK_FUZZ_TARGET(serve) {
  if (size == 0) return 0;
  const unsigned mode = data[0];
  const RobotModel& robot = robot_for(mode & 3);
  // the server's flags (a request's "options" are parsed on top of them), for a solver of a few generations
  SolverFlags flags;
  const SolverOptions small = small_options();
  flags.population = small.population;
  flags.parents = small.parents;
  flags.max_generations = small.max_generations;
  flags.orientation = (mode >> 2 & 3) == 1 ? "z-axis" : (mode >> 2 & 3) == 2 ? "none" : "full";
  flags.ignore_limits = mode >> 4 & 1;
  if (mode >> 5 & 1) {
    flags.solutions = 2;
    flags.solution_generations = 2;
  }
  const SolverOptions o = flags.options();
  struct Made {
    SolverFlags flags;
    Solver solver;
    SolverOptions options;
    std::unique_ptr<Server> server;
  };
  static Made* made[64] = {};  // one per mode (made once: a solver costs more than a request)
  Made*& m = made[mode & 63];
  if (!m) {
    m = new Made{flags, Solver(robot, o, make_threads_backend(1)), {}, nullptr};
    m->options = m->solver.options();
    m->server = std::make_unique<Server>(Server{robot, m->solver, m->flags, m->options, robot.home(), {}, nullptr});
  }
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  std::string line;
  bool too_long = false;
  int answered = 0;
  for (std::uint64_t number = 1; answered < 8 && read_line(in, line, too_long); ++number) {
    if (too_long || trim(line).empty()) continue;
    const std::string at = "stdin:" + std::to_string(number) + ": ";
    json out;
    try {  // a bad request is an answer; an exception would end the server
      out = serve_answer(*m->server, line, at);
    } catch (const std::exception& e) {
      finding(at + "serve_answer threw (" + typeid(e).name() + "): " + printable(e.what(), 400));
    }
    check_answer(robot, o, out, at);
    ++answered;
  }
  return 0;
}
