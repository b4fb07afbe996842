#pragma once
// Robot description files (YAML) and the built-in catalog.
#include <cstddef>
#include <string>
#include <vector>

#include "evoik/robot_model.hpp"

namespace evoik {

/// The largest robot file (and YAML text) accepted: 1 MiB.
inline constexpr std::size_t kMaxRobotFileBytes = std::size_t{1} << 20;

/// Parses YAML text. `origin` names the source in error messages (a path or
/// "catalog:NAME"). Throws InputError "ORIGIN:LINE: expected ..., found ...".
RobotModel parse_robot_yaml(const std::string& text, const std::string& origin);

/// Reads (at most kMaxRobotFileBytes, a larger file is an error) and parses a
/// robot file. Throws InputError.
RobotModel load_robot_file(const std::string& path);

/// Names of the robots embedded in the library (host/robots/*.yaml).
std::vector<std::string> catalog_names();
/// The YAML text of a catalog robot. Throws InputError for an unknown name.
const std::string& catalog_yaml(const std::string& name);
/// A catalog robot by name.
RobotModel load_catalog_robot(const std::string& name);

/// `spec` is a catalog name, or a path to a file (anything containing '/' or
/// ending in .yaml/.yml, or an existing file). Throws InputError.
RobotModel load_robot(const std::string& spec);

}  // namespace evoik
