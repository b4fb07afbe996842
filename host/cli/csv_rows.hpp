#pragma once
// Reading the CSV files of targets that evoik batch and evoik path take: lines
// of bounded length, comma-separated fields, decimal numbers, x,y,z,a,b,c rows.
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "evoik/backend.hpp"
#include "evoik/robot_model.hpp"

namespace evoik::cli {

/// The longest line read (a header or a row), characters.
inline constexpr std::size_t kMaxLine = std::size_t{1} << 16;

/// The next line of `in` into `line` (false at the end of the input). A line
/// longer than kMaxLine (a CR before its newline not counted) sets `too_long`, leaves `line` empty and, where
/// skip_long, is skipped to its end: no input makes a line take unbounded
/// memory. Otherwise `*rest_unread` (where given) says whether its end is still
/// to read (serve answers first: a line without end, /dev/zero, had no answer).
/// A last line without a newline is a line. A read that fails is false
/// too, with in.bad() set (std::cin's too, where only stdin's error indicator
/// said so): the caller names it.
bool read_line(std::istream& in, std::string& line, bool& too_long, bool skip_long = true, bool* rest_unread = nullptr);
std::string trim(const std::string& s);
/// The comma-separated fields of a line, trimmed (a trailing comma ends in an empty field).
std::vector<std::string> split_fields(const std::string& line);
/// fields.size() as a wrong count's message gives it, naming an empty last field ("7, the last one empty: a
/// trailing comma?").
std::string fields_found(const std::vector<std::string>& fields);
/// Whether every field reads as a number (a header line must not: a file
/// without a header would lose its first row), inf and 1e400 included.
bool all_numbers(const std::vector<std::string>& fields);
/// How a target's rotation is written (--rotation): ZYX angles a,b,c in the
/// robot's angle unit, or a unit quaternion, vector part first (qx,qy,qz,qw:
/// ROS, tf2, SciPy, Pinocchio's XYZQUAT) or scalar first (qw,qx,qy,qz: Eigen's
/// constructor, MuJoCo, cuRobo).
enum class Rotation { Zyx, QuatXyzw, QuatWxyz };
/// "zyx", "quat-xyzw", "quat-wxyz" (the --rotation values).
Rotation rotation_from_string(const std::string& s);  ///< throws InputError
std::string to_string(Rotation r);
/// The columns of a pose: x,y,z then the rotation's.
struct PoseColumns {
  Rotation rotation = Rotation::Zyx;
  std::size_t count() const { return rotation == Rotation::Zyx ? 6 : 7; }
  /// The column names, e.g. {"x","y","z","qx","qy","qz","qw"}.
  const std::vector<std::string>& names() const;
  /// "x,y,z,a,b,c".
  std::string list() const;
  /// "x,y,z (mm),a,b,c (deg, ZYX)" or "x,y,z (mm),qx,qy,qz,qw (unit quaternion)".
  std::string describe(const Units& units) const;
};
/// " (the rotation's columns are read with --orientation none too, and
/// ignored)" for a header's message where the orientation is none, else "":
/// a file of x,y,z alone was refused without a word why.
std::string rotation_read_anyway(Orientation orientation);
/// Opens a CSV file of targets at `path` and reads its header line, which
/// must have one of the column counts in `columns` and not be a row of
/// numbers (a file without a header would lose its first row); a UTF-8 byte
/// order mark is skipped. `expected` names the header ("a header line of 6
/// columns (x,y,z,a,b,c)"). Throws InputError "PATH: ..." or
/// "PATH:1: expected ..., found ...".
/// With `pose`: a header whose first names are another --rotation's pose
/// columns exactly (x,y,z,qw,qx,qy,qz under quat-xyzw, case aside) is refused
/// too, naming the --rotation it is written for: a quaternion in the other
/// order would be read as another rotation without a word.
/// `header`, where given, receives the header's fields.
/// "/dev/stdin" (stdin_dash's "-") is read from descriptor 0 as it is, not
/// opened again: a socket, and a file already read in part, as they are.
std::unique_ptr<std::istream> open_targets(const std::string& path, const std::vector<std::size_t>& columns, const std::string& expected,
                                           const PoseColumns* pose = nullptr, std::vector<std::string>* header = nullptr);
/// open_targets on an open stream (`path` for its messages): reads and checks
/// the header line, leaving `in` at the first data row.
void read_targets_header(std::istream& in, const std::string& path, const std::vector<std::size_t>& columns, const std::string& expected,
                         const PoseColumns* pose = nullptr, std::vector<std::string>* header = nullptr);
/// Whether a header's first fields are a pose's columns, as some --rotation
/// names them (case aside): into *rotation where they are.
bool names_pose_columns(const std::vector<std::string>& header, Rotation* rotation = nullptr);
/// The data rows of a CSV file after its header, for the commands that refuse
/// a bad row (path, fk --joints-file): the fields of each row that is not
/// blank, with "PATH:LINE: " for its messages; a line over kMaxLine
/// characters, a row of another column count and a failed read are
/// InputErrors naming the line.
class StrictRows {
 public:
  /// `names`: the columns for a message ("x,y,z,a,b,c", "q1..q6").
  StrictRows(std::istream& in, std::string path, std::size_t columns, std::string names)
      : in_(in), path_(std::move(path)), columns_(columns), names_(std::move(names)) {}
  /// The next row's fields; false at the end of the input.
  bool next(std::vector<std::string>& fields);
  /// "PATH:LINE: " of the row last read.
  const std::string& at() const { return at_; }
  /// Its line number (from 1, the header's).
  std::uint64_t line() const { return number_; }

