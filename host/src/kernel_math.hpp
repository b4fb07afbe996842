#pragma once
// The kernels' per-child math (kernels/evk_math.h) compiled as C++, once for
// double (the threads backend's scalar reference) and once for float (what
// the OpenCL float kernels and the threads backend's float packs compute).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "evoik/backend.hpp"
#include "evoik/errors.hpp"
#include "evoik/kinematics.hpp"
#include "evoik/robot_model.hpp"

namespace evoik::kern {
#include "evk_common.h"

/// The minimax polynomials of Cephes' sin and cos on [-pi/4, pi/4], for
/// double and for packs of doubles (kernel_pack.hpp): the same operations in
/// the same order, so every lane rounds as the scalar does.
template <class T>
inline void evk_sincos_poly(T y, T* s, T* c) {
  const T z = y * y;
  *s = y + y * z * (((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z +
                       2.75573136213857245213e-6) * z - 1.98412698295895385996e-4) * z +
                     8.33333333332211858878e-3) * z - 1.66666666666666307295e-1);
  *c = 1.0 - 0.5 * z + z * z * (((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z -
                                   2.75573141792967388112e-7) * z + 2.48015872888517045348e-5) * z -
                                 1.38888888888730564116e-3) * z + 4.16666666666665929218e-2);
}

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
  double sy, cy;
  evk_sincos_poly(y, &sy, &cy);
  switch (static_cast<long long>(j) & 3) {
    case 0: *s = sy; *c = cy; break;
    case 1: *s = cy; *c = -sy; break;
    case 2: *s = -sy; *c = -cy; break;
    default: *s = -cy; *c = sy; break;
  }
}

inline double evk_sel(bool m, double a, double b) { return m ? a : b; }

/// The power of two p with p^2 x in [1, 4), for x > 0 normal (evk_math.h's
/// equilibration): from the exponent bits, exact.
inline double evk_pow2_rsqrt(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  const long long e = static_cast<long long>((b >> 52) & 0x7ff) - 1023;
  const std::uint64_t r = static_cast<std::uint64_t>(1023 - (e >> 1)) << 52;
  double p;
  std::memcpy(&p, &r, sizeof p);
  return p;
}
inline float evk_pow2_rsqrt(float x) { return std::ldexp(1.0f, -(std::ilogb(x) >> 1)); }

/// atan2 for double and for packs of doubles, within a few ulp of libm's:
/// reduction to t = min/max in [0, 1], Cephes' atan (t > 0.66 reduced by
/// pi/4, then its rational minimax approximation), and the octant. The same
/// operations in every lane, so scalar and packs round alike. Returns +pi for
/// y = -0, x < 0 (libm: -pi); the kernels pass y >= 0.
template <class T>
inline T evk_atan2_generic(T y, T x) {
  using std::fabs;
  const T ax = fabs(x), ay = fabs(y);
  const auto swap = ay > ax;
  const T num = evk_sel(swap, ax, ay), den = evk_sel(swap, ay, ax);
  const T t = evk_sel(den > 0.0, num / den, T(0.0));
  const auto big = t > 0.66;
  const T xr = evk_sel(big, (t - 1.0) / (t + 1.0), t);
  const T z = xr * xr;
  const T pn = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
                1.228866684490136173410e2) * z - 6.485021904942025371773e1;
  const T qd = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
                4.853903996359136964868e2) * z + 1.945506571482613964425e2;
  const double pio2 = 1.57079632679489661923, pio4 = 7.85398163397448309616e-1, more = 6.123233995736765886130e-17;
  T r = xr * (z * pn / qd) + xr;
  r = evk_sel(big, T(pio4) + (r + 0.5 * more), r);
  r = evk_sel(swap, T(pio2) - r + more, r);
  r = evk_sel(x < 0.0, T(2.0 * pio2) - r + 2.0 * more, r);
  return evk_sel(y < 0.0, -r, r);
}

namespace d {
inline double atan2(double y, double x) { return evk_atan2_generic(y, x); }
using std::cos; using std::fabs; using std::floor; using std::log; using std::sin;
using std::sqrt;
typedef double evk_real;
// inlined max/min (std::fmax is a libm call); the kernels never pass NaN here
// where it matters: evk_limit_joint handles NaN explicitly.
inline evk_real fmax(evk_real a, evk_real b) { return a > b ? a : b; }
inline evk_real fmin(evk_real a, evk_real b) { return a < b ? a : b; }
#include "evk_math.h"
}  // namespace d

// float: the OpenCL float kernels' arithmetic, their branch-free polynomial
// sincos and atan2 included (EVK_FLOAT_POLYNOMIALS), as the threads backend's
// float packs (kern::pf) compute it in every lane
namespace f {
using std::cos; using std::fabs; using std::floor; using std::log; using std::rint; using std::sin;
using std::sqrt;
typedef float evk_real;
// inlined max/min (std::fmax is a libm call); the kernels never pass NaN here
// where it matters: evk_limit_joint handles NaN explicitly.
inline evk_real fmax(evk_real a, evk_real b) { return a > b ? a : b; }
inline evk_real fmin(evk_real a, evk_real b) { return a < b ? a : b; }
#define EVK_FLOAT_POLYNOMIALS 1
#include "evk_math.h"
#undef EVK_FLOAT_POLYNOMIALS
}  // namespace f

