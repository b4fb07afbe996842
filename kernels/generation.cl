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
 * The robot blob (evk_common.h layout, mm and rad) is a __constant argument.
 *
 * Work: one work-item per (problem, family). A family is a parent and the
 * children k with k * u / m == l. The work-item evaluates the parent once
 * (evk_parent_eval_errors: pose, error, Jacobian; evk_gram) and then each of
 * its children (evk_child_eval_gram, or a copy of the parent and its errors
 * where the child's gain is 0), as the threads backend does per problem.
 * Work-item g takes family l = g / count of active problem i = g % count, so
 * neighbouring work-items run the same children (same parameters, same
 * control flow) for neighbouring problems.
 *
 * Data layout, structure of arrays (S = problems in the loaded batch):
 *   targets     [12][S]         R row-major (9), p in mm (3)
 *   population  [n][m][S]       joint j of child k of problem slot s at (j * m + k) * S + s
 *   control     [count] active slots, [count] modes, [count][u] parent indices
 *               (a negative parent index: that family's children are random restarts)
 *   params      [4][m]          gain, damping, noise, chain (0 or 1) per child
 *   errors      [count][m]      (position mm, orientation deg), the host's order
 */
#if EVK_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double evk_real;
#else
typedef float evk_real;
#endif

#include "evk_math.h"

__kernel void evk_generation(__constant evk_real* robot, __global const evk_real* targets,
                             __global const uint* ids, __global const evk_real* current,
                             __global evk_real* next,
                             __global const int* control, __global const evk_real* params,
                             __global float2* errors, int count, int stride, uint generation,
                             uint key0, uint key1) {
  const int g = (int)get_global_id(0);
  if (g >= count * EVK_U) return;
  const int l = g / count;
  const int i = g - l * count;
  const int slot = control[i];
  const int family_parent = control[2 * count + i * EVK_U + l];
  const int mode = family_parent < 0 ? EVK_MODE_RANDOM : control[count + i];
  const int parent = max(family_parent, 0);

  evk_real Rt[9], pt[3];
  for (int c = 0; c < 9; ++c) Rt[c] = targets[c * stride + slot];
  for (int c = 0; c < 3; ++c) pt[c] = targets[(9 + c) * stride + slot];
  evk_real qp[EVK_N];
  for (int j = 0; j < EVK_N; ++j) qp[j] = current[(j * EVK_M + parent) * stride + slot];

  evk_real Jp[6 * EVK_N];
  evk_real G[36]; /* Gram matrix of Jp, shared by the children without noise */
  evk_real e[6];
  evk_real parent_pos = (evk_real)0, parent_ori = (evk_real)0; /* the parent's own errors */
  if (mode == EVK_MODE_STEP) {
    evk_parent_eval_errors(robot, EVK_N, EVK_MODIFIED, EVK_NUMERIC, qp, Rt, pt, Jp, e, &parent_pos,
                           &parent_ori);
    evk_gram(EVK_N, Jp, G);
  } else {
    for (int c = 0; c < 6 * EVK_N; ++c) Jp[c] = (evk_real)0;
    for (int c = 0; c < 36; ++c) G[c] = (evk_real)0;
    for (int c = 0; c < 6; ++c) e[c] = (evk_real)0;
  }

  evk_rng rng;
  rng.k0 = key0;
  rng.k1 = key1;
  rng.problem = ids[slot];
  rng.generation = generation;
  const int first = (l * EVK_M + EVK_U - 1) / EVK_U;
  const int last = ((l + 1) * EVK_M + EVK_U - 1) / EVK_U;
  /* the previous child's joints and error, where a chord step starts */
  evk_real qc[EVK_N], ec[6];
  for (int j = 0; j < EVK_N; ++j) qc[j] = qp[j];
  for (int c = 0; c < 6; ++c) ec[c] = e[c];
  /* the factorised damped system, shared by consecutive children with the same damping */
  evk_factor F;
  evk_real factored = (evk_real)-1;
  for (int k = first; k < last; ++k) {
    const evk_real gain = params[k];
    const evk_real l2 = params[EVK_M + k];
    evk_real pos, ori;
    if (mode == EVK_MODE_STEP && gain == (evk_real)0) {
      /* the child copies its parent: its joints, and the errors of the parent's evaluation */
      for (int j = 0; j < EVK_N; ++j) qc[j] = qp[j];
      for (int c = 0; c < 6; ++c) ec[c] = e[c];
      pos = parent_pos;
      ori = parent_ori;
    } else {
      if (mode == EVK_MODE_STEP && l2 != factored) {
        evk_damped_factor(EVK_N, G, l2, &F);
        factored = l2;
      }
      evk_real J[6 * EVK_N]; /* the mutation (noise) changes its Jacobian */
      for (int c = 0; c < 6 * EVK_N; ++c) J[c] = Jp[c];
      rng.child = (uint)k;
      const int chain = params[3 * EVK_M + k] != (evk_real)0 && k > first;
      evk_real q0[EVK_N], e0[6];
      for (int j = 0; j < EVK_N; ++j) q0[j] = chain ? qc[j] : qp[j];
      for (int c = 0; c < 6; ++c) e0[c] = chain ? ec[c] : e[c];
      evk_child_eval_gram(robot, EVK_N, EVK_MODIFIED, mode == EVK_MODE_RANDOM, q0, J, G, &F, e0, gain, l2,
                          params[2 * EVK_M + k], rng, Rt, pt, qc, ec, &pos, &ori);
    }
    for (int j = 0; j < EVK_N; ++j) next[(j * EVK_M + k) * stride + slot] = qc[j];
    errors[i * EVK_M + k] = (float2)((float)pos, (float)ori);
  }
}

/* Joints of the requested (slot, child) pairs: out[r * n + j]. */
__kernel void evk_gather(__global const evk_real* population, __global const int2* which,
                         __global evk_real* out, int count, int stride) {
  const int r = (int)get_global_id(0);
  if (r >= count) return;
  const int2 w = which[r];
  for (int j = 0; j < EVK_N; ++j) out[r * EVK_N + j] = population[(j * EVK_M + w.y) * stride + w.x];
}
