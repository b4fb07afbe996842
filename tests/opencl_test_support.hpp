#pragma once
// Shared by the OpenCL tests: the device check that skips (or, with
// EVOIK_REQUIRE_OPENCL=1 as CI sets it, fails) when there is no OpenCL
// device, and prints the device in the test log.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "evoik/errors.hpp"
#include "evoik/opencl_backend.hpp"
#include "test_helpers.hpp"

namespace evoik::test {

inline bool opencl_required() {
  const char* v = std::getenv("EVOIK_REQUIRE_OPENCL");
  return v && std::string(v) == "1";
}

/// The default OpenCL device, or why there is none. Printed once per process.
inline const std::optional<DeviceInfo>& opencl_device(std::string* why = nullptr) {
  static std::string reason;
  static const std::optional<DeviceInfo> device = []() -> std::optional<DeviceInfo> {
    try {
      DeviceInfo d = select_opencl_device();
      std::cout << "[ OpenCL   ] device " << d.index << ": " << d.name << " (" << d.type << ", " << d.platform << ", driver "
                << d.driver_version << ", " << d.compute_units << " compute units, fp64 " << (d.fp64 ? "yes" : "no") << ")"
                << std::endl;
      return d;
    } catch (const DeviceError& e) {
      reason = e.what();
      std::cout << "[ OpenCL   ] no device: " << reason << std::endl;
      return std::nullopt;
    }
  }();
  if (why) *why = reason;
  return device;
}

}  // namespace evoik::test

/// Skips the test without an OpenCL device, or fails it when EVOIK_REQUIRE_OPENCL=1.
#define EVOIK_NEED_OPENCL()                                                                      \
  do {                                                                                           \
    std::string evoik_why_;                                                                      \
    if (!::evoik::test::opencl_device(&evoik_why_)) {                                            \
      if (::evoik::test::opencl_required()) FAIL() << "EVOIK_REQUIRE_OPENCL=1 but " << evoik_why_; \
      GTEST_SKIP() << "no OpenCL device: " << evoik_why_;                                        \
    }                                                                                            \
  } while (0)
