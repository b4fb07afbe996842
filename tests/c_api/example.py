"""evoik from Python through ctypes (the standard library only): the C
interface of libevoik_c.so (evoik/evoik.h). Run by the test suite
(tests/c_api.cmake) as `python3 example.py PATH/TO/libevoik_c.so`; exit 0
when every check holds.

SI units: metres and radians; a pose is x, y, z, qx, qy, qz, qw.
"""
import ctypes
import math
import random
import sys

lib = ctypes.CDLL(sys.argv[1] if len(sys.argv) > 1 else "libevoik_c.so")
P = ctypes.POINTER
c_double_p, c_int_p = P(ctypes.c_double), P(ctypes.c_int)
lib.evoik_version.restype = ctypes.c_char_p
lib.evoik_last_error.restype = ctypes.c_char_p
lib.evoik_backend_description.restype = ctypes.c_char_p
lib.evoik_backend_description.argtypes = [ctypes.c_void_p]
lib.evoik_solver_create.argtypes = [P(ctypes.c_void_p), ctypes.c_char_p, ctypes.c_char_p]
lib.evoik_solver_destroy.argtypes = [ctypes.c_void_p]
lib.evoik_dof.argtypes = [ctypes.c_void_p]
lib.evoik_joint_limits.argtypes = [ctypes.c_void_p, c_double_p, c_double_p, c_double_p]
lib.evoik_fk.argtypes = [ctypes.c_void_p, ctypes.c_size_t, c_double_p, c_double_p]
lib.evoik_solve.argtypes = [ctypes.c_void_p, ctypes.c_size_t, c_double_p, c_double_p, ctypes.c_uint32,
                            c_double_p, c_int_p, c_int_p, c_double_p, c_double_p]


def check(rc):
    if rc != 0:
        raise RuntimeError("evoik error %d: %s" % (rc, lib.evoik_last_error().decode()))


solver = ctypes.c_void_p()
check(lib.evoik_solver_create(ctypes.byref(solver), b"ur5", b'{"tol-pos": 0.01, "tol-ori": 0.001}'))
n = lib.evoik_dof(solver)
print("evoik", lib.evoik_version().decode(), n, "joints,", lib.evoik_backend_description(solver).decode())

# 500 reachable targets: the FK of random joints within the limits
count = 500
lo, hi = (ctypes.c_double * n)(), (ctypes.c_double * n)()
check(lib.evoik_joint_limits(solver, lo, hi, None))
rng = random.Random(1)
joints = (ctypes.c_double * (count * n))(*[rng.uniform(lo[j], hi[j]) for _ in range(count) for j in range(n)])
poses = (ctypes.c_double * (count * 7))()
check(lib.evoik_fk(solver, count, joints, poses))

# solved in one call from home
answers = (ctypes.c_double * (count * n))()
status = (ctypes.c_int * count)()
generations = (ctypes.c_int * count)()
check(lib.evoik_solve(solver, count, poses, None, 0, answers, status, generations, None, None))
converged = sum(1 for s in status if s == 0)
print("%d of %d converged, mean %.2f generations" % (converged, count, sum(generations) / count))

# every answer reaches its target (the FK of the answers)
reached = (ctypes.c_double * (count * 7))()
check(lib.evoik_fk(solver, count, answers, reached))
worst = max(math.dist(reached[7 * i:7 * i + 3], poses[7 * i:7 * i + 3]) for i in range(count)) * 1000
print("largest position error %.2e mm" % worst)

# an error is a code and a message
bad = ctypes.c_void_p()
rc = lib.evoik_solver_create(ctypes.byref(bad), b"ur5", b'{"tol_pos": 1}')
print("bad option:", rc, lib.evoik_last_error().decode())
lib.evoik_solver_destroy(solver)
sys.exit(0 if converged == count and worst <= 0.0101 and rc == 2 and not bad.value else 1)
