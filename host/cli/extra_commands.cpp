// Commands and backend selection that depend on the OpenCL backend: the
// backend factory behind --backend, `evoik devices` and `evoik batch`.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "batch_command.hpp"
#include "cli_common.hpp"
#include "evoik/errors.hpp"
#include "evoik/threads_backend.hpp"
#include "evoik/detail/text_stream.hpp"
#if EVOIK_HAS_OPENCL
#include "evoik/opencl_backend.hpp"
#endif

namespace evoik::cli {
using json = nlohmann::json;

namespace {

#if EVOIK_HAS_OPENCL
std::string gib(std::uint64_t bytes) {
  detail::TextStream s;
  s << std::fixed << std::setprecision(1) << static_cast<double>(bytes) / (1024.0 * 1024.0 * 1024.0) << " GiB";
  return s.str();
}
#endif

class DevicesCommand : public Command {
 public:
  explicit DevicesCommand(CLI::App& app)
      : Command(app.add_subcommand("devices", "List the OpenCL platforms and devices (--device takes the index)")) {
    sub_->add_flag("--json", json_, "Print JSON");
  }
  int run() override {
#if EVOIK_HAS_OPENCL
    const std::vector<DeviceInfo> devices = list_opencl_devices();
    int chosen = -1;
    try {
      chosen = select_opencl_device().index;
    } catch (const DeviceError&) {  // e.g. EVOIK_DEVICE names no device: list them anyway
    }
    if (json_) {
      json out = json::array();
      for (const auto& d : devices)
        out.push_back({{"index", d.index},
                       {"platform", d.platform},
                       {"name", d.name},
                       {"type", d.type},
                       {"compute_units", d.compute_units},
                       {"fp64", d.fp64},
                       {"driver_version", d.driver_version},
                       {"opencl_version", d.opencl_version},
                       {"global_memory_bytes", d.global_memory},
                       {"default", d.index == chosen}});
      std::cout << json_text(out) << "\n";
      return 0;
    }
    std::string platform;
    for (const auto& d : devices) {
      if (d.platform != platform) {
        platform = d.platform;
        std::cout << "platform: " << platform << "\n";
        std::cout << "  " << std::left << std::setw(7) << "index" << std::setw(13) << "type" << std::setw(6) << "CUs"
                  << std::setw(6) << "fp64" << std::setw(11) << "memory" << "device (driver)\n";
      }
      std::cout << "  " << std::left << std::setw(7) << (std::to_string(d.index) + (d.index == chosen ? "*" : ""))
                << std::setw(13) << d.type << std::setw(6) << d.compute_units << std::setw(6) << (d.fp64 ? "yes" : "no")
                << std::setw(11) << gib(d.global_memory) << d.name << " (" << d.driver_version << ")\n";
    }
    if (chosen >= 0) std::cout << "* the default device of --backend opencl\n";
    return 0;
#else
    throw DeviceError("evoik devices: this build of evoik has no OpenCL backend (configure with -DEVOIK_WITH_OPENCL=ON)");
#endif
  }

 private:
  bool json_ = false;
};

}  // namespace

std::vector<std::unique_ptr<Command>> make_extra_commands(CLI::App& app) {
  std::vector<std::unique_ptr<Command>> c;
  c.push_back(std::make_unique<DevicesCommand>(app));
  c.push_back(make_batch_command(app));
  c.push_back(make_reach_command(app));
  c.push_back(make_path_command(app));
  c.push_back(make_serve_command(app));
  return c;
}

namespace {
std::unique_ptr<Backend> make_backend_of(const SolverFlags& flags, std::string* note) {
  // before anything is built, whichever backend is asked for
  ThreadsBackend::check_thread_count(flags.threads, "--threads");
  if (flags.backend == "threads") {
    flags.check_backend_flags("threads");
    return make_threads_backend(flags.threads);
  }
#if EVOIK_HAS_OPENCL
  OpenClOptions o;
  o.device = flags.device;
  if (flags.backend == "opencl") {
    flags.check_backend_flags("opencl");
    return make_opencl_backend(o);
  }
  if (flags.backend == "auto") {
    // an explicit --device asks for OpenCL on that device; otherwise OpenCL only where a GPU is
    if (!flags.device.empty()) flags.check_backend_flags("opencl");  // (--threads N cannot apply)
    if (!flags.device.empty() || opencl_gpu_available()) {
      auto backend = make_opencl_backend(o);
      if (note) *note = "evoik: --backend auto picked opencl (" + dynamic_cast<OpenClBackend&>(*backend).device().name + ")";
      return backend;
    }
    if (note) *note = "evoik: --backend auto picked threads (no OpenCL GPU found)";
    return make_threads_backend(flags.threads);
  }
#else
  if (flags.backend == "auto") {
    if (!flags.device.empty())  // (auto with --device asks for OpenCL, as with the backend built)
      throw DeviceError("--device: this build of evoik has no OpenCL backend (configure with -DEVOIK_WITH_OPENCL=ON)");
    if (note) *note = "evoik: --backend auto picked threads (this build has no OpenCL backend)";
    return make_threads_backend(flags.threads);
  }
  if (flags.backend == "opencl")
    throw DeviceError("--backend opencl: this build of evoik has no OpenCL backend (configure with -DEVOIK_WITH_OPENCL=ON)");
#endif
  throw InputError("--backend: expected threads, opencl or auto, found '" + flags.backend + "'");
}
}  // namespace

std::unique_ptr<Backend> make_backend(const SolverFlags& flags, std::string* note, SolverOptions* options) {
  std::unique_ptr<Backend> backend = make_backend_of(flags, note);
  if (options) options->precision = flags.precision_on(backend->name());
  return backend;
}

}  // namespace evoik::cli
