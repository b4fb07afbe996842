#include "opencl/cl_util.hpp"

#include <cstdio>

namespace evoik::opencl {

std::string error_name(cl_int code) {
  switch (code) {
#define EVK_CL_CODE(c) \
  case c: return #c;
    EVK_CL_CODE(CL_SUCCESS)
    EVK_CL_CODE(CL_DEVICE_NOT_FOUND)
    EVK_CL_CODE(CL_DEVICE_NOT_AVAILABLE)
    EVK_CL_CODE(CL_COMPILER_NOT_AVAILABLE)
    EVK_CL_CODE(CL_MEM_OBJECT_ALLOCATION_FAILURE)
    EVK_CL_CODE(CL_OUT_OF_RESOURCES)
    EVK_CL_CODE(CL_OUT_OF_HOST_MEMORY)
    EVK_CL_CODE(CL_PROFILING_INFO_NOT_AVAILABLE)
    EVK_CL_CODE(CL_MEM_COPY_OVERLAP)
    EVK_CL_CODE(CL_IMAGE_FORMAT_MISMATCH)
    EVK_CL_CODE(CL_IMAGE_FORMAT_NOT_SUPPORTED)
    EVK_CL_CODE(CL_BUILD_PROGRAM_FAILURE)
    EVK_CL_CODE(CL_MAP_FAILURE)
    EVK_CL_CODE(CL_MISALIGNED_SUB_BUFFER_OFFSET)
    EVK_CL_CODE(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST)
    EVK_CL_CODE(CL_COMPILE_PROGRAM_FAILURE)
    EVK_CL_CODE(CL_LINKER_NOT_AVAILABLE)
    EVK_CL_CODE(CL_LINK_PROGRAM_FAILURE)
    EVK_CL_CODE(CL_DEVICE_PARTITION_FAILED)
    EVK_CL_CODE(CL_KERNEL_ARG_INFO_NOT_AVAILABLE)
    EVK_CL_CODE(CL_INVALID_VALUE)
    EVK_CL_CODE(CL_INVALID_DEVICE_TYPE)
    EVK_CL_CODE(CL_INVALID_PLATFORM)
    EVK_CL_CODE(CL_INVALID_DEVICE)
    EVK_CL_CODE(CL_INVALID_CONTEXT)
    EVK_CL_CODE(CL_INVALID_QUEUE_PROPERTIES)
    EVK_CL_CODE(CL_INVALID_COMMAND_QUEUE)
    EVK_CL_CODE(CL_INVALID_HOST_PTR)
    EVK_CL_CODE(CL_INVALID_MEM_OBJECT)
    EVK_CL_CODE(CL_INVALID_IMAGE_FORMAT_DESCRIPTOR)
    EVK_CL_CODE(CL_INVALID_IMAGE_SIZE)
    EVK_CL_CODE(CL_INVALID_SAMPLER)
    EVK_CL_CODE(CL_INVALID_BINARY)
    EVK_CL_CODE(CL_INVALID_BUILD_OPTIONS)
    EVK_CL_CODE(CL_INVALID_PROGRAM)
    EVK_CL_CODE(CL_INVALID_PROGRAM_EXECUTABLE)
    EVK_CL_CODE(CL_INVALID_KERNEL_NAME)
    EVK_CL_CODE(CL_INVALID_KERNEL_DEFINITION)
    EVK_CL_CODE(CL_INVALID_KERNEL)
    EVK_CL_CODE(CL_INVALID_ARG_INDEX)
    EVK_CL_CODE(CL_INVALID_ARG_VALUE)
    EVK_CL_CODE(CL_INVALID_ARG_SIZE)
    EVK_CL_CODE(CL_INVALID_KERNEL_ARGS)
    EVK_CL_CODE(CL_INVALID_WORK_DIMENSION)
    EVK_CL_CODE(CL_INVALID_WORK_GROUP_SIZE)
    EVK_CL_CODE(CL_INVALID_WORK_ITEM_SIZE)
    EVK_CL_CODE(CL_INVALID_GLOBAL_OFFSET)
    EVK_CL_CODE(CL_INVALID_EVENT_WAIT_LIST)
    EVK_CL_CODE(CL_INVALID_EVENT)
    EVK_CL_CODE(CL_INVALID_OPERATION)
    EVK_CL_CODE(CL_INVALID_GL_OBJECT)
    EVK_CL_CODE(CL_INVALID_BUFFER_SIZE)
    EVK_CL_CODE(CL_INVALID_MIP_LEVEL)
    EVK_CL_CODE(CL_INVALID_GLOBAL_WORK_SIZE)
    EVK_CL_CODE(CL_INVALID_PROPERTY)
    EVK_CL_CODE(CL_INVALID_IMAGE_DESCRIPTOR)
    EVK_CL_CODE(CL_INVALID_COMPILER_OPTIONS)
    EVK_CL_CODE(CL_INVALID_LINKER_OPTIONS)
    EVK_CL_CODE(CL_INVALID_DEVICE_PARTITION_COUNT)
#undef EVK_CL_CODE
    case -1001: return "CL_PLATFORM_NOT_FOUND_KHR";
    default: return "CL_ERROR_" + std::to_string(code);
  }
}

void check(cl_int code, const char* call, const std::string& context) {
  if (code == CL_SUCCESS) return;
  std::string what = std::string(call) + " failed: " + error_name(code) + " (" + std::to_string(code) + ")";
  if (!context.empty()) what += ": " + context;
  if (is_out_of_memory(code)) throw OutOfDeviceMemory(what, code);
  throw DeviceError(what);
}

void log_release_failure(const char* call, cl_int code) noexcept {
  std::fprintf(stderr, "evoik: %s failed: %s (%d)\n", call, error_name(code).c_str(), static_cast<int>(code));
}

std::string platform_string(cl_platform_id p, cl_platform_info what) {
  size_t size = 0;
  check(clGetPlatformInfo(p, what, 0, nullptr, &size), "clGetPlatformInfo");
  std::string s(size, '\0');
  if (size) check(clGetPlatformInfo(p, what, size, s.data(), nullptr), "clGetPlatformInfo");
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string device_string(cl_device_id d, cl_device_info what) {
  size_t size = 0;
  check(clGetDeviceInfo(d, what, 0, nullptr, &size), "clGetDeviceInfo");
  std::string s(size, '\0');
  if (size) check(clGetDeviceInfo(d, what, size, s.data(), nullptr), "clGetDeviceInfo");
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace evoik::opencl
