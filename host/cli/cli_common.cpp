// Shared pieces of the evoik CLI (cli_common.hpp): parsing of lists, joints
// and targets, units and JSON of results, used by the subcommands and by the
// C interface (host/capi).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <iomanip>
#include <locale>
#include <set>
#include <sstream>
#include <vector>

#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/pose.hpp"
#include "evoik/robot_file.hpp"
#include "cli_common.hpp"
#include "evoik/detail/decimal.hpp"
#include "evoik/detail/text_stream.hpp"

#include <charconv>

using evoik::InputError;
using json = nlohmann::json;

namespace evoik::cli {

std::string fewer_joints_hint(const RobotModel& robot, Orientation orientation) {
  if (robot.dof() >= 6 || orientation != Orientation::Full) return "";
  return robot.name() + " has " + std::to_string(robot.dof()) + (robot.dof() == 1 ? " joint" : " joints") +
         ": a full pose has 6 coordinates, and only poses its joints give are reached (--orientation z-axis asks for 5, "
         "none for the position's 3)";
}

RobotModel load_robot_noted(const std::string& spec) {
  RobotModel r = load_robot(spec);
  const std::vector<std::string> names = catalog_names();
  std::error_code ec;
  if (std::find(names.begin(), names.end(), spec) != names.end() &&
      std::filesystem::is_regular_file(spec, ec))  // (a folder of that name is no robot file)
    std::cerr << "evoik: note: " << quote_value(spec) << " is the catalog's robot; for the file of that name here, give ./" << spec << "\n";
  return r;
}

std::vector<double> parse_list(const std::string& flag, const std::string& text, int expected,
                               const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    // blanks around an item allowed ("1, 2, 3"), as around a single number's flag
    const detail::DecimalRead r = detail::read_decimal(trim(item));
    if (r.status != detail::DecimalStatus::Number)
      throw InputError(flag + ": expected " + what + ", found " + quote_value(item) + detail::decimal_range_note(r.status) + " in " +
                       quote_value(text));
    v.push_back(r.value);
  }
  if (!text.empty() && text.back() == ',') throw InputError(flag + ": expected " + what + ", found a trailing comma in " + quote_value(text));
  if (expected >= 0 && static_cast<int>(v.size()) != expected)
    throw InputError(flag + ": expected " + std::to_string(expected) + " values (" + what + "), found " +
                     std::to_string(v.size()) + " in " + quote_value(text));
  return v;
}

std::string limits_violation(const RobotModel& robot, const Eigen::VectorXd& q, bool ignore_revolute_limits, bool si) {
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& j = robot.joint(i);
    const bool finite = std::isfinite(q[i]);
    const double bound = j.type == JointType::Revolute ? kMaxAngle : kMaxLength;  // SI, as RobotModel::within_limits
    const bool free = !j.limited || (ignore_revolute_limits && j.type == JointType::Revolute);
    if (finite && free && std::abs(q[i]) <= bound) continue;
    if (finite && !free && q[i] >= j.min - kLimitSlack && q[i] <= j.max + kLimitSlack) continue;  // as the solver's start_problem
    // a message (streams only here: this runs for every start and row)
    const double k = si ? 1.0 : robot.joint_unit_scale(i);
    const Units& u = robot.declared_units();
    const std::string unit = " " + (j.type == JointType::Revolute ? (si ? "rad" : u.angle_name()) : (si ? "m" : u.length_name()));
    detail::TextStream s;
    if (!finite) {
      s << "expected q" << i + 1 << " finite, found " << q[i];
    } else if (free) {
      // (as many digits as show the value past the bound: at 6, 5.72958e+07 deg and 5.72958e+07 looked alike)
      s << std::setprecision(digits_apart(bound / k, std::abs(q[i]) / k)) << "expected q" << i + 1 << " within " << bound / k << unit
        << " of 0 (a joint without limits), found " << q[i] / k;
    } else {
      const double lo = declared_limit(j, false, k), hi = declared_limit(j, true, k), x = declared_value(q[i], k);
      s << std::setprecision(digits_past(lo, hi, x)) << "expected q" << i + 1 << " within [" << lo << ", " << hi << "]"
        << unit << ", found " << x;
      if (ignore_revolute_limits && j.type == JointType::Prismatic) s << " (--ignore-limits drops revolute joints' limits only)";
    }
    return s.str();
  }
  return "";
}

