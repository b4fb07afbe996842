#include "csv_rows.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <locale>
#include <sstream>

#include "cli_common.hpp"
#include "evoik/errors.hpp"
#include "evoik/pose.hpp"
#include "evoik/solver.hpp"
#include "evoik/detail/decimal.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik::cli {

bool read_line(std::istream& in, std::string& line, bool& too_long, bool skip_long, bool* rest_unread) {
  // kMaxLine characters, a CR where the line ends in CRLF (not counted), and getline's NUL
  thread_local std::vector<char> buf(kMaxLine + 2);
  too_long = false;
  if (rest_unread) *rest_unread = false;
  line.clear();
  in.getline(buf.data(), static_cast<std::streamsize>(buf.size()));
  const std::streamsize got = in.gcount();
  // a read that failed (EIO, a reset socket, a folder as standard input) is no end of the input and no long line:
  // a file stream says so by badbit; std::cin, on stdio, by stdin's error indicator alone (it said end of input)
  if (in.bad() || (&in == &std::cin && std::ferror(stdin))) {
    in.setstate(std::ios::badbit);
    return false;
  }
  if (in.fail() && !in.eof()) {  // kMaxLine + 1 characters and no end of line yet
    in.clear();
    if (skip_long) in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    else if (rest_unread) *rest_unread = true;
    too_long = true;
    return true;
  }
  if (got == 0 && in.eof()) return false;
  const bool delimited = !in.eof();  // the newline was extracted, not stored
  const size_t length = static_cast<size_t>(got - (delimited ? 1 : 0));
  in.clear(in.rdstate() & ~std::ios::failbit);  // a last line without a newline is a line
  if (length > kMaxLine && buf[length - 1] != '\r') {  // kMaxLine + 1 characters, the whole line read
    too_long = true;
    return true;
  }
  line.assign(buf.data(), length);
  return true;
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) fields.push_back(trim(f));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string fields_found(const std::vector<std::string>& fields) {
  std::string s = std::to_string(fields.size());
  // (a value, then nothing: a row of commas alone is no trailing comma)
  if (fields.size() > 1 && fields.back().empty() && !fields[fields.size() - 2].empty()) s += ", the last one empty: a trailing comma?";
  return s;
}

bool all_numbers(const std::vector<std::string>& fields) {
  for (const std::string& f : fields)
    if (detail::read_decimal(f).status == detail::DecimalStatus::NotDecimal) return false;
  return true;
}

namespace {

/// A header field as a name: unquoted ("qw", as Python's csv.QUOTE_NONNUMERIC writes it), lower case.
std::string column_name(const std::string& field) {
  std::string f = field;
  if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = trim(f.substr(1, f.size() - 2));
  std::transform(f.begin(), f.end(), f.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return f;
}

/// The order ("wxyz", "xyzw", ...) in which header[3..6] name a quaternion's parts: four names of one prefix
/// (none, "q", "quat_", "orientation.", ...) each ending in another of x, y, z and w; else "".
std::string quaternion_order(const std::vector<std::string>& header) {
  if (header.size() < 7) return {};
  std::string order, prefix;
  for (std::size_t i = 3; i < 7; ++i) {
    const std::string f = column_name(header[i]);
    if (f.empty() || std::string("xyzw").find(f.back()) == std::string::npos || order.find(f.back()) != std::string::npos) return {};
    if (i == 3) prefix = f.substr(0, f.size() - 1);
    else if (f.compare(0, f.size() - 1, prefix) != 0 || f.size() != prefix.size() + 1) return {};
    order += f.back();
  }
  return order;
}

}  // namespace

bool names_pose_columns(const std::vector<std::string>& header, Rotation* rotation) {
  // a quaternion by its parts' names, whatever names its position and its prefix ("px,py,pz,qw,qx,qy,qz",
  // "x,y,z,quat_w,quat_x,quat_y,quat_z"): only the exact x,y,z,qx,qy,qz,qw and x,y,z,qw,qx,qy,qz were known
  const std::string order = quaternion_order(header);
  if (order == "xyzw" || order == "wxyz") {
    if (rotation) *rotation = order == "xyzw" ? Rotation::QuatXyzw : Rotation::QuatWxyz;
    return true;
  }
  const std::vector<std::string>& names = PoseColumns{Rotation::Zyx}.names();
  if (header.size() < names.size()) return false;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (column_name(header[i]) != names[i]) return false;
  if (rotation) *rotation = Rotation::Zyx;
  return true;
}

std::string rotation_read_anyway(Orientation orientation) {
  return orientation == Orientation::None ? " (the rotation's columns are read with --orientation none too, and ignored)" : "";
}

namespace {

/// Reads descriptor 0 through a buffer of its own (it is not closed); a
/// failed read sets the stream's badbit.
class StdinBuf : public std::streambuf {
 protected:
  int_type underflow() override {
    ssize_t k;
    do k = ::read(STDIN_FILENO, buf_, sizeof buf_);
    while (k < 0 && errno == EINTR);
    if (k < 0) throw std::ios_base::failure(std::strerror(errno));  // (the istream takes it as badbit)
    if (k == 0) return traits_type::eof();
    setg(buf_, buf_, buf_ + k);
    return traits_type::to_int_type(buf_[0]);
  }

