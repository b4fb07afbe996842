/* evoik per-child math, written once for both backends.
 *
 * Include after defining:
 *   evk_real            the scalar type (float or double)
 * No include guard: C++ includes it once per scalar type inside a namespace.
 *
 * Internal units: joint values in rad (revolute) or mm (prismatic); positions
 * in mm. ("mm" is the kernel length unit: 1 mm, or for a robot of more than
 * 10 m reach its reach / 10 m, set by the host, kern::kernel_length_mm, which
 * converts the errors back to mm.) The solver works in "scaled" units that make position and orientation
 * commensurate the way the paper does: pose errors in mm and degrees, joint
 * steps in degrees (revolute) or mm (prismatic; with revolute joints in the
 * chain, the unit evk_prismatic_scale gives). Jacobians are stored
 * column-major, J[6 * c + r].
 */
#include "evk_common.h"

/* Lane-parallel instantiation (the C++ packs of kernel_pack.hpp, OpenCL
 * vector types in generation.cl with EVK_W > 1): an includer that defines
 * EVK_PACK also defines evk_real as a pack of lanes and these macros, and its
 * own evk_stream_words; otherwise they
 * take their scalar meaning. Data-dependent control flow is written with them,
 * so that one source serves OpenCL (one work-item), scalar C++ and packs:
 *   EVK_MASK            a per-lane truth value (scalar: int)
 *   EVK_SELECT(m, a, b) per lane, m ? a : b
 *   EVK_ANY(m)          whether any lane's m holds (guards work that only some
 *                       lanes need; scalar: m)
 *   EVK_SCALAR          the type of the robot blob (scalar in every lane)
 *   EVK_RNG             the random stream of a child (a pack: one per lane)
 * and the function evk_stream_words (below). */
#ifndef EVK_PACK
#define EVK_MASK int
#define EVK_SELECT(m, a, b) ((m) ? (a) : (b))
#define EVK_ANY(m) (m)
#define EVK_SCALAR evk_real
#define EVK_RNG evk_rng
#endif

#define EVK_C(x) ((evk_real)(x))
#define EVK_S(x) ((EVK_SCALAR)(x))
#if defined(EVK_OPENCL) && EVK_DOUBLE
#define EVK_SINCOS(x, s, c) (*(s) = sincos((x), (c)))
#elif defined(EVK_OPENCL) || defined(EVK_FLOAT_POLYNOMIALS)
/* float (OpenCL, and the threads backend's float packs, which define
 * EVK_FLOAT_POLYNOMIALS): branch-free polynomial sincos (Cephes' sinf/cosf on
 * [-pi/4, pi/4]), so that a compiler can vectorize across work-items without
 * a library call; written with EVK_SELECT, so that it also serves vector
 * types (EVK_W > 1, the C++ packs). */
EVK_FN void evk_sincos_f(evk_real x, evk_real* s, evk_real* c) {
  const evk_real j = rint(x * 0.636619772367581343f);
  const evk_real y = (x - j * 1.5707963705062866f) + j * 4.37113900018624283e-8f;
  const evk_real z = y * y;
  const evk_real sy = y + y * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
  const evk_real cy = 1.0f - 0.5f * z + z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
  const evk_real q = j - 4.0f * floor(j * 0.25f); /* the quadrant, 0 to 3 (exact) */
  const EVK_MASK odd = (q == 1.0f) | (q == 3.0f);
  const evk_real a = EVK_SELECT(odd, cy, sy); /* sin up to sign */
  const evk_real b = EVK_SELECT(odd, sy, cy); /* cos up to sign */
  *s = EVK_SELECT(q >= 2.0f, -a, a);
  *c = EVK_SELECT((q == 1.0f) | (q == 2.0f), -b, b);
}
#define EVK_SINCOS(x, s, c) evk_sincos_f((x), (s), (c))
/* float: branch-free atan2 (Cephes' atanf polynomial after reduction to
 * |t| <= tan(pi/8)), for the same reason. */
EVK_FN evk_real evk_atan2_f(evk_real y, evk_real x) {
  const evk_real ax = fabs(x), ay = fabs(y);
  const evk_real mx = fmax(ax, ay), mn = fmin(ax, ay);
  const evk_real a = mn / fmax(mx, (evk_real)1e-30f); /* [0, 1] */
  const EVK_MASK big = a > 0.414213562373095f;
  const evk_real t = EVK_SELECT(big, (a - 1.0f) / (a + 1.0f), a);
  const evk_real z = t * t;
  evk_real r = EVK_SELECT(big, (evk_real)0.785398163397448f, (evk_real)0.0f) +
               t + t * z * (-3.33329491539e-1f + z * (1.99777106478e-1f + z * (-1.38776856032e-1f + z * 8.05374449538e-2f)));
  r = EVK_SELECT(ay > ax, 1.57079632679490f - r, r);
  r = EVK_SELECT(x < 0.0f, 3.14159265358979f - r, r);
  return EVK_SELECT(y < 0.0f, -r, r);
}
#define EVK_ATAN2(y, x) evk_atan2_f((y), (x))
#endif
#ifndef EVK_ATAN2
#define EVK_ATAN2(y, x) atan2((y), (x))
#endif
#ifndef EVK_OPENCL
#ifndef EVK_SINCOS
#define EVK_SINCOS(x, s, c) evk_sincos((x), (s), (c)) /* defined by the C++ includer */
#endif
#define EVK_POW2_RSQRT(x) evk_pow2_rsqrt(x)           /* defined by the C++ includer */
#else
/* The power of two p with p^2 x in [1, 4), x > 0 normal: an exact scaling. */
#define EVK_POW2_RSQRT(x) ldexp(EVK_C(1), -(ilogb(x) >> 1))
#endif
#define EVK_PI EVK_S(3.14159265358979323846)
#define EVK_TWO_PI EVK_S(6.283185307179586477)
#define EVK_DEG EVK_S(57.295779513082320877) /* degrees per radian */
#define EVK_RAD EVK_S(0.017453292519943295769) /* radians per degree */

typedef struct {
  evk_real r[9]; /* row-major rotation */
  evk_real p[3]; /* mm */
} evk_frame;

