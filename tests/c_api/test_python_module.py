#!/usr/bin/env python3
"""The evoik Python module (host/python/evoik.py.in) against the C interface it wraps and against the CLI.

    EVOIK_C_LIBRARY=libevoik_c.so python3 test_python_module.py BUILD/python EVOIK_CLI

Run by ctest (tests/c_api.cmake). The module is checked against raw ctypes calls of the same library (bit for
bit), its FK against `evoik fk --json` (17 digits), its answers with its FK, and its errors.
"""
import array
import collections
import ctypes
import ctypes.util
import json
import math
import os
import random
import subprocess
import sys
import threading
import time
import unittest

MODULE_DIR = sys.argv.pop(1)
sys.path.insert(0, MODULE_DIR)
EVOIK = sys.argv.pop(1)
import evoik  # noqa: E402


def reachable(solver, count, seed):
    """Targets: the FK of random joints within the limits (continuous joints within a turn)."""
    rng = random.Random(seed)
    lo, hi = solver.limits
    joints = [[rng.uniform(max(a, -math.pi), min(b, math.pi)) for a, b in zip(lo, hi)] for _ in range(count)]
    return joints, solver.fk_many(joints)


def puma_child(count, seed, body):
    """A script for a child process (where a crash or a KeyboardInterrupt is the child's own): a Puma solver `s` on one
    thread and `targets`, `count` reachable poses drawn with `seed`, then `body` (indented 12 spaces, as here)."""
    return f"""if True:
            import array, math, random, signal, sys, threading, time
            sys.path.insert(0, sys.argv[1])
            import evoik
            s = evoik.Solver("puma560", threads=1)
            rng, (lo, hi) = random.Random({seed}), s.limits
            targets = s.fk_many([[rng.uniform(max(a, -math.pi), min(b, math.pi)) for a, b in zip(lo, hi)] for _ in range({count})])
""" + body