/// Millimetres per kernel length unit: 1 (the kernels work in mm), or for a
/// robot whose reach bound passes 10 m, its reach over 10 m, so that its
/// lengths in kernel units stay those of a 10 m arm; for one within 10 mm,
/// its reach over 10 mm, those of a 10 mm arm. The damped systems' floor of
/// 1e-9 trace(A) grows with the square of the lengths: on an arm of 10 km the
/// position rows outweighed the orientation rows so far that the orientation
/// never converged (3 of 20 targets at 1 mm / 0.5 deg), and on one of 1 um
/// links the orientation rows damped the position away (7 of 100 targets
/// converged at 1 % of a link, 67 of 100 on links of 3 um). A robot whose
/// reach has no bound (a prismatic joint without limits) keeps 1 mm: its
/// fixed lengths do not size it (a slide of any travel beside offsets of
/// 1e-9 mm converged on 0 of 30 targets in their unit), and limits on the
/// slide give it a reach and its unit.
inline double kernel_length_mm(const RobotModel& robot) {
  const double reach_mm = robot.reach_bound() * 1000.0;
  constexpr double kLargest = 1e4, kSmallest = 10;  // mm: robots within keep the kernels' bits as they were
  if (!std::isfinite(reach_mm) || !(reach_mm > 0)) return 1.0;
  return reach_mm > kLargest ? reach_mm / kLargest : reach_mm < kSmallest ? reach_mm / kSmallest : 1.0;
}

/// What both backends' kernels can run: 1 to EVK_MAX_JOINTS joints, 1 <= parents <= population (InputError naming
/// `backend` otherwise; the threads backend took parents 8 of population 4, and indexed past its arrays).
inline void check_kernel_config(const char* backend, const RobotModel& robot, const KernelConfig& config) {
  if (robot.dof() < 1 || robot.dof() > EVK_MAX_JOINTS || config.population < 1 || config.parents < 1 ||
      config.parents > config.population)
    throw InputError(std::string(backend) + ": expected 1 to " + std::to_string(EVK_MAX_JOINTS) +
                     " joints and 1 <= parents <= population");
}

/// The robot blob of evk_common.h (kernel length units, rad) for a model, with the orientation target of its solves.
template <typename Real>
std::vector<Real> robot_blob(const RobotModel& robot, Orientation orientation = Orientation::Full) {
  const double per_m = 1000.0 / kernel_length_mm(robot);  // kernel length units per metre
  std::vector<Real> b(EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * static_cast<size_t>(robot.dof()));
  b[EVK_ROBOT_ORIENTATION] = static_cast<Real>(orientation == Orientation::ZAxis  ? EVK_ORIENT_Z_AXIS
                                               : orientation == Orientation::None ? EVK_ORIENT_NONE
                                                                                  : EVK_ORIENT_FULL);
  bool revolute = false, prismatic = false;
  for (const Joint& J : robot.joints()) (J.type == JointType::Prismatic ? prismatic : revolute) = true;
  b[EVK_ROBOT_MIXED] = revolute && prismatic ? Real(1) : Real(0);
  const Eigen::Isometry3d& T = robot.T_flange_tool();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) b[static_cast<size_t>(3 * i + j)] = static_cast<Real>(T.linear()(i, j));
    b[static_cast<size_t>(9 + i)] = static_cast<Real>(T.translation()[i] * per_m);
  }
  for (int j = 0; j < robot.dof(); ++j) {
    const Joint& J = robot.joint(j);
    Real* p = b.data() + EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * j;
    const bool prismatic = J.type == JointType::Prismatic;
    const double unit = prismatic ? per_m : 1.0;
    p[EVK_J_TYPE] = prismatic ? Real(1) : Real(0);
    p[EVK_J_A] = static_cast<Real>(J.a * per_m);
    p[EVK_J_COS_ALPHA] = static_cast<Real>(std::cos(J.alpha));
    p[EVK_J_SIN_ALPHA] = static_cast<Real>(std::sin(J.alpha));
    p[EVK_J_D] = static_cast<Real>(J.d * per_m);
    p[EVK_J_THETA] = static_cast<Real>(theta_offset(J));  // (within half a turn, as the reference FK takes it)
    p[EVK_J_LIMITED] = J.limited ? Real(1) : Real(0);
    p[EVK_J_MIN] = static_cast<Real>(J.min * unit);
    p[EVK_J_MAX] = static_cast<Real>(J.max * unit);
  }
  return b;
}

/// SI joint value -> kernel unit (rad, kernel length unit) for joint j.
inline double to_kernel_unit(const RobotModel& robot, int j) {
  return robot.joint(j).type == JointType::Prismatic ? 1000.0 / kernel_length_mm(robot) : 1.0;
}

}  // namespace evoik::kern
