#include "evoik/robot_model.hpp"

#include <algorithm>
#include <iomanip>

#include <charconv>
#include <cmath>
#include <sstream>

#include "evoik/errors.hpp"
#include "evoik/pose.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik {

double Units::radians_per_unit() const { return angle == AngleUnit::Radian ? 1.0 : M_PI / 180.0; }

namespace {
std::string fail_prefix(const std::string& name) { return "robot '" + name + "': "; }
}  // namespace

std::string robot_name_problem(const std::string& name) {
  if (name.empty()) return "expected a non-empty name";
  if (!utf8_without_controls(name)) return "expected a UTF-8 name without control characters, found '" + printable(name) + "'";
  if (name.find_first_not_of(" \t") == std::string::npos) return "expected a name, found only blanks: '" + name + "'";
  return "";
}

RobotModel::RobotModel(std::string name, DhConvention convention, Units declared_units,
                       std::vector<Joint> joints, Eigen::VectorXd home,
                       Eigen::Isometry3d T_flange_tool, Eigen::Isometry3d T_base_0)
    : name_(std::move(name)),
      convention_(convention),
      units_(declared_units),
      joints_(std::move(joints)),
      home_(std::move(home)),
      T_flange_tool_(T_flange_tool),
      T_base_0_(T_base_0) {
  const std::string pre = fail_prefix(name_);
  if (const std::string why = robot_name_problem(name_); !why.empty()) throw InputError("robot: " + why);
  if (joints_.empty() || dof() > kMaxJoints) {
    throw InputError(pre + "expected 1 to " + std::to_string(kMaxJoints) + " joints, found " +
                     std::to_string(dof()));
  }
  // |v| within kMaxLength (m) or kMaxAngle (rad)
  const auto bounded = [&](double v, bool length, const std::string& what) {
    const double bound = length ? kMaxLength : kMaxAngle;
    if (std::abs(v) > bound) {
      detail::TextStream s;
      s << pre << "expected |" << what << "| <= " << bound << (length ? " m" : " rad") << ", found " << v;
      throw InputError(s.str());
    }
  };
  for (int i = 0; i < dof(); ++i) {
    const Joint& j = joints_[static_cast<size_t>(i)];
    for (double v : {j.a, j.alpha, j.d, j.theta})
      if (!std::isfinite(v))
        throw InputError(pre + "joint " + std::to_string(i + 1) + ": expected finite D-H values");
    const std::string name = "joint " + std::to_string(i + 1) + " ";
    const bool prismatic = j.type == JointType::Prismatic;
    bounded(j.a, true, name + "a");
    bounded(j.d, true, name + "d");
    bounded(j.alpha, false, name + "alpha");
    bounded(j.theta, false, name + "theta");
    if (j.limited) {
      if (!std::isfinite(j.min) || !std::isfinite(j.max))
        throw InputError(pre + "joint " + std::to_string(i + 1) + ": expected finite limits");
      bounded(j.min, prismatic, name + "min");
      bounded(j.max, prismatic, name + "max");
      if (!(j.min < j.max)) {
        detail::TextStream s;
        s << pre << "joint " << i + 1 << ": expected min < max, found min " << j.min << " >= max "
          << j.max;
        throw InputError(s.str());
      }
    }
  }
  const bool default_home = home_.size() == 0;
  if (default_home) home_ = Eigen::VectorXd::Zero(dof());
  if (home_.size() != dof())
    throw InputError(pre + "home: expected " + std::to_string(dof()) + " values, found " +
                     std::to_string(home_.size()));
  for (int i = 0; i < dof(); ++i) {
    const Joint& j = joints_[static_cast<size_t>(i)];
    // (named as a robot file names it: "joint 1's home")
    if (!std::isfinite(home_[i]))  // (it said "outside its limits", of a joint without limits too)
      throw InputError(pre + "expected joint " + std::to_string(i + 1) + "'s home finite, found " +
                       (std::isnan(home_[i]) ? "nan" : home_[i] > 0 ? "inf" : "-inf"));
    if (j.limited && (home_[i] < j.min - kLimitSlack || home_[i] > j.max + kLimitSlack)) {
      const char* unit = j.type == JointType::Revolute ? " rad" : " m";
      detail::TextStream s;
      if (default_home)  // (none given: the caller never wrote one, so name the default, as a robot file's message does)
        s << pre << "expected joint " << i + 1 << "'s limits [" << j.min << ", " << j.max << "]" << unit
          << " to contain 0, the default home; give a home";
      else  // to the digits that tell the home from the limit it passes (at 6, "found 1.5708 against [-1.5708, 1.5708]")
        s << std::setprecision(digits_past(j.min, j.max, home_[i])) << pre << "expected joint " << i + 1
          << "'s home within its limits [" << j.min << ", " << j.max << "]" << unit << ", found " << home_[i];
      throw InputError(s.str());
    }
  }
  for (int i = 0; i < dof(); ++i)  // (finite: checked above)
    bounded(home_[i], joints_[static_cast<size_t>(i)].type == JointType::Prismatic, "joint " + std::to_string(i + 1) + "'s home");
  for (const auto& [T, what] : {std::pair<const Eigen::Isometry3d&, const char*>{T_flange_tool_, "tool"}, {T_base_0_, "base"}}) {
    if (!T.matrix().allFinite()) throw InputError(pre + what + ": expected finite values");
    if (const std::string why = bottom_row_problem(T.matrix()); !why.empty()) throw InputError(pre + what + ": " + why);
    for (int k = 0; k < 3; ++k) bounded(T.translation()[k], true, std::string(what) + " xyz's " + "xyz"[k]);
    if (const std::string why = rotation_problem(T.linear()); !why.empty()) throw InputError(pre + what + ": " + why);
  }
  T_0_base_ = T_base_0_.inverse(Eigen::Isometry);

  // Reach bound: each D-H step moves the origin by at most sqrt(a^2 + d^2),
  // with d at its largest magnitude for a prismatic joint.
  double reach = 0, fixed = 0;
  for (const Joint& j : joints_) {
    double dmax = std::abs(j.d);
    if (j.type == JointType::Prismatic)
      dmax = j.limited ? std::max(std::abs(j.d + j.min), std::abs(j.d + j.max))
                       : std::numeric_limits<double>::infinity();
    reach += std::hypot(j.a, dmax);
    fixed += std::hypot(j.a, j.d);
  }
  reach_bound_ = reach + T_flange_tool_.translation().norm();
  fixed_lengths_ = fixed + T_flange_tool_.translation().norm();
}

