"""Single solves through the C interface from Python (ctypes, the standard
library only): the time of one evoik_solve call of one target, over `count`
random reachable targets (the FK of random joints within the limits), on one
worker, beside one call for all of them.

    python3 bench/c_api_latency.py build/host/libevoik_c.so puma560 [count] [build/python]

With the folder of the evoik Python module (the build tree's python/) as the
fourth argument, the same single solves through evoik.Solver.solve too.

Compare with the C++ single solves of `evoik-bench peers --robots ROBOT` run
in the same minutes: the difference is what the C interface and ctypes cost a
call.
"""
import ctypes
import math
import random
import sys
import time

lib = ctypes.CDLL(sys.argv[1])
robot = sys.argv[2].encode()
count = int(sys.argv[3]) if len(sys.argv) > 3 else 2000
P = ctypes.POINTER
dp, ip = P(ctypes.c_double), P(ctypes.c_int)
lib.evoik_last_error.restype = ctypes.c_char_p
lib.evoik_solver_create.argtypes = [P(ctypes.c_void_p), ctypes.c_char_p, ctypes.c_char_p]
lib.evoik_solver_destroy.argtypes = [ctypes.c_void_p]
lib.evoik_dof.argtypes = [ctypes.c_void_p]
lib.evoik_joint_limits.argtypes = [ctypes.c_void_p, dp, dp, dp]
lib.evoik_fk.argtypes = [ctypes.c_void_p, ctypes.c_size_t, dp, dp]
lib.evoik_solve.argtypes = [ctypes.c_void_p, ctypes.c_size_t, dp, dp, ctypes.c_uint32, dp, ip, ip, dp, dp]



def check(rc):
    if rc != 0:
        sys.exit("evoik error %d: %s" % (rc, lib.evoik_last_error().decode()))


solver = ctypes.c_void_p()
check(lib.evoik_solver_create(ctypes.byref(solver), robot, b'{"threads": 1}'))
n = lib.evoik_dof(solver)
lo, hi = (ctypes.c_double * n)(), (ctypes.c_double * n)()
check(lib.evoik_joint_limits(solver, lo, hi, None))
rng = random.Random(1)
bounds = [(max(lo[j], -math.pi), min(hi[j], math.pi)) for j in range(n)]  # a joint without limits: one turn
joints = (ctypes.c_double * (count * n))(*[rng.uniform(*bounds[j]) for _ in range(count) for j in range(n)])
poses = (ctypes.c_double * (count * 7))()
check(lib.evoik_fk(solver, count, joints, poses))

one, answer, status = (ctypes.c_double * 7)(), (ctypes.c_double * n)(), ctypes.c_int()
times, converged = [], 0
for i in range(count):
    ctypes.memmove(one, ctypes.addressof(poses) + 8 * 7 * i, 8 * 7)
    status.value = -1
    t0 = time.perf_counter()
    rc = lib.evoik_solve(solver, 1, one, None, i, answer, ctypes.byref(status), None, None, None)
    times.append(time.perf_counter() - t0)
    check(rc)
    converged += status.value == 0
times.sort()
# seeded, as a tracking loop (TRAC-IK's way) calls it: the start 0.05 rad (or m) from the joints that gave the target
seeds = [[min(max(joints[n * i + j] + 0.05, lo[j]), hi[j]) for j in range(n)] for i in range(count)]
seed, stimes = (ctypes.c_double * n)(), []
for i in range(count):
    ctypes.memmove(one, ctypes.addressof(poses) + 8 * 7 * i, 8 * 7)
    seed[:] = seeds[i]
    t0 = time.perf_counter()
    rc = lib.evoik_solve(solver, 1, one, seed, i, answer, ctypes.byref(status), None, None, None)
    stimes.append(time.perf_counter() - t0)
    check(rc)
stimes.sort()
answers = (ctypes.c_double * (count * n))()
t0 = time.perf_counter()
rc = lib.evoik_solve(solver, count, poses, None, 0, answers, None, None, None, None)
batch = time.perf_counter() - t0
check(rc)
lib.evoik_solver_destroy(solver)
module = ""
if len(sys.argv) > 4:
    sys.path.insert(0, sys.argv[4])
    import evoik

    s = evoik.Solver(robot.decode(), library=sys.argv[1], threads=1)
    targets = [tuple(poses[7 * i:7 * i + 7]) for i in range(count)]
    mtimes, mconverged = [], 0
    for i, t in enumerate(targets):
        t0 = time.perf_counter()
        r = s.solve(t, id=i)
        mtimes.append(time.perf_counter() - t0)
        mconverged += r.converged
    mtimes.sort()
    mstimes = []
    for i, t in enumerate(targets):
        t0 = time.perf_counter()
        s.solve(t, start=seeds[i], id=i)
        mstimes.append(time.perf_counter() - t0)
    mstimes.sort()
    t0 = time.perf_counter()
    s.solve_many(targets)
    mbatch = time.perf_counter() - t0
    s.close()
    module = ("; through evoik.Solver: %d converged, median %.1f us, p95 %.1f us, seeded median %.1f us, solve_many %.1f us a target"
              % (mconverged, mtimes[count // 2] * 1e6, mtimes[int(count * 0.95)] * 1e6, mstimes[count // 2] * 1e6, mbatch / count * 1e6))
print("%s: %d single solves through ctypes, one worker: %d converged, median %.1f us, p95 %.1f us, seeded (0.05 off) median %.1f us; "
      "one call of %d: %.1f us a target"
      % (robot.decode(), count, converged, times[count // 2] * 1e6, times[int(count * 0.95)] * 1e6, stimes[count // 2] * 1e6, count,
         batch / count * 1e6) + module)
