#pragma once
// The task a target sets (its error and Jacobian in the rows it constrains),
// by the reference kinematics in double: for the host's Newton steps (path.cpp's
// toward_mid_range, solver.cpp's polished solutions). Private to the library.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

#include "evoik/kinematics.hpp"
#include "evoik/robot_model.hpp"

namespace evoik {

// the task's sizes: at most 6 rows, at most kMaxJoints columns (no heap)
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxJoints>;
using TaskSquare = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;

/// The rows of the task that `o` asks for: 6 (the whole pose), 5 (the z
/// axis: position and two rotations normal to it), 3 (position).
inline int task_rows(Orientation o) { return o == Orientation::Full ? 6 : o == Orientation::ZAxis ? 5 : 3; }

/// The task at q for a target, in the base frame: its error e (m, rad) and
/// Jacobian A, as task_rows(o) rows, and the tool's errors as the solver
/// measures them (mm, deg). The z axis's rows are the rotations about the
/// tool's x and y axes: the shortest rotation taking its z axis onto the
/// target's, and what the joints do to it (the rotation about z is free).
inline std::pair<double, double> task(const RobotModel& robot, const Eigen::VectorXd& q, const Eigen::Isometry3d& target, Orientation o,
                                      TaskVector& e, TaskMatrix& A) {
  const auto [T, J] = tool_pose_and_jacobian(robot, q);
  e.resize(task_rows(o));
  A.resize(task_rows(o), robot.dof());
  e.head<3>() = target.translation() - T.translation();
  A.topRows<3>() = J.topRows<3>();
  if (o == Orientation::Full) {
    const Eigen::AngleAxisd r(target.linear() * T.linear().transpose());
    e.tail<3>() = r.angle() * r.axis();
    A.bottomRows<3>() = J.bottomRows<3>();
  } else if (o == Orientation::ZAxis) {
    const Eigen::Vector3d z = T.linear().col(2), w = z.cross(target.linear().col(2));
    const double sine = w.norm(), angle = std::atan2(sine, z.dot(target.linear().col(2)));
    // opposite axes: any rotation normal to z, here about the tool's x axis
    const Eigen::Vector3d r = sine > 0 ? Eigen::Vector3d(w * (angle / sine)) : Eigen::Vector3d(T.linear().col(0) * angle);
    for (int k = 0; k < 2; ++k) {
      e[3 + k] = T.linear().col(k).dot(r);
      A.row(3 + k) = T.linear().col(k).transpose() * J.bottomRows<3>();
    }
  }
  return pose_errors(T, target, o);
}

/// `q` carried onto the exact solution of `target` by Gauss-Newton steps of
/// the task (minimal-norm steps: a redundant arm keeps its place along the
/// self-motion), limits ignored: where two answers within the tolerances are
/// one configuration, the solver's tolerances let them differ by degrees near
/// a singularity, and their polished joints by nothing. Up to 12 steps, each
/// moving no joint more than 0.2 rad or 0.05 m; `q` itself (unpolished) where
/// they do not reach 1e-10 rad and 1e-10 of the arm's reach (at least 1 m:
/// double resolves no finer on an arm of kilometres).
inline Eigen::VectorXd polished(const RobotModel& robot, const Eigen::VectorXd& q, const Eigen::Isometry3d& target, Orientation o) {
  const int rows = task_rows(o);
  const double reach = std::isfinite(robot.reach_bound()) ? std::max(1.0, robot.reach_bound()) : 1.0;
  Eigen::VectorXd x = q;
  TaskVector e;
  TaskMatrix A;
  for (int it = 0; it <= 12; ++it) {
    (void)task(robot, x, target, o, e, A);
    if (e.head<3>().lpNorm<Eigen::Infinity>() <= 1e-10 * reach && e.tail(rows - 3).lpNorm<Eigen::Infinity>() <= 1e-10) return x;
    if (it == 12) break;
    const Eigen::LDLT<TaskSquare> f(A * A.transpose() + 1e-12 * TaskSquare::Identity(rows, rows));
    Eigen::VectorXd du = A.transpose() * f.solve(e);
    double worst = 0;
    for (int j = 0; j < robot.dof(); ++j)
      worst = std::max(worst, std::abs(du[j]) / (robot.joint(j).type == JointType::Revolute ? 0.2 : 0.05));
    if (worst > 1) du /= worst;
    x += du;
  }
  return q;
}

}  // namespace evoik
