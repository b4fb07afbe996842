/* evoik: one generation of every active problem of a batch in one dispatch.
 * The per-child math is evk_math.h, shared with the C++ threads backend.
 *
 * Build options (fixed for the life of a solver, so that loops unroll and
 * private arrays stay in registers):
 *   -DEVK_N=n            joints
 *   -DEVK_M=m            children per problem
 *   -DEVK_U=u            parents (families) per problem
 *   -DEVK_MODIFIED=0|1   D-H convention
 *   -DEVK_NUMERIC=0|1    eq. (4) finite-difference Jacobian instead of the analytic one
 *   -DEVK_DOUBLE=0|1     double (needs cl_khr_fp64) instead of float
 *   -DEVK_W=1|2|4|8|16   problems per work-item (OpenCL vector types, see below)
 * The robot blob (evk_common.h layout, mm and rad) is a __constant argument.
 *
 * Work: one work-item per (EVK_W problems, family). A family is a parent and
 * the children k with k * u / m == l. The work-item evaluates the parent once
 * (evk_parent_eval_errors: pose, error, Jacobian; evk_gram) and then each of
 * its children (evk_child_eval_gram, or a copy of the parent and its errors
 * where the child's gain is 0; a chord step with the Jacobian of its
 * predecessor's step after evk_secant_update), as the threads
 * backend does per family.
 * Neighbouring work-items run the same children (same parameters, same
 * control flow) for neighbouring problems.
 *
 * EVK_W == 1 (GPUs): scalar types, a problem per work-item. EVK_W > 1 (CPU
 * devices): the problems in the lanes of OpenCL vector types, data-dependent
 * branches as lane masks (EVK_SELECT / EVK_ANY), as the threads backend's
 * packs do; one source for both. PoCL does not vectorize the scalar kernel
 * across work-items (its per-child control flow defeats its loop
 * vectorizer); vector types it compiles to SIMD instructions: 3.7x the
 * scalar throughput with 8 float lanes (AVX-512 Xeon, PoCL 3.1). Per lane
 * the arithmetic is the scalar instance's: the same bits in float where the
 * device's vector and scalar built-ins (sqrt, division, and log/sin/cos of
 * the noise) round alike, as PoCL's do; in double the library's sincos may
 * differ in the last bit between its vector and scalar versions
 * (tests/test_opencl_backend.cpp, OpenClLanes).
 *
 * Data layout, structure of arrays (S = problems in the loaded batch):
 *   targets     [12][S]         R row-major (9), p in mm (3)
 *   population  [n][m][S]       joint j of child k of problem slot s at (j * m + k) * S + s
 *   control     [count] active slots, [count][u] parent indices
 *               (a negative parent index: that family's children are random restarts)
 *   params      [4][m]          gain, damping, noise, chain (0 or 1) per child
 *   errors      [count][m]      (position mm, orientation deg), the host's order
 */
#if EVK_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#endif
#ifndef EVK_W
#define EVK_W 1
#endif

#include "evk_common.h"
#define EVK_CAT_(a, b) a##b
#define EVK_CAT(a, b) EVK_CAT_(a, b)
#if EVK_DOUBLE
#define EVK_SCALAR double
#else
#define EVK_SCALAR float
#endif
typedef EVK_SCALAR evk_elem; /* one real of a buffer */
#if EVK_W == 1 /* one problem per work-item: scalar types */
typedef EVK_SCALAR evk_real;
typedef int evk_mask;
typedef uint evk_uvec;
#define EVK_LOAD(p) ((p)[0])
#define EVK_STORE(v, p) ((p)[0] = (v))
#define EVK_CONVERT_REAL(x) ((evk_real)(x))
#define EVK_SELECT(m, a, b) ((m) ? (a) : (b))
#define EVK_ANY(m) (m)
#else /* EVK_W lanes: OpenCL vector types, as the threads backend's packs */
typedef EVK_CAT(EVK_SCALAR, EVK_W) evk_real;
#if EVK_DOUBLE
typedef EVK_CAT(long, EVK_W) evk_mask; /* what comparisons of doubleN give */
#else
typedef EVK_CAT(int, EVK_W) evk_mask;
#endif
typedef EVK_CAT(uint, EVK_W) evk_uvec;
#define EVK_LOAD(p) EVK_CAT(vload, EVK_W)(0, (p))
#define EVK_STORE(v, p) EVK_CAT(vstore, EVK_W)((v), 0, (p))
#define EVK_CONVERT_REAL EVK_CAT(EVK_CAT(convert_, EVK_SCALAR), EVK_W)
#define EVK_SELECT(m, a, b) select((evk_real)(b), (evk_real)(a), (m))
#define EVK_ANY(m) any(m)
#endif
/* evk_math.h with the lane macros above (see its header) */
#define EVK_PACK 1
#define EVK_MASK evk_mask
/* the lanes' random streams: key and generation shared, problem and child per lane */
typedef struct {
  uint k0, k1, generation;
  evk_uvec problem, child;
} evk_rng_v;
#define EVK_RNG evk_rng_v
#define EVK_VEC_MULHI(m, c) mul_hi((evk_uvec)(m), (c))
#define EVK_VEC_MULLO(m, c) ((evk_uvec)(m) * (c))
/* Philox4x32-10 (evk_common.h's rounds) on every lane. */
EVK_FN void evk_stream_words(evk_rng_v rng, uint block, evk_real* w) {
  evk_uvec c0 = (evk_uvec)(block), c1 = rng.child, c2 = (evk_uvec)(rng.generation), c3 = rng.problem;
  uint k0 = rng.k0, k1 = rng.k1;
  EVK_PHILOX_ROUNDS(evk_uvec, c0, c1, c2, c3, k0, k1, EVK_VEC_MULHI, EVK_VEC_MULLO)
  w[0] = EVK_CONVERT_REAL(c0);
  w[1] = EVK_CONVERT_REAL(c1);
  w[2] = EVK_CONVERT_REAL(c2);
  w[3] = EVK_CONVERT_REAL(c3);
}
#include "evk_math.h"

