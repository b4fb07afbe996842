#pragma once
// Reading the CSV files of targets that evoik batch and evoik path take: lines
// of bounded length, comma-separated fields, decimal numbers, x,y,z,a,b,c rows.
#include <Eigen/Geometry>

#include <cstddef>
#include <fstream>
#include <istream>
#include <string>
#include <vector>

#include "evoik/robot_model.hpp"

namespace evoik::cli {

/// The longest line read (a header or a row), characters.
inline constexpr std::size_t kMaxLine = std::size_t{1} << 16;

/// The next line of `in` into `line` (false at the end of the input). A line
/// longer than kMaxLine sets `too_long`, leaves `line` empty and, where
/// skip_long, is skipped to its end: no input makes a line take unbounded
/// memory. A last line without a newline is a line.
bool read_line(std::istream& in, std::string& line, bool& too_long, bool skip_long = true);
std::string trim(const std::string& s);
/// The comma-separated fields of a line, trimmed (a trailing comma ends in an empty field).
std::vector<std::string> split_fields(const std::string& line);
/// Whether the whole of `s` reads as a decimal number (into *x): hex (0x10,
/// 0x1p-1) is not one; inf and nan are, to be refused as not finite.
bool read_number(const std::string& s, double* x);
/// Whether every field reads as a number (a header line must not: a file
/// without a header would lose its first row).
bool all_numbers(const std::vector<std::string>& fields);
/// Opens a CSV file of targets at `path` and reads its header line, which
/// must have one of the column counts in `columns` and not be a row of
/// numbers (a file without a header would lose its first row); a UTF-8 byte
/// order mark is skipped. `expected` names the header ("a header line of 6
/// columns (x,y,z,a,b,c)"). Throws InputError "PATH: ..." or
/// "PATH:1: expected ..., found ...".
std::ifstream open_targets(const std::string& path, const std::vector<std::size_t>& columns, const std::string& expected);
/// The fields of a target row as numbers into `v`: empty where they all are,
/// else "expected a [finite] number in column C (NAME), found 'S'"; columns 1
/// to 6 are x,y,z,a,b,c, the rest q1, q2, ...
std::string row_numbers(const std::vector<std::string>& fields, std::vector<double>& v);
/// x,y,z,a,b,c in the robot's units (ZYX angles) as T_base_tool (SI) into
/// `T`: empty, or what is wrong with the target (evoik::target_problem).
std::string row_pose(const RobotModel& robot, const std::vector<double>& v, Eigen::Isometry3d& T);

}  // namespace evoik::cli
