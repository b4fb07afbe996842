#pragma once
// The kernels' per-child math (kernels/evk_math.h) on packs of kLanes doubles:
// one lane per (problem, family) work item, the same arithmetic in every lane
// as the scalar double instantiation (kern::d) does for one item. Built on the
// GCC/Clang vector extensions, so the compiler emits SSE2, AVX2 or NEON
// instructions, whichever the function being compiled targets; the threads
// backend compiles its pack loop for AVX-512, AVX2 and the baseline and picks
// one when it starts (results are bit-identical: no FMA, IEEE operations only).
//
// Data-dependent branches of evk_math.h are EVK_SELECT / EVK_ANY (see its
// header): a lane takes a branch's value only where its mask holds, and the
// branch is computed when any lane needs it.
#include <cmath>
#include <cstdint>

#include "kernel_math.hpp"

#if !defined(__GNUC__) && !defined(__clang__)
#error "kernel_pack.hpp needs the GCC/Clang vector extensions"
#endif

#define EVK_PACK_FN inline __attribute__((always_inline))

namespace evoik::kern::p {

constexpr int kLanes = 4;
typedef double vd __attribute__((vector_size(8 * kLanes)));
typedef long long vl __attribute__((vector_size(8 * kLanes)));

/// Per-lane truth value: all bits set (true) or clear (false).
struct Mask {
  vl m;
};
EVK_PACK_FN Mask operator&(Mask a, Mask b) { return {a.m & b.m}; }
EVK_PACK_FN Mask operator|(Mask a, Mask b) { return {a.m | b.m}; }
EVK_PACK_FN Mask operator!(Mask a) { return {~a.m}; }
EVK_PACK_FN bool any(Mask a) {
  vl r = a.m;
  for (int i = 1; i < kLanes; ++i) r[0] |= a.m[i];
  return r[0] != 0;
}

/// kLanes doubles; a double converts to a pack of that value in every lane.
struct Pack {
  vd v;
  Pack() = default;
  EVK_PACK_FN Pack(double x) : v(vd{} + x) {}
  EVK_PACK_FN explicit Pack(vd x) : v(x) {}
  EVK_PACK_FN Pack& operator+=(Pack b) { v += b.v; return *this; }
  EVK_PACK_FN Pack& operator-=(Pack b) { v -= b.v; return *this; }
  EVK_PACK_FN Pack& operator*=(Pack b) { v *= b.v; return *this; }
};
EVK_PACK_FN Pack operator+(Pack a, Pack b) { return Pack(a.v + b.v); }
EVK_PACK_FN Pack operator-(Pack a, Pack b) { return Pack(a.v - b.v); }
EVK_PACK_FN Pack operator*(Pack a, Pack b) { return Pack(a.v * b.v); }
EVK_PACK_FN Pack operator/(Pack a, Pack b) { return Pack(a.v / b.v); }
EVK_PACK_FN Pack operator-(Pack a) { return Pack(-a.v); }
EVK_PACK_FN Mask operator<(Pack a, Pack b) { return {a.v < b.v}; }
EVK_PACK_FN Mask operator>(Pack a, Pack b) { return {a.v > b.v}; }
EVK_PACK_FN Mask operator<=(Pack a, Pack b) { return {a.v <= b.v}; }
EVK_PACK_FN Mask operator>=(Pack a, Pack b) { return {a.v >= b.v}; }
EVK_PACK_FN Mask operator==(Pack a, Pack b) { return {a.v == b.v}; }
EVK_PACK_FN Mask operator!=(Pack a, Pack b) { return {a.v != b.v}; }

EVK_PACK_FN Pack evk_sel(Mask m, Pack a, Pack b) { return Pack(m.m ? a.v : b.v); }

// The functions evk_math.h calls, lane by lane with the scalar semantics of
// kern::d (fmax/fmin there are a > b ? a : b).
EVK_PACK_FN Pack fmax(Pack a, Pack b) { return evk_sel(a > b, a, b); }
EVK_PACK_FN Pack fmin(Pack a, Pack b) { return evk_sel(a < b, a, b); }
EVK_PACK_FN Pack fabs(Pack a) {
  return Pack((vd)((vl)a.v & (vl{} + 0x7fffffffffffffffLL)));
}
EVK_PACK_FN Pack sqrt(Pack a) {
  Pack r;
  for (int i = 0; i < kLanes; ++i) r.v[i] = __builtin_sqrt(a.v[i]);
  return r;
}
/// Round to nearest even, |x| < 2^51: the addition rounds away the fraction.
EVK_PACK_FN Pack round_even(Pack x) {
  const vd magic = vd{} + 6755399441055744.0;  // 1.5 * 2^52
  return Pack((x.v + magic) - magic);
}
EVK_PACK_FN Pack floor(Pack x) {  // |x| < 2^51 (evk_limit_joint checks |v| < 1e6)
  const Pack r = round_even(x);
  return evk_sel(r > x, r - 1.0, r);
}
#define EVK_PACK_LANEWISE(f)                                  \
  EVK_PACK_FN Pack f(Pack a) {                                \
    Pack r;                                                   \
    for (int i = 0; i < kLanes; ++i) r.v[i] = std::f(a.v[i]); \
    return r;                                                 \
  }
EVK_PACK_LANEWISE(log)
EVK_PACK_LANEWISE(sin)
EVK_PACK_LANEWISE(cos)
#undef EVK_PACK_LANEWISE
EVK_PACK_FN Pack atan2(Pack y, Pack x) { return evk_atan2_generic(y, x); }
/// kern::evk_pow2_rsqrt in every lane.
EVK_PACK_FN Pack evk_pow2_rsqrt(Pack x) {
  const vl e = (((vl)x.v >> 52) & 0x7ff) - 1023;
  return Pack((vd)((1023 - (e >> 1)) << 52));
}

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

/// The random streams of the lanes: the key and generation are shared, the
/// problem and child differ per lane.
struct evk_rng_pack {
  evk_u32 k0, k1, generation;
  evk_u32 problem[kLanes];
  evk_u32 child[kLanes];
};

/// Philox4x32-10 of evk_common.h in every lane at once: 32-bit words held in
/// 64-bit lanes, so that a 32 x 32 -> 64 bit product is one vector multiply
/// (vpmuludq). Same words as the scalar evk_philox4x32 (a test checks).
typedef unsigned long long vu __attribute__((vector_size(8 * kLanes)));
#define EVK_PACK_MULHI(m, c) (((c) * (vu{} + (m))) >> 32)
#define EVK_PACK_MULLO(m, c) (((c) * (vu{} + (m))) & (vu{} + 0xffffffffull))
EVK_PACK_FN void evk_philox4x32_pack(vu c0, vu c1, vu c2, vu c3, evk_u32 k0, evk_u32 k1, vu* out) {
  EVK_PHILOX_ROUNDS(vu, c0, c1, c2, c3, k0, k1, EVK_PACK_MULHI, EVK_PACK_MULLO)
  out[0] = c0;
  out[1] = c1;
  out[2] = c2;
  out[3] = c3;
}
#undef EVK_PACK_MULHI
#undef EVK_PACK_MULLO

EVK_PACK_FN void evk_stream_words(const evk_rng_pack& rng, evk_u32 block, Pack* w) {
  vu child, problem;
  for (int i = 0; i < kLanes; ++i) {
    child[i] = rng.child[i];
    problem[i] = rng.problem[i];
  }
  vu words[4];
  evk_philox4x32_pack(vu{} + block, child, vu{} + rng.generation, problem, rng.k0, rng.k1, words);
  for (int k = 0; k < 4; ++k) w[k] = Pack(__builtin_convertvector((vl)words[k], vd));
}

typedef Pack evk_real;
#define EVK_PACK 1
#define EVK_MASK ::evoik::kern::p::Mask
#define EVK_SELECT(m, a, b) ::evoik::kern::p::evk_sel((m), (a), (b))
#define EVK_ANY(m) ::evoik::kern::p::any(m)
#define EVK_SCALAR double
#define EVK_RNG const ::evoik::kern::p::evk_rng_pack&
#include "evk_math.h"
#undef EVK_PACK
#undef EVK_MASK
#undef EVK_SELECT
#undef EVK_ANY
#undef EVK_SCALAR
#undef EVK_RNG

}  // namespace evoik::kern::p