EVK_FN void evk_frame_identity(evk_frame* T) {
  for (int i = 0; i < 9; ++i) T->r[i] = EVK_C(0);
  T->r[0] = T->r[4] = T->r[8] = EVK_C(1);
  T->p[0] = T->p[1] = T->p[2] = EVK_C(0);
}

/* T <- T * M, with M given by rotation m (row-major) and translation t. */
EVK_FN void evk_frame_mul(evk_frame* T, const evk_real* m, const evk_real* t) {
  evk_real r[9];
  evk_real p[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      r[3 * i + j] = T->r[3 * i] * m[j] + T->r[3 * i + 1] * m[3 + j] + T->r[3 * i + 2] * m[6 + j];
    p[i] = T->r[3 * i] * t[0] + T->r[3 * i + 1] * t[1] + T->r[3 * i + 2] * t[2] + T->p[i];
  }
  for (int i = 0; i < 9; ++i) T->r[i] = r[i];
  for (int i = 0; i < 3; ++i) T->p[i] = p[i];
}

/* T <- T * A_j(q) for joint j of the robot blob. */
EVK_FN void evk_apply_joint(evk_frame* T, EVK_ROBOT_AS const EVK_SCALAR* robot, int j, int modified,
                            evk_real q) {
  EVK_ROBOT_AS const EVK_SCALAR* J = robot + EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * j;
  const int prismatic = J[EVK_J_TYPE] > EVK_S(0.5);
  const evk_real theta = J[EVK_J_THETA] + (prismatic ? EVK_C(0) : q);
  const evk_real d = J[EVK_J_D] + (prismatic ? q : EVK_C(0));
  evk_real ct, st;
  EVK_SINCOS(theta, &st, &ct);
  const EVK_SCALAR ca = J[EVK_J_COS_ALPHA], sa = J[EVK_J_SIN_ALPHA], a = J[EVK_J_A];
  /* Column by column (X, Y, Z are the columns of T's rotation): cheaper than
   * a general product, and the values stay in registers. */
  evk_real* r = T->r;
  for (int i = 0; i < 3; ++i) {
    const evk_real X = r[3 * i], Y = r[3 * i + 1], Z = r[3 * i + 2];
    if (modified) { /* Rx(alpha) Tx(a) Rz(theta) Tz(d) */
      const evk_real Y1 = ca * Y + sa * Z;
      const evk_real Z1 = ca * Z - sa * Y;
      r[3 * i] = ct * X + st * Y1;
      r[3 * i + 1] = ct * Y1 - st * X;
      r[3 * i + 2] = Z1;
      T->p[i] += a * X + d * Z1;
    } else { /* Rz(theta) Tz(d) Tx(a) Rx(alpha) */
      const evk_real X1 = ct * X + st * Y;
      const evk_real Y1 = ct * Y - st * X;
      r[3 * i] = X1;
      r[3 * i + 1] = ca * Y1 + sa * Z;
      r[3 * i + 2] = ca * Z - sa * Y1;
      T->p[i] += d * Z + a * X1;
    }
  }
}

EVK_FN void evk_apply_tool(evk_frame* T, EVK_ROBOT_AS const EVK_SCALAR* robot) {
  /* T <- T * [m t] with the flange-to-tool transform of the blob */
  evk_real r[9];
  evk_real p[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      r[3 * i + j] = T->r[3 * i] * robot[j] + T->r[3 * i + 1] * robot[3 + j] + T->r[3 * i + 2] * robot[6 + j];
    p[i] = T->r[3 * i] * robot[9] + T->r[3 * i + 1] * robot[10] + T->r[3 * i + 2] * robot[11] + T->p[i];
  }
  for (int i = 0; i < 9; ++i) T->r[i] = r[i];
  for (int i = 0; i < 3; ++i) T->p[i] = p[i];
}

/* Tool pose T_base_tool at q. */
EVK_FN void evk_fk(EVK_ROBOT_AS const EVK_SCALAR* robot, int n, int modified, const evk_real* q,
                   evk_frame* T) {
  evk_frame_identity(T);
  EVK_UNROLLED for (int j = 0; j < n; ++j) evk_apply_joint(T, robot, j, modified, q[j]);
  evk_apply_tool(T, robot);
}

/* Tool pose and the geometric Jacobian in scaled units (rows: mm and deg per
 * joint unit, joint units deg or mm), column-major J[6 * c + r]. */
EVK_FN void evk_fk_jacobian(EVK_ROBOT_AS const EVK_SCALAR* robot, int n, int modified,
                            const evk_real* q, evk_frame* T, evk_real* J) {
  evk_real z[3 * EVK_ARRAY_JOINTS];
  evk_real o[3 * EVK_ARRAY_JOINTS];
  evk_frame_identity(T);
  EVK_UNROLLED for (int j = 0; j < n; ++j) {
    if (modified) evk_apply_joint(T, robot, j, modified, q[j]);
    for (int i = 0; i < 3; ++i) {
      z[3 * j + i] = T->r[3 * i + 2];
      o[3 * j + i] = T->p[i];
    }
    if (!modified) evk_apply_joint(T, robot, j, modified, q[j]);
  }
  evk_apply_tool(T, robot);
  EVK_UNROLLED for (int j = 0; j < n; ++j) {
    EVK_ROBOT_AS const EVK_SCALAR* P = robot + EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * j;
    const evk_real zx = z[3 * j], zy = z[3 * j + 1], zz = z[3 * j + 2];
    evk_real* c = J + 6 * j;
    if (P[EVK_J_TYPE] > EVK_S(0.5)) {
      c[0] = zx; c[1] = zy; c[2] = zz;
      c[3] = EVK_C(0); c[4] = EVK_C(0); c[5] = EVK_C(0);
    } else {
      const evk_real dx = T->p[0] - o[3 * j], dy = T->p[1] - o[3 * j + 1], dz = T->p[2] - o[3 * j + 2];
      c[0] = (zy * dz - zz * dy) * EVK_RAD;
      c[1] = (zz * dx - zx * dz) * EVK_RAD;
      c[2] = (zx * dy - zy * dx) * EVK_RAD;
      c[3] = zx; c[4] = zy; c[5] = zz;
    }
  }
}