class Solve(unittest.TestCase):
    def test_same_answers_as_the_c_interface_bit_for_bit(self):
        lib = evoik.load_library()
        with evoik.Solver("kuka", threads=1, tol_pos=0.01) as s:
            _, targets = reachable(s, 50, 1)
            mine = s.solve_many(targets, first_id=7)
            # the same call through ctypes by hand
            handle = ctypes.c_void_p()
            self.assertEqual(lib.evoik_solver_create(ctypes.byref(handle), b"kuka", b'{"threads": 1, "tol-pos": 0.01}'), 0)
            try:
                n = 6
                flat = (ctypes.c_double * (7 * len(targets)))(*[v for t in targets for v in t])
                q = (ctypes.c_double * (n * len(targets)))()
                status, gens = (ctypes.c_int * len(targets))(), (ctypes.c_int * len(targets))()
                self.assertEqual(lib.evoik_solve(handle, len(targets), flat, None, 7, q, status, gens, None, None), 0)
            finally:
                lib.evoik_solver_destroy(handle)
            for k, r in enumerate(mine):
                self.assertEqual(r.joints, tuple(q[n * k:n * k + n]), k)
                self.assertEqual(r.status, evoik.STATUS[status[k]])
                self.assertEqual(r.generations, gens[k])
            # one at a time with the same ids: the same answers
            for k in (0, 13, 49):
                self.assertEqual(s.solve(targets[k], id=7 + k).joints, mine[k].joints)

    def test_answers_reach_their_targets_and_fk_is_the_clis(self):
        with evoik.Solver("panda", tol_pos=0.01, tol_ori=0.001, threads=1) as s:
            self.assertEqual(s.dof, 7)
            self.assertIn("threads", s.backend)
            joints, targets = reachable(s, 100, 2)
            results = s.solve_many(targets)
            self.assertTrue(all(r.converged for r in results), [r for r in results if not r.converged])
            for r, t, p in zip(results, targets, s.fk_many([r.joints for r in results])):
                self.assertLess(math.dist(p[:3], t[:3]) * 1000, 0.0101)
                self.assertLess(r.position_error_mm, 0.0101)
                dot = abs(sum(a * b for a, b in zip(p[3:], t[3:])))
                self.assertLess(2 * math.degrees(math.acos(min(1.0, dot))), 0.00101)
            # fk against the CLI's (the panda file is in m and rad, as the module)
            for q in joints[:5]:
                out = subprocess.run([EVOIK, "fk", "--robot", "panda", "--joints", ",".join(repr(v) for v in q), "--json"],
                                     capture_output=True, text=True, check=True).stdout
                cli = json.loads(out)
                mine = s.fk(q)
                for a, b in zip(mine[:3], cli["position"]):
                    self.assertAlmostEqual(a, b, places=12)
                w = cli["quaternion_xyzw"]
                sign = 1.0 if sum(a * b for a, b in zip(mine[3:], w)) >= 0 else -1.0
                for a, b in zip(mine[3:], w):
                    self.assertAlmostEqual(a, sign * b, places=12)

    def test_starts_unreachable_targets_and_options(self):
        with evoik.Solver("ur5", threads=1, ignore_limits=True, seed=2 ** 63 + 5) as s:
            self.assertEqual(s.limits, ((-math.inf,) * 6, (math.inf,) * 6))  # ignore_limits: revolute joints unlimited
            r = s.solve([5.0, 0, 0, 0, 0, 0, 1])  # 5 m out
            self.assertEqual(r.status, "out-of-reach")
            self.assertFalse(r.converged)
            self.assertGreater(r.position_error_mm, 3000)
            joints, targets = reachable(s, 3, 3)
            # from a start at the answer itself: converged at once
            r = s.solve(targets[0], start=joints[0])
            self.assertTrue(r.converged)
            self.assertLessEqual(r.generations, 1)
            # a start as a list, a tuple or a buffer (the first two straight into the kept buffer, as the target is:
            # a seeded loop took solve_many's path, 2-3 times as long): solve_many's answers, bit for bit
            near = [[v + 0.05 for v in q] for q in joints]
            want = [x.joints for x in s.solve_many(targets, starts=near, first_id=7)]
            for form in (list, tuple, lambda q: array.array("d", q)):
                self.assertEqual([s.solve(t, start=form(q), id=7 + k).joints for k, (t, q) in enumerate(zip(targets, near))], want)
            with self.assertRaisesRegex(evoik.InputError, "^start: expected 6 numbers, found 5$"):
                s.solve(targets[0], start=near[0][:5])
            # the C interface's value messages too (target 0: a batch of one) name the one target and start plainly
            with self.assertRaisesRegex(evoik.InputError, "^start: expected q2 finite, found nan"):
                s.solve(targets[0], start=[0, math.nan, 0, 0, 0, 0])
            with self.assertRaisesRegex(evoik.InputError, "^start: expected q2 finite, found nan"):
                s.solve(array.array("d", targets[0]), start=array.array("d", [0, math.nan, 0, 0, 0, 0]))
            with self.assertRaisesRegex(evoik.InputError, r"^target: expected finite numbers \(x, y, z, qx, qy, qz, qw\), found y = nan"):
                s.solve([0.5, math.nan, 0, 0, 0, 0, 1])
            with self.assertRaisesRegex(evoik.InputError, "^start: expected 6 numbers, found the number 0.5$"):
                s.solve(targets[0], start=0.5)
        # stall: a tilted Scara tool (it turns about z only) makes no progress and is given up on, status "stalled"
        with evoik.Solver("scara", threads=1, stall=10, max_generations=100000) as s:
            r = s.solve([0.4, 0.2, 0.1, 0.3826834, 0, 0, 0.9238795])
            self.assertEqual(r.status, "stalled")
            self.assertFalse(r.converged)
            self.assertGreaterEqual(r.generations, 11)
            self.assertLess(r.generations, 1000)
        self.assertEqual(evoik.STATUS[5], "stalled")
        # a seed past 64 bits is named as given (it reached the C side as a double: '1.8446744073709552e+19')
        for seed in (2 ** 64, -1):
            with self.assertRaisesRegex(evoik.InputError, f"^options: seed: expected an integer from 0 to 18446744073709551615, "
                                                          f"found '{seed}'$"):
                evoik.Solver("ur5", seed=seed)
        # a seed above 2^53 as a Python int is the seed the C interface takes as a string of digits
        with evoik.Solver("ur5", threads=1, seed=2 ** 63 + 5) as a, evoik.Solver("ur5", threads=1, seed=str(2 ** 63 + 5)) as b:
            _, targets = reachable(a, 5, 4)
            self.assertEqual([r.joints for r in a.solve_many(targets)], [r.joints for r in b.solve_many(targets)])

    def test_solve_arrays_is_solve_many_as_flat_arrays(self):
        with evoik.Solver("ur5", threads=2, tol_pos=0.05) as s:
            joints, targets = reachable(s, 300, 6)
            starts = [s.home if k % 3 else [x + 0.01 for x in q] for k, q in enumerate(joints)]
            targets = targets + [[5.0, 0, 0, 0, 0, 0, 1]]  # one out of reach
            starts = starts + [s.home]
            many = s.solve_many(targets, starts, first_id=9)
            b = s.solve_arrays(targets, starts, first_id=9)
            self.assertIsInstance(b, evoik.Batch)
            self.assertEqual(len(b), len(targets))
            self.assertEqual((b.joints.typecode, b.status.typecode, b.generations.typecode), ("d", "i", "i"))
            self.assertEqual(len(b.joints), 6 * len(targets))
            self.assertEqual(b.converged(), sum(r.converged for r in many))
            self.assertEqual(evoik.STATUS[b.status[-1]], "out-of-reach")
            for k, r in enumerate(many):  # bit for bit
                got = b.result(k)
                self.assertEqual((got.joints, got.status, got.generations), (r.joints, r.status, r.generations), k)
                self.assertEqual((got.position_error_mm, got.orientation_error_deg), (r.position_error_mm, r.orientation_error_deg), k)
                self.assertEqual(tuple(b.joints[6 * k:6 * k + 6]), r.joints, k)
            flat = array.array("d", [v for t in targets for v in t])  # a buffer in: the same
            self.assertEqual(s.solve_arrays(flat, starts, first_id=9).joints, b.joints)
            poses = s.fk_arrays(joints)  # fk_many's poses, flat
            self.assertEqual(poses.typecode, "d")
            self.assertEqual(tuple(poses), tuple(v for p in s.fk_many(joints) for v in p))
            self.assertEqual(len(s.fk_arrays([])), 0)
            self.assertEqual(len(s.solve_arrays([])), 0)
            b.joints.append(0.0)  # the arrays are the caller's, free of evoik's views
            with self.assertRaisesRegex(evoik.InputError, "starts: expected one start per target"):
                s.solve_arrays(targets, starts[:-1])

    def test_solutions_are_the_clis(self):
        # the CLI's solve --solutions 5 (the ur5 file's joints in degrees) and the module's, for the same target
        target_cli = "0.3,0.2,0.4,10,170,0"
        out = subprocess.run([EVOIK, "solve", "--robot", "ur5", "--target", target_cli, "--solutions", "5", "--order", "nearest",
                              "--json", "--threads", "1"], capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stderr)
        cli = json.loads(out.stdout)["solutions"]
        with evoik.Solver("ur5", threads=1, order="nearest") as s:
            # the same pose as a quaternion: Rz(10 deg) Ry(170 deg)
            a, b = math.radians(10) / 2, math.radians(170) / 2
            q = (-math.sin(a) * math.sin(b), math.cos(a) * math.sin(b), math.sin(a) * math.cos(b), math.cos(a) * math.cos(b))
            mine = s.solutions((0.3, 0.2, 0.4) + q, max_solutions=5)
            self.assertEqual(len(mine), len(cli))
            self.assertGreaterEqual(len(mine), 2)
            for m, c in zip(mine, cli):
                self.assertTrue(m.converged)
                self.assertEqual(m.generations, c["generation"])
                for x, y in zip(m.joints, c["joints"]):
                    self.assertAlmostEqual(math.degrees(x), y, places=6)
            # the first of the found order is solve()'s answer
            with evoik.Solver("ur5", threads=1) as found:
                self.assertEqual(found.solutions((0.3, 0.2, 0.4) + q, 4)[0].joints, found.solve((0.3, 0.2, 0.4) + q).joints)
            # out of reach: the best pose, not converged
            far = s.solutions((5.0, 0, 0, 0, 0, 0, 1), 3)
            self.assertEqual([r.status for r in far], ["out-of-reach"])
            with self.assertRaisesRegex(evoik.InputError, "max_solutions: expected an integer from 1 to 64"):
                s.solutions((0.3, 0.2, 0.4) + q, 65)

    def test_path_is_the_clis(self):
        # the module's path and `evoik path` on the same waypoints: a 7-joint arm in both redundancy modes (the
        # panda file's joints are in radians, as the module's), and the Puma (degrees) with steps of 0.2 deg, so
        # that the search runs, with its budget and the step in the file's unit as on the command line
        import tempfile
        cases = [("panda", {"redundancy": "mid-range"}, ["--redundancy", "mid-range"], 1.0),
                 ("panda", {"redundancy": "none"}, ["--redundancy", "none"], 1.0),
                 ("puma560", {"max_step_angle": 0.2, "search_solutions": 3, "solution_generations": 20},
                  ["--max-step-angle", "0.2", "--search-solutions", "3", "--solution-generations", "20"], math.degrees(1))]
        answers = {}
        for robot, options, flags, unit in cases:
            with evoik.Solver(robot, threads=1) as s:
                lo, hi = s.limits
                # a start the CLI reads to the same bits: whole degrees for the Puma, converted as evoik does
                a = [l + 0.3 * (h - l) for l, h in zip(lo, hi)] if unit == 1.0 else [math.radians(round(math.degrees(l + 0.3 * (h - l))))
                                                                                      for l, h in zip(lo, hi)]
                b = [l + 0.6 * (h - l) for l, h in zip(lo, hi)] if robot == "panda" else [x + 0.1 for x in a]
                waypoints = s.fk_many([[x + (y - x) * k / 19 for x, y in zip(a, b)] for k in range(20)])
            with tempfile.TemporaryDirectory() as d:
                path_csv = os.path.join(d, "in.csv")
                with open(path_csv, "w") as f:
                    # positions in the file's unit (the Puma's mm; the module's poses are in metres)
                    scale = 1.0 if unit == 1.0 else 1000.0
                    f.write("x,y,z,qx,qy,qz,qw\n" + "".join(",".join(repr(v * scale) for v in w[:3]) + "," + ",".join(repr(v) for v in w[3:])
                                                             + "\n" for w in waypoints))
                start = ",".join(repr(v) if unit == 1.0 else str(round(math.degrees(v))) for v in a)
                out = subprocess.run([EVOIK, "path", "--robot", robot, "--targets", path_csv, "--rotation", "quat-xyzw", "--out", "-",
                                      "--start", start, "--threads", "1"] + flags, capture_output=True, text=True)
            self.assertIn(out.returncode, (0, 1), out.stderr)
            rows = [line.split(",") for line in out.stdout.splitlines()[1:]]
            with evoik.Solver(robot, threads=1, **options) as s:
                mine = s.path(waypoints, start=a)
            self.assertEqual(len(mine), len(rows))
            n = len(a)
            for p, row in zip(mine, rows):
                self.assertIsInstance(p, evoik.PathPoint)
                self.assertTrue(p.converged)
                self.assertEqual(p.continuous, row[2] == "true")
                self.assertEqual(p.searched, row[3] == "true")
                self.assertEqual(p.generations, int(row[4]))
                for x, y in zip(p.joints, row[5:5 + n]):
                    self.assertAlmostEqual(x * unit, float(y), places=6)
            answers[(robot, flags[1])] = [p.joints for p in mine]
            if robot == "puma560":
                self.assertGreater(sum(p.searched for p in mine), 0, "steps of 0.2 deg: the search ran")
        self.assertNotEqual(answers[("panda", "mid-range")], answers[("panda", "none")],
                            "the pull toward the middle moves a 7-joint arm's answers")
        with evoik.Solver("panda") as s:
            bad = [list(w) for w in waypoints[:3]]
            bad[2][1] = float("nan")
            with self.assertRaisesRegex(evoik.InputError, "waypoint 2: expected finite numbers"):
                s.path(bad)
            with self.assertRaisesRegex(evoik.InputError, "start: expected 7 numbers, found 2"):
                s.path(waypoints[:3], start=[0, 0])
            with self.assertRaisesRegex(evoik.InputError, "start: expected q1 within"):
                s.path([], start=[100.0] * 7)
            self.assertEqual(s.path([]), [])
        with self.assertRaisesRegex(evoik.InputError, "options: redundancy-gain: applies to redundancy mid-range only"):
            evoik.Solver("panda", redundancy="none", redundancy_gain=0.3)

    def test_opencl(self):
        try:
            s = evoik.Solver("puma560", backend="opencl")
        except evoik.DeviceError as e:
            if os.environ.get("EVOIK_REQUIRE_OPENCL") == "1":
                raise
            self.skipTest(str(e))
        with s:
            self.assertIn("opencl", s.backend.lower())
            _, targets = reachable(s, 20, 5)
            self.assertTrue(all(r.converged for r in s.solve_many(targets)))


