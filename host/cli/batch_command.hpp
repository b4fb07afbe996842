#pragma once
// evoik batch: many targets from a CSV file, streamed in chunks.
#include <memory>

#include "cli_common.hpp"

namespace evoik::cli {

std::unique_ptr<Command> make_batch_command(CLI::App& app);

/// One data row of batch's targets (after the header): the pose's columns,
/// or those and the robot's n start joints (robot units), into p.target and
/// p.start (default_start where the row has no joints; p.id is not set).
/// Empty, or what is wrong with the row ("expected ..., found ...", for
/// "IN:LINE: " to precede): its column count, a field that is no finite
/// number, the pose (row_pose), where `solver` is given its
/// target_tolerance_problem, the joints (joints_from_values).
std::string batch_row(const RobotModel& robot, const PoseColumns& columns, const std::string& line, const Eigen::VectorXd& default_start,
                      bool ignore_limits, const Solver* solver, ProblemSetup& p);

}  // namespace evoik::cli
