// The part of the C++ packs (kernel_pack.hpp) that is the same for every lane
// type. No include guard: kernel_pack.hpp includes it once per pack kind,
// inside the kind's namespace, after defining
//   evk_lane      the real of a lane (double or float)
//   evk_lane_int  the signed integer of the same width (a lane's mask, its bits)
//   kLanes        lanes per pack
// and before the kind's own functions (rint, sincos) and evk_math.h.

typedef evk_lane vd __attribute__((vector_size(sizeof(evk_lane) * kLanes)));
typedef evk_lane_int vl __attribute__((vector_size(sizeof(evk_lane) * kLanes)));

/// Per-lane truth value: all bits set (true) or clear (false).
struct Mask {
  vl m;
};
EVK_PACK_FN Mask operator&(Mask a, Mask b) { return {a.m & b.m}; }
EVK_PACK_FN Mask operator|(Mask a, Mask b) { return {a.m | b.m}; }
EVK_PACK_FN Mask operator!(Mask a) { return {~a.m}; }
EVK_PACK_FN bool any(Mask a) {  // (the or of its 64-bit words: 4 for either kind, not 8 lanes of floats)
  unsigned long long w[sizeof(vl) / 8];
  std::memcpy(w, &a.m, sizeof w);
  unsigned long long r = 0;
  for (unsigned long long x : w) r |= x;
  return r != 0;
}

/// kLanes reals; a real converts to a pack of that value in every lane.
struct Pack {
  vd v;
  Pack() = default;
  EVK_PACK_FN Pack(evk_lane x) : v(vd{} + x) {}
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
// kern::d and kern::f (fmax/fmin there are a > b ? a : b).
EVK_PACK_FN Pack fmax(Pack a, Pack b) { return evk_sel(a > b, a, b); }
EVK_PACK_FN Pack fmin(Pack a, Pack b) { return evk_sel(a < b, a, b); }
EVK_PACK_FN Pack fabs(Pack a) { return Pack((vd)((vl)a.v & ~(vl)(-vd{}))); }  // (-vd{}: -0, the sign bits)
EVK_PACK_FN Pack sqrt(Pack a) {
  Pack r;
  for (int i = 0; i < kLanes; ++i) r.v[i] = std::sqrt(a.v[i]);
  return r;
}
/// Round to nearest even: the kind's own (below).
EVK_PACK_FN Pack rint(Pack x);
EVK_PACK_FN Pack floor(Pack x) {
  const Pack r = rint(x);
  return evk_sel(r > x, r - evk_lane(1), r);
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

/// kern::evk_pow2_rsqrt in every lane: the power of two p with p^2 x in
/// [1, 4), for x > 0 normal and finite, from the exponent bits.
EVK_PACK_FN Pack evk_pow2_rsqrt(Pack x) {
  constexpr int mantissa = std::numeric_limits<evk_lane>::digits - 1;                 // 52, 23
  constexpr evk_lane_int bias = std::numeric_limits<evk_lane>::max_exponent - 1;      // 1023, 127
  const vl e = (((vl)x.v >> mantissa) & (2 * bias + 1)) - bias;
  return Pack((vd)((bias - (e >> 1)) << mantissa));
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

/// A pack of the words (each below 2^32) as reals, rounded as the scalar
/// conversion (evk_real)word rounds.
template <class Words>
EVK_PACK_FN Pack evk_lanes_of_words(Words w) {
  if constexpr (sizeof(evk_lane) == 8) {
    return Pack(__builtin_convertvector((vl)w, vd));  // exact
  } else {
    typedef evk_u32 vw __attribute__((vector_size(4 * kLanes)));
    return Pack(__builtin_convertvector(__builtin_convertvector(w, vw), vd));  // one rounding
  }
}

EVK_PACK_FN void evk_stream_words(const evk_rng_pack& rng, evk_u32 block, Pack* w) {
  vu child, problem;
  for (int i = 0; i < kLanes; ++i) {
    child[i] = rng.child[i];
    problem[i] = rng.problem[i];
  }
  vu words[4];
  evk_philox4x32_pack(vu{} + block, child, vu{} + rng.generation, problem, rng.k0, rng.k1, words);
  for (int k = 0; k < 4; ++k) w[k] = evk_lanes_of_words(words[k]);
}