class Buffers(unittest.TestCase):
    def test_buffers_and_sequences_give_the_same(self):
        with evoik.Solver("scara", threads=1) as s:
            joints, targets = reachable(s, 10, 6)
            flat = array.array("d", [v for t in targets for v in t])
            two_d = memoryview(flat).cast("B").cast("d", shape=[10, 7])  # as a numpy array of shape (10, 7) presents itself
            a = [r.joints for r in s.solve_many(targets)]
            self.assertEqual([r.joints for r in s.solve_many(flat)], a)
            self.assertEqual([r.joints for r in s.solve_many(two_d)], a)
            self.assertEqual(s.fk_many(array.array("d", [v for q in joints for v in q])), s.fk_many(joints))
            # a writable buffer is read where it lies (and left as it was), a read-only one (bytes) copied: the
            # same answers either way
            before = flat.tobytes()
            self.assertEqual([r.joints for r in s.solve_arrays(flat).results()], a)
            self.assertEqual(flat.tobytes(), before)
            read_only = memoryview(before).cast("d")
            self.assertTrue(read_only.readonly)
            self.assertEqual([r.joints for r in s.solve_many(read_only)], a)
            self.assertEqual(s.solve_many([]), [])
            self.assertEqual(s.fk_many([]), [])

    def test_shapes_and_formats(self):
        with evoik.Solver("scara", threads=1) as s:
            with self.assertRaisesRegex(evoik.InputError, "expected float64 values, found a buffer of format 'f'"):
                s.solve_many(array.array("f", [0.0] * 7))
            with self.assertRaisesRegex(evoik.InputError, "expected rows of 7 values"):
                s.solve_many(array.array("d", [0.0] * 8))
            with self.assertRaisesRegex(evoik.InputError, "target 1: expected 7 numbers, found 6"):
                s.solve_many([[0.5, 0, 0, 0, 0, 0, 1], [0.5, 0, 0, 0, 0, 0]])
            with self.assertRaisesRegex(evoik.InputError, "joints 0: expected 4 numbers"):
                s.fk_many([["a", 0, 0, 0]])
            # one target, one joint vector: named without a row index (it said "target 0: ...")
            with self.assertRaisesRegex(evoik.InputError, "^target: expected 7 numbers, found 6$"):
                s.solve([0.5, 0, 0, 0, 0, 0])
            with self.assertRaisesRegex(evoik.InputError, "^joints: expected 4 numbers, found 3$"):
                s.fk([0.1, 0.2, 0.3])
            with self.assertRaisesRegex(evoik.InputError, r"starts: expected one start per target \(1\), found 2"):
                s.solve_many([[0.5, 0, 0, 0, 0, 0, 1]], starts=[s.home, s.home])
            # one start for every target: the answers of that start given per target (the CLI's --start)
            q0 = [0.3, -0.4, 0.05, 0.2]
            poses = [s.fk([0.1 * k, 0.5, 0.1, -0.2]) for k in range(5)]
            shared = s.solve_many(poses, start=q0, first_id=3)
            self.assertEqual([r.joints for r in shared], [r.joints for r in s.solve_many(poses, starts=[q0] * 5, first_id=3)])
            self.assertEqual(list(s.solve_arrays(poses, start=q0, first_id=3).joints), [v for r in shared for v in r.joints])
            self.assertEqual(s.solve_many([], start=q0), [])
            with self.assertRaisesRegex(evoik.InputError, "start and starts: expected one of them"):
                s.solve_many(poses, starts=[q0] * 5, start=q0)
            with self.assertRaisesRegex(evoik.InputError, "start: expected 4 numbers, found 3"):
                s.solve_many(poses, start=q0[:3])
            # one start's numbers where a start per target was expected (it said "start 0: expected 4 numbers, found 0")
            with self.assertRaisesRegex(evoik.InputError, r"start 0: expected a row of 4 numbers, found the number 0 \(a sequence of "
                                                          r"rows is expected, not of numbers; one row for every target is \[row\] \* count\)"):
                s.solve_many([[0.5, 0, 0, 0, 0, 0, 1]] * 3, starts=[0] * 4)
            with self.assertRaisesRegex(evoik.InputError, r"target 0: expected a row of 7 numbers, found the number 0.5 \(a sequence of "
                                                          r"rows is expected, not of numbers\)$"):
                s.solve_many([0.5, 0, 0, 0, 0, 0, 1])  # (one target flat: [target] is the call, no hint of repeating it)
            self.assertIsInstance(evoik.InputError(2, "x"), ValueError)
            # text, mappings and sets are not rows of numbers
            for bad in ("0000", b"\x00" * 4, {0: 1, 1: 2, 2: 3, 3: 4}, {1.0, 2.0, 3.0, 4.0}):
                with self.assertRaises(evoik.InputError):
                    s.fk(bad)
            with self.assertRaises(evoik.InputError):
                s.fk_many(["0000"])
            # one target or start as a buffer of any shape
            pose = s.fk(s.home)
            one = memoryview(array.array("d", pose)).cast("B").cast("d", shape=[1, 7])
            self.assertEqual(s.solve(one).joints, s.solve(pose).joints)
            self.assertEqual(s.solutions(one, 2)[0].joints, s.solutions(pose, 2)[0].joints)
            start = memoryview(array.array("d", s.home)).cast("B").cast("d", shape=[1, 4])
            self.assertEqual(s.solve(pose, start=start).joints, s.solve(pose, start=s.home).joints)
            with self.assertRaisesRegex(evoik.InputError, "id: expected an integer from 0 to 2\\^32 - 1"):
                s.solve(pose, id=2 ** 32)
            # no rows, in a buffer of shape (0, 7) as numpy.zeros((0, 7)) presents itself (it had no cast to bytes)
            empty = memoryview((ctypes.c_double * 7 * 0)())
            self.assertEqual(empty.shape, (0, 7))
            self.assertEqual(s.solve_many(empty), [])
            self.assertEqual(len(s.solve_arrays(empty)), 0)
            self.assertEqual(s.path(empty), [])
            self.assertEqual(s.fk_many(memoryview((ctypes.c_double * 4 * 0)())), [])
            with self.assertRaisesRegex(evoik.InputError, r"expected rows of 7 values, found a buffer of shape \(0, 6\)"):
                s.solve_many(memoryview((ctypes.c_double * 6 * 0)()))
            # Batch.result as a list indexes: -1 the last (it once gave empty joints), past either end IndexError
            _, targets = reachable(s, 3, 8)
            b = s.solve_arrays(targets)
            self.assertEqual([b.result(k).joints for k in (-3, -2, -1)], [r.joints for r in b.results()])
            self.assertEqual(len(b.result(-1).joints), 4)
            for k in (3, -4):  # (a message naming the target, not range's)
                with self.assertRaisesRegex(IndexError, rf"target {k}: expected -3 to 2 \(a batch of 3\)"):
                    b.result(k)
            with self.assertRaises(TypeError):
                b.result(1.0)

    def test_numpy_like_integers_are_ids_and_options_bools_are_not(self):
        # numpy's scalars as ids, counts and options (numpy.int64 has __index__, numpy.float32 __float__ and a dtype,
        # numpy.bool_ is named so): the ones their Python values would be; a bool is no id
        class Int64:
            def __init__(self, v):
                self.v = v

            def __index__(self):
                return self.v

        class Float32(Int64):
            dtype = "float32"
            __index__ = None

            def __float__(self):
                return float(self.v)

        class bool_(Int64):  # noqa: N801 (numpy 1's name; numpy 2's is bool)
            __module__ = "numpy"

            def __index__(self):  # (numpy 1 deprecated it, numpy 2 refuses it: a bool is no index)
                raise TypeError("not an index")

            def __bool__(self):
                return bool(self.v)

        numpy2_bool = type("bool", (bool_,), {"__module__": "numpy"})

        with evoik.Solver("scara", threads=1) as s:
            pose = s.fk(s.home)
            self.assertEqual(s.solve(pose, id=Int64(3)).joints, s.solve(pose, id=3).joints)
            self.assertEqual(s.solutions(pose, Int64(2), id=Int64(3))[0].joints, s.solutions(pose, 2, id=3)[0].joints)
            self.assertEqual(s.solve_many([pose], first_id=Int64(3))[0].joints, s.solve(pose, id=3).joints)
            for bad in (True, 2.0, "3"):
                with self.assertRaisesRegex(evoik.InputError, "id: expected an integer from 0 to 2\\^32 - 1, found"):
                    s.solve(pose, id=bad)
                with self.assertRaisesRegex(evoik.InputError, "first_id: expected an integer"):
                    s.solve_many([pose], first_id=bad)
            with self.assertRaisesRegex(evoik.InputError, "max_solutions: expected an integer from 1 to 64, found True"):
                s.solutions(pose, True)
        for true in (bool_(True), numpy2_bool(True)):
            with evoik.Solver("scara", threads=1, ignore_limits=true) as c:
                self.assertEqual(c.limits[0][0], -math.inf)  # (ignore_limits took: the Scara's revolute joints unlimited)
            with self.assertRaisesRegex(evoik.InputError, "id: expected an integer"):
                evoik.Solver("scara", threads=1).solve([0.5, 0, 0, 0, 0, 0, 1], id=true)
        with evoik.Solver("scara", threads=Int64(1), tol_pos=Float32(0.5), ignore_limits=bool_(True)) as a, \
                evoik.Solver("scara", threads=1, tol_pos=0.5, ignore_limits=True) as b:
            _, targets = reachable(a, 5, 9)
            self.assertEqual([r.joints for r in a.solve_many(targets)], [r.joints for r in b.solve_many(targets)])
        with self.assertRaisesRegex(evoik.InputError, "options: tol-pos: expected a string, a finite number or a boolean, found a value of type type"):
            evoik.Solver("scara", tol_pos=Int64)

    def test_one_rule_for_numbers_in_every_call(self):
        # solve's fast path (a list or tuple into the kept buffer) once took a float32 or integer buffer and text
        # ("1.5"), which the other calls refused but for text (_rows took float("1.5")), and 10**400 raised a bare
        # OverflowError: now every call refuses them alike, with InputError
        import fractions
        with evoik.Solver("scara", threads=1) as s:
            pose, start = s.fk(s.home), list(s.home)
            want = s.solve(pose).joints
            for kind in ("f", "l", "q", "i"):
                with self.assertRaisesRegex(evoik.InputError, f"target: expected float64 values, found a buffer of format '{kind}'"):
                    s.solve(array.array(kind, [int(v) for v in pose] if kind != "f" else pose))
                with self.assertRaisesRegex(evoik.InputError, f"target 0: expected float64 values, found a buffer of format '{kind}'"):
                    s.solve_many([array.array(kind, [0] * 7)])  # a row that is a buffer: float64 too
            with self.assertRaisesRegex(evoik.InputError, "joints: expected float64 values, found a buffer of format 'f'"):
                s.fk(array.array("f", start))
            with self.assertRaisesRegex(evoik.InputError, "start 0: expected float64 values, found a buffer of format 'f'"):
                s.solve_many([pose], starts=[array.array("f", start)])
            for text in ("1.5", b"1.5"):
                bad = [text] + list(pose[1:])
                for call in (lambda: s.solve(bad), lambda: s.solve(tuple(bad)), lambda: s.solve(iter(bad)), lambda: s.solve_many([bad]),
                             lambda: s.solutions(bad, 2), lambda: s.path([bad]), lambda: s.solve(pose, start=[text] + start[1:]),
                             lambda: s.fk([text] + start[1:]), lambda: s.fk_many([[text] + start[1:]])):
                    with self.assertRaisesRegex(evoik.InputError, r"(target|waypoint|start|joints)( 0)?: expected (7|4) numbers, found "):
                        call()
            for huge in (10 ** 400, -10 ** 400, 10 ** 5000):  # (10**5000 has no repr: a message all the same)
                bad = [huge] + list(pose[1:])
                for call in (lambda: s.solve(bad), lambda: s.solve(tuple(bad)), lambda: s.solve_many([bad]), lambda: s.solutions(bad, 2),
                             lambda: s.path([bad]), lambda: s.solve(pose, start=[huge] + start[1:]), lambda: s.fk([huge] + start[1:])):
                    with self.assertRaisesRegex(evoik.InputError, r"(target|waypoint|start|joints)( 0)?: expected numbers within float64's range"):
                        call()
            # numbers: floats, ints, bools, anything with __float__ or __index__ (numpy's scalars), in every call alike
            exact = [fractions.Fraction(v) for v in pose]
            self.assertEqual(s.solve(exact).joints, want)
            self.assertEqual(s.solve_many([exact])[0].joints, want)
            self.assertEqual(s.solve(array.array("d", pose)).joints, want)
            self.assertEqual(s.fk([int(v) for v in start]), s.fk([float(int(v)) for v in start]))


