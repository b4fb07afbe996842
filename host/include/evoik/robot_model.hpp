#pragma once
// A serial chain described by its Denavit-Hartenberg table.
//
// Units inside the library are SI: lengths in metres, angles in radians, for
// the D-H table, joint values, limits and poses. A robot file may declare mm or
// m and deg or rad; the loader converts, and the model remembers the declared
// units so the CLI can print in them.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "evoik/detail/eigen_abi.hpp"

namespace evoik {

enum class JointType { Revolute, Prismatic };
enum class DhConvention {
  Standard,  ///< A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)
  Modified   ///< A_i = Rx(alpha) Tx(a) Rz(theta) Tz(d)  (Craig 1989)
};
enum class LengthUnit { Millimetre, Metre };
enum class AngleUnit { Degree, Radian };

struct Units {
  LengthUnit length = LengthUnit::Metre;
  AngleUnit angle = AngleUnit::Radian;
  double metres_per_unit() const { return length == LengthUnit::Metre ? 1.0 : 1e-3; }
  double radians_per_unit() const;
  std::string length_name() const { return length == LengthUnit::Metre ? "m" : "mm"; }
  std::string angle_name() const { return angle == AngleUnit::Radian ? "rad" : "deg"; }
};

/// One row of the D-H table, in metres and radians. For a revolute joint the
/// joint variable is added to theta; for a prismatic joint it is added to d.
struct Joint {
  JointType type = JointType::Revolute;
  double a = 0, alpha = 0, d = 0, theta = 0;
  bool limited = false;  ///< a revolute joint without limits is continuous
  double min = 0, max = 0;
};

inline constexpr int kMaxJoints = 32;
/// The largest magnitudes a robot may have, so that no finite value overflows
/// the float kernels: lengths (a, d, prismatic limits and home, the tool's
/// offset) in metres, angles (alpha, theta, revolute limits and home) in radians.
inline constexpr double kMaxLength = 1e6;
inline constexpr double kMaxAngle = 1e6;
/// How far (rad or m) a joint value may lie past a limit and still count as
/// within it: for starts and homes (the solver, the command line, the C
/// interface and robot files take the same) and for answers.
inline constexpr double kLimitSlack = 1e-9;

/// What is wrong with a robot name, for RobotModel and robot files alike: empty, not UTF-8, with a control or
/// direction character (a newline breaks every line that names it; U+202E shows it reversed), or blanks only;
/// empty when nothing is.
std::string robot_name_problem(const std::string& name);

/// Validated once when built, immutable afterwards. Throws InputError.
/// `si` (a value in SI) in a unit of `si_per_unit` SI, as a file declares it:
/// of si / si_per_unit and its neighbours a float step either side, the one
/// that reads back (times si_per_unit, as a file's values are read) as `si`
/// itself, the shortest in text where several do (else the quotient). A
/// limit of -125 deg is -125 * (pi / 180) rad, which divided back is
/// -125.00000000000001: a controller checking degrees against the file takes
/// it for past the limit. `prefer` breaks a tie between values as short:
/// -1 the smaller, 1 the larger, 0 the quotient.
double declared_value(double si, double si_per_unit, int prefer = 0);
/// A joint's limit (max, else min) in a unit of `si_per_unit` SI: of the
/// values as short that read back as it, the one within the range (a file's
/// max of -116.51260542880483 deg printed as -116.51260542880482, past it).
double declared_limit(const Joint& j, bool max, double si_per_unit);

class RobotModel {
 public:
  RobotModel(std::string name, DhConvention convention, Units declared_units,
             std::vector<Joint> joints, Eigen::VectorXd home = {},
             Eigen::Isometry3d T_flange_tool = Eigen::Isometry3d::Identity(),
             Eigen::Isometry3d T_base_0 = Eigen::Isometry3d::Identity());

