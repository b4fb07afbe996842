#pragma once
// Small helpers over the OpenCL C API: every call checked and turned into an
// evoik::DeviceError that names the call and the error code, RAII handles
// whose destructors log instead of throwing, typed clGet*Info wrappers.
#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include <string>
#include <utility>
#include <vector>

#include "evoik/errors.hpp"

namespace evoik::opencl {

/// "CL_OUT_OF_RESOURCES" for -5, "CL_ERROR_-1234" for an unknown code.
std::string error_name(cl_int code);

/// Throws DeviceError("CALL failed: NAME (CODE)[: context]") unless code is CL_SUCCESS.
void check(cl_int code, const char* call, const std::string& context = {});

/// True for the codes that mean the device ran out of memory.
inline bool is_out_of_memory(cl_int code) {
  return code == CL_MEM_OBJECT_ALLOCATION_FAILURE || code == CL_OUT_OF_RESOURCES || code == CL_OUT_OF_HOST_MEMORY;
}

/// Thrown for CL errors that mean "out of device memory", so a backend can
/// add the batch size that would fit.
class OutOfDeviceMemory : public DeviceError {
 public:
  OutOfDeviceMemory(const std::string& what, cl_int code) : DeviceError(what), code_(code) {}
  cl_int code() const { return code_; }

 private:
  cl_int code_;
};

/// Logs a failed release to stderr (destructors must not throw).
void log_release_failure(const char* call, cl_int code) noexcept;

template <typename T, cl_int (*Release)(T), const char* Name>
class Handle {
 public:
  Handle() = default;
  explicit Handle(T h) : h_(h) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  T get() const { return h_; }
  explicit operator bool() const { return h_ != nullptr; }
  void reset(T h = nullptr) noexcept {
    if (h_) {
      const cl_int rc = Release(h_);
      if (rc != CL_SUCCESS) log_release_failure(Name, rc);
    }
    h_ = h;
  }

 private:
  T h_ = nullptr;
};

inline constexpr char kReleaseContext[] = "clReleaseContext";
inline constexpr char kReleaseQueue[] = "clReleaseCommandQueue";
inline constexpr char kReleaseProgram[] = "clReleaseProgram";
inline constexpr char kReleaseKernel[] = "clReleaseKernel";
inline constexpr char kReleaseMem[] = "clReleaseMemObject";

using Context = Handle<cl_context, clReleaseContext, kReleaseContext>;
using Queue = Handle<cl_command_queue, clReleaseCommandQueue, kReleaseQueue>;
using Program = Handle<cl_program, clReleaseProgram, kReleaseProgram>;
using Kernel = Handle<cl_kernel, clReleaseKernel, kReleaseKernel>;
using Mem = Handle<cl_mem, clReleaseMemObject, kReleaseMem>;

std::string platform_string(cl_platform_id p, cl_platform_info what);
std::string device_string(cl_device_id d, cl_device_info what);

template <typename V>
V device_value(cl_device_id d, cl_device_info what, const char* name) {
  V v{};
  check(clGetDeviceInfo(d, what, sizeof(V), &v, nullptr), "clGetDeviceInfo", name);
  return v;
}

/// Sets kernel argument `index`; the error names the kernel and the argument.
template <typename V>
void set_arg(cl_kernel k, cl_uint index, const V& v, const char* kernel_name) {
  const cl_int rc = clSetKernelArg(k, index, sizeof(V), &v);
  if (rc != CL_SUCCESS) check(rc, "clSetKernelArg", std::string(kernel_name) + " argument " + std::to_string(index));
}

}  // namespace evoik::opencl
