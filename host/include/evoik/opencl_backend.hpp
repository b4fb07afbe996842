#pragma once
// The OpenCL backend: the same per-child math as the threads backend
// (kernels/evk_math.h), one kernel dispatch per generation, the population
// kept in device memory. Any OpenCL 1.2 device: GPUs through their vendor's
// ICD, CPUs through PoCL.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "evoik/backend.hpp"

namespace evoik {

/// One OpenCL device, as list_opencl_devices() reports it.
struct DeviceInfo {
  int index = 0;               ///< position in the flattened list of all platforms' devices
  std::string platform;        ///< platform name
  std::string name;            ///< device name
  std::string type;            ///< "GPU", "CPU", "accelerator", "custom" or "other"
  int compute_units = 0;
  bool fp64 = false;           ///< cl_khr_fp64: --precision double is possible
  std::string driver_version;
  std::string opencl_version;  ///< CL_DEVICE_VERSION
  std::uint64_t global_memory = 0;     ///< bytes
  std::uint64_t max_allocation = 0;    ///< bytes, CL_DEVICE_MAX_MEM_ALLOC_SIZE
};

/// Every device of every platform. Throws DeviceError when there is no OpenCL
/// platform (with the hint to install pocl-opencl-icd or a vendor ICD).
std::vector<DeviceInfo> list_opencl_devices();

/// True when an OpenCL GPU exists; false when there is none or no platform at all.
bool opencl_gpu_available();

/// The device that OpenClBackend picks for `requested` (see OpenClOptions::device).
/// Throws DeviceError.
DeviceInfo select_opencl_device(const std::string& requested = {});

struct OpenClOptions {
  /// Index into list_opencl_devices() or a case-insensitive substring of the
  /// device (or platform) name. Empty: $EVOIK_DEVICE, else the first GPU, else
  /// the first device.
  std::string device;
  /// Device memory the backend may use, bytes; 0: 90 % of the device's global memory (the rest for the driver).
  std::uint64_t memory_limit = 0;
  /// Work-group size of the generation kernel; 0: chosen per device.
  int work_group_size = 0;
  /// Problems per work-item (1, 2, 4, 8, or 16 in float), in OpenCL vector types; 0:
  /// $EVOIK_OPENCL_LANES, else chosen per device (CPU devices: 8 in float, 4
  /// in double; GPUs: 1).
  int lanes = 0;
};

/// Kernel sources: embedded at build time; $EVOIK_KERNEL_DIR may name a folder
/// whose .cl/.h files replace the embedded ones of the same name.
/// Built programs are cached in $EVOIK_CACHE_DIR, else $XDG_CACHE_HOME/evoik,
/// else ~/.cache/evoik; a missing, corrupt or unwritable cache only costs a build.
class OpenClBackend : public Backend {
 public:
  /// Picks the device and creates its context and queue. Throws DeviceError.
  explicit OpenClBackend(const OpenClOptions& options = {});
  ~OpenClBackend() override;
  OpenClBackend(const OpenClBackend&) = delete;
  OpenClBackend& operator=(const OpenClBackend&) = delete;

  std::string name() const override { return "opencl"; }
  std::string description() const override;
  /// Builds (or loads from the cache) the program for this robot and config.
  /// Precision::Double needs cl_khr_fp64 (DeviceError otherwise).
  void configure(const RobotModel& robot, const KernelConfig& config) override;
  void load(const std::vector<ProblemSetup>& problems) override;
  void evaluate(const GenerationRequest& request, std::vector<ChildError>& errors) override;
  std::vector<Eigen::VectorXd> gather_joints(
      const std::vector<std::pair<int, int>>& slot_child) override;
  /// On a pool of host threads (one per core), made at the first call: the
  /// device is idle while the host selects.
  void host_parallel_for(int count, const std::function<void(int, int)>& fn) override;

  const DeviceInfo& device() const;
  /// Whether configure() took the program binary from the on-disk cache.
  bool program_from_cache() const;
  /// The largest batch that fits the device memory (after configure()).
  std::size_t max_batch() const;
  /// GPUs: 131072 problems (4 work-items each), or max_batch() where less; a
  /// few thousand would fill a few percent of a large GPU. CPU devices: 4096.
  std::size_t preferred_batch() const override;
  Precision precision() const override;

 private:
  /// DeviceError in a fork()'s child of the process that made this backend.
  void check_process() const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::unique_ptr<Backend> make_opencl_backend(const OpenClOptions& options = {});

}  // namespace evoik
