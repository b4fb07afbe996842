#pragma once
// Kernel sources (embedded, or from $EVOIK_KERNEL_DIR) and program builds
// with an on-disk binary cache.
#include <map>
#include <string>

#include "opencl/cl_util.hpp"
#include "opencl/device.hpp"

namespace evoik::opencl {

/// Kernel files by name: the embedded kernels/*.cl and *.h, each replaced by
/// the file of the same name in $EVOIK_KERNEL_DIR when that is set.
std::map<std::string, std::string> kernel_files();

/// `main` with every `#include "NAME"` of one of `files` replaced by that
/// file's text (recursively, with #line markers for the build log).
std::string expand_includes(const std::map<std::string, std::string>& files, const std::string& main);

/// The cache folder: $EVOIK_CACHE_DIR, else $XDG_CACHE_HOME/evoik, else
/// $HOME/.cache/evoik; empty when none can be named.
std::string cache_dir();

struct BuiltProgram {
  Program program;
  bool from_cache = false;
  std::string cache_file;  ///< where the binary is (or would have been) cached
};

/// Builds `source` for `device` with `options`; `label` names the program in
/// errors. A cached binary for the same (platform, device, driver, options,
/// source) is used when present and valid; otherwise the source is built and
/// the binary stored. Cache problems never fail the build. A failed build
/// throws DeviceError carrying the build log.
BuiltProgram build_program(cl_context context, const DeviceRef& device, const std::string& source,
                           const std::string& options, const std::string& label);

}  // namespace evoik::opencl