 private:
  std::istream& in_;
  std::string path_;
  std::size_t columns_;
  std::string names_, line_, at_;
  std::uint64_t number_ = 1;
};
/// A pose as the columns write it, in the robot's declared units: x,y,z then
/// ZYX angles or the unit quaternion with w >= 0 in the columns' order
/// (-0 written as 0).
std::vector<double> pose_values(const RobotModel& robot, const Eigen::Isometry3d& T, const PoseColumns& columns);
/// The fields of a target row as numbers into `v`: empty where they all are,
/// else "expected a [finite] number in column C (NAME), found 'S'"; the first
/// columns are the pose's (columns.names()), the rest q1, q2, ...
std::string row_numbers(const std::vector<std::string>& fields, std::vector<double>& v, const PoseColumns& columns = {});
/// As above, the first columns named by `names` (none: every column is q1, q2, ...).
std::string row_numbers(const std::vector<std::string>& fields, std::vector<double>& v, const std::vector<std::string>& names);
/// The pose in the first columns.count() values of `v` (robot units) as
/// T_base_tool (SI) into `T`: empty, or what is wrong with it (a quaternion
/// whose norm is not 1 within 1e-3, evoik::target_problem). A quaternion is
/// normalised; q and -q are the same rotation.
std::string row_pose(const RobotModel& robot, const std::vector<double>& v, Eigen::Isometry3d& T, const PoseColumns& columns = {});
/// As row_pose, where `v` may also hold x,y,z alone (a position without a
/// rotation: the identity, for targets whose orientation is not asked for).
std::string pose_from_values(const RobotModel& robot, std::vector<double> v, Eigen::Isometry3d& T, const PoseColumns& columns = {});
/// Joint values in the robot's declared units into `q` (SI): empty, or
/// "expected qJ within [min, max], found v" (limits_violation).
std::string joints_from_values(const RobotModel& robot, const std::vector<double>& declared, bool ignore_revolute_limits,
                               Eigen::VectorXd& q);
/// How far a quaternion's norm may be from 1 (rounding of printed values).
inline constexpr double kQuaternionNormSlack = 1e-3;
/// The rotation of a quaternion whose norm is within kQuaternionNormSlack of 1
/// (normalised) into R: empty, or "expected a unit quaternion (NAMES, norm 1
/// within 0.001), found norm N" (NaN components included).
std::string unit_quaternion_rotation(const Eigen::Quaterniond& q, const std::string& names, Eigen::Ref<Eigen::Matrix3d> R);

}  // namespace evoik::cli
