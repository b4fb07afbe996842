#pragma once
// evoik serve: one request line's answer, apart from the command's loop.
#include <nlohmann/json.hpp>

#include <string>
#include <unordered_map>
#include <vector>

#include "cli_common.hpp"
#include "json_options.hpp"

namespace evoik::cli {

/// What a server answers its requests with.
struct Server {
  const RobotModel& robot;
  Solver& solver;
  const SolverFlags& flags;      ///< the server's: a request's "options" are these flags and its own
  const SolverOptions& options;  ///< the solver's, as made from `flags`
  Eigen::VectorXd default_start; ///< the start of a request without one
  /// Requests' "options" parsed so far, by their text (a client sends few
  /// kinds), and the ones the solver holds now (nullptr: `options`).
  std::unordered_map<std::string, SolverOptions> parsed;
  const SolverOptions* active = nullptr;
};

/// The solver flags a request's "options" may give (flag names without
/// "--"): what the host loop reads (solver.hpp, Solver::set_options).
const std::vector<OptionKey>& request_option_keys();

/// The answer to one request line of evoik serve (the text of the line, `at`
/// "stdin:LINE: " for its messages): the solve's fields (result_json and
/// time_us), or {"error": "stdin:LINE: expected ..., found ..."}, either
/// with the request's id where it has one.
nlohmann::json serve_answer(Server& server, const std::string& line, const std::string& at);

}  // namespace evoik::cli
