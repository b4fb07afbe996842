#pragma once
// OpenCL device enumeration and selection.
#include <string>
#include <vector>

#include "evoik/opencl_backend.hpp"
#include "opencl/cl_util.hpp"

namespace evoik::opencl {

struct DeviceRef {
  DeviceInfo info;
  cl_platform_id platform = nullptr;
  cl_device_id id = nullptr;
  std::string platform_version;
};

inline constexpr const char* kInstallHint = "install pocl-opencl-icd or your GPU vendor's OpenCL ICD";

/// All devices of all platforms, in the order list_opencl_devices() reports.
/// Throws DeviceError (with kInstallHint) when there is no platform or no device.
std::vector<DeviceRef> enumerate_devices();

/// `requested`: an index, a case-insensitive name substring, or empty for
/// $EVOIK_DEVICE, else the first GPU, else the first device.
DeviceRef select_device(const std::string& requested);

}  // namespace evoik::opencl