class Sharing(unittest.TestCase):
    def test_threads_take_a_shared_solver_in_turn_and_copies_are_refused(self):
        import copy
        import pickle
        import threading
        with evoik.Solver("ur5", threads=1) as s:
            _, targets = reachable(s, 40, 12)
            want = [s.solve(t, id=k).joints for k, t in enumerate(targets)]
            batch = [r.joints for r in s.solve_many(targets)]
            got, errors = {}, []

            def work(name):
                try:
                    for _ in range(3):
                        got.setdefault(name, []).append(([s.solve(t, id=k).joints for k, t in enumerate(targets)],
                                                         [r.joints for r in s.solve_many(targets)]))
                except Exception as e:  # noqa: BLE001 (reported below)
                    errors.append(e)

            workers = [threading.Thread(target=work, args=(n,)) for n in range(3)]
            for w in workers:
                w.start()
            for w in workers:
                w.join()
            self.assertEqual(errors, [])
            for runs in got.values():
                for singles, many in runs:
                    self.assertEqual(singles, want)
                    self.assertEqual(many, batch)
            for f in (copy.copy, copy.deepcopy, pickle.dumps):
                with self.assertRaisesRegex(TypeError, "cannot be copied"):
                    f(s)

    @unittest.skipUnless(hasattr(os, "fork"), "no os.fork")
    def test_a_solver_made_before_a_fork_solves_in_the_child(self):
        # multiprocessing's fork start method with a solver made at a module's top level: fork() copies the calling
        # thread only, and the batch once waited for the parent's workers forever; now the child starts its own.
        # The OpenCL backend refuses there (DeviceError), its driver's threads being the parent's.
        with evoik.Solver("puma560", threads=2) as s:
            _, targets = reachable(s, 300, 10)
            want = [r.joints for r in s.solve_many(targets)]
            for used in (False, True):  # the child's first call on the pool; and a pool already restarted once
                read, write = os.pipe()
                pid = os.fork()
                if pid == 0:  # (the child: anything raised ends it with code 1, a hang with SIGALRM)
                    code = 1
                    try:
                        import signal
                        signal.alarm(60)
                        os.close(read)
                        got = [r.joints for r in s.solve_many(targets)] if used else None
                        got = [r.joints for r in s.solve_many(targets)]
                        os.write(write, json.dumps(got).encode())
                        code = 0
                    finally:
                        os._exit(code)
                os.close(write)
                with os.fdopen(read, "rb") as f:
                    text = f.read()
                _, status = os.waitpid(pid, 0)
                self.assertEqual(os.waitstatus_to_exitcode(status), 0)
                self.assertEqual([tuple(q) for q in json.loads(text)], want)
            self.assertEqual([r.joints for r in s.solve_many(targets)], want)  # and the parent's pool still works

    @unittest.skipUnless(hasattr(os, "fork"), "no os.fork")
    def test_a_fork_during_another_threads_call_refuses_that_solver_in_the_child(self):
        # the child inherited the solver's lock held by a thread that is not there: its next call waited forever;
        # now it refuses (the C solver was copied mid-call), and another solver carries on
        with evoik.Solver("puma560", threads=2) as s, evoik.Solver("puma560", threads=1) as other:
            _, targets = reachable(s, 50000, 12)
            busy = threading.Thread(target=lambda: s.solve_many(targets))
            busy.start()
            while not s._busy.locked() and busy.is_alive():
                time.sleep(0.001)
            pid = os.fork()
            if pid == 0:
                code = 1
                try:
                    import signal
                    signal.alarm(60)
                    try:
                        s.solve(targets[0])
                    except evoik.InputError as e:
                        code = 0 if "forked" in str(e) and other.solve(targets[0]).converged else 3
                    s.close()
                finally:
                    os._exit(code)
            busy.join()
            _, status = os.waitpid(pid, 0)
            self.assertEqual(os.waitstatus_to_exitcode(status), 0)
            self.assertTrue(s.solve(targets[0]).converged)  # the parent's solver is as it was

    def test_close_waits_for_a_call_in_progress(self):
        # a thread inside a long solve_many while another closes the solver: the call completes (close waits for
        # it: it once freed the C solver under the call, a segfault), then every call raises; in a child process,
        # so that a crash is this test's failure
        child = puma_child(20000, 14, """
            outcome = []

            def work():
                try:
                    outcome.append(len(s.solve_many(targets)))
                except evoik.InputError as e:
                    outcome.append(str(e))

            worker = threading.Thread(target=work)
            worker.start()
            while not s._busy.locked() and worker.is_alive():  # until the worker is inside the call
                time.sleep(0.0005)
            closers = [threading.Thread(target=s.close) for _ in range(4)]  # (twice at once once could free twice)
            for c in closers:
                c.start()
            s.close()
            for t in closers + [worker]:
                t.join()
            print(outcome)
            for call in (lambda: s.solve(targets[0]), lambda: s.solve(targets[0], start=s.home), lambda: s.solve_many(targets[:2]),
                         lambda: s.fk(s.home), lambda: s.solutions(targets[0]), lambda: s.path(targets[:2])):
                try:
                    call()
                    print("no error")
                except evoik.InputError as e:
                    print(e)
            s.close()
            with s:
                pass
        """)
        out = subprocess.run([sys.executable, "-c", child, MODULE_DIR], capture_output=True, text=True, timeout=120)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertEqual(out.stdout.splitlines(), ["[20000]"] + ["the solver was closed"] * 6)


