#pragma once
// Error types. Every error the library throws is an evoik::Error; the CLI maps
// InputError to exit code 2 and DeviceError to exit code 3.
#include <stdexcept>
#include <string>

namespace evoik {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input from a user: a robot file, a CSV row, a command-line value.
/// what() is one line, "PATH:LINE: what was expected, what was found" where a
/// file and line are known.
class InputError : public Error {
 public:
  using Error::Error;
};

/// No usable compute device, a kernel that failed to build, device memory.
class DeviceError : public Error {
 public:
  using Error::Error;
};

}  // namespace evoik