  const std::string& name() const { return name_; }
  DhConvention convention() const { return convention_; }
  const Units& declared_units() const { return units_; }
  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  /// Joint i, 0 to dof() - 1 (else InputError, as every check of the library).
  const Joint& joint(int i) const {
    if (i < 0 || i >= dof()) joint_index_error(i);
    return joints_[static_cast<size_t>(i)];
  }
  const Eigen::VectorXd& home() const { return home_; }
  const Eigen::Isometry3d& T_flange_tool() const { return T_flange_tool_; }
  /// Where the D-H table's frame 0 lies in the base frame, the frame that
  /// targets and tool poses are given in (identity unless the robot file has
  /// a `base`: a robot on a pedestal or tilted, a URDF's base link). The
  /// solver's backends work in frame 0: Solver maps each target into it.
  const Eigen::Isometry3d& T_base_0() const { return T_base_0_; }
  bool has_base() const { return T_base_0_.matrix() != Eigen::Matrix4d::Identity(); }
  /// A base-frame pose in frame 0: T_base_0()^-1 * T_base_x.
  Eigen::Isometry3d in_frame0(const Eigen::Isometry3d& T_base_x) const { return T_0_base_ * T_base_x; }

  /// Upper bound on the distance from frame 0's origin (the base origin
  /// without a `base`) to the tool point (m).
  double reach_bound() const { return reach_bound_; }
  /// The chain's fixed lengths (m): sum of sqrt(a^2 + d^2) over the joints,
  /// a prismatic joint's d its offset alone, plus the tool's offset. It
  /// equals reach_bound() without prismatic joints, and stays finite where a
  /// prismatic joint without limits makes that infinite.
  double fixed_lengths() const { return fixed_lengths_; }
  /// True where no joint values bring the tool point within tolerance_mm of
  /// the position p (m, base frame): p is farther from frame 0's origin than
  /// reach_bound() plus the tolerance.
  bool beyond_reach(const Eigen::Vector3d& p, double tolerance_mm) const {
    return (T_0_base_ * p).norm() * 1000.0 > reach_bound_ * 1000.0 + tolerance_mm;
  }
  /// True if q has dof() finite entries inside the limits (tolerance in joint
  /// units); a joint without limits within kMaxAngle rad or kMaxLength m, as
  /// a file's values (beyond, a turn's fraction is lost to rounding).
  bool within_limits(const Eigen::VectorXd& q, double tolerance = kLimitSlack) const;
  /// The first joint of q (dof() values, else InputError) that within_limits refuses, or -1.
  int first_outside_limits(const Eigen::VectorXd& q, double tolerance = kLimitSlack) const;
  /// InputError unless q holds dof() values ("robot 'R': expected 6 joint values, got 3").
  void check_count(const Eigen::VectorXd& q) const;
  /// a - b per joint (SI), continuous revolute joints the short way round a turn ([-pi, pi]).
  /// These four take dof() values (else InputError).
  Eigen::VectorXd joint_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  /// Clamps to limits and wraps continuous revolute joints into (-pi, pi].
  Eigen::VectorXd normalized(const Eigen::VectorXd& q) const;

  /// Joint values in the file's declared units <-> SI; to declared units by
  /// declared_value, so that a joint at a limit of -125 deg prints as -125.
  Eigen::VectorXd joints_from_declared(const Eigen::VectorXd& q_declared) const;
  Eigen::VectorXd joints_to_declared(const Eigen::VectorXd& q_si) const;
  double joint_unit_scale(int i) const;  ///< SI per declared unit for joint i

  /// "revolute" or "prismatic" per joint, e.g. "RRPR".
  std::string joint_types_string() const;

 private:
  [[noreturn]] void joint_index_error(int i) const;

  std::string name_;
  DhConvention convention_;
  Units units_;
  std::vector<Joint> joints_;
  Eigen::VectorXd home_;
  Eigen::Isometry3d T_flange_tool_;
  Eigen::Isometry3d T_base_0_, T_0_base_;
  double reach_bound_ = 0, fixed_lengths_ = 0;
};

}  // namespace evoik