/* Rotation vector (radians) of a rotation matrix R (row-major), and its angle. */
EVK_FN evk_real evk_log_rotation(const evk_real* R, evk_real* w) {
  const evk_real vx = R[7] - R[5], vy = R[2] - R[6], vz = R[3] - R[1]; /* 2 sin(t) axis */
  evk_real c = (R[0] + R[4] + R[8] - EVK_C(1)) * EVK_C(0.5);
  c = fmin(EVK_C(1), fmax(EVK_C(-1), c));
  const evk_real s2 = sqrt(vx * vx + vy * vy + vz * vz); /* 2 sin(t) */
  const evk_real angle = EVK_ATAN2(EVK_C(0.5) * s2, c);
  /* angle/(2 sin(angle)), -> 1/2 as angle -> 0 */
  const evk_real f = EVK_SELECT(s2 > EVK_C(1e-6), angle / s2, EVK_C(0.5));
  w[0] = vx * f; w[1] = vy * f; w[2] = vz * f;
  const EVK_MASK near_pi = !(c > EVK_C(-0.8));
  if (EVK_ANY(near_pi)) {
    /* near pi: axis from the symmetric part, sign from the skew part */
    const evk_real omc = EVK_C(1) - c;
    const evk_real sx = sqrt(fmax(EVK_C(0), (R[0] - c) / omc));
    const evk_real sy = sqrt(fmax(EVK_C(0), (R[4] - c) / omc));
    const evk_real sz = sqrt(fmax(EVK_C(0), (R[8] - c) / omc));
    const EVK_MASK use_x = (sx >= sy) & (sx >= sz);
    const EVK_MASK use_y = (!use_x) & (sy >= sz);
    const evk_real pivot = EVK_SELECT(use_x, sx, EVK_SELECT(use_y, sy, sz));
    const evk_real h = EVK_C(1) / (EVK_C(2) * omc * pivot);
    const evk_real xy = (R[1] + R[3]) * h, xz = (R[2] + R[6]) * h, yz = (R[5] + R[7]) * h;
    const evk_real ax = EVK_SELECT(use_x, sx, EVK_SELECT(use_y, xy, xz));
    const evk_real ay = EVK_SELECT(use_y, sy, EVK_SELECT(use_x, xy, yz));
    const evk_real az = EVK_SELECT(use_x, xz, EVK_SELECT(use_y, yz, sz));
    const evk_real norm = sqrt(ax * ax + ay * ay + az * az);
    const evk_real sign = EVK_SELECT((ax * vx + ay * vy + az * vz) < EVK_C(0), EVK_C(-1), EVK_C(1));
    const evk_real g = sign * angle / norm;
    w[0] = EVK_SELECT(near_pi, ax * g, w[0]);
    w[1] = EVK_SELECT(near_pi, ay * g, w[1]);
    w[2] = EVK_SELECT(near_pi, az * g, w[2]);
  }
  return angle;
}

/* v (3 reals) <- v - (v . z) z, z the tool's z axis of T: the part of v
 * normal to it. */
EVK_FN void evk_normal_to_tool_z(const evk_frame* T, evk_real* v) {
  const evk_real along = v[0] * T->r[2] + v[1] * T->r[5] + v[2] * T->r[8];
  v[0] -= along * T->r[2];
  v[1] -= along * T->r[5];
  v[2] -= along * T->r[8];
}

/* Pose error of T against the target (Rt row-major, pt mm):
 * e = [pt - p (mm); w (deg)] with w the rotation vector (base frame) that
 * takes T's orientation to the one sought, as `orientation` says:
 *   EVK_ORIENT_FULL    log(Rt * R^T): the whole rotation;
 *   EVK_ORIENT_Z_AXIS  the shortest rotation taking the tool's z axis onto the
 *                      target's: axis z x zt (its part along z, rounding,
 *                      removed), angle atan2(|z x zt|, z . zt) (anti-parallel
 *                      axes: about the tool's x axis); w is normal to z;
 *   EVK_ORIENT_NONE    w = 0, and the orientation error is 0.
 * The Jacobian's rotation rows are reduced to match (evk_free_rotation).
 * Returns that rotation's angle in deg (the orientation error); *pos_err gets
 * |pt - p| in mm. */
