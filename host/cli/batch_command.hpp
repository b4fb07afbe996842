#pragma once
// evoik batch: many targets from a CSV file, streamed in chunks.
#include <memory>

#include "cli_common.hpp"

namespace evoik::cli {

std::unique_ptr<Command> make_batch_command(CLI::App& app);

}  // namespace evoik::cli
