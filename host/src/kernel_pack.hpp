#pragma once
// The kernels' per-child math (kernels/evk_math.h) on packs of lanes: one lane
// per (problem, family) work item, the same arithmetic in every lane as the
// scalar instantiation does for one item. Two kinds, one namespace each:
//   kern::p   4 doubles: the threads backend's reference (--precision double),
//             lane for lane the arithmetic of kern::d;
//   kern::pf  8 floats: --precision float, lane for lane the arithmetic of
//             kern::f, which is the OpenCL float kernels' (their branch-free
//             polynomial sincos and atan2, EVK_FLOAT_POLYNOMIALS): twice the
//             lanes per instruction.
// Built on the GCC/Clang vector extensions, so the compiler emits SSE2, AVX2
// or NEON instructions, whichever the function being compiled targets; the
// threads backend compiles its pack loop for AVX-512, AVX2 and the baseline
// and picks one when it starts (results are bit-identical: no FMA, IEEE
// operations only).
//
// Data-dependent branches of evk_math.h are EVK_SELECT / EVK_ANY (see its
// header): a lane takes a branch's value only where its mask holds, and the
// branch is computed when any lane needs it.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "kernel_math.hpp"

#if !defined(__GNUC__) && !defined(__clang__)
#error "kernel_pack.hpp needs the GCC/Clang vector extensions"
#endif

#define EVK_PACK_FN inline __attribute__((always_inline))

// What evk_math.h needs of a pack kind beyond kernel_pack_lanes.inc.
#define EVK_PACK 1
#define EVK_MASK Mask
#define EVK_SELECT(m, a, b) evk_sel((m), (a), (b))
#define EVK_ANY(m) any(m)
#define EVK_RNG const evk_rng_pack&

namespace evoik::kern::p {

typedef double evk_lane;
typedef long long evk_lane_int;
constexpr int kLanes = 4;
#include "kernel_pack_lanes.inc"

/// Round to nearest even for |x| < 2^51 only (what the kernels pass here:
/// evk_limit_joint checks |v| < 1e6): the addition rounds away the fraction.
EVK_PACK_FN Pack rint(Pack x) {
  const vd magic = vd{} + 6755399441055744.0;  // 1.5 * 2^52
  return Pack((x.v + magic) - magic);
}
EVK_PACK_FN Pack atan2(Pack y, Pack x) { return evk_atan2_generic(y, x); }
/// kern::d's evk_sincos in every lane (the same reduction and polynomials).
EVK_PACK_FN void evk_sincos(Pack x, Pack* s, Pack* c) {
  if (any(!(fabs(x) < 1e5))) {  // huge or not finite in some lane: the scalar function per lane
    for (int i = 0; i < kLanes; ++i) {
      double si, ci;  // (Clang takes no address of a vector's element)
      kern::evk_sincos(x.v[i], &si, &ci);
      s->v[i] = si;
      c->v[i] = ci;
    }
    return;
  }
  const vd magic = vd{} + 6755399441055744.0;
  const vd t = x.v * 0.63661977236758134308 + magic;  // j + 1.5 * 2^52: j in the low mantissa bits
  const Pack j(t - magic);
  const vl quadrant = (vl)t & 3;
  const Pack y = (x - j * 1.57079632673412561417e+00) - j * 6.07710050650619224932e-11;
  Pack sy, cy;
  kern::evk_sincos_poly(y, &sy, &cy);
  const Mask odd{(quadrant & 1) != 0};
  const Mask sin_neg{(quadrant & 2) != 0};          // quadrants 2, 3
  const Mask cos_neg{((quadrant + 1) & 2) != 0};    // quadrants 1, 2
  const Pack a = evk_sel(odd, cy, sy), b = evk_sel(odd, sy, cy);
  *s = evk_sel(sin_neg, -a, a);
  *c = evk_sel(cos_neg, -b, b);
}

typedef Pack evk_real;
#define EVK_SCALAR double
#include "evk_math.h"
#undef EVK_SCALAR

}  // namespace evoik::kern::p

namespace evoik::kern::pf {

typedef float evk_lane;
typedef int evk_lane_int;
constexpr int kLanes = 8;
#include "kernel_pack_lanes.inc"

/// rint (round to nearest even) of every lane, as libm's: below 2^23 adding
/// 2^23 to |x| rounds away the fraction (the sign is put back, so -0.3 gives
/// -0); from 2^23 on every float is an integer.
EVK_PACK_FN Pack rint(Pack x) {
  const vd big = vd{} + 8388608.0f;  // 2^23
  const vl sign = (vl)x.v & (vl)(-vd{});
  const Pack a = fabs(x);
  const Pack r((vd)((vl)((a.v + big) - big) | sign));
  return evk_sel(a < 8388608.0f, r, x);
}
typedef Pack evk_real;
#define EVK_SCALAR float
#define EVK_FLOAT_POLYNOMIALS 1
#include "evk_math.h"
#undef EVK_FLOAT_POLYNOMIALS
#undef EVK_SCALAR

}  // namespace evoik::kern::pf

namespace evoik::kern {
/// What the threads backend's pack loop (and the tests) take of a pack kind.
template <class P, class M, class R, class F, class Lane, int Lanes>
struct PackKind {
  typedef P Pack;
  typedef M Mask;
  typedef R Rng;
  typedef F Factor;
  typedef Lane Real;
  static constexpr int kLanes = Lanes;
};
namespace p {
typedef PackKind<Pack, Mask, evk_rng_pack, evk_factor, evk_lane, kLanes> Kind;
}
namespace pf {
typedef PackKind<Pack, Mask, evk_rng_pack, evk_factor, evk_lane, kLanes> Kind;
}
}  // namespace evoik::kern

#undef EVK_PACK
#undef EVK_MASK
#undef EVK_SELECT
#undef EVK_ANY
#undef EVK_RNG