std::string quote_value(const std::string& text) {
  bool cut = false;
  const std::string shown = "'" + printable(text, 40, &cut) + "'";
  return cut ? shown + " (" + std::to_string(text.size()) + " characters)" : shown;
}

Eigen::VectorXd parse_joints(const RobotModel& robot, const std::string& flag, const std::string& text,
                             bool ignore_revolute_limits) {
  const std::vector<double> v = parse_list(flag, text, robot.dof(),
                                           "joint values q1,...,q" + std::to_string(robot.dof()) + " in " + joint_units(robot));
  Eigen::VectorXd q;
  if (const std::string why = joints_from_values(robot, v, ignore_revolute_limits, q); !why.empty()) throw InputError(flag + ": " + why);
  return q;
}

std::string joint_columns(int n) { return n == 1 ? std::string("q1") : "q1..q" + std::to_string(n); }

std::string joint_units(const RobotModel& robot) {
  std::string s;
  bool rev = false, pri = false;
  for (const auto& j : robot.joints()) (j.type == JointType::Revolute ? rev : pri) = true;
  if (rev) s += robot.declared_units().angle_name() + " (revolute)";
  if (pri) s += std::string(rev ? ", " : "") + robot.declared_units().length_name() + " (prismatic)";
  return s;
}

Eigen::Isometry3d parse_target(const RobotModel& robot, const std::string& flag, const std::string& text, bool position_only,
                               const PoseColumns& columns) {
  const auto u = robot.declared_units();
  const std::string what = columns.describe(u);
  const std::size_t n = columns.count();
  std::vector<double> v = parse_list(flag, text, position_only ? -1 : static_cast<int>(n), what);
  if (position_only && v.size() != 3 && v.size() != n)
    throw InputError(flag + ": expected 3 values (x,y,z in " + u.length_name() + ") or " + std::to_string(n) + " (" + what +
                     "), found " + std::to_string(v.size()) + " in " + quote_value(text));
  Eigen::Isometry3d T;  // (x,y,z alone, position only: the rotation is not used)
  if (const std::string why = pose_from_values(robot, v, T, columns); !why.empty()) throw InputError(flag + ": " + why);
  return T;
}

std::string flag_message(const std::string& what) {
  static const char* const flags[] = {"population", "parents", "noise", "alpha-floor", "alpha-decay", "tol-pos", "tol-ori", "weight-pos", "max-generations",
                                      "solutions", "solution-generations", "solution-separation"};
  for (const char* f : flags)
    if (what.rfind(std::string(f) + ": ", 0) == 0) return "--" + what;
  if (const std::string w = "fitness weights: "; what.rfind(w, 0) == 0) return "--weight-pos and --weight-ori: " + what.substr(w.size());
  // a float backend's tolerance check behind the place it names ("voxel (0, 0, 3) at (...) m: tol-pos: ..."); not
  // the C interface's "options: tol-pos: expected a number", which names the key of its options object
  if (const size_t at = what.find(": tol-pos: "); at != std::string::npos && what.rfind("options: ", 0) != 0)
    return what.substr(0, at + 2) + "--" + what.substr(at + 2);
  return what;
}

void hide_options(CLI::App* sub, std::initializer_list<const char*> names) {
  for (const char* name : names) sub->get_option(name)->group("");
}

void add_rotation_option(CLI::App* sub, std::string& value) {
  sub->add_option("--rotation", value,
                  "how targets give their rotation: zyx (default: a,b,c, ZYX angles in the robot's angle unit), quat-xyzw "
                  "(qx,qy,qz,qw, a unit quaternion vector part first, as ROS and tf2) or quat-wxyz (qw,qx,qy,qz, scalar first)")
      ->check(one_of({"zyx", "quat-xyzw", "quat-wxyz"}));
}

std::string json_text(const json& j) { return j.dump(2, ' ', false, json::error_handler_t::replace); }

json units_json(const RobotModel& robot) {
  return {{"length", robot.declared_units().length_name()}, {"angle", robot.declared_units().angle_name()}};
}

