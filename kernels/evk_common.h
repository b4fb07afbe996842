/* evoik: definitions shared by the OpenCL C kernels and the C++ threads backend.
 *
 * This header compiles as OpenCL C 1.2 and as C++17. The math that depends on
 * the scalar type lives in evk_math.h, which is included once per scalar type
 * (see host/src/kernel_math.hpp for the C++ side and generation.cl for OpenCL).
 */
#ifndef EVK_COMMON_H
#define EVK_COMMON_H

#ifdef __OPENCL_C_VERSION__
#define EVK_OPENCL 1
/* static: in OpenCL C (C99 semantics) "inline" alone gives no external
 * definition, a link error wherever the compiler declines to inline.
 * Two build options for GPUs, off by default until measured on one
 * (bench/gpu-check.sh times both; bench/ptx-resources.sh estimates their
 * registers and local memory offline; they change no result):
 *   -DEVK_INLINE=1   every function always_inline, so that the arrays they
 *                    take by pointer can live in registers
 *   -DEVK_UNROLL=1   the loops over joints and the 6 x 6 algebra fully
 *                    unrolled (#pragma unroll), so that no array is indexed
 *                    at run time (which puts it in local memory on a GPU) */
#if defined(EVK_INLINE) && EVK_INLINE
#define EVK_FN static inline __attribute__((always_inline))
#else
#define EVK_FN static inline
#endif
#if defined(EVK_UNROLL) && EVK_UNROLL
#define EVK_UNROLLED _Pragma("unroll")
#else
#define EVK_UNROLLED
#endif
#define EVK_ROBOT_AS __constant
typedef uint evk_u32;
#define EVK_MULHI(a, b) mul_hi((uint)(a), (uint)(b))
#else
#include <cstdint>
/* always_inline: the threads backend instantiates its loop per joint count, and
 * the constant must reach the kernels' loops for them to unroll (as in OpenCL). */
#if defined(__GNUC__) || defined(__clang__)
#define EVK_FN inline __attribute__((always_inline))
#else
#define EVK_FN inline
#endif
#define EVK_ROBOT_AS
#define EVK_UNROLLED /* GCC unrolls the loops of the instantiated packs itself */
typedef std::uint32_t evk_u32;
#define EVK_MULHI(a, b) \
  ((evk_u32)(((std::uint64_t)(evk_u32)(a) * (std::uint64_t)(evk_u32)(b)) >> 32))
#endif

/* Robot blob layout: EVK_ROBOT_HEADER reals, then EVK_JOINT_STRIDE per joint.
 * Units: millimetres and radians. */
#define EVK_ROBOT_HEADER 14 /* T_flange_tool: R row-major (9), p (3); the orientation target (1); mixed (1) */
#define EVK_ROBOT_ORIENTATION 12
#define EVK_ROBOT_MIXED 13 /* 1 where the chain has revolute and prismatic joints (evk_prismatic_scale), else 0 */
/* What of the target's orientation a solve must reach (the blob's
 * EVK_ROBOT_ORIENTATION, from KernelConfig::orientation). */
#define EVK_ORIENT_FULL 0   /* the whole rotation */
#define EVK_ORIENT_Z_AXIS 1 /* the tool's z axis along the target's; the rotation about it is free */
#define EVK_ORIENT_NONE 2   /* none: position only */
#define EVK_JOINT_STRIDE 9
#define EVK_J_TYPE 0     /* 0 revolute, 1 prismatic */
#define EVK_J_A 1
#define EVK_J_COS_ALPHA 2
#define EVK_J_SIN_ALPHA 3
#define EVK_J_D 4
#define EVK_J_THETA 5
#define EVK_J_LIMITED 6  /* 1 limited, 0 continuous revolute / unbounded prismatic */
#define EVK_J_MIN 7
#define EVK_J_MAX 8

/* Largest chain the kernels handle (robot files are validated against it). */
#define EVK_MAX_JOINTS 32

/* The size of the per-child joint arrays: the chain's own where it is a build
 * option (the OpenCL kernels' -DEVK_N), else the largest chain (the threads
 * backend's C++, which takes any). Sized by 32 joints, a 6-joint kernel's
 * private arrays took 2,896 bytes of a GPU work-item's local memory, 1,672
 * sized by its own (clang for NVIDIA's PTX, a review's measure). */
#ifdef EVK_N
#define EVK_ARRAY_JOINTS EVK_N
#else
#define EVK_ARRAY_JOINTS EVK_MAX_JOINTS
#endif

/* Chord steps of chains with at most this many joints take the secant-updated
 * Jacobian of their predecessor's step (evk_secant_update); longer (redundant)
 * chains take the parent's. Measured on the PA10 (bench table2, seeds 1-8),
 * the update saves 5 % of the generations (3.66 against 3.87), but the
 * returned point on the self-motion manifold then depends on float rounding
 * when the start is singular: the OpenCL float answers left the threads
 * backend's on half of the targets (tests/test_opencl_backend.cpp,
 * OpenClParity: joints within 1e-3 for 53 of 105, against 120 of 120). */
#define EVK_SECANT_MAX_JOINTS 6

/* Philox4x32-10 (Salmon et al., SC'11), counter-based: the same (key, counter)
 * gives the same four words on every device and thread count. */
#define EVK_PHILOX_M0 0xD2511F53u
#define EVK_PHILOX_M1 0xCD9E8D57u
#define EVK_PHILOX_W0 0x9E3779B9u
#define EVK_PHILOX_W1 0xBB67AE85u

/* The ten rounds on the counter words c0..c3 (lvalues of type T: one word,
 * or one per lane) with the key k0, k1 (evk_u32 lvalues); MULHI(M, c) and
 * MULLO(M, c) give the high and low 32 bits of the 32 x 32-bit product M c.
 * Written once for the scalar generator below, the OpenCL kernel's vector
 * lanes (generation.cl) and the C++ packs (kernel_pack.hpp). */
#define EVK_PHILOX_ROUNDS(T, c0, c1, c2, c3, k0, k1, MULHI, MULLO) \
  for (int evk_round_ = 0; evk_round_ < 10; ++evk_round_) {        \
    const T hi0_ = MULHI(EVK_PHILOX_M0, c0);                          \
    const T lo0_ = MULLO(EVK_PHILOX_M0, c0);                          \
    const T hi1_ = MULHI(EVK_PHILOX_M1, c2);                          \
    const T lo1_ = MULLO(EVK_PHILOX_M1, c2);                          \
    c0 = hi1_ ^ c1 ^ k0;                                              \
    c1 = lo1_;                                                        \
    c2 = hi0_ ^ c3 ^ k1;                                              \
    c3 = lo0_;                                                        \
    k0 = (evk_u32)(k0 + EVK_PHILOX_W0);                               \
    k1 = (evk_u32)(k1 + EVK_PHILOX_W1);                               \
  }

#define EVK_MULLO(a, b) ((evk_u32)((evk_u32)(a) * (evk_u32)(b)))
EVK_FN void evk_philox4x32(evk_u32 c0, evk_u32 c1, evk_u32 c2, evk_u32 c3, evk_u32 k0, evk_u32 k1,
                           evk_u32* out) {
  EVK_PHILOX_ROUNDS(evk_u32, c0, c1, c2, c3, k0, k1, EVK_MULHI, EVK_MULLO)
  out[0] = c0;
  out[1] = c1;
  out[2] = c2;
  out[3] = c3;
}

/* Random stream of one child: key = seed, counter = (block, child, generation, problem). */
typedef struct {
  evk_u32 k0, k1, problem, generation, child;
} evk_rng;

#endif /* EVK_COMMON_H */
