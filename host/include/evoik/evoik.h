/* evoik's C interface: the solver behind a stable C ABI (libevoik_c.so), for
 * callers through a foreign-function interface (Python's ctypes, Julia's
 * ccall, Rust, MATLAB) and for C programs. C99 and C++.
 *
 * Units are SI throughout, as in the C++ API: metres and radians, joints in
 * rad (revolute) or m (prismatic). A pose is 7 doubles: x, y, z, then a unit
 * quaternion qx, qy, qz, qw (vector part first, as ROS and SciPy write it); a
 * quaternion whose norm is within 1e-3 of 1 is normalised, one farther off is
 * bad input. Arrays are row-major: pose i at poses + 7 i, joints of problem i
 * at joints + dof i.
 *
 * Errors: every function that can fail returns an evoik_error code and leaves
 * a message for evoik_last_error() (per thread): one line, except a kernel
 * that does not build, whose build log follows; on an error nothing is
 * written to the output arrays (but see evoik_solve on a device that fails
 * part-way). A target that is not reached is no error:
 * its status says why, and its joints are the best pose found. Calls read
 * numbers (robot files, options) and write them (kernel build options,
 * joint-limit messages) in the "C" locale whatever the host set (setlocale,
 * or C++'s std::locale::global; other messages follow a C++ global locale).
 *
 * A solver is not safe to use from two threads at once; make one per thread
 * (each has its own backend: give each "threads": 1, or N solvers start N
 * times the cores in workers; a solver that has run evoik_path holds two
 * more backends, the path's and its search's, of the same kind), or let one
 * solve a batch: the batch is what runs in parallel (on the threads backend's
 * workers, or on an OpenCL device).
 * A long call (a large batch, a long path) can be cut short from another
 * thread, or a signal handler, with evoik_solver_cancel.
 * After fork(), a child may use a threads-backend solver made before it (its
 * first call there starts workers of its own: fork copies the calling thread
 * only); an OpenCL one is refused there with EVOIK_NO_DEVICE (the driver's
 * context and threads stay in the parent), and may only be destroyed. A new
 * OpenCL solver in such a child may hang in the driver (PoCL's does): start
 * OpenCL processes afresh (exec), not by fork alone. A fork while another
 * thread is inside a call on a solver copies that solver mid-call: do not use
 * it in the child.
 */
#ifndef EVOIK_EVOIK_H
#define EVOIK_EVOIK_H

#include <stddef.h>
#include <stdint.h>

#if defined(__GNUC__) || defined(__clang__)
#define EVOIK_C_EXPORT __attribute__((visibility("default")))
#else
#define EVOIK_C_EXPORT
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** The version of this interface: functions, options and statuses are only ever added. */
#define EVOIK_C_API_VERSION 5  /* 2: evoik_solutions; 3: evoik_path; 4: evoik_solver_cancel; 5: "stall", EVOIK_STALLED */

/** Return codes, the same numbers as the CLI's exit codes. */
enum evoik_error {
  EVOIK_OK = 0,
  EVOIK_BAD_INPUT = 2,   /**< a bad argument, option, robot file, target or start */
  EVOIK_NO_DEVICE = 3,   /**< no usable OpenCL device (the message names the fix) */
  EVOIK_INTERNAL = 4,    /**< out of memory, or a bug (please report it) */
  EVOIK_CANCELLED = 5    /**< evoik_solver_cancel ended the call: every output is written (API version 4) */
};

/** Per target: why its solve ended. */
enum evoik_status {
  EVOIK_CONVERGED = 0,       /**< within both tolerances */
  EVOIK_GENERATION_CAP = 1,  /**< max-generations reached; the best pose found */
  EVOIK_OUT_OF_REACH = 2,    /**< beyond the chain's reach; the best pose found */
  EVOIK_TIME_LIMIT = 3,      /**< time-limit-ms ran out; the best pose found */
  EVOIK_STOPPED = 4,         /**< the call was cancelled first (evoik_solver_cancel); the best pose found (API version 4) */
  EVOIK_STALLED = 5          /**< "stall" generations passed without progress; the best pose found (API version 5) */
};

typedef struct evoik_solver evoik_solver;

/** "0.1.0": the library's version. */
EVOIK_C_EXPORT const char* evoik_version(void);

/** The message of the last failed call on this thread ("" when none). The
 * pointer stays valid for the thread's life; the next failed call overwrites
 * the text (16 KiB at most, a longer message cut short). */
EVOIK_C_EXPORT const char* evoik_last_error(void);

/** EVOIK_C_API_VERSION of the library loaded (a caller's header may be older). */
EVOIK_C_EXPORT int evoik_api_version(void);

