#pragma once
// The kernels' per-child math (kernels/evk_math.h) compiled as C++, once for
// double (the threads backend) and once for float (to test what the OpenCL
// kernels compute, on the CPU).
#include <cmath>
#include <cstdint>
#include <vector>

#include "evoik/robot_model.hpp"

namespace evoik::kern {
#include "evk_common.h"

/// sin and cos of x together, double precision (about 1 ulp for |x| < 1e5):
/// Cody-Waite reduction by pi/2 and Cephes' minimax polynomials on
/// [-pi/4, pi/4]. glibc's sincos is several times slower and dominated the
/// threads backend's forward kinematics.
inline void evk_sincos(double x, double* s, double* c) {
  if (!(std::fabs(x) < 1e5)) {  // huge or not finite: the library call
    *s = std::sin(x);
    *c = std::cos(x);
    return;
  }
  const double j = std::nearbyint(x * 0.63661977236758134308);  // 2/pi
  const double y = (x - j * 1.57079632673412561417e+00) - j * 6.07710050650619224932e-11;
  const double z = y * y;
  const double sy = y + y * z * (((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z +
                                    2.75573136213857245213e-6) * z - 1.98412698295895385996e-4) * z +
                                  8.33333333332211858878e-3) * z - 1.66666666666666307295e-1);
  const double cy = 1.0 - 0.5 * z + z * z * (((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z -
                                                2.75573141792967388112e-7) * z + 2.48015872888517045348e-5) * z -
                                              1.38888888888730564116e-3) * z + 4.16666666666665929218e-2);
  switch (static_cast<long long>(j) & 3) {
    case 0: *s = sy; *c = cy; break;
    case 1: *s = cy; *c = -sy; break;
    case 2: *s = -sy; *c = -cy; break;
    default: *s = -cy; *c = sy; break;
  }
}
inline void evk_sincos(float x, float* s, float* c) {
  *s = std::sin(x);
  *c = std::cos(x);
}

namespace d {
using std::atan2; using std::cos; using std::fabs; using std::floor; using std::log; using std::sin;
using std::sqrt;
typedef double evk_real;
// inlined max/min (std::fmax is a libm call); the kernels never pass NaN here
// where it matters: evk_limit_joint handles NaN explicitly.
inline evk_real fmax(evk_real a, evk_real b) { return a > b ? a : b; }
inline evk_real fmin(evk_real a, evk_real b) { return a < b ? a : b; }
#include "evk_math.h"
}  // namespace d

namespace f {
using std::atan2; using std::cos; using std::fabs; using std::floor; using std::log; using std::sin;
using std::sqrt;
typedef float evk_real;
// inlined max/min (std::fmax is a libm call); the kernels never pass NaN here
// where it matters: evk_limit_joint handles NaN explicitly.
inline evk_real fmax(evk_real a, evk_real b) { return a > b ? a : b; }
inline evk_real fmin(evk_real a, evk_real b) { return a < b ? a : b; }
#include "evk_math.h"
}  // namespace f

/// The robot blob of evk_common.h (mm, rad) for a model.
template <typename Real>
std::vector<Real> robot_blob(const RobotModel& robot) {
  std::vector<Real> b(EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * static_cast<size_t>(robot.dof()));
  const Eigen::Isometry3d& T = robot.T_flange_tool();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) b[static_cast<size_t>(3 * i + j)] = static_cast<Real>(T.linear()(i, j));
    b[static_cast<size_t>(9 + i)] = static_cast<Real>(T.translation()[i] * 1000.0);
  }
  for (int j = 0; j < robot.dof(); ++j) {
    const Joint& J = robot.joint(j);
    Real* p = b.data() + EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * j;
    const bool prismatic = J.type == JointType::Prismatic;
    const double unit = prismatic ? 1000.0 : 1.0;
    p[EVK_J_TYPE] = prismatic ? Real(1) : Real(0);
    p[EVK_J_A] = static_cast<Real>(J.a * 1000.0);
    p[EVK_J_COS_ALPHA] = static_cast<Real>(std::cos(J.alpha));
    p[EVK_J_SIN_ALPHA] = static_cast<Real>(std::sin(J.alpha));
    p[EVK_J_D] = static_cast<Real>(J.d * 1000.0);
    p[EVK_J_THETA] = static_cast<Real>(J.theta);
    p[EVK_J_LIMITED] = J.limited ? Real(1) : Real(0);
    p[EVK_J_MIN] = static_cast<Real>(J.min * unit);
    p[EVK_J_MAX] = static_cast<Real>(J.max * unit);
  }
  return b;
}

/// SI joint value -> kernel unit (rad, mm) for joint j.
inline double to_kernel_unit(const RobotModel& robot, int j) {
  return robot.joint(j).type == JointType::Prismatic ? 1000.0 : 1.0;
}

}  // namespace evoik::kern