json pose_json(const RobotModel& robot, const Eigen::Isometry3d& T) {
  const auto u = robot.declared_units();
  const std::vector<double> zyx = pose_values(robot, T, PoseColumns{Rotation::Zyx});        // x,y,z,a,b,c
  const std::vector<double> xyzw = pose_values(robot, T, PoseColumns{Rotation::QuatXyzw});  // x,y,z,qx,qy,qz,qw (w >= 0)
  json m = json::array();
  for (int r = 0; r < 4; ++r) {
    json row = json::array();
    for (int c = 0; c < 4; ++c) row.push_back(c == 3 && r < 3 ? T.matrix()(r, c) / u.metres_per_unit() : T.matrix()(r, c));
    m.push_back(row);
  }
  return {{"position", {zyx[0], zyx[1], zyx[2]}},
          {"zyx", {zyx[3], zyx[4], zyx[5]}},
          {"quaternion_xyzw", {xyzw[3], xyzw[4], xyzw[5], xyzw[6]}},
          {"matrix", m}};
}

json result_json(const RobotModel& robot, const Result& res, bool several) {
  const Eigen::VectorXd q = robot.joints_to_declared(res.joints);
  json out = {{"converged", res.converged()},
              {"status", to_string(res.status)},
              {"generations", res.generations},
              {"joints", std::vector<double>(q.data(), q.data() + q.size())},
              {"position_error_mm", error_digits(res.position_error_mm)},
              {"orientation_error_deg", error_digits(res.orientation_error_deg)}};
  if (several) {
    json all = json::array();
    for (const Solution& x : res.solutions) {
      const Eigen::VectorXd d = robot.joints_to_declared(x.joints);
      all.push_back({{"joints", std::vector<double>(d.data(), d.data() + d.size())},
                     {"position_error_mm", error_digits(x.position_error_mm)},
                     {"orientation_error_deg", error_digits(x.orientation_error_deg)},
                     {"generation", x.generation}});
    }
    out["solutions"] = all;
  }
  return out;
}

std::ostream& operator<<(std::ostream& out, Exact x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x.value);
  return out.write(buf, r.ptr - buf);
}

double error_digits(double x) {
  if (!std::isfinite(x) || x == 0) return x;
  float f = static_cast<float>(x);
  if (std::abs(static_cast<double>(f)) > std::abs(x)) f = std::nextafter(f, 0.0f);  // toward zero (a double error)
  char buf[48];
  auto r = std::to_chars(buf, buf + sizeof buf, f);
  double y = x;
  std::from_chars(buf, r.ptr, y);
  if (std::abs(y) <= std::abs(x)) return y;
  // the shortest digits read above: 9 significant digits of f toward zero (within half a float's step of f)
  r = std::to_chars(buf, buf + sizeof buf, static_cast<double>(f), std::chars_format::scientific, 16);
  const char* e = std::find(buf, r.ptr, 'e');
  const std::ptrdiff_t mantissa = (buf[0] == '-' ? 1 : 0) + 10;  // "d." and 8 decimals
  std::string t(buf, buf + mantissa);
  t.append(e, static_cast<std::size_t>(r.ptr - e));
  std::from_chars(t.data(), t.data() + t.size(), y);
  return y;
}

std::ostream& operator<<(std::ostream& out, ErrorDigits x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, error_digits(x.value));
  return out.write(buf, r.ptr - buf);
}

double user_digits(double x) {
  if (!std::isfinite(x) || x == 0) return x;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 15);
  double y = x;
  std::from_chars(buf, r.ptr, y);
  return y;
}

int text_decimals(const std::string& unit) { return unit == "m" || unit == "rad" ? 6 : 4; }

namespace {
/// At least `decimals`, or as many as show `x`'s first digit and `digits - 1` more (at most 15).
int decimals_to_show(double x, int digits, int decimals) {
  if (!std::isfinite(x) || !(x > 0)) return decimals;
  return std::clamp(digits - 1 - static_cast<int>(std::floor(std::log10(x))), decimals, 15);
}
}  // namespace

int length_decimals(const RobotModel& robot) {
  const double size_m = std::isfinite(robot.reach_bound()) ? robot.reach_bound() : robot.fixed_lengths();
  const Units& u = robot.declared_units();
  return decimals_to_show(size_m / u.metres_per_unit(), 4, text_decimals(u.length_name()));
}

int error_decimals(double tolerance) { return decimals_to_show(tolerance, 3, 4); }

std::string fixed_text(double x, int decimals) {
  detail::TextStream s;
  s << std::fixed << std::setprecision(decimals) << x;
  std::string t = s.str();
  if (std::isfinite(x) && t[0] == '-' && t.find_first_of("123456789") == std::string::npos) t.erase(0, 1);  // (-inf keeps its sign)
  return t;
}