EVK_FN evk_real evk_pose_error(const evk_frame* T, const evk_real* Rt, const evk_real* pt, int orientation,
                               evk_real* e, evk_real* pos_err) {
  e[0] = pt[0] - T->p[0];
  e[1] = pt[1] - T->p[1];
  e[2] = pt[2] - T->p[2];
  *pos_err = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  if (orientation == EVK_ORIENT_NONE) {
    e[3] = e[4] = e[5] = EVK_C(0);
    return EVK_C(0);
  }
  if (orientation == EVK_ORIENT_Z_AXIS) {
    const evk_real zx = T->r[2], zy = T->r[5], zz = T->r[8];
    evk_real axis[3] = {zy * Rt[8] - zz * Rt[5], zz * Rt[2] - zx * Rt[8], zx * Rt[5] - zy * Rt[2]};
    /* normal to z also in float: near anti-parallel axes the rounding of the
     * cross product is as large as the product, and would tilt the half turn */
    evk_normal_to_tool_z(T, axis);
    const evk_real cx = axis[0], cy = axis[1], cz = axis[2];
    const evk_real s = sqrt(cx * cx + cy * cy + cz * cz);          /* sin(angle) */
    const evk_real c = zx * Rt[2] + zy * Rt[5] + zz * Rt[8];      /* cos(angle) */
    const evk_real angle = EVK_ATAN2(s, c);
    const EVK_MASK apart = s > EVK_C(1e-6);
    const evk_real f = EVK_SELECT(apart, angle / s, EVK_C(1)) * EVK_DEG; /* angle / sin(angle) -> 1 */
    const EVK_MASK flip = (!apart) & (c < EVK_C(0));               /* anti-parallel: a half turn about x */
    const evk_real h = angle * EVK_DEG;
    e[3] = EVK_SELECT(flip, T->r[0] * h, cx * f);
    e[4] = EVK_SELECT(flip, T->r[3] * h, cy * f);
    e[5] = EVK_SELECT(flip, T->r[6] * h, cz * f);
    return h;
  }
  evk_real E[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      E[3 * i + j] = Rt[3 * i] * T->r[3 * j] + Rt[3 * i + 1] * T->r[3 * j + 1] +
                     Rt[3 * i + 2] * T->r[3 * j + 2];
  evk_real w[3];
  const evk_real angle = evk_log_rotation(E, w);
  e[3] = w[0] * EVK_DEG;
  e[4] = w[1] * EVK_DEG;
  e[5] = w[2] * EVK_DEG;
  return angle * EVK_DEG;
}

/* The orientation target of the robot blob (EVK_ORIENT_*). */
EVK_FN int evk_orientation(EVK_ROBOT_AS const EVK_SCALAR* robot) { return (int)robot[EVK_ROBOT_ORIENTATION]; }

/* The Jacobian (6 x n column-major, scaled units) of what evk_pose_error asks
 * for, from the whole pose's at T: position only, rotation rows 0; the z axis
 * only, rotation rows projected normal to the tool's z axis (I - z z^T), the
 * turn about z being free. Otherwise the steps would ask for no rotation (or
 * no turn about z) and spend the free joints on holding it: 2-5.5x the
 * generations for targets near the workspace boundary (tests/test_solver.cpp,
 * OrientationTargets). Position only with 4 or 5 joints keeps the rows: the
 * left pseudo-inverse's n x n system would have rank 3, singular in float
 * (runaway steps on the Puma's first five joints in a review); its steps hold
 * the rotation instead, as before this reduction (2.8 against 3.2 mean
 * generations there). */
EVK_FN void evk_free_rotation(int orientation, int n, const evk_frame* T, evk_real* J) {
  if (orientation == EVK_ORIENT_NONE && (n <= 3 || n >= 6)) {
    EVK_UNROLLED for (int c = 0; c < n; ++c) J[6 * c + 3] = J[6 * c + 4] = J[6 * c + 5] = EVK_C(0);
  } else if (orientation == EVK_ORIENT_Z_AXIS) {
    EVK_UNROLLED for (int c = 0; c < n; ++c) evk_normal_to_tool_z(T, J + 6 * c + 3);
  }
}

/* Whether joint j of the robot blob is prismatic. */
EVK_FN int evk_is_prismatic(EVK_ROBOT_AS const EVK_SCALAR* robot, int j) {
  return robot[EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * j + EVK_J_TYPE] > EVK_S(0.5);
}

/* The scaled unit of a prismatic joint's steps (kernel length units) at a
 * configuration whose analytic Jacobian J (scaled units) is given: the norm
 * of J's largest revolute column (the length its lever moves per degree, the
 * degree itself included), at least 1. J's prismatic columns are multiplied
 * by it; returns it (1 where nothing changes: a chain without prismatic or
 * without revolute joints (the blob's EVK_ROBOT_MIXED, set once by the host),
 * and the paper's method, whose eq. (4) steps by 0.01 mm). Marquardt's damping is relative to each task row: where a row
 * mixes revolute columns of long levers with a prismatic one (a boom 50 m
 * out: 870 mm per degree against 1 mm per mm), the directions that only the
 * prismatic joint reaches were damped to about 1e-4 of the step asked, and
 * reachable targets stayed millimetres off for 1000 generations (a review's
 * robot with an unlimited prismatic joint). At one scale the damping treats
 * the joints alike; a revolute-only chain's arithmetic is unchanged. */
EVK_FN evk_real evk_prismatic_scale(EVK_ROBOT_AS const EVK_SCALAR* robot, int n, int numeric_jacobian, evk_real* J) {
  if (!(robot[EVK_ROBOT_MIXED] > EVK_S(0.5)) || numeric_jacobian) return EVK_C(1);
  evk_real big = EVK_C(1);
  EVK_UNROLLED for (int j = 0; j < n; ++j) {
    if (evk_is_prismatic(robot, j)) continue;
    evk_real n2 = EVK_C(0);
    for (int r = 0; r < 6; ++r) n2 += J[6 * j + r] * J[6 * j + r];
    big = fmax(big, n2);
  }
  const evk_real ps = sqrt(big);
  EVK_UNROLLED for (int j = 0; j < n; ++j)
    if (evk_is_prismatic(robot, j))
      for (int r = 0; r < 6; ++r) J[6 * j + r] *= ps;
  return ps;
}

/* Scaled joint unit -> internal unit for joint j: deg -> rad, and a
 * prismatic joint's ps (evk_prismatic_scale; 1 for eq. (4)) -> kernel length
 * units. */
EVK_FN evk_real evk_step_scale(EVK_ROBOT_AS const EVK_SCALAR* robot, int j, evk_real ps) {
  return evk_is_prismatic(robot, j) ? ps : EVK_C(EVK_RAD);
}

/* The paper's eq. (4): forward differences of the pose with a step of 0.01
 * scaled joint units (0.01 deg or 0.01 mm), in scaled units. */
#define EVK_NUMERIC_STEP EVK_C(0.01)
EVK_FN void evk_fk_numeric_jacobian(EVK_ROBOT_AS const EVK_SCALAR* robot, int n, int modified,
                                    const evk_real* q, evk_frame* T, evk_real* J) {
  evk_fk(robot, n, modified, q, T);
  evk_real qh[EVK_ARRAY_JOINTS];
  EVK_UNROLLED for (int j = 0; j < n; ++j) qh[j] = q[j];
  EVK_UNROLLED for (int c = 0; c < n; ++c) {
    qh[c] = q[c] + EVK_NUMERIC_STEP * evk_step_scale(robot, c, EVK_C(1));
    evk_frame Th;
    evk_fk(robot, n, modified, qh, &Th);
    qh[c] = q[c];
    evk_real e[6];
    evk_real unused;
    /* error of T against Th as target = [ph - p; log(Rh R^T)] */
    evk_pose_error(T, Th.r, Th.p, EVK_ORIENT_FULL, e, &unused);
    for (int r = 0; r < 6; ++r) J[6 * c + r] = e[r] / EVK_NUMERIC_STEP;
  }
}

/* Factorisation A = L D L^T in place (A is dim x dim, row-major, dim <= 6;
 * the unit lower triangle L overwrites A's strict lower triangle), inv[j] =
 * 1 / D(j, j). No square roots. Pivots are floored so that a singular A gives
 * a bounded solution rather than NaN. */
EVK_FN void evk_ldl_factor(int dim, evk_real* A, evk_real* inv) {
  evk_real D[6];
  EVK_UNROLLED for (int j = 0; j < dim; ++j) {
    evk_real w[6]; /* L(j, k) D(k, k) */
    evk_real d = A[dim * j + j];
    EVK_UNROLLED for (int k = 0; k < j; ++k) {
      w[k] = A[dim * j + k] * D[k];
      d -= A[dim * j + k] * w[k];
    }
    D[j] = fmax(d, EVK_C(1e-12));
    inv[j] = EVK_C(1) / D[j];
    EVK_UNROLLED for (int i = j + 1; i < dim; ++i) {
      evk_real t = A[dim * i + j];
      EVK_UNROLLED for (int k = 0; k < j; ++k) t -= A[dim * i + k] * w[k];
      A[dim * i + j] = t * inv[j];
    }
  }
}

/* b <- (L D L^T)^-1 b with the factor of evk_ldl_factor. */
EVK_FN void evk_ldl_solve(int dim, const evk_real* L, const evk_real* inv, evk_real* b) {
  EVK_UNROLLED for (int i = 0; i < dim; ++i) { /* L z = b */
    evk_real t = b[i];
    EVK_UNROLLED for (int k = 0; k < i; ++k) t -= L[dim * i + k] * b[k];
    b[i] = t;
  }
  EVK_UNROLLED for (int i = 0; i < dim; ++i) b[i] *= inv[i]; /* D w = z */
  EVK_UNROLLED for (int i = dim - 1; i >= 0; --i) { /* L^T x = w */
    evk_real t = b[i];
    EVK_UNROLLED for (int k = i + 1; k < dim; ++k) t -= L[dim * k + i] * b[k];
    b[i] = t;
  }
}

/* Damped (pseudo-)inverse step, scaled units: n == 6 inverse, n > 6 right
 * pseudo-inverse J^T (J J^T + D)^-1 e, n < 6 left pseudo-inverse
 * (J^T J + D)^-1 J^T e, with Marquardt's scale-free damping
 * D = mu diag(A) + 1e-9 trace(A) I, mu = max(l2, 1e-9): each row (task
 * direction or joint) is damped relative to its own magnitude, so millimetres
 * and degrees need no common scale. */
#define EVK_DAMPING_FLOOR EVK_C(1e-9)

/* The damping of a step vanishes with the error (Levenberg-Marquardt with
 * mu proportional to |e|, Yamashita & Fukushima 2001: fast convergence also
 * where the Jacobian is singular at the solution): a step's mu is its rung's
 * times min(1, |e| / EVK_DAMPING_ERROR), |e| the error (mm and deg, as the
 * fitness mixes them) at the point whose Jacobian the step takes. Measured on
 * the paper's robots (bench table2, seeds 1-8): a fixed first-step mu of 1e-2
 * or 1e-3 stalled near singular solutions at 1e-5 m / 1e-5 rad (Kuka seed 4:
 * 24.5 mean generations; Puma seed 7: 16.3), one of 1e-4 cost 8-9 % more
 * generations at 1 mm / 0.5 deg than this scaling. */
#define EVK_DAMPING_ERROR EVK_C(300)
EVK_FN evk_real evk_damping_scale(const evk_real* e) {
  evk_real s = EVK_C(0);
  for (int k = 0; k < 6; ++k) s += e[k] * e[k];
  return fmin(EVK_C(1), sqrt(s) / EVK_DAMPING_ERROR);
}

/* Gram matrix of the damped system: J J^T (6 x 6) for n >= 6, J^T J (n x n)
 * for n < 6, row-major. Children of one parent share it when their Jacobian
 * is not mutated. */
EVK_FN void evk_gram(int n, const evk_real* J, evk_real* G) {
  if (n >= 6) {
    EVK_UNROLLED for (int r = 0; r < 6; ++r)
      EVK_UNROLLED for (int s = 0; s <= r; ++s) {
        evk_real t = EVK_C(0);
        EVK_UNROLLED for (int c = 0; c < n; ++c) t += J[6 * c + r] * J[6 * c + s];
        G[6 * r + s] = t;
        G[6 * s + r] = t;
      }
  } else {
    EVK_UNROLLED for (int r = 0; r < n; ++r)
      EVK_UNROLLED for (int s = 0; s <= r; ++s) {
        evk_real t = EVK_C(0);
        EVK_UNROLLED for (int k = 0; k < 6; ++k) t += J[6 * r + k] * J[6 * s + k];
        G[n * r + s] = t;
        G[n * s + r] = t;
      }
  }
}

/* The damped system D(G) = G + mu diag(G) + 1e-9 trace(G) I of a Gram matrix
 * G, factorised once and shared by every child that steps with the same G
 * and damping (the chord steps reuse their predecessor's). Equilibrated
 * first: S D S with S a power of two per row (exact) has its diagonal in
 * [1, 4), so that rows in mm and in degrees lose no precision to each other
 * in float. */
typedef struct {
  evk_real L[36];  /* L D L^T factor of S D S: unit lower triangle, row-major dim x dim */
  evk_real inv[6]; /* 1 / D(j, j) of the factor */
  evk_real sc[6];  /* S */
} evk_factor;

EVK_FN void evk_damped_factor(int n, const evk_real* G, evk_real l2, evk_factor* F) {
  const int dim = n >= 6 ? 6 : n;
  evk_real tr = EVK_C(0);
  EVK_UNROLLED for (int r = 0; r < dim; ++r) tr += G[(dim + 1) * r];
  const evk_real mu = fmax(l2, EVK_DAMPING_FLOOR);
  evk_real d[6]; /* the damped diagonal */
  EVK_UNROLLED for (int r = 0; r < dim; ++r) {
    d[r] = G[(dim + 1) * r] + (mu * G[(dim + 1) * r] + EVK_DAMPING_FLOOR * tr);
    F->sc[r] = EVK_POW2_RSQRT(fmax(d[r], EVK_C(1e-30)));
  }
  /* S D S in one pass over G (the lower triangle is all the factorisation reads) */
  evk_real* A = F->L;
  EVK_UNROLLED for (int r = 0; r < dim; ++r) {
    EVK_UNROLLED for (int c = 0; c < r; ++c) A[dim * r + c] = G[dim * r + c] * (F->sc[r] * F->sc[c]);
    A[(dim + 1) * r] = d[r] * (F->sc[r] * F->sc[r]);
  }
  evk_ldl_factor(dim, A, F->inv);
}

/* The damped step dq for the error e with a factorisation of J's system. */
EVK_FN void evk_damped_apply(int n, const evk_real* J, const evk_factor* F, const evk_real* e,
                             evk_real* dq) {
  evk_real b[6];
  if (n >= 6) {
    EVK_UNROLLED for (int r = 0; r < 6; ++r) b[r] = e[r] * F->sc[r];
    evk_ldl_solve(6, F->L, F->inv, b);
    EVK_UNROLLED for (int r = 0; r < 6; ++r) b[r] *= F->sc[r];
    EVK_UNROLLED for (int c = 0; c < n; ++c) {
      evk_real t = EVK_C(0);
      EVK_UNROLLED for (int r = 0; r < 6; ++r) t += J[6 * c + r] * b[r];
      dq[c] = t;
    }
  } else {
    EVK_UNROLLED for (int r = 0; r < n; ++r) {
      evk_real t = EVK_C(0);
      EVK_UNROLLED for (int k = 0; k < 6; ++k) t += J[6 * r + k] * e[k];
      b[r] = t * F->sc[r];
    }
    evk_ldl_solve(n, F->L, F->inv, b);
    EVK_UNROLLED for (int c = 0; c < n; ++c) dq[c] = b[c] * F->sc[c];
  }
}

/* The damped step with the Gram matrix G of J given (G is not modified). */
EVK_FN void evk_damped_solve(int n, const evk_real* J, const evk_real* G, const evk_real* e,
                             evk_real l2, evk_real* dq) {
  evk_factor F;
  evk_damped_factor(n, G, l2, &F);
  evk_damped_apply(n, J, &F, e, dq);
}

EVK_FN void evk_damped_step(int n, const evk_real* J, const evk_real* e, evk_real l2,
                            evk_real* dq) {
  evk_real G[36];
  evk_gram(n, J, G);
  evk_damped_solve(n, J, G, e, l2, dq);
}

/* The four words of block `block` of a child's random stream, as reals
 * (Philox4x32-10, counter (block, child, generation, problem), key = seed). A
 * pack instantiation provides its own, one stream per lane. */
#ifndef EVK_PACK
EVK_FN void evk_stream_words(EVK_RNG rng, evk_u32 block, evk_real* w) {
  evk_u32 words[4];
  evk_philox4x32(block, rng.child, rng.generation, rng.problem, rng.k0, rng.k1, words);
  for (int i = 0; i < 4; ++i) w[i] = (evk_real)words[i];
}
#endif

/* Two standard normals from two uniform words (Box-Muller). */
EVK_FN void evk_normal2(evk_real a, evk_real b, evk_real* z0, evk_real* z1) {
  const evk_real u1 = (a + EVK_C(1)) * EVK_C(2.3283064365386963e-10); /* (0, 1] */
  const evk_real u2 = b * EVK_C(2.3283064365386963e-10);              /* [0, 1) */
  const evk_real r = sqrt(EVK_C(-2) * log(u1));
  const evk_real t = EVK_C(6.283185307179586477) * u2;
  *z0 = r * cos(t);
  *z1 = r * sin(t);
}

/* A revolute joint whose range spans more than a turn reaches the same pose
 * a turn away: a value past one limit moves a turn back when that lands
 * inside the range (the step is then not stopped by the limit). */
EVK_FN evk_real evk_turn_into_range(EVK_ROBOT_AS const EVK_SCALAR* P, evk_real v) {
  if (P[EVK_J_TYPE] < EVK_S(0.5) && P[EVK_J_LIMITED] > EVK_S(0.5) && P[EVK_J_MAX] - P[EVK_J_MIN] > EVK_TWO_PI) {
    const EVK_MASK down = (v > P[EVK_J_MAX]) & (v - EVK_TWO_PI >= P[EVK_J_MIN]);
    const EVK_MASK up = (v < P[EVK_J_MIN]) & (v + EVK_TWO_PI <= P[EVK_J_MAX]);
    v = EVK_SELECT(down, v - EVK_TWO_PI, EVK_SELECT(up, v + EVK_TWO_PI, v));
  }
  return v;
}

/* Keeps joint j inside its limits; continuous revolute joints wrap to (-pi, pi]. */
EVK_FN evk_real evk_limit_joint(EVK_ROBOT_AS const EVK_SCALAR* robot, int j, evk_real v) {
  EVK_ROBOT_AS const EVK_SCALAR* P = robot + EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * j;
  if (P[EVK_J_LIMITED] > EVK_S(0.5)) {
    v = evk_turn_into_range(P, v);
    v = EVK_SELECT(!(v >= P[EVK_J_MIN]), EVK_C(P[EVK_J_MIN]), v); /* also NaN */
    v = EVK_SELECT(!(v <= P[EVK_J_MAX]), EVK_C(P[EVK_J_MAX]), v);
    return v;
  }
  if (P[EVK_J_TYPE] > EVK_S(0.5)) return v;
  v = EVK_SELECT(!(fabs(v) < EVK_C(1e6)), EVK_C(0), v); /* not finite or absurd: back to zero */
  v = v - EVK_TWO_PI * floor(v / EVK_TWO_PI); /* [0, 2pi) */
  return EVK_SELECT(v > EVK_PI, v - EVK_TWO_PI, v);
}

/* Uniform random joints within the limits (continuous joints: (-pi, pi]),
 * from the stream rng. */
EVK_FN void evk_random_joints(EVK_ROBOT_AS const EVK_SCALAR* robot, int n, EVK_RNG rng, evk_real* q) {
  evk_real words[4];
  EVK_UNROLLED for (int j = 0; j < n; ++j) {
    if ((j & 3) == 0) evk_stream_words(rng, (evk_u32)(j >> 2) | 0x80000000u, words);
    const evk_real u = words[j & 3] * EVK_C(2.3283064365386963e-10);
    EVK_ROBOT_AS const EVK_SCALAR* P = robot + EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * j;
    const EVK_SCALAR lo = P[EVK_J_LIMITED] > EVK_S(0.5) ? P[EVK_J_MIN] : -EVK_PI;
    const EVK_SCALAR hi = P[EVK_J_LIMITED] > EVK_S(0.5) ? P[EVK_J_MAX] : EVK_PI;
    q[j] = evk_limit_joint(robot, j, lo + (hi - lo) * u);
  }
}

/* The step from q0 to qc in scaled units (dq; revolute differences taken in
 * [-pi, pi); prismatic ones in units of ps, evk_prismatic_scale); returns its
 * squared length dq^T dq. */
EVK_FN evk_real evk_joint_step(EVK_ROBOT_AS const EVK_SCALAR* robot, int n, const evk_real* q0,
                               const evk_real* qc, evk_real ps, evk_real* dq) {
  evk_real ss = EVK_C(0);
  EVK_UNROLLED for (int j = 0; j < n; ++j) {
    evk_real d = qc[j] - q0[j];
    if (!evk_is_prismatic(robot, j)) d = d - EVK_TWO_PI * floor(d / EVK_TWO_PI + EVK_C(0.5));
    dq[j] = d / evk_step_scale(robot, j, ps);
    ss += dq[j] * dq[j];
  }
  return ss;
}

/* Broyden's rank-one secant update of the Jacobian J whose step dq (squared
 * length ss, evk_joint_step) changed the error from e0 to ec:
 * Jn = J + ((e0 - ec) - J dq) dq^T / ss, so that Jn dq = e0 - ec and Jn w = J w
 * for every w orthogonal to dq. Jn is J where the step is (near) zero. */
EVK_FN void evk_secant_update(int n, const evk_real* J, const evk_real* dq, evk_real ss, const evk_real* e0,
                              const evk_real* ec, evk_real* Jn) {
  evk_real r[6];
  for (int k = 0; k < 6; ++k) r[k] = e0[k] - ec[k];
  EVK_UNROLLED for (int j = 0; j < n; ++j)
    for (int k = 0; k < 6; ++k) r[k] -= J[6 * j + k] * dq[j];
  const evk_real inv = EVK_SELECT(ss > EVK_C(1e-12), EVK_C(1) / fmax(ss, EVK_C(1e-12)), EVK_C(0));
  EVK_UNROLLED for (int j = 0; j < n; ++j) {
    const evk_real w = dq[j] * inv;
    for (int k = 0; k < 6; ++k) Jn[6 * j + k] = J[6 * j + k] + r[k] * w;
  }
}

/* The chord-step bookkeeping both backends share. A child's step from q0
 * (error e0) to qc (error ec) with the Jacobian J (prismatic columns scaled by
 * ps, evk_prismatic_scale): returns its squared length
 * (the next chord's cap, see evk_chord_cap) and, for a chain with secant
 * chords (at most EVK_SECANT_MAX_JOINTS joints), gives the next chord's
 * Jacobian in Jn (which may be J itself). */
EVK_FN evk_real evk_after_step(EVK_ROBOT_AS const EVK_SCALAR* robot, int n, const evk_real* J, const evk_real* q0,
                               const evk_real* qc, const evk_real* e0, const evk_real* ec, evk_real ps, evk_real* Jn) {
  evk_real dq[EVK_ARRAY_JOINTS];
  const evk_real ss = evk_joint_step(robot, n, q0, qc, ps, dq);
  if (n <= EVK_SECANT_MAX_JOINTS) evk_secant_update(n, J, dq, ss, e0, ec, Jn);
  return ss;
}

/* max_step2 of a step that is not shortened */
#define EVK_NO_CAP EVK_C(1e30)
/* A chord's cap: no longer than the step before it where that was not zero
 * (after a copy, nothing to measure). */
EVK_FN evk_real evk_chord_cap(evk_real prev_step2) {
  return EVK_SELECT(prev_step2 > EVK_C(0), prev_step2, EVK_NO_CAP);
}

/* Per-parent part of a child's evaluation: the parent's pose, its error e
 * against the target (scaled units) and the Jacobian (analytic or eq. (4)),
 * reduced to what the orientation target asks for (evk_free_rotation);
 * *pos_err and *ori_err get the parent's own errors (mm, deg). */
EVK_FN void evk_parent_eval_errors(EVK_ROBOT_AS const EVK_SCALAR* robot, int n, int modified,
                                   int numeric_jacobian, const evk_real* qp, const evk_real* Rt,
                                   const evk_real* pt, evk_real* J, evk_real* e,
                                   evk_real* pos_err, evk_real* ori_err) {
  evk_frame T;
  if (numeric_jacobian)
    evk_fk_numeric_jacobian(robot, n, modified, qp, &T, J);
  else
    evk_fk_jacobian(robot, n, modified, qp, &T, J);
  const int orientation = evk_orientation(robot);
  *ori_err = evk_pose_error(&T, Rt, pt, orientation, e, pos_err);
  evk_free_rotation(orientation, n, &T, J);
}

EVK_FN void evk_parent_eval(EVK_ROBOT_AS const EVK_SCALAR* robot, int n, int modified,
                            int numeric_jacobian, const evk_real* qp, const evk_real* Rt,
                            const evk_real* pt, evk_real* J, evk_real* e) {
  evk_real pos, ori;
  evk_parent_eval_errors(robot, n, modified, numeric_jacobian, qp, Rt, pt, J, e, &pos, &ori);
}

/* Per-child part: mutation J + sigma N(0, 1) (eq. (6)), damped (pseudo-)inverse
 * step scaled by `gain` (eq. (7)), limits, the child's FK and its errors.
 * The step starts from q0 with the error e0 there: the parent and its error,
 * or, for a chord step, the previous child and its error. G is the Gram
 * matrix of J (evk_gram) and F the factorisation of its damped system with
 * damping l2 (evk_damped_factor), both used where sigma == 0; J is modified
 * only by the mutation (pass a copy where sigma > 0). gain == 0 copies q0.
 * random: the child is uniform random joints instead (a restart). ps: J's
 * prismatic unit (evk_prismatic_scale). ec gets the child's error (scaled
 * units). */
EVK_FN void evk_child_eval_gram(EVK_ROBOT_AS const EVK_SCALAR* robot, int n, int modified,
                                EVK_MASK random, const evk_real* q0, evk_real* J,
                                const evk_real* G, const evk_factor* F, const evk_real* e0,
                                evk_real gain, evk_real max_step2, evk_real l2, evk_real sigma, evk_real ps, EVK_RNG rng,
                                const evk_real* Rt, const evk_real* pt, evk_real* qc,
                                evk_real* ec, evk_real* pos_err, evk_real* ori_err) {
  const EVK_MASK step = (!random) & (gain != EVK_C(0));
  EVK_UNROLLED for (int j = 0; j < n; ++j) qc[j] = q0[j];
  if (EVK_ANY(step)) {
    evk_real dq[EVK_ARRAY_JOINTS];
    evk_real Gm[36];
    const evk_real* Gs = G;
    if (EVK_ANY(sigma > EVK_C(0))) {
      /* sigma == 0 lanes of a pack add zeros and get G and F again */
      const int count = 6 * n;
      for (int i = 0; i < count; i += 4) {
        evk_real words[4];
        evk_stream_words(rng, (evk_u32)(i >> 2), words);
        evk_real z[4];
        evk_normal2(words[0], words[1], &z[0], &z[1]);
        evk_normal2(words[2], words[3], &z[2], &z[3]);
        for (int k = 0; k < 4 && i + k < count; ++k) J[i + k] += sigma * z[k];
      }
      evk_gram(n, J, Gm);
      Gs = Gm;
      evk_damped_solve(n, J, Gm, e0, l2, dq);
    } else {
      evk_damped_apply(n, J, F, e0, dq);
    }
    /* a step (gain dq) longer than max_step2^(1/2), scaled units, is
     * shortened to it; no division by zero in lanes that are not */
    evk_real d2 = EVK_C(0);
    EVK_UNROLLED for (int j = 0; j < n; ++j) d2 += dq[j] * dq[j];
    d2 *= gain * gain;
    gain = EVK_SELECT(d2 > max_step2, gain * sqrt(max_step2 / fmax(d2, max_step2)), gain);
    /* Joints whose step would leave their limits are fixed at the limit and
     * the remaining joints re-solved once for what is left of the step
     * (otherwise a joint pressed into its limit stalls the whole chain). */
    evk_real eg[6];
    for (int r = 0; r < 6; ++r) eg[r] = gain * e0[r];
    /* Gc: the Gram matrix with the fixed joints' columns removed, downdated
     * from Gs rather than recomputed. */
    evk_real Gc[36];
    const int dim = n >= 6 ? 6 : n; /* Gc's: 6 x 6 (J J^T) or n x n (J^T J) */
    int have_gc = 0;
    const EVK_MASK none = step & (!step); /* false in every lane */
    EVK_MASK clamped = none;
    EVK_MASK fixed[EVK_ARRAY_JOINTS];
    evk_real plain[EVK_ARRAY_JOINTS];
    EVK_UNROLLED for (int j = 0; j < n; ++j) {
      EVK_ROBOT_AS const EVK_SCALAR* P = robot + EVK_ROBOT_HEADER + EVK_JOINT_STRIDE * j;
      const evk_real s = evk_step_scale(robot, j, ps);
      plain[j] = q0[j] + gain * dq[j] * s;
      fixed[j] = none;
      if (P[EVK_J_LIMITED] > EVK_S(0.5)) {
        const evk_real v = evk_turn_into_range(P, plain[j]);
        const EVK_MASK out = step & ((v < P[EVK_J_MIN]) | (v > P[EVK_J_MAX]));
        if (EVK_ANY(out)) {
          const evk_real delta = (fmin(EVK_C(P[EVK_J_MAX]), fmax(EVK_C(P[EVK_J_MIN]), v)) - q0[j]) / s;
          /* (its lower triangle and diagonal: all evk_damped_factor reads) */
          if (!have_gc)
            for (int r = 0; r < dim; ++r)
              for (int c = 0; c <= r; ++c) Gc[dim * r + c] = Gs[dim * r + c];
          have_gc = 1;
          if (n >= 6) {
            for (int r = 0; r < 6; ++r)
              for (int c = 0; c <= r; ++c)
                Gc[6 * r + c] = EVK_SELECT(out, Gc[6 * r + c] - J[6 * j + r] * J[6 * j + c], Gc[6 * r + c]);
          } else { /* row j left of the diagonal, column j below it */
            for (int i = 0; i <= j; ++i) Gc[n * j + i] = EVK_SELECT(out, EVK_C(0), Gc[n * j + i]);
            for (int i = j; i < n; ++i) Gc[n * i + j] = EVK_SELECT(out, EVK_C(0), Gc[n * i + j]);
          }
          for (int r = 0; r < 6; ++r) eg[r] = EVK_SELECT(out, eg[r] - J[6 * j + r] * delta, eg[r]);
          fixed[j] = out;
          clamped = clamped | out;
        }
      }
    }
    if (EVK_ANY(clamped)) {
      /* the free joints' system: the fixed joints' columns zeroed */
      evk_real Jc[6 * EVK_ARRAY_JOINTS];
      EVK_UNROLLED for (int j = 0; j < n; ++j)
        for (int r = 0; r < 6; ++r) Jc[6 * j + r] = EVK_SELECT(fixed[j], EVK_C(0), J[6 * j + r]);
      evk_real dq2[EVK_ARRAY_JOINTS];
      evk_damped_solve(n, Jc, Gc, eg, l2, dq2);
      EVK_UNROLLED for (int j = 0; j < n; ++j) {
        const evk_real resolved = EVK_SELECT(fixed[j], plain[j], q0[j] + dq2[j] * evk_step_scale(robot, j, ps));
        plain[j] = EVK_SELECT(clamped, resolved, plain[j]);
      }
    }
    EVK_UNROLLED for (int j = 0; j < n; ++j) qc[j] = EVK_SELECT(step, evk_limit_joint(robot, j, plain[j]), qc[j]);
  }
  if (EVK_ANY(random)) {
    evk_real qr[EVK_ARRAY_JOINTS];
    evk_random_joints(robot, n, rng, qr);
    EVK_UNROLLED for (int j = 0; j < n; ++j) qc[j] = EVK_SELECT(random, qr[j], qc[j]);
  }
  evk_frame T;
  evk_fk(robot, n, modified, qc, &T);
  *ori_err = evk_pose_error(&T, Rt, pt, evk_orientation(robot), ec, pos_err);
}

#ifndef EVK_PACK
#undef EVK_MASK
#undef EVK_SELECT
#undef EVK_ANY
#undef EVK_SCALAR
#undef EVK_RNG
#endif
/* (C++ includes this file once per scalar type: each chooses its own) */
#undef EVK_SINCOS
#undef EVK_ATAN2
#undef EVK_POW2_RSQRT