/* Work-item g takes family l = g / groups of the EVK_W active problems
 * i = (g % groups) * EVK_W + lane, groups = ceil(count / EVK_W): the lanes
 * share the family, so its children's parameters and control flow; lanes
 * past the last problem repeat it and write nothing. */
__kernel void evk_generation(__constant EVK_SCALAR* robot, __global const EVK_SCALAR* targets,
                             __global const uint* ids, __global const EVK_SCALAR* current,
                             __global EVK_SCALAR* next,
                             __global const int* control, __global const EVK_SCALAR* params,
                             __global float2* errors, int count, int stride, uint generation,
                             uint key0, uint key1) {
  const int groups = (count + EVK_W - 1) / EVK_W;
  const int g = (int)get_global_id(0);
  if (g >= groups * EVK_U) return;
  const int l = g / groups;
  const int i0 = (g - l * groups) * EVK_W;
  int lane_i[EVK_W], lane_slot[EVK_W], lane_parent[EVK_W];
  EVK_SCALAR tmp[EVK_W];
  uint utmp[EVK_W];
  int any_random = 0, any_step = 0;
  for (int v = 0; v < EVK_W; ++v) {
    const int i = min(i0 + v, count - 1);
    lane_i[v] = i;
    lane_slot[v] = control[i];
    const int fp = control[count + i * EVK_U + l];
    const int random = fp < 0;
    lane_parent[v] = random ? -1 : fp;
    any_random |= random;
    any_step |= !random;
    tmp[v] = random ? (EVK_SCALAR)1 : (EVK_SCALAR)0;
  }
  const evk_mask random = EVK_LOAD(tmp) != (evk_real)0;

  evk_real Rt[9], pt[3];
  for (int c = 0; c < 12; ++c) {
    for (int v = 0; v < EVK_W; ++v) tmp[v] = targets[c * stride + lane_slot[v]];
    if (c < 9) Rt[c] = EVK_LOAD(tmp);
    else pt[c - 9] = EVK_LOAD(tmp);
  }
  evk_real qp[EVK_N];
  for (int j = 0; j < EVK_N; ++j) {
    for (int v = 0; v < EVK_W; ++v) tmp[v] = current[(j * EVK_M + max(lane_parent[v], 0)) * stride + lane_slot[v]];
    qp[j] = EVK_LOAD(tmp);
  }

  evk_real Jp[6 * EVK_N];
  evk_real G[36];
  evk_real e[6];
  evk_real parent_pos = (evk_real)0, parent_ori = (evk_real)0;
  evk_real ps = (evk_real)1; /* the prismatic joints' step unit */
  if (any_step) {
    evk_parent_eval_errors(robot, EVK_N, EVK_MODIFIED, EVK_NUMERIC, qp, Rt, pt, Jp, e, &parent_pos,
                           &parent_ori);
    ps = evk_prismatic_scale(robot, EVK_N, EVK_NUMERIC, Jp);
    evk_gram(EVK_N, Jp, G);
  } else {
    for (int c = 0; c < 6 * EVK_N; ++c) Jp[c] = (evk_real)0;
    for (int c = 0; c < 36; ++c) G[c] = (evk_real)0;
    for (int c = 0; c < 6; ++c) e[c] = (evk_real)0;
  }

  evk_rng_v rng;
  rng.k0 = key0;
  rng.k1 = key1;
  rng.generation = generation;
  for (int v = 0; v < EVK_W; ++v) utmp[v] = ids[lane_slot[v]];
  rng.problem = EVK_LOAD(utmp);
  const int first = (l * EVK_M + EVK_U - 1) / EVK_U;
  const int last = ((l + 1) * EVK_M + EVK_U - 1) / EVK_U;
  evk_real qc[EVK_N], ec[6];
  for (int j = 0; j < EVK_N; ++j) qc[j] = qp[j];
  for (int c = 0; c < 6; ++c) ec[c] = e[c];
  /* F: the factorised damped system of the parent's Jacobian with damping
   * `factored` (shared by consecutive children), or of a chord step's. */
  evk_factor F;
  EVK_SCALAR factored = (EVK_SCALAR)-1;
  const evk_real parent_scale = evk_damping_scale(e); /* of the steps that take the parent's Jacobian */
  evk_real Jb[6 * EVK_N]; /* the secant-updated Jacobian a chord step takes */
  evk_real prev_step2 = (evk_real)0; /* squared length of the step before it (scaled units) */
  for (int k = first; k < last; ++k) {
    const EVK_SCALAR gain = params[k];
    const EVK_SCALAR l2 = params[EVK_M + k];
    const EVK_SCALAR sigma = params[2 * EVK_M + k];
    const int chain = params[3 * EVK_M + k] != (EVK_SCALAR)0 && k > first;
    const int secant = EVK_N <= EVK_SECANT_MAX_JOINTS ? chain : 0; /* the secant-updated Jacobian */
    const int next_chain = k + 1 < last && params[3 * EVK_M + k + 1] != (EVK_SCALAR)0;
    evk_real pos, ori;
    if (gain == (EVK_SCALAR)0 && !any_random) {
      /* every lane copies its parent */
      for (int j = 0; j < EVK_N; ++j) qc[j] = qp[j];
      for (int c = 0; c < 6; ++c) ec[c] = e[c];
      pos = parent_pos;
      ori = parent_ori;
      if (next_chain) { /* a zero step: the secant update leaves J as it is */
        for (int c = 0; c < 6 * EVK_N; ++c) Jb[c] = Jp[c];
        prev_step2 = (evk_real)0;
      }
    } else {
      evk_real q0[EVK_N], e0[6];
      for (int j = 0; j < EVK_N; ++j) q0[j] = chain ? qc[j] : qp[j];
      for (int c = 0; c < 6; ++c) e0[c] = chain ? ec[c] : e[c];
      /* the damping, scaled by the error where the step's Jacobian was taken */
      const evk_real l2v = (evk_real)l2 * (secant ? evk_damping_scale(e0) : parent_scale);
      evk_real J[6 * EVK_N];
      for (int c = 0; c < 6 * EVK_N; ++c) J[c] = secant ? Jb[c] : Jp[c];
      evk_real Gb[36];
      /* (every lane a restart, as islands 1..u-1 are in generation 0: no step reads a Jacobian, its system or the
       * secant update, so none is made) */
      if (secant) {
        if (any_step && !(sigma > (EVK_SCALAR)0)) { /* as evk_child_eval_gram decides: no mutation */
          evk_gram(EVK_N, J, Gb);
          evk_damped_factor(EVK_N, Gb, l2v, &F);
          factored = (EVK_SCALAR)-1; /* F no longer holds the parent's system */
        }
      } else if (any_step && l2 != factored) { /* the same rung damping gives the same l2v */
        evk_damped_factor(EVK_N, G, l2v, &F);
        factored = l2;
      }
      rng.child = (evk_uvec)((uint)k);
      /* a chord step is no longer than the (non-zero) step before it */
      const evk_real max_step2 = chain ? evk_chord_cap(prev_step2) : EVK_NO_CAP;
      evk_child_eval_gram(robot, EVK_N, EVK_MODIFIED, random, q0, J, secant ? Gb : G, &F, e0, (evk_real)gain,
                          max_step2, l2v, (evk_real)sigma, ps, rng, Rt, pt, qc, ec, &pos, &ori);
      if (gain == (EVK_SCALAR)0) { /* the lanes that do not restart copy their parent */
        for (int j = 0; j < EVK_N; ++j) qc[j] = EVK_SELECT(random, qc[j], qp[j]);
        for (int c = 0; c < 6; ++c) ec[c] = EVK_SELECT(random, ec[c], e[c]);
        pos = EVK_SELECT(random, pos, parent_pos);
        ori = EVK_SELECT(random, ori, parent_ori);
      }
      /* the step's length, and the secant update of the Jacobian it took (mutated, if so) */
      if (next_chain && any_step) prev_step2 = evk_after_step(robot, EVK_N, J, q0, qc, e0, ec, ps, Jb);
    }
    for (int j = 0; j < EVK_N; ++j) {
      EVK_STORE(qc[j], tmp);
      for (int v = 0; v < EVK_W; ++v)
        if (i0 + v < count) next[(j * EVK_M + k) * stride + lane_slot[v]] = tmp[v];
    }
    EVK_SCALAR ptmp[EVK_W];
    EVK_STORE(pos, tmp);
    EVK_STORE(ori, ptmp);
    for (int v = 0; v < EVK_W; ++v)
      if (i0 + v < count) errors[lane_i[v] * EVK_M + k] = (float2)((float)tmp[v], (float)ptmp[v]);
  }
}
/* Joints of the requested (slot, child) pairs: out[r * n + j]. */
__kernel void evk_gather(__global const evk_elem* population, __global const int2* which,
                         __global evk_elem* out, int count, int stride) {
  const int r = (int)get_global_id(0);
  if (r >= count) return;
  const int2 w = which[r];
  for (int j = 0; j < EVK_N; ++j) out[r * EVK_N + j] = population[(j * EVK_M + w.y) * stride + w.x];
}