 private:
  char buf_[1 << 16];
};

/// An istream that owns its buffer.
class OwnedInput : public std::istream {
 public:
  explicit OwnedInput(std::unique_ptr<std::streambuf> b) : std::istream(b.get()), buf_(std::move(b)) {}

 private:
  std::unique_ptr<std::streambuf> buf_;
};

}  // namespace

std::unique_ptr<std::istream> open_targets(const std::string& path, const std::vector<std::size_t>& columns, const std::string& expected,
                                           const PoseColumns* pose, std::vector<std::string>* header_fields) {
  std::unique_ptr<std::istream> in;
  // as a robot file that cannot be opened is named ("PATH: expected a readable robot file, found no such file")
  const auto unreadable = [&](const std::string& found) {
    return InputError(printable(path, 4096) + ": expected a readable CSV file, found " + found);
  };
  if (path == "/dev/stdin") {
    if (::fcntl(STDIN_FILENO, F_GETFL) < 0)
      throw unreadable("a standard input that cannot be read: " + std::string(std::strerror(errno)));
    in = std::make_unique<OwnedInput>(std::make_unique<StdinBuf>());
  } else {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw unreadable("a directory");
    auto file = std::make_unique<std::filebuf>();
    errno = 0;
    if (!file->open(path, std::ios::in)) {
      throw unreadable(unopenable_file(path, errno));
    }
    in = std::make_unique<OwnedInput>(std::move(file));
  }
  read_targets_header(*in, path, columns, expected, pose, header_fields);
  return in;
}

void read_targets_header(std::istream& in, const std::string& path, const std::vector<std::size_t>& columns, const std::string& expected,
                         const PoseColumns* pose, std::vector<std::string>* header_fields) {
  std::string header;
  bool too_long = false;
  if (!read_line(in, header, too_long, false))
    throw InputError(path + (in.bad() ? ": read failed at line 1 (a folder, or a device that failed?)" : ": expected a header line, found an empty file"));
  if (header.rfind("\xEF\xBB\xBF", 0) == 0) header.erase(0, 3);  // a UTF-8 byte order mark
  if (!header.empty() && header.back() == '\r') header.pop_back();  // CRLF's CR is the line's end, not text a message quotes
  const std::string at = path + ":1: expected " + expected + ", found ";
  if (too_long) throw InputError(at + "a line of more than " + std::to_string(kMaxLine) + " characters");
  if (header.rfind("\xFF\xFE", 0) == 0 || header.rfind("\xFE\xFF", 0) == 0 || header.find('\0') != std::string::npos)
    throw InputError(path + ":1: expected UTF-8 (or ASCII) text, found " +
                     (header.rfind(std::string("\xFF\xFE\0\0", 4), 0) == 0 || header.rfind(std::string("\0\0\xFE\xFF", 4), 0) == 0
                          ? "a UTF-32 byte order mark"
                      : header[0] == '\xFF' || header[0] == '\xFE' ? "a UTF-16 byte order mark"
                                                                  : "a NUL byte (UTF-16 or a binary file?)") +
                     ": save it as UTF-8");
  if (trim(header).empty()) throw InputError(at + "a blank line (the header must be the file's first line)");
  const std::vector<std::string> fields = split_fields(header);
  // the --rotation whose pose columns the header names, if any other than the one asked for
  std::string written_for;
  Rotation named = Rotation::Zyx;
  if (pose && names_pose_columns(fields, &named) && named != pose->rotation)
    written_for = " (the columns of --rotation " + to_string(named) + ")";
  const bool count_fits = std::find(columns.begin(), columns.end(), fields.size()) != columns.end();
  // the count is right, the names are not --rotation's: `found` in the header, and the way out
  const auto not_the_pose_columns = [&](const std::string& found, const std::string& fix) {
    return InputError(path + ":1: expected the pose columns of --rotation " + to_string(pose->rotation) + " (" + pose->list() +
                      "), found " + found + " in " + quote_value(header) + ": " + fix);
  };
  // the quaternion's parts named in an order neither --rotation reads (x,y,z,qz,qy,qx,qw): they would be misread
  if (const std::string order = quaternion_order(fields);
      count_fits && pose && pose->rotation != Rotation::Zyx && !order.empty() && order != "xyzw" && order != "wxyz")
    throw not_the_pose_columns("the quaternion's parts in the order " + order,
                               "evoik reads xyzw (--rotation quat-xyzw) or wxyz (quat-wxyz); reorder the columns");
  if (count_fits && !written_for.empty())  // another --rotation's
    throw not_the_pose_columns("those of --rotation " + to_string(named),
                               "give --rotation " + to_string(named) + ", or name the columns as they are");
  if (!count_fits) throw InputError(at + std::to_string(fields.size()) + " in " + quote_value(header) + written_for);
  if (all_numbers(fields)) throw InputError(at + "a row of numbers (the first line is the header)");
  if (header_fields) *header_fields = fields;
}

Rotation rotation_from_string(const std::string& s) {
  if (s == "zyx") return Rotation::Zyx;
  if (s == "quat-xyzw") return Rotation::QuatXyzw;
  if (s == "quat-wxyz") return Rotation::QuatWxyz;
  throw InputError("--rotation: expected 'zyx', 'quat-xyzw' or 'quat-wxyz', found " + quote_value(s));
}

std::string to_string(Rotation r) {
  switch (r) {
    case Rotation::Zyx: return "zyx";
    case Rotation::QuatXyzw: return "quat-xyzw";
    case Rotation::QuatWxyz: return "quat-wxyz";
  }
  return "?";
}

const std::vector<std::string>& PoseColumns::names() const {
  static const std::vector<std::string> zyx = {"x", "y", "z", "a", "b", "c"}, xyzw = {"x", "y", "z", "qx", "qy", "qz", "qw"},
                                        wxyz = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  return rotation == Rotation::Zyx ? zyx : rotation == Rotation::QuatXyzw ? xyzw : wxyz;
}

std::string PoseColumns::list() const {
  std::string s;
  for (const std::string& n : names()) s += (s.empty() ? "" : ",") + n;
  return s;
}

std::string PoseColumns::describe(const Units& u) const {
  const std::vector<std::string>& n = names();
  std::string rotation_part;
  for (std::size_t i = 3; i < n.size(); ++i) rotation_part += (i > 3 ? "," : "") + n[i];
  return "x,y,z (" + u.length_name() + ")," + rotation_part +
         (rotation == Rotation::Zyx ? " (" + u.angle_name() + ", ZYX)" : " (unit quaternion)");
}

std::string row_numbers(const std::vector<std::string>& fields, std::vector<double>& v, const PoseColumns& columns) {
  return row_numbers(fields, v, columns.names());
}

std::string row_numbers(const std::vector<std::string>& fields, std::vector<double>& v, const std::vector<std::string>& names) {
  v.resize(fields.size());
  for (size_t i = 0; i < fields.size(); ++i) {
    const std::string& s = fields[i];
    // "column 3 (z)", named only for a message
    const auto column = [&] {
      return "column " + std::to_string(i + 1) + " (" + (i < names.size() ? names[i] : "q" + std::to_string(i - names.size() + 1)) + ")";
    };
    const detail::DecimalRead r = detail::read_decimal(s);
    if (r.status == detail::DecimalStatus::NonFinite) return "expected a finite number in " + column() + ", found " + quote_value(s);
    if (r.status != detail::DecimalStatus::Number)
      return "expected a number in " + column() + ", found " + quote_value(s) + detail::decimal_range_note(r.status);
    v[i] = r.value;
  }
  return {};
}

std::string pose_from_values(const RobotModel& robot, std::vector<double> v, Eigen::Isometry3d& T, const PoseColumns& columns) {
  if (v.size() == 3) {  // no rotation: the identity
    v.resize(columns.count(), 0.0);
    if (columns.rotation == Rotation::QuatXyzw) v[6] = 1.0;
    if (columns.rotation == Rotation::QuatWxyz) v[3] = 1.0;
  }
  return row_pose(robot, v, T, columns);
}

std::string joints_from_values(const RobotModel& robot, const std::vector<double>& declared, bool ignore_revolute_limits,
                               Eigen::VectorXd& q) {
  q = robot.joints_from_declared(Eigen::Map<const Eigen::VectorXd>(declared.data(), static_cast<Eigen::Index>(declared.size())));
  return limits_violation(robot, q, ignore_revolute_limits);
}

std::string row_pose(const RobotModel& robot, const std::vector<double>& v, Eigen::Isometry3d& T, const PoseColumns& columns) {
  const Units u = robot.declared_units();
  const Eigen::Vector3d p = Eigen::Vector3d(v[0], v[1], v[2]) * u.metres_per_unit();
  if (columns.rotation == Rotation::Zyx) {
    // Within 1e6 rad, as joint values and a robot file's angles: beyond, a turn's fraction is lost to
    // rounding (a yaw of 1e17 deg was read as -84.4 deg, where 1e17 mod 360 is -80).
    for (int k = 3; k < 6; ++k) {
      if (std::abs(v[k] * u.radians_per_unit()) <= kMaxAngle) continue;
      const double bound = kMaxAngle / u.radians_per_unit();
      detail::TextStream s;
      s << std::setprecision(digits_apart(bound, std::abs(v[k]))) << "expected ZYX angle " << columns.names()[k] << " within " << bound
        << " " << u.angle_name();
      if (u.angle_name() != "rad") s << " (1e6 rad)";
      s << " of 0 (beyond, a turn's fraction is lost to rounding), found " << v[k];
      return s.str();
    }
    T = pose_from_xyz_zyx(p, Eigen::Vector3d(v[3], v[4], v[5]) * u.radians_per_unit());
  } else {
    const Eigen::Quaterniond q = columns.rotation == Rotation::QuatXyzw ? Eigen::Quaterniond(v[6], v[3], v[4], v[5])
                                                                         : Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
    T = Eigen::Isometry3d::Identity();
    if (std::string why = unit_quaternion_rotation(q, columns.list().substr(6), T.linear()); !why.empty()) return why;
    T.translation() = p;
  }
  return target_problem(T);
}

std::string unit_quaternion_rotation(const Eigen::Quaterniond& q, const std::string& names, Eigen::Ref<Eigen::Matrix3d> R) {
  const double norm = q.coeffs().stableNorm();  // (q.norm() overflows to inf past 1e154, underflows to 0 below 1e-154)
  if (!(std::abs(norm - 1.0) <= kQuaternionNormSlack)) {
    detail::TextStream s;
    s << "expected a unit quaternion (" << names << ", norm 1 within " << kQuaternionNormSlack << "), found norm " << norm;
    return s.str();
  }
  R = q.normalized().toRotationMatrix();
  return {};
}

bool StrictRows::next(std::vector<std::string>& fields) {
  bool too_long = false;
  while (read_line(in_, line_, too_long)) {
    ++number_;
    at_ = path_ + ":" + std::to_string(number_) + ": ";
    if (too_long) throw InputError(at_ + "expected a row of at most " + std::to_string(kMaxLine) + " characters, found a longer one");
    if (trim(line_).empty()) continue;  // blank lines are not rows
    fields = split_fields(line_);
    if (fields.size() != columns_)
      throw InputError(at_ + "expected " + std::to_string(columns_) + " values (" + names_ + "), found " + fields_found(fields));
    return true;
  }
  if (in_.bad()) throw InputError(path_ + ": read failed after line " + std::to_string(number_));
  return false;
}

std::vector<double> pose_values(const RobotModel& robot, const Eigen::Isometry3d& T, const PoseColumns& columns) {
  const Units u = robot.declared_units();
  const Eigen::Vector3d p = T.translation() / u.metres_per_unit();
  std::vector<double> v{p.x(), p.y(), p.z()};
  if (columns.rotation == Rotation::Zyx) {
    const Eigen::Vector3d a = zyx_from_rotation(T.linear()) / u.radians_per_unit();
    v.insert(v.end(), {a.x(), a.y(), a.z()});
  } else {
    const Eigen::Quaterniond q = positive_quaternion(T.linear());
    if (columns.rotation == Rotation::QuatXyzw) v.insert(v.end(), {q.x(), q.y(), q.z(), q.w()});
    else v.insert(v.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  for (double& x : v) x += 0.0;  // -0 -> 0
  return v;
}

}  // namespace evoik::cli
