#pragma once
// evoik serve: one request line's answer, apart from the command's loop.
#include <nlohmann/json.hpp>

#include <string>

#include "cli_common.hpp"

namespace evoik::cli {

/// The answer to one request line of evoik serve (the text of the line, `at`
/// "stdin:LINE: " for its messages): the solve's fields (result_json and
/// time_us), or {"error": "stdin:LINE: expected ..., found ..."}, either
/// with the request's id where it has one. `options` are the solver's,
/// `ignore_limits` --ignore-limits (for a request's start), default_start
/// the start of a request without one.
nlohmann::json serve_answer(const RobotModel& robot, Solver& solver, const SolverOptions& options, bool ignore_limits,
                            const Eigen::VectorXd& default_start, const std::string& line, const std::string& at);

}  // namespace evoik::cli