/**
 * A solver for a robot: a catalog name ("puma560") or a robot file's path.
 * options: NULL for the defaults, or a JSON object whose keys are the CLI's
 * solver flags without the dashes, with the CLI's defaults, checks and
 * messages (which name them by these keys: "tol-pos: expected ..."):
 * "backend" ("threads" | "opencl" | "auto"), "threads" (workers of the threads
 * backend, 0 = every core), "device", "precision" ("float" | "double"; by
 * default float on OpenCL, double on threads), "method" ("evoik" |
 * "paper"), "population", "parents", "noise", "tol-pos" (mm), "tol-ori" (deg),
 * "weight-pos", "weight-ori", "max-generations", "stall" (generations without
 * progress before a target is given up, 0 = never; API version 5), "seed" (0 to 2^64 - 1, a
 * number or a string of digits: above 2^53 a string, which JavaScript and
 * MATLAB numbers cannot hold exactly), "orientation" ("full" | "z-axis" |
 * "none"), "ignore-limits" (true | false), "time-limit-ms" (solves of one
 * target only; evoik_path: each waypoint's), "solution-generations" and
 * "solution-separation" (for evoik_solutions, and evoik_path's search where a
 * joint jumps), "order" ("found" | "nearest" | "manipulability" | "isotropy";
 * for evoik_solutions only), and for evoik_path only evoik path's flags: "max-step-angle"
 * and "max-step-length" (in the robot file's angle and length units, as on
 * the command line: 30 deg and 100 mm by default), "search-solutions" (2 to
 * 64), "redundancy" ("mid-range" | "none") and "redundancy-gain" (0 to 1).
 * Bad input: an unknown key, a key twice, a value of the wrong
 * type, an empty string, "solutions" (evoik_solutions takes the count per
 * call), "nearest" (write "order": "nearest"), and, as on the command line,
 * "device" with backend "threads" or "threads" with backend "opencl" ("auto"
 * takes both).
 * On success *solver is the new solver (free it with evoik_solver_destroy);
 * on an error it is set to NULL.
 */
EVOIK_C_EXPORT int evoik_solver_create(evoik_solver** solver, const char* robot, const char* options);

/**
 * Cancels the call running on `solver` (evoik_solve, evoik_solutions,
 * evoik_path), from another thread or a signal handler (it takes no lock and
 * allocates nothing): the call ends after the generation in progress and
 * returns EVOIK_CANCELLED, with every output written (EVOIK_OK where every
 * target was finished before the cancel took effect). Targets that converged
 * first keep the answers they get without a cancel; those still being solved
 * end with status EVOIK_STOPPED (EVOIK_OUT_OF_REACH beyond the reach bound)
 * and their best pose, and those not begun with EVOIK_STOPPED, generations 0
 * and their start (a path's waypoints: the last converged answer), its errors
 * measured. A waypoint whose solve converged but whose nearest-solutions
 * search was cut short keeps the candidates found by then (the plain answer
 * where the search found none), converged. Where no call is running the
 * cancel does nothing: the next call runs in full. NULL is fine. It must not
 * race with evoik_solver_destroy. API version 4.
 */
EVOIK_C_EXPORT void evoik_solver_cancel(evoik_solver* solver);

/** Frees the solver (NULL is fine). The handle is gone after it: no other
 * call may use it, and none may be running on it, cancel included. */
EVOIK_C_EXPORT void evoik_solver_destroy(evoik_solver* solver);

/** Joints of the solver's robot (0 for NULL). */
EVOIK_C_EXPORT int evoik_dof(const evoik_solver* solver);

/** The backend, e.g. "threads (2 workers, double, avx512)" (valid until the solver is destroyed; "" for NULL). */
EVOIK_C_EXPORT const char* evoik_backend_description(const evoik_solver* solver);

/**
 * The joint limits (dof values each; SI). A joint without limits (a
 * continuous revolute joint, or any revolute joint with "ignore-limits") has
 * -INFINITY and +INFINITY. home: the robot's home joints. Any pointer may be
 * NULL.
 */
EVOIK_C_EXPORT int evoik_joint_limits(const evoik_solver* solver, double* min, double* max, double* home);

/** Tool poses of `count` joint vectors (count x dof) into poses (count x 7).
 * Joints outside the limits are bad input, and so is any joint value past
 * 1e6 rad or m from 0 (also where evoik_joint_limits says +-INFINITY). */
EVOIK_C_EXPORT int evoik_fk(const evoik_solver* solver, size_t count, const double* joints, double* poses);

