#include "opencl/device.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <mutex>

namespace evoik {
namespace opencl {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string type_name(cl_device_type t) {
  if (t & CL_DEVICE_TYPE_GPU) return "GPU";
  if (t & CL_DEVICE_TYPE_CPU) return "CPU";
  if (t & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  if (t & CL_DEVICE_TYPE_CUSTOM) return "custom";
  return "other";
}

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

std::string device_list(const std::vector<DeviceRef>& all) {
  std::string s;
  for (const auto& d : all) s += (s.empty() ? "" : ", ") + std::to_string(d.info.index) + " '" + d.info.name + "'";
  return s;
}

}  // namespace

std::vector<DeviceRef> enumerate_devices() {
  // One enumeration at a time in the process: an ICD may start up lazily on
  // the first call, and PoCL's start-up is not thread-safe (two solvers made
  // on two threads at once crashed in clGetDeviceInfo, or one saw no device;
  // tests/c_api/create_on_threads.c)
  static std::mutex enumerating;
  const std::lock_guard<std::mutex> lock(enumerating);
  cl_uint count = 0;
  const cl_int rc = clGetPlatformIDs(0, nullptr, &count);
  if (rc == -1001 /* CL_PLATFORM_NOT_FOUND_KHR */ || (rc == CL_SUCCESS && count == 0))
    throw DeviceError("no OpenCL platform found (clGetPlatformIDs: " + error_name(rc == CL_SUCCESS ? -1001 : rc) + "); " +
                      kInstallHint);
  check(rc, "clGetPlatformIDs");
  std::vector<cl_platform_id> platforms(count);
  check(clGetPlatformIDs(count, platforms.data(), nullptr), "clGetPlatformIDs");

  std::vector<DeviceRef> out;
  for (cl_platform_id p : platforms) {
    cl_uint n = 0;
    const cl_int drc = clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &n);
    if (drc == CL_DEVICE_NOT_FOUND || n == 0) continue;
    check(drc, "clGetDeviceIDs");
    std::vector<cl_device_id> ids(n);
    check(clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, n, ids.data(), nullptr), "clGetDeviceIDs");
    const std::string pname = platform_string(p, CL_PLATFORM_NAME);
    const std::string pversion = platform_string(p, CL_PLATFORM_VERSION);
    for (cl_device_id id : ids) {
      DeviceRef d;
      d.platform = p;
      d.id = id;
      d.platform_version = pversion;
      DeviceInfo& i = d.info;
      i.index = static_cast<int>(out.size());
      i.platform = pname;
      i.name = device_string(id, CL_DEVICE_NAME);
      i.type = type_name(device_value<cl_device_type>(id, CL_DEVICE_TYPE, "CL_DEVICE_TYPE"));
      i.compute_units = static_cast<int>(device_value<cl_uint>(id, CL_DEVICE_MAX_COMPUTE_UNITS, "CL_DEVICE_MAX_COMPUTE_UNITS"));
      const std::string ext = device_string(id, CL_DEVICE_EXTENSIONS);
      i.fp64 = (" " + ext + " ").find(" cl_khr_fp64 ") != std::string::npos;
      i.driver_version = device_string(id, CL_DRIVER_VERSION);
      i.opencl_version = device_string(id, CL_DEVICE_VERSION);
      i.global_memory = device_value<cl_ulong>(id, CL_DEVICE_GLOBAL_MEM_SIZE, "CL_DEVICE_GLOBAL_MEM_SIZE");
      i.max_allocation = device_value<cl_ulong>(id, CL_DEVICE_MAX_MEM_ALLOC_SIZE, "CL_DEVICE_MAX_MEM_ALLOC_SIZE");
      out.push_back(std::move(d));
    }
  }
  if (out.empty())
    throw DeviceError("no OpenCL device found on " + std::to_string(count) + " platform" + (count == 1 ? "" : "s") + "; " +
                      kInstallHint);
  return out;
}

DeviceRef select_device(const std::string& requested) {
  std::vector<DeviceRef> all = enumerate_devices();
  std::string want = requested, source = "--device";
  if (want.empty()) {
    const char* env = std::getenv("EVOIK_DEVICE");
    if (env && *env) {
      want = env;
      source = "EVOIK_DEVICE";
      if (want.find_first_not_of(" \t") == std::string::npos)  // (as --device: ' ' matched the first name with a space)
        throw DeviceError("EVOIK_DEVICE '" + want + "': expected a device index or a name substring (evoik devices lists them)");
    }
  }
  if (want.empty()) {
    for (const auto& d : all)
      if (d.info.type == "GPU") return d;
    return all.front();
  }
  if (all_digits(want)) {
    const long index = std::strtol(want.c_str(), nullptr, 10);
    if (want.size() > 6 || index >= static_cast<long>(all.size()))
      throw DeviceError(source + " " + printable(want, 40) + ": expected a device index 0 to " + std::to_string(all.size() - 1) +
                        " or a name substring, found " + std::to_string(all.size()) + " device" +
                        (all.size() == 1 ? "" : "s") + ": " + device_list(all));
    return all[static_cast<size_t>(index)];
  }
  const std::string w = lower(want);
  for (const auto& d : all)
    if (lower(d.info.name).find(w) != std::string::npos) return d;
  for (const auto& d : all)
    if (lower(d.info.platform).find(w) != std::string::npos) return d;
  throw DeviceError(source + " '" + printable(want, 40) + "': no OpenCL device name contains it; devices: " + device_list(all));
}

}  // namespace opencl

std::vector<DeviceInfo> list_opencl_devices() {
  std::vector<DeviceInfo> out;
  for (const auto& d : opencl::enumerate_devices()) out.push_back(d.info);
  return out;
}

DeviceInfo select_opencl_device(const std::string& requested) { return opencl::select_device(requested).info; }

bool opencl_gpu_available() {
  try {
    for (const auto& d : opencl::enumerate_devices())
      if (d.info.type == "GPU") return true;
  } catch (const DeviceError&) {
  }
  return false;
}

}  // namespace evoik