std::string format_joints(const RobotModel& robot, const Eigen::VectorXd& q_declared) {
  const int angle = text_decimals(robot.declared_units().angle_name()), length = length_decimals(robot);
  std::string s;
  for (Eigen::Index i = 0; i < q_declared.size(); ++i)
    s += (i ? ", " : "") + fixed_text(q_declared[i], robot.joint(static_cast<int>(i)).type == JointType::Revolute ? angle : length);
  return s;
}

std::string a_json_type(const json& v) {
  const std::string t = v.type_name();
  return (t == "array" || t == "object" ? "an " : t == "null" ? "" : "a ") + t;
}

namespace {

/// The first number literal of `text` (JSON already parsed) that is not 0 but
/// underflows a double to 0: nlohmann's DOM reads 1e-400 as 0 without a word.
class UnderflowSeeker : public json::json_sax_t {
 public:
  std::string found;
  bool number_float(double, const std::string& s) override {
    if (detail::read_decimal(s).status == detail::DecimalStatus::Underflow) found = s;
    return found.empty();
  }
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(json::number_integer_t) override { return true; }
  bool number_unsigned(json::number_unsigned_t) override { return true; }
  bool string(std::string&) override { return true; }
  bool binary(json::binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(std::string&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t, const std::string&, const json::exception&) override { return false; }
};

}  // namespace

std::string parse_json_object(const std::string& text, json& out) {
  // (the parser said "unexpected end of input" at the NUL: UTF-16 or binary input named as batch names it)
  if (const size_t nul = text.find('\0'); nul != std::string::npos)
    return "expected a JSON object in UTF-8 (or ASCII) text, found a NUL byte at column " + std::to_string(nul + 1) +
           " (UTF-16, or a binary stream?)";
  std::vector<std::set<std::string>> keys;  // per open object
  std::string twice;
  bool too_deep = false, zero = false;
  const json::parser_callback_t note = [&](int depth, json::parse_event_t event, json& parsed) {
    // (depth: the arrays and objects around this one) deeper values are dropped, not kept: copying and writing a value
    // recurse, and 32000 arrays in a line of serve's overflowed a stack of 1 MiB
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) && depth >= kMaxJsonDepth) {
      too_deep = true;
      return false;
    }
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    else if (event == json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    else if (event == json::parse_event_t::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second && twice.empty())
      twice = parsed.get<std::string>();
    else if (event == json::parse_event_t::value && parsed.is_number_float() && parsed.get<double>() == 0) zero = true;
    return true;
  };
  try {
    out = json::parse(text, note);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number no double holds
    std::string why = e.what();  // "[json.exception.parse_error.101] parse error at line 1, column 7: ..."
    if (const auto at = why.find("] "); at != std::string::npos) why.erase(0, at + 2);
    // its "last read: '...'" is the text as it came (control characters as <U+0001>): bytes that are no UTF-8 escaped
    if (!utf8_without_controls(why)) why = printable(why, std::string::npos);
    if (dynamic_cast<const json::out_of_range*>(&e)) {
      // nlohmann's "number overflow parsing '1e400'" as the decimal reader says it
      const std::string said = "number overflow parsing '";
      const size_t at = why.find(said), end = at == std::string::npos ? at : why.find('\'', at + said.size());
      if (end == std::string::npos) return "expected numbers a double holds, found " + why;
      return "expected numbers a double holds, found " + why.substr(at + said.size() - 1, end - at - said.size() + 2) +
             detail::decimal_range_note(detail::DecimalStatus::Overflow);
    }
    return "expected a JSON object, found text that is not JSON (" + why + ")";
  }
  if (too_deep) {
    out = json();
    return "expected JSON nested at most " + std::to_string(kMaxJsonDepth) + " deep, found arrays or objects nested deeper";
  }
  if (zero) {  // (a 0 read: its literal may be one a double cannot hold)
    UnderflowSeeker seeker;
    json::sax_parse(text, &seeker);
    if (!seeker.found.empty()) {
      out = json();
      return "expected numbers a double holds, found " + quote_value(seeker.found) + detail::decimal_range_note(detail::DecimalStatus::Underflow);
    }
  }
  if (!out.is_object()) return "expected a JSON object, found " + a_json_type(out);
  if (!twice.empty()) return "expected each key once in an object, found " + quote_value(twice) + " twice";
  return {};
}

}  // namespace evoik::cli