/**
 * Inverse kinematics of `count` targets (count x 7 poses).
 * starts: count x dof start joints, or NULL for the robot's home.
 * first_id: problem i has id first_id + i, which keys its random numbers, so
 *   that the same id, target and start give the same answer in any call and
 *   at any thread count (and as `evoik batch` gives row first_id + i with the
 *   same flags). first_id + count must not pass 2^32.
 * joints: count x dof answers (required). status (evoik_status), generations,
 * position_error_mm and orientation_error_deg: count values each, or NULL.
 * The targets are checked first (bad input writes nothing), then solved in
 * chunks of the backend's preferred batch, so that the device's and the
 * host's memory bound a chunk, not the call; a device that fails part-way
 * (EVOIK_NO_DEVICE, EVOIK_INTERNAL) leaves the chunks before it written.
 * Returns EVOIK_OK when every target was solved, converged or not
 * (EVOIK_CANCELLED where evoik_solver_cancel cut the call short).
 */
EVOIK_C_EXPORT int evoik_solve(evoik_solver* solver, size_t count, const double* targets, const double* starts, uint32_t first_id,
                double* joints, int* status, int* generations, double* position_error_mm, double* orientation_error_deg);

/**
 * Up to max_solutions (1 to 64) distinct solutions of one target (7 doubles),
 * as `evoik solve --solutions K` lists them: the first is evoik_solve's answer
 * for the same id, target and start (with the default "order" "found"; a
 * start that already meets the target is that answer, found here in
 * generation 1 by the copy of the start, where evoik_solve says 0); then
 * each island that converges elsewhere is recorded where its joints differ from
 * those found by "solution-separation" (1 deg or 1 mm per joint; continuous
 * joints modulo a turn) and restarts, until max_solutions are found or
 * "solution-generations" (50) generations have passed. "order" ("found",
 * "nearest" to start, "manipulability", "isotropy") says how they are listed.
 * start: dof joints or NULL (home); id keys the random numbers as in evoik_solve.
 * joints: max_solutions x dof (required); row 0 is always written: the first
 * solution, or the best pose found where the target was not reached.
 * found (required): the solutions written, 0 where the target was not reached
 * (always written: 0 on an error too).
 * status: as evoik_solve's (or NULL). generations (the generation that found
 * each solution, 1 for the first found in generation 1; row 0 of an unreached
 * target: the generations run), position_error_mm, orientation_error_deg:
 * max_solutions values each (row 0 at least), or NULL. EVOIK_CANCELLED
 * (evoik_solver_cancel): the solutions found by then. API version 2.
 */
EVOIK_C_EXPORT int evoik_solutions(evoik_solver* solver, const double* target, const double* start, uint32_t id, int max_solutions,
                                   double* joints, int* found, int* status, int* generations, double* position_error_mm,
                                   double* orientation_error_deg);

/**
 * A path: `count` waypoints (count x 7 poses) solved in order, each from the
 * answer to the one before, so that the joints move continuously, as
 * `evoik path` solves the rows of its file with the same options: answers
 * unwound by whole turns, the nearest-solutions search where a joint moves
 * more than its allowed step, and with "redundancy" "mid-range" (the default)
 * each answer moved along the self-motion toward the middle of the limits.
 * start: dof joints the path starts from, or NULL (home; the first waypoint's
 * step is then not measured). Waypoint k is problem id k. "time-limit-ms" is
 * each waypoint's. The path solver (with its own backends, of the kind this
 * solver took) is built on the first call.
 * joints: count x dof answers (required): a waypoint not reached has its best
 * pose, and the next starts from the last converged answer. status,
 * continuous (1: converged, and no joint moved more than its allowed step
 * from the previous converged answer or the start; 0 otherwise), searched
 * (1 where the search ran), generations (of both solves where searched),
 * position_error_mm, orientation_error_deg: count values each, or NULL.
 * The start and every waypoint are checked first (bad input writes nothing,
 * and is bad input with count 0 too); a device that fails part-way
 * (EVOIK_NO_DEVICE, EVOIK_INTERNAL: the search's backend is made at the first
 * jump) leaves the waypoints before it written.
 * Returns EVOIK_OK when every waypoint was solved, converged or not
 * (EVOIK_CANCELLED where evoik_solver_cancel cut the call short).
 * API version 3.
 */
EVOIK_C_EXPORT int evoik_path(evoik_solver* solver, size_t count, const double* waypoints, const double* start, double* joints,
                              int* status, int* continuous, int* searched, int* generations, double* position_error_mm,
                              double* orientation_error_deg);

#ifdef __cplusplus
}
#endif

#endif /* EVOIK_EVOIK_H */