class Cancel(unittest.TestCase):
    def test_cancel_from_another_thread_raises_cancelled_with_the_results(self):
        with evoik.Solver("puma560", threads=1) as s:
            joints, targets = reachable(s, 60000, 21)  # about half a second on one core: cancelled after 50 ms
            flat = array.array("d", [v for t in targets for v in t])
            # every other target starts beside its answer (most of those converge in the first generation), the rest from home
            lo, hi = s.limits
            starts = [s.home if k % 2 else [min(max(x + 0.005, a), b) for x, a, b in zip(q, lo, hi)] for k, q in enumerate(joints)]

            def cancelled(call):
                """The Cancelled that call() raises, cancelled from another thread from 50 ms on until it returns
                (a cancel before the call begins is lost)."""
                returned = threading.Event()

                def cancel():
                    time.sleep(0.05)
                    while not returned.is_set():
                        s.cancel()
                        time.sleep(0.005)
                canceller = threading.Thread(target=cancel)
                canceller.start()
                try:
                    with self.assertRaises(evoik.Cancelled) as caught:
                        call()
                finally:
                    returned.set()
                    canceller.join()
                return caught.exception
            e = cancelled(lambda: s.solve_many(flat, starts))
            self.assertIsInstance(e, evoik.Error)
            self.assertEqual(e.code, 5)
            self.assertIn("cancelled (evoik_solver_cancel)", str(e))
            self.assertEqual(len(e.results), len(targets))
            counts = collections.Counter(r.status for r in e.results)
            self.assertLessEqual(set(counts), {"converged", "stopped"}, counts)
            self.assertGreater(counts["stopped"], len(targets) // 2, counts)
            for k, r in enumerate(e.results):
                if r.status == "stopped" and r.generations == 0:
                    self.assertEqual(r.joints, tuple(starts[k]), k)  # not begun: its start
            # the converged answers are the ones each gets alone (how many converged first depends on the load)
            converged = [k for k, r in enumerate(e.results) if r.converged]
            for k in converged[:20]:
                self.assertEqual(s.solve(targets[k], start=starts[k], id=k).joints, e.results[k].joints, k)
            # solve_arrays, cancelled the same way: its Batch is the Cancelled's results
            b = cancelled(lambda: s.solve_arrays(flat, starts)).results
            self.assertIsInstance(b, evoik.Batch)
            self.assertEqual(len(b), len(targets))
            self.assertLessEqual(set(b.status), {0, 4})
            self.assertGreater(b.status.count(4), len(targets) // 2)
            for k in [k for k in range(len(b)) if b.status[k] == 0][:20]:
                self.assertEqual(b.result(k).joints, s.solve(targets[k], start=starts[k], id=k).joints, k)
            s.cancel()  # no call running: nothing happens, the next call runs in full
            self.assertTrue(all(r.converged for r in s.solve_many(targets[:300])))
            self.assertEqual(evoik.STATUS[4], "stopped")

    def test_ctrl_c_cancels_a_long_call_and_goes_on(self):
        # SIGINT to the main thread 100 ms into a solve_many of seconds: KeyboardInterrupt within a generation or
        # two, the solver free for the next call; in a child process (its KeyboardInterrupt is its own). 100,000
        # targets: the time after the cancel is mostly Python's building of their results (200,000 took 0.75 s of
        # a 0.76 s bound on a loaded machine)
        child = puma_child(100000, 15, """
            flat = array.array("d", [v for t in targets for v in t])
            main = threading.main_thread().ident
            threading.Timer(0.1, lambda: signal.pthread_kill(main, signal.SIGINT)).start()
            began = time.perf_counter()
            try:
                s.solve_many(flat)
                print("not interrupted")
            except KeyboardInterrupt:
                print("interrupted after", round(time.perf_counter() - began, 3), "s")
            began = time.perf_counter()
            print(sum(r.converged for r in s.solve_many(targets[:2000])), "of 2000 converged in",
                  round(time.perf_counter() - began, 3), "s")
            print([t.name for t in threading.enumerate()])
            # any exception a signal handler raises (here SIGALRM's TimeoutError), inside a with block that closes
            # the solver: the call is cancelled and waited for first (it once went on, the solver freed under it)
            def deadline(*args):
                raise TimeoutError("deadline")
            signal.signal(signal.SIGALRM, deadline)
            try:
                with s:
                    signal.setitimer(signal.ITIMER_REAL, 0.1)
                    s.solve_many(flat)
            except TimeoutError:
                print("timeout:", [t.name for t in threading.enumerate()])
        """)
        out = subprocess.run([sys.executable, "-c", child, MODULE_DIR], capture_output=True, text=True, timeout=120)
        self.assertEqual(out.returncode, 0, out.stderr)
        lines = out.stdout.splitlines()
        self.assertEqual(len(lines), 4, out.stdout)
        self.assertEqual(lines[3], "timeout: ['MainThread']", out.stdout)
        self.assertTrue(lines[0].startswith("interrupted after"), lines[0])
        # 100,000 targets take seconds on one core (2,000 take about 2 % of that): cut short well before
        interrupted, later = float(lines[0].split()[2]), float(lines[1].split()[-2])
        self.assertTrue(lines[1].startswith("2000 of 2000 converged"), lines[1])
        self.assertLess(interrupted, 0.1 + 20 * later, out.stdout)
        self.assertEqual(lines[2], "['MainThread']", "no helper thread left behind")


class Errors(unittest.TestCase):
    def test_evoiks_messages(self):
        with self.assertRaises(evoik.InputError) as e:
            evoik.Solver("puma600")
        self.assertEqual(e.exception.code, 2)
        self.assertIn("puma600", str(e.exception))
        with self.assertRaisesRegex(evoik.InputError, "tol-poss"):
            evoik.Solver("ur5", tol_poss=1)
        with self.assertRaisesRegex(evoik.InputError, "options: threads: applies to the threads backend"):
            evoik.Solver("ur5", backend="opencl", threads=2)
        # the key named (it said "found Out of range float values are not JSON compliant", Python's json's words)
        with self.assertRaisesRegex(evoik.InputError, "^options: tol-pos: expected a string, a finite number or a boolean, found nan$"):
            evoik.Solver("ur5", tol_pos=float("nan"))
        with self.assertRaisesRegex(evoik.InputError, "^options: device: expected a string, a finite number or a boolean, found a value of type object$"):
            evoik.Solver("ur5", device=object())
        # one key given twice, as tol_pos and "tol-pos", is refused as the C interface refuses it (the last won)
        with self.assertRaisesRegex(evoik.InputError, "^options: expected each key once in an object, found 'tol-pos' twice \\(as tol_pos and as tol-pos\\)$"):
            evoik.Solver("ur5", tol_pos=1, **{"tol-pos": 0.5})
        with evoik.Solver("ur5", threads=1) as s:
            with self.assertRaisesRegex(evoik.InputError, "^target: expected a unit quaternion"):
                s.solve([0.3, 0, 0.3, 0, 0, 0, 2])
            with self.assertRaisesRegex(evoik.InputError, "^start: expected q1 within"):
                s.solve([0.3, 0, 0.3, 0, 0, 0, 1], start=[100, 0, 0, 0, 0, 0])
            with self.assertRaisesRegex(evoik.InputError, "^target 1: expected a unit quaternion"):  # (a batch's: indexed)
                s.solve_many([[0.3, 0, 0.3, 0, 0, 0, 1], [0.3, 0, 0.3, 0, 0, 0, 2]])
            with self.assertRaisesRegex(evoik.InputError, "first_id"):
                s.solve_many([[0.3, 0, 0.3, 0, 0, 0, 1]], first_id=2 ** 32)
        # evoik's errors survive pickling (a process pool sends them back so): their type, code and message
        import pickle
        for e in (evoik.InputError(2, "bad"), evoik.DeviceError(3, "no device"), evoik.InternalError(4, "bug"), evoik.Error(2, "x"),
                  evoik.Cancelled(5, "cancelled", [1, 2])):
            back = pickle.loads(pickle.dumps(e))
            self.assertIs(type(back), type(e))
            self.assertEqual((back.code, str(back)), (e.code, str(e)))
        self.assertEqual(pickle.loads(pickle.dumps(evoik.Cancelled(5, "c", [1, 2]))).results, [1, 2])
        s.close()
        s.close()  # twice is fine
        with self.assertRaisesRegex(evoik.InputError, "the solver was closed"):
            s.fk(s.home)

    def test_a_nul_in_the_robot_argument_is_refused(self):
        # C reads a string up to its first NUL: "ur5\0garbage" once made a ur5, and "robot.yaml\0x" read robot.yaml
        import pathlib
        import tempfile
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "arm.yaml")
            with open(path, "w") as f:
                f.write("name: arm\nconvention: standard\nunits: {length: m, angle: rad}\njoints:\n"
                        "  - {type: revolute, a: 0.5, alpha: 0, d: 0, theta: 0}\n  - {type: revolute, a: 0.4, alpha: 0, d: 0, theta: 0}\n")
            with evoik.Solver(path) as s, evoik.Solver(pathlib.Path(path)) as p:
                self.assertEqual((s.dof, p.dof), (2, 2))
            for bad in ("ur5\0garbage", "ur5\0", path + "\0x", pathlib.Path(path + "\0x")):
                with self.assertRaisesRegex(evoik.InputError, "robot: expected a name or path without a NUL character"):
                    evoik.Solver(bad)
        with self.assertRaisesRegex(evoik.InputError, "robot: expected a catalog name or a robot file's path"):
            evoik.Solver("ur5\ud800")  # (no file system encoding of a lone surrogate outside surrogateescape's)
        # the options' strings go as JSON escapes (\u0000), which evoik refuses itself
        with self.assertRaisesRegex(evoik.InputError, "without NUL"):
            evoik.Solver("ur5", backend="threads\0x")

    def test_a_library_that_is_not_there(self):
        # not bad input (it once was InputError, code 2): LibraryError, an OSError, naming every place looked
        import tempfile
        from unittest import mock
        with self.assertRaisesRegex(evoik.LibraryError, "expected libevoik_c.so .* found none: library=/nowhere/libevoik_c.so "
                                                        r"\(.*No such file"):
            evoik.Solver("ur5", library="/nowhere/libevoik_c.so")
        self.assertTrue(issubclass(evoik.LibraryError, OSError))
        self.assertFalse(issubclass(evoik.LibraryError, (evoik.Error, ValueError)))
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaisesRegex(evoik.LibraryError, f"found none: library={d} \\(a directory: expected the library's file"):
                evoik.load_library(d)
            with mock.patch.dict(os.environ, {"EVOIK_C_LIBRARY": d}):
                with self.assertRaisesRegex(evoik.LibraryError, f"found none: EVOIK_C_LIBRARY={d} \\(a directory"):
                    evoik.Solver("ur5")
            # no EVOIK_C_LIBRARY: the installed path, then the system's, both named
            installed = os.path.join(d, "libevoik_c.so.1")
            with mock.patch.dict(os.environ, {"EVOIK_C_LIBRARY": ""}), mock.patch.object(evoik, "_INSTALLED_LIBRARY", installed):
                with mock.patch("ctypes.util.find_library", return_value=None):
                    with self.assertRaisesRegex(evoik.LibraryError, f"found none: installed at {installed} \\(.*\\); not found on the "
                                                                    r"system's library path \(find_library\('evoik_c'\) found none\)$"):
                        evoik.load_library()
                with mock.patch("ctypes.util.find_library", return_value="libevoik_c_nowhere.so.1"):
                    with self.assertRaisesRegex(evoik.LibraryError, f"installed at {installed} \\(.*\\); on the system's library path: "
                                                                    r"libevoik_c_nowhere.so.1 \(.*\)$"):
                        evoik.load_library()
        libm = ctypes.util.find_library("m")
        if libm:
            with self.assertRaisesRegex(evoik.LibraryError, f"library={libm}: expected evoik's C library .* without evoik_api_version"):
                evoik.load_library(libm)
        self.assertRegex(evoik.version(), r"^\d+\.\d+\.\d+")


class Slices(unittest.TestCase):
    def test_slices_give_the_answers_of_one_call(self):
        # the README's way to report progress: slices with first_id their offset give one call's answers, bit for bit
        with evoik.Solver("puma560", threads=2) as s:
            _, targets = reachable(s, 300, 11)
            whole = s.solve_arrays(targets)
            parts = [s.solve_arrays(targets[k:k + 70], first_id=k) for k in range(0, 300, 70)]
            joined = array.array("d")
            for p in parts:
                joined.extend(p.joints)
            self.assertEqual(joined.tobytes(), whole.joints.tobytes())
            self.assertEqual(sum((list(p.generations) for p in parts), []), list(whole.generations))
            # without the offsets, other random numbers: other answers for some targets
            plain = array.array("d")
            for k in range(0, 300, 70):
                plain.extend(s.solve_arrays(targets[k:k + 70]).joints)
            self.assertNotEqual(plain.tobytes(), whole.joints.tobytes())


class Readme(unittest.TestCase):
    def test_the_readmes_example_runs_as_it_is(self):
        # the README's Python block used names it never defined (a review): it runs now, as written, in a fresh interpreter
        readme = open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "README.md"), encoding="utf-8").read()
        block = readme[readme.index("```python\nimport evoik") + len("```python\n"):]
        block = block[:block.index("```\n")]
        r = subprocess.run([sys.executable, "-c", f"import sys; sys.path.insert(0, {MODULE_DIR!r})\n" + block],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout, "converged 20 8 True\n", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
