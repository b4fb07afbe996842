// Commands and backend selection that depend on the OpenCL backend.
#include "cli_common.hpp"
#include "evoik/errors.hpp"
#include "evoik/threads_backend.hpp"

namespace evoik::cli {

std::vector<std::unique_ptr<Command>> make_extra_commands(CLI::App&) { return {}; }

std::unique_ptr<Backend> make_backend(const SolverFlags& flags, std::string* note) {
  if (flags.backend == "threads") return make_threads_backend(flags.threads);
  if (flags.backend == "auto") {
    if (note) *note = "evoik: --backend auto picked threads (no OpenCL GPU support in this build)";
    return make_threads_backend(flags.threads);
  }
  throw DeviceError("--backend opencl: this build of evoik has no OpenCL backend");
}

}  // namespace evoik::cli