bool RobotModel::within_limits(const Eigen::VectorXd& q, double tolerance) const {
  return q.size() == dof() && first_outside_limits(q, tolerance) < 0;
}

int RobotModel::first_outside_limits(const Eigen::VectorXd& q, double tolerance) const {
  check_count(q);
  for (int i = 0; i < dof(); ++i) {
    if (!std::isfinite(q[i])) return i;
    const Joint& j = joints_[static_cast<size_t>(i)];
    if (j.limited && (q[i] < j.min - tolerance || q[i] > j.max + tolerance)) return i;
    if (!j.limited && std::abs(q[i]) > (j.type == JointType::Revolute ? kMaxAngle : kMaxLength)) return i;
  }
  return -1;
}

void RobotModel::joint_index_error(int i) const {
  throw InputError("robot '" + name_ + "': expected a joint index from 0 to " + std::to_string(dof() - 1) + ", found " + std::to_string(i));
}

void RobotModel::check_count(const Eigen::VectorXd& q) const {
  if (q.size() != dof())
    throw InputError("robot '" + name_ + "': expected " + std::to_string(dof()) + " joint values, got " + std::to_string(q.size()));
}

Eigen::VectorXd RobotModel::joint_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  check_count(a);  // (a - b of other sizes read past the shorter one)
  check_count(b);
  Eigen::VectorXd d = a - b;
  for (int i = 0; i < dof(); ++i) {
    const Joint& j = joints_[static_cast<size_t>(i)];
    if (j.type == JointType::Revolute && !j.limited) d[i] = std::remainder(d[i], 2 * M_PI);
  }
  return d;
}

Eigen::VectorXd RobotModel::normalized(const Eigen::VectorXd& q) const {
  check_count(q);
  Eigen::VectorXd r = q;
  for (int i = 0; i < dof(); ++i) {
    const Joint& j = joints_[static_cast<size_t>(i)];
    if (j.limited) {
      r[i] = std::min(j.max, std::max(j.min, r[i]));
    } else if (j.type == JointType::Revolute) {
      r[i] = std::remainder(r[i], 2 * M_PI);  // [-pi, pi]
      if (r[i] <= -M_PI) r[i] += 2 * M_PI;
    }
  }
  return r;
}

double RobotModel::joint_unit_scale(int i) const {
  return joint(i).type == JointType::Revolute ? units_.radians_per_unit() : units_.metres_per_unit();
}

Eigen::VectorXd RobotModel::joints_from_declared(const Eigen::VectorXd& q) const {
  check_count(q);
  Eigen::VectorXd r = q;
  for (int i = 0; i < dof(); ++i) r[i] *= joint_unit_scale(i);
  return r;
}

namespace {
/// Digits of the shortest text that reads back as x.
std::ptrdiff_t shortest_length(double x) {
  char buf[32];
  return std::to_chars(buf, buf + sizeof buf, x).ptr - buf;
}

}  // namespace

double declared_value(double q, double scale, int prefer) {
  if (scale == 1.0 || !std::isfinite(q)) return q;
  const double d = q / scale;
  double best = d;
  bool exact = d * scale == q;
  std::ptrdiff_t length = shortest_length(d);
  for (const double c : {std::nextafter(d, -HUGE_VAL), std::nextafter(d, HUGE_VAL)}) {
    if (c * scale != q) continue;
    const std::ptrdiff_t l = shortest_length(c);
    if (!exact || l < length || (l == length && prefer != 0 && (prefer < 0 ? c < best : c > best))) {
      best = c;
      length = l;
      exact = true;
    }
  }
  return best;
}

double declared_limit(const Joint& j, bool max, double scale) { return declared_value(max ? j.max : j.min, scale, max ? -1 : 1); }

Eigen::VectorXd RobotModel::joints_to_declared(const Eigen::VectorXd& q) const {
  check_count(q);
  Eigen::VectorXd r = q;
  for (int i = 0; i < dof(); ++i) {
    const Joint& J = joints_[static_cast<size_t>(i)];
    const bool at_limit = J.limited && (r[i] == J.max || r[i] == J.min);  // (printed as the limit is)
    r[i] = at_limit ? declared_limit(J, r[i] == J.max, joint_unit_scale(i)) : declared_value(r[i], joint_unit_scale(i));
  }
  return r;
}

std::string RobotModel::joint_types_string() const {
  std::string s;
  for (const Joint& j : joints_) s += j.type == JointType::Revolute ? 'R' : 'P';
  return s;
}

}  // namespace evoik
