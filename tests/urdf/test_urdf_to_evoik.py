#!/usr/bin/env python3
"""host/tools/urdf_to_evoik.py against independent computations (run by ctest).

    python3 test_urdf_to_evoik.py EVOIK_CLI

- The converted UR5 (tests/urdf/ur5.urdf, ur_description's chain) against
  evoik's catalog ur5 (Universal Robots' published D-H table): the same tool
  point at every joint vector, turned by the 180 degrees about z that lie
  between ur_description's base_link and UR's base frame.
- The URDF's own FK (products of origin and joint transforms; rpy checked
  against a hand-computed case) against evoik's FK of the converted file
  (`evoik fk --joints-file`), on the UR5 and on random URDF trees: any axes
  (skew, parallel, coincident, intersecting), revolute, continuous and
  prismatic joints, fixed joints between them, rotated origins, side branches.
- Round trips URDF FK -> `evoik batch` on the converted file -> URDF FK.
- Bad input: one line naming the file and line, exit 2, no output file.
"""
import csv
import io
import math
import os
import random
import stat
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "host", "tools"))
import urdf_to_evoik as u  # noqa: E402

TOOL = os.path.join(HERE, "..", "..", "host", "tools", "urdf_to_evoik.py")
EVOIK = None


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, **kw)


def convert(urdf_path, *flags):
    r = run([sys.executable, TOOL, urdf_path, *flags])
    if r.returncode != 0:
        raise AssertionError(f"urdf_to_evoik exit {r.returncode}: {r.stderr}")
    return r.stdout


def quat_matrix(x, y, z, w):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def evoik_fk(robot, rows, units=(1.0, 180.0 / math.pi)):
    """evoik's poses (R, p in metres) at the rows (joints in the URDF's rad and m, joint kinds), through
    `fk --joints-file`; robot a file or a catalog name, units its (per metre, per radian)."""
    with tempfile.TemporaryDirectory() as d:
        joints = os.path.join(d, "joints.csv")
        with open(joints, "w") as f:
            f.write(",".join(f"q{i + 1}" for i in range(len(rows[0][0]))) + "\n")
            for q, kinds in rows:
                f.write(",".join(repr(v * (units[0] if k == "prismatic" else units[1])) for v, k in zip(q, kinds)) + "\n")
        r = run([EVOIK, "fk", "--robot", robot, "--joints-file", joints, "--out", "-", "--rotation", "quat-xyzw"])
    if r.returncode != 0:
        raise AssertionError(f"evoik fk exit {r.returncode}: {r.stderr}")
    out = list(csv.reader(io.StringIO(r.stdout)))[1:]
    return [(quat_matrix(*map(float, row[3:7])), [float(v) / units[0] for v in row[:3]]) for row in out]


def kinds(chain):
    return ["prismatic" if j.type == "prismatic" else "revolute" for j in chain.moving]


def random_q(chain, rng):
    q = []
    for j in chain.moving:
        lo, hi = (-math.pi, math.pi) if j.type == "continuous" else (j.lower, j.upper)
        q.append(rng.uniform(lo, hi))
    return q


def random_urdf(rng, moving):
    """A URDF tree: a chain of `moving` joints with fixed joints between, side branches, any axes."""
    links, joints = ["root"], []
    parent, k = "root", 0

    def vec(scale):
        if scale > 3 and rng.random() < 0.15:  # an rpy at the gimbal lock, or a rounding away from it
            return f"{rng.uniform(-3, 3)!r} {rng.choice([1, -1]) * (math.pi / 2 + rng.choice([0, 1e-9, -3e-8])) !r} {rng.uniform(-3, 3)!r}"
        return " ".join(repr(rng.uniform(-scale, scale)) for _ in range(3))

    previous_axis = "0 0 1"
    while k < moving:
        link = f"l{len(links)}"
        links.append(link)
        if rng.random() < 0.2:
            joints.append(f'<joint name="f{len(joints)}" type="fixed"><parent link="{parent}"/><child link="{link}"/>'
                          f'<origin xyz="{vec(0.3)}" rpy="{vec(3.1)}"/></joint>')
        else:
            kind = rng.choice(["revolute", "revolute", "continuous", "prismatic"])
            shape = rng.random()
            # axes: random, a coordinate axis, the previous one again (parallel or coincident); origins: random or none
            axis = vec(1.0) if shape < 0.4 else rng.choice(["1 0 0", "0 1 0", "0 0 1", "0 0 -1"]) if shape < 0.7 else previous_axis
            origin = "" if rng.random() < 0.25 else f'<origin xyz="{vec(0.4)}" rpy="{vec(3.1) if rng.random() < 0.6 else "0 0 0"}"/>'
            limit = ""
            if kind == "revolute":  # limits about 0, or (a fifth of them) beside it
                lo, hi = rng.uniform(-3.0, 0.0), rng.uniform(0.2, 3.0)
                if rng.random() < 0.2:
                    lo, hi = (0.3, 2.5) if rng.random() < 0.5 else (-2.5, -0.3)
                limit = f'<limit lower="{lo!r}" upper="{hi!r}" effort="1" velocity="1"/>'
            elif kind == "prismatic":
                limit = f'<limit lower="{rng.uniform(-0.4, 0.1)!r}" upper="{rng.uniform(0.15, 0.5)!r}" effort="1" velocity="1"/>'
            joints.append(f'<joint name="j{k}" type="{kind}"><parent link="{parent}"/><child link="{link}"/>{origin}'
                          f'<axis xyz="{axis}"/>{limit}</joint>')
            previous_axis = axis
            k += 1
        if rng.random() < 0.3:  # a side branch, so that --tip picks the chain
            side = f"side{len(links)}"
            links.append(side)
            joints.append(f'<joint name="s{len(joints)}" type="revolute"><parent link="{parent}"/><child link="{side}"/>'
                          f'<axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>')
        parent = link
    tip = parent  # the last moving joint's child, or (mostly) a tool link fixed to it
    if rng.random() < 0.8:
        tip = f"tip{len(links)}"
        links.append(tip)
        joints.append(f'<joint name="tool" type="fixed"><parent link="{parent}"/><child link="{tip}"/>'
                      f'<origin xyz="{vec(0.2)}" rpy="{vec(3.1)}"/></joint>')
    body = "\n".join(f'  <link name="{n}"/>' for n in links) + "\n" + "\n".join("  " + j for j in joints)
    return f'<?xml version="1.0"?>\n<robot name="random">\n{body}\n</robot>\n', tip


class Distances:
    @staticmethod
    def assert_poses_near(case, a, b, tol, what):
        dp, da = u.pose_distance(a, b)
        case.assertLess(dp, tol, f"{what}: positions {a[1]} vs {b[1]} ({dp:.3g} m apart)")
        case.assertLess(da, tol, f"{what}: rotations {a[0]} vs {b[0]} ({da:.3g} rad apart)")


class UrdfFk(unittest.TestCase):
    def test_rpy_and_axis_motion_by_hand(self):
        # one revolute joint about x at origin (1, 2, 3) turned by rpy (0.3, -0.4, 0.5), a tip 0.5 along its y
        urdf = ('<robot name="h"><link name="a"/><link name="b"/><link name="c"/>'
                '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="1 2 3" rpy="0.3 -0.4 0.5"/>'
                '<axis xyz="1 0 0"/><limit lower="-1" upper="1"/></joint>'
                '<joint name="t" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0.5 0"/></joint></robot>')
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "h.urdf")
            with open(path, "w") as f:
                f.write(urdf)
            chain = u.Chain(path, u.read_xml(path))
            q = 0.7
            # R = Rz(0.5) Ry(-0.4) Rx(0.3), written out; then Rx(q); the tip at R Rx(q) (0, 0.5, 0) + (1, 2, 3)
            cr, sr, cp, sp, cy, sy = math.cos(0.3), math.sin(0.3), math.cos(-0.4), math.sin(-0.4), math.cos(0.5), math.sin(0.5)
            R = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                 [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                 [-sp, cp * sr, cp * cr]]
            v = [0.0, 0.5 * math.cos(q), 0.5 * math.sin(q)]
            p = [1 + sum(R[0][k] * v[k] for k in range(3)), 2 + sum(R[1][k] * v[k] for k in range(3)),
                 3 + sum(R[2][k] * v[k] for k in range(3))]
            T = chain.fk([q])
            for i in range(3):
                self.assertAlmostEqual(T[1][i], p[i], places=14)
            # the tip's x axis is the joint's axis, turned by R only
            for i in range(3):
                self.assertAlmostEqual(T[0][i][0], R[i][0], places=14)


class Ur5(unittest.TestCase):
    def test_matches_universal_robots_dh_table(self):
        path = os.path.join(HERE, "ur5.urdf")
        chain = u.Chain(path, u.read_xml(path))
        self.assertEqual([j.name for j in chain.moving][:2], ["shoulder_pan_joint", "shoulder_lift_joint"])
        with tempfile.TemporaryDirectory() as d:
            converted = os.path.join(d, "ur5-urdf.yaml")
            with open(converted, "w") as f:
                f.write(convert(path))
            rng = random.Random(3)
            qs = [[0.0] * 6] + [random_q(chain, rng) for _ in range(40)]
            rows = [(q, kinds(chain)) for q in qs]
            ours = evoik_fk(converted, rows)
            catalog = evoik_fk("ur5", rows)
            flip = u.rot_z(math.pi)
            fixed = None
            for q, mine, theirs in zip(qs, ours, catalog):
                # ur_description's base_link is UR's base frame turned by 180 degrees about z: x and y change sign
                self.assertLess(math.dist(mine[1], [-theirs[1][0], -theirs[1][1], theirs[1][2]]), 1e-6, f"q {q}")
                # and its ee_link is UR's flange frame turned by a fixed rotation
                turn = (u.mat_mul(u.transpose(u.mat_mul(flip, theirs[0])), mine[0]), [0.0, 0.0, 0.0])
                fixed = fixed or turn
                self.assertLess(u.pose_distance(turn, fixed)[1], 1e-6, f"q {q}")
            # evoik's FK of the converted file against the URDF's own
            for (q, _), mine in zip(rows, ours):
                Distances.assert_poses_near(self, mine, chain.fk(q), 1e-9, f"ur5 at {q}")


class Ur5Variants(unittest.TestCase):
    def test_tilted_mount_near_gimbal_lock_and_a_base_mid_tree(self):
        # the UR5 on a tilted mount, its ee_link yaw written 1.570796327 (the tool then lies 3e-10 off the gimbal
        # lock of its ZYX angles); and the chain from the upper arm on. Each file within 1e-9 of its URDF.
        with open(os.path.join(HERE, "ur5.urdf")) as f:
            text = f.read()
        variants = {
            "tilted": (text.replace('<origin xyz="0 0 0" rpy="0 0 0"/>', '<origin xyz="0.1 -0.2 0.3" rpy="0.3 0.2 0.1"/>', 1)
                       .replace('rpy="0 0 1.570796325"', 'rpy="0 0 1.570796327"'), []),
            "upper arm on": (text, ["--base", "upper_arm_link"]),
        }
        with tempfile.TemporaryDirectory() as d:
            for name, (urdf, flags) in variants.items():
                path = os.path.join(d, "v.urdf")
                with open(path, "w") as f:
                    f.write(urdf)
                chain = u.Chain(path, u.read_xml(path), *(flags[1:] if flags else []))
                converted = os.path.join(d, "v.yaml")
                with open(converted, "w") as f:
                    f.write(convert(path, *flags))
                rng = random.Random(9)
                rows = [(random_q(chain, rng), kinds(chain)) for _ in range(20)]
                self.assertEqual(len(chain.moving), 6 if name == "tilted" else 4)
                for (q, _), mine in zip(rows, evoik_fk(converted, rows)):
                    Distances.assert_poses_near(self, mine, chain.fk(q), 1e-9, f"{name} at {q}")


class HardCases(unittest.TestCase):
    def test_found_by_fuzzing(self):
        """URDFs a reviewer's fuzzing found exit 4 on: a tool 1e-10 rad from the ZYX gimbal lock; axes 9e-10 rad from
        parallel (taken as parallel); common normals 1e5 m out (every digit written); rpy rounded to 4 decimals; a first
        axis 7e-6 rad off the base's x, 40 m out (frame 0's x from the base's y since)."""
        folder = os.path.join(HERE, "hard")
        with tempfile.TemporaryDirectory() as d:
            for name in sorted(os.listdir(folder)):
                path = os.path.join(folder, name)
                chain = u.Chain(path, u.read_xml(path))
                converted = os.path.join(d, name + ".yaml")
                with open(converted, "w") as f:
                    f.write(convert(path))
                rng = random.Random(11)
                rows = [(random_q(chain, rng), kinds(chain)) for _ in range(10)]
                # within 1e-9, as the converter checked; the axes taken as parallel move the tool by 9e-10 rad times
                # its lever, and evoik's FK through frames 1e5 m out rounds at 1e5 m
                tol = 1e-8 if name in ("par.urdf", "far15.urdf") else 1e-9
                for (q, _), mine in zip(rows, evoik_fk(converted, rows)):
                    Distances.assert_poses_near(self, mine, chain.fk(q), tol, f"{name} at {q}")


class Panda(unittest.TestCase):
    def test_matches_franka_dh_table(self):
        # franka_description's URDF and Franka's published (Craig) table, the catalog's panda (m, rad): the same
        # base frame and the same flange, so the same poses; joint 4's limits exclude 0, so home is their midpoint
        path = os.path.join(HERE, "panda.urdf")
        chain = u.Chain(path, u.read_xml(path))
        with tempfile.TemporaryDirectory() as d:
            converted = os.path.join(d, "panda-urdf.yaml")
            text = convert(path, "--length", "mm")
            self.assertIn("home: [0, 0, 0, -90.0002104591497, 0, 0, 0]", text)
            with open(converted, "w") as f:
                f.write(text)
            rng = random.Random(4)
            rows = [(random_q(chain, rng), kinds(chain)) for _ in range(40)]
            for (q, _), mine, theirs, urdf in zip(rows, evoik_fk(converted, rows, (1000.0, 180.0 / math.pi)),
                                                 evoik_fk("panda", rows, (1.0, 1.0)), [chain.fk(q) for q, _ in rows]):
                Distances.assert_poses_near(self, mine, theirs, 1e-9, f"panda against the catalog at {q}")
                Distances.assert_poses_near(self, mine, urdf, 1e-9, f"panda against its URDF at {q}")


class RandomTrees(unittest.TestCase):
    def test_fk_and_round_trips(self):
        rng = random.Random(20261216)
        sizes = [1, 2, 3, 4, 5, 6, 6, 7, 7, 8, 9, 10, 12, 16]
        solved = total = 0
        with tempfile.TemporaryDirectory() as d:
            for n, size in enumerate(sizes * 2):
                text, tip = random_urdf(rng, size)
                path = os.path.join(d, f"r{n}.urdf")
                with open(path, "w") as f:
                    f.write(text)
                chain = u.Chain(path, u.read_xml(path), tip=tip)
                units = ("mm", "deg") if n % 2 else ("m", "rad")
                converted = os.path.join(d, f"r{n}.yaml")
                with open(converted, "w") as f:
                    f.write(convert(path, "--tip", tip, "--length", units[0], "--angle", units[1]))
                scale = (1000.0 if units[0] == "mm" else 1.0, 180.0 / math.pi if units[1] == "deg" else 1.0)
                zero = [0.0 if j.type == "continuous" or j.lower <= 0 <= j.upper else j.lower for j in chain.moving]
                qs = [zero] + [random_q(chain, rng) for _ in range(10)]
                rows = [(q, kinds(chain)) for q in qs]
                for (q, _), mine in zip(rows, evoik_fk(converted, rows, scale)):
                    Distances.assert_poses_near(self, mine, chain.fk(q), 1e-8, f"{path} at {q}:\n{text}")
                # round trips: targets from the URDF's FK, solved by evoik batch, answers checked with the URDF's FK
                targets = os.path.join(d, f"t{n}.csv")
                goals = [chain.fk(random_q(chain, rng)) for _ in range(4)]
                with open(targets, "w") as f:
                    f.write("x,y,z,qx,qy,qz,qw\n")
                    for R, p in goals:
                        f.write(",".join(repr(v * scale[0]) for v in p) + "," + ",".join(repr(v) for v in quaternion(R)) + "\n")
                out = os.path.join(d, f"a{n}.csv")
                r = run([EVOIK, "batch", "--robot", converted, "--targets", targets, "--out", out, "--rotation", "quat-xyzw",
                         "--threads", "1", "--tol-pos", "0.01", "--tol-ori", "0.001"])
                self.assertIn(r.returncode, (0, 1), r.stderr)
                with open(out) as f:
                    answers = list(csv.reader(f))[1:]
                self.assertEqual(len(answers), len(goals), r.stderr)
                for goal, row in zip(goals, answers):
                    total += 1
                    if row[1] != "true":
                        continue
                    solved += 1
                    q = [float(v) / (scale[0] if k == "prismatic" else scale[1]) for v, k in zip(row[3:3 + size], kinds(chain))]
                    dp, da = u.pose_distance(chain.fk(q), goal)
                    self.assertLess(dp, 1.1e-5, f"{converted}: answer {q}")
                    self.assertLess(da, 1.1e-3 * math.pi / 180, f"{converted}: answer {q}")
        print(f"random URDF trees: {len(sizes) * 2} chains, {solved}/{total} round trips solved at 0.01 mm / 0.001 deg",
              file=sys.stderr, flush=True)
        self.assertEqual(solved, total)


def quaternion(R):
    """(x, y, z, w) of a rotation matrix (Shepperd's method)."""
    t = R[0][0] + R[1][1] + R[2][2]
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        return ((R[2][1] - R[1][2]) / s, (R[0][2] - R[2][0]) / s, (R[1][0] - R[0][1]) / s, 0.25 * s)
    i = max(range(3), key=lambda k: R[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    s = math.sqrt(1.0 + R[i][i] - R[j][j] - R[k][k]) * 2
    q = [0.0, 0.0, 0.0, (R[k][j] - R[j][k]) / s]
    q[i] = 0.25 * s
    q[j] = (R[j][i] + R[i][j]) / s
    q[k] = (R[k][i] + R[i][k]) / s
    return tuple(q)


class BadInput(unittest.TestCase):
    BASE = ('<robot name="b">\n<link name="a"/>\n<link name="b"/>\n'
            '<joint name="j" type="revolute">\n<parent link="a"/>\n<child link="b"/>\n<axis xyz="0 0 1"/>\n'
            '<limit lower="-1" upper="1"/>\n</joint>\n</robot>\n')

    def expect(self, text, line, message, *flags):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.urdf")
            with open(path, "w") as f:
                f.write(text)
            out = os.path.join(d, "out.yaml")
            r = run([sys.executable, TOOL, path, "--out", out, *flags])
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertEqual(r.stderr.count("\n"), 1, r.stderr)
            where = f"{path}:{line}: " if line else f"{path}: "
            self.assertIn(where + message, r.stderr)
            self.assertFalse(os.path.exists(out), "no output file on bad input")
            self.assertEqual(os.listdir(d), ["bad.urdf"], "no temporary file left")

    def test_each_problem_is_one_line(self):
        b = self.BASE
        self.expect(b.replace("</joint>", "</joint"), 10, "expected well-formed XML, found")
        self.expect("<robo/>", 1, "expected the root element <robot>, found <robo>")
        self.expect(b.replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'), 7, "expected a non-zero axis for joint 'j'")
        self.expect(b.replace('<axis xyz="0 0 1"/>', '<axis xyz="0 1"/>'), 7, 'expected 3 numbers in xyz="..." of <axis>, found 2')
        self.expect(b.replace('<axis xyz="0 0 1"/>', '<axis xyz="0 nan 1"/>'), 7, "expected finite numbers in xyz")
        self.expect(b.replace('<limit lower="-1" upper="1"/>\n', ""), 4, "expected a <limit lower=\"...\" upper=\"...\"/> for revolute joint 'j'")
        self.expect(b.replace('lower="-1"', 'lower="2"'), 8, "expected lower < upper for joint 'j', found lower 2.0 >= upper 1.0")
        # a <limit> of effort and velocity alone: the bounds missing said so (not "lower 0.0 >= upper 0.0")
        self.expect(b.replace('<limit lower="-1" upper="1"/>', '<limit effort="1" velocity="1"/>'), 8,
                    "expected lower=\"...\" and upper=\"...\" in the <limit> of revolute joint 'j' (URDF's defaults, 0 and 0, are no "
                    "range), found neither")
        self.expect(b.replace('<axis xyz="0 0 1"/>', '<axis xyz="${ax} 0 1"/>'), 7,
                    "expected finite numbers in xyz=\"...\" of <axis>, found '${ax} 0 1' (a xacro property: expand the file with xacro first)")
        # $(arg x) holds a space: the hint, not a count of words (a review)
        self.expect(b.replace('<axis xyz="0 0 1"/>', '<origin rpy="$(arg r) 0 0"/><axis xyz="0 0 1"/>'), 7,
                    "expected finite numbers in rpy=\"...\" of <origin>, found '$(arg r) 0 0' (a xacro property: expand the file with xacro first)")
        # a xacro element left in would drop what it holds (a tool link inside <xacro:if>: the tool 200 mm off; a review)
        self.expect(b.replace("</robot>", '<xacro:if value="1">\n<link name="c"/></xacro:if>\n</robot>'), 10,
                    "expected plain URDF, found <xacro:if> (a xacro file: expand it with xacro first")
        # the first joint floating (a mobile base's): the way past it named (a review)
        self.expect(b.replace('type="revolute"', 'type="floating"'), 4,
                    "expected revolute, continuous, prismatic or fixed joints along the chain, found joint 'j' of type floating "
                    "(a mobile base's: --base 'b' starts the chain past it)")
        # a leaf as --base: said so (it said "expected a moving joint between 'b' and 'b'"; a review)
        self.expect(b, 0, "--base: expected a link with joints below it, found 'b', a leaf", "--base", "b")
        self.expect(b.replace('type="revolute"', 'type="hinge"'), 4, "expected a joint type")
        self.expect(b.replace('<child link="b"/>', '<child link="c"/>'), 4, "expected joint 'j''s child to be a link of the robot, found 'c'")
        self.expect(b.replace('<limit', '<mimic joint="x"/><limit'), 8,
                    "expected independent joints along the chain, found joint 'j' mimicking another (<mimic>)")
        self.expect(b.replace('type="revolute"', 'type="fixed"'), 0, "expected a moving joint between 'a' and 'b', found none")
        branch = b.replace("</robot>", '<link name="c"/><joint name="k" type="fixed"><parent link="a"/><child link="c"/></joint>\n</robot>')
        self.expect(branch, 0, "--tip: expected the link the chain ends at; the tree under 'a' has 2 leaves: b, c")
        self.expect(branch, 0, "--tip: expected a link below --base 'b', found 'c', which is not", "--base", "b", "--tip", "c")
        self.expect(b, 0, "--tip: expected a link of the robot (a, b), found 'z'", "--tip", "z")
        many = '<robot name="m"><link name="l0"/>' + "".join(
            f'<link name="l{i + 1}"/><joint name="j{i}" type="continuous"><parent link="l{i}"/><child link="l{i + 1}"/></joint>'
            for i in range(33)) + "</robot>"
        self.expect(many, 0, "expected at most 32 moving joints between 'l0' and 'l33', found 33")
        # a loop of joints beside the tree, and a joint on one link
        loop = b.replace("</robot>", '<link name="c"/><link name="d"/>\n<joint name="k" type="fixed"><parent link="c"/>'
                         '<child link="d"/></joint>\n<joint name="m" type="fixed"><parent link="d"/><child link="c"/></joint>\n</robot>')
        self.expect(loop, 12, "expected the joints to form a tree, found joint 'm' on a loop of joints that the root 'a' does not reach")
        self.expect(loop, 12, "expected the joints to form a tree", "--tip", "c")
        self_joint = b.replace("</robot>", '<joint name="k" type="fixed">\n<parent link="b"/><child link="b"/></joint>\n</robot>')
        self.expect(self_joint, 10, "expected joint 'k' to join two links, found 'b' as its parent and child")
        twice = b.replace("</robot>", '<link name="c"/><joint name="j" type="fixed">\n<parent link="b"/><child link="c"/></joint>\n</robot>')
        self.expect(twice, 10, "expected joint names to be unique, found 'j' again")
        # what a robot file cannot hold
        self.expect(b.replace('lower="-1" upper="1"', 'lower="-1e9" upper="1e9"'), 8,
                    "expected limits within 1e+06 rad for joint 'j' (what a robot file holds), found [-1000000000.0, 1000000000.0]")
        self.expect(b.replace('type="revolute"', 'type="prismatic"').replace('lower="-1" upper="1"', 'lower="-1e-13" upper="-5e-14"'), 8,
                    "expected limits for joint 'j' that differ in 15 significant digits")
        far = b.replace('<axis xyz="0 0 1"/>', '<origin xyz="2e6 0 0"/><axis xyz="0 0 1"/>')
        self.expect(far, 0, "expected a chain within 1e+06 m (the lengths a robot file holds), found frame 0 (the base) from 'a''s origin 2000000 m out")
        self.expect(b.replace('<robot name="b">', '<robot name="x&#133;y">'), 1, "the robot's name: expected a name without control characters")
        self.expect(b, 0, "--name: expected a name without control characters", "--name", "x\ny")
        self.expect(b, 0, "--name: expected a UTF-8 name", "--name", os.fsdecode(b"a\xffb"))
        # a bad flag: one line too
        r = run([sys.executable, TOOL, "x.urdf", "--length", "km"])
        self.assertEqual((r.returncode, r.stderr.count("\n")), (2, 1), r.stderr)
        self.assertIn("urdf_to_evoik: argument --length: invalid choice: 'km'", r.stderr)
        r = run([sys.executable, TOOL, "x.urdf", "--parallel-within", "0_0"])  # (float() took it as 0; a review)
        self.assertEqual((r.returncode, r.stderr.count("\n")), (2, 1), r.stderr)
        self.assertIn("urdf_to_evoik: argument --parallel-within: expected a decimal number, found '0_0'", r.stderr)

    def test_names_are_refused_where_evoik_refuses_them(self):
        # the converter refused fewer characters than evoik (U+200B, U+202E, U+FEFF...) and wrote files evoik
        # refused, exiting 0 (a review): the same verdict on every character of the sets and their neighbours
        points = (list(range(0, 0x21)) + list(range(0x7E, 0xA2)) + [0xAD, 0xE9, 0x4E2D, 0x1F600, 0xFEFE, 0xFEFF, 0xFF00, 0x61B, 0x61C, 0x61D]
                  + list(range(0x2009, 0x2031)) + list(range(0x205E, 0x206B)))
        with tempfile.TemporaryDirectory() as d:
            for o in points:
                name = f"a{chr(o)}b"
                path = os.path.join(d, "r.yaml")
                with open(path, "w", encoding="utf-8") as f:  # the character as a YAML escape: the name, not the file, is judged
                    f.write(f'name: "a\\U{o:08X}b"\nconvention: standard\nunits: {{length: m, angle: rad}}\n'
                            'joints:\n  - {type: revolute, a: 1, alpha: 0, d: 0, theta: 0}\n')
                r = run([EVOIK, "robots", path])
                self.assertIn(r.returncode, (0, 2), r.stderr)
                self.assertEqual(u.name_problem(name) is None, r.returncode == 0,
                                 f"U+{o:04X}: converter {u.name_problem(name)!r}, evoik {r.stderr.strip()!r}")
        self.expect(self.BASE, 0, "--name: expected a name of more than blanks", "--name", "  ")
        self.expect(self.BASE, 0, "--name: expected a name without control characters", "--name", "arm\u200b1")
        # a name too long for the file evoik reads (1 MiB; it is written three times): refused, nothing written
        self.expect(self.BASE.replace('<robot name="b">', f'<robot name="{"n" * 400000}">'), 0,
                    "expected a robot file of at most 1 MiB, as evoik reads, found")
        # a long joint name: named as the cause (the message blamed a robot name of 1 character)
        long_joint = self.BASE.replace('name="j"', f'name="{"j" * 1100000}"')
        self.expect(long_joint, 0, "expected a robot file of at most 1 MiB, as evoik reads, found")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "long.urdf")
            with open(path, "w") as f:
                f.write(long_joint)
            r = run([sys.executable, TOOL, path, "--out", os.path.join(d, "out.yaml")])
            self.assertRegex(r.stderr, r"\(its longest line, of 1100\d\d\d characters, is '[^']*\.\.\..*jjjjjjjj.*': a name that long\)")

    def test_numbers_are_plain_decimals(self):
        # as evoik's robot files read them: float() alone took 1_0 as 10, other scripts' digits, inf and nan spellings
        b = self.BASE
        for bad in ["1_0", "\u0661", "\uff11", "1e400", "inf", "-Infinity", "nan", "+NaN", "0x10", "1.0f", "1..0", "e5", ".", "+"]:
            self.expect(b.replace('<axis xyz="0 0 1"/>', f'<origin xyz="0 0 {bad}"/><axis xyz="0 0 1"/>'), 7,
                        f"expected finite numbers in xyz=\"...\" of <origin>, found '{bad}'")
        self.expect(b.replace('upper="1"', 'upper="\u0661"'), 8, "expected finite numbers in upper=\"...\" of <limit>, found '\u0661'")
        # a literal that is not 0 read as 0 (float() says nothing): refused, as evoik's files refuse it
        self.expect(b.replace('<axis xyz="0 0 1"/>', '<origin xyz="0 0 -2.5e-999"/><axis xyz="0 0 1"/>'), 7,
                    "expected numbers a double holds in xyz=\"...\" of <origin>, found '-2.5e-999', which underflows a double to 0")
        at = u.Element("origin", {}, 3, None)
        for good, v in [("1", 1.0), ("-2.5", -2.5), ("+.5", 0.5), ("3.", 3.0), ("007", 7.0), ("1e-3", 1e-3), ("-2E+2", -200.0)]:
            self.assertEqual(u.parse_number("f.urdf", at, "xyz", good), v)
        for good, v in [("0e-999", 0.0), ("-0.000", 0.0), ("4.9e-324", 5e-324)]:
            self.assertEqual(u.parse_number("f.urdf", at, "xyz", good), v)

    def test_output_files(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "b.urdf")
            with open(path, "w") as f:
                f.write(self.BASE)
            # a folder as --out: an error, and no temporary file left beside it
            os.mkdir(os.path.join(d, "dir"))
            r = run([sys.executable, TOOL, path, "--out", os.path.join(d, "dir")])
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertEqual(r.stderr.count("\n"), 1, r.stderr)
            self.assertEqual(sorted(os.listdir(d)), ["b.urdf", "dir"])
            # an empty --out is no name (a folder was blamed)
            r = run([sys.executable, TOOL, path, "--out", ""])
            self.assertEqual((r.returncode, r.stderr), (2, "urdf_to_evoik: --out: expected a file name (or - for standard output), found ''\n"))
            # an input without end (/dev/zero) is read to a bound, not until memory runs out (a MemoryError traceback)
            r = run([sys.executable, TOOL, "/dev/zero", "--out", os.path.join(d, "z.yaml")])
            self.assertEqual((r.returncode, r.stderr), (2, "urdf_to_evoik: /dev/zero: expected a URDF of at most 64 MiB, found more\n"))
            self.assertEqual(sorted(os.listdir(d)), ["b.urdf", "dir"])
            # a new file gets the permissions the umask gives, not mkstemp's 0600
            out = os.path.join(d, "b.yaml")
            r = run([sys.executable, TOOL, path, "--out", out], preexec_fn=lambda: os.umask(0o022))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(os.stat(out).st_mode & 0o777, 0o644)
            # an existing file keeps its permissions; a symbolic link keeps pointing at the file it names; a FIFO
            # is written in place
            os.chmod(out, 0o640)
            self.assertEqual(run([sys.executable, TOOL, path, "--out", out]).returncode, 0)
            self.assertEqual(os.stat(out).st_mode & 0o777, 0o640)
            link = os.path.join(d, "link.yaml")
            os.symlink(out, link)
            os.unlink(out)
            self.assertEqual(run([sys.executable, TOOL, path, "--out", link]).returncode, 0)
            self.assertTrue(os.path.islink(link) and os.path.isfile(out))
            fifo = os.path.join(d, "fifo")
            os.mkfifo(fifo)
            with subprocess.Popen([sys.executable, TOOL, path, "--out", fifo], stderr=subprocess.PIPE) as proc:
                with open(fifo) as f:
                    self.assertIn("name: \"b\"", f.read())
                self.assertEqual(proc.wait(), 0, proc.stderr.read())
            self.assertTrue(stat.S_ISFIFO(os.stat(fifo).st_mode))
            # a descriptor's name is written through the descriptor, as evoik's outputs are: /dev/stdout into a
            # pipe (it named the pipe's /proc entry and failed), >> appends (it replaced the file), /dev/fd/N of
            # a process substitution, and a link to /dev/stdout
            r = subprocess.run([sys.executable, TOOL, path, "--out", "/dev/stdout"], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn('name: "b"', r.stdout)
            kept = os.path.join(d, "kept.yaml")
            with open(kept, "w") as f:
                f.write("# before\n")
            r = subprocess.run(f"{sys.executable} {TOOL} {path} --out /dev/stdout >> {kept}", shell=True, capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(kept) as f:
                appended = f.read()
            self.assertTrue(appended.startswith("# before\n") and 'name: "b"' in appended, appended)
            r = subprocess.run(["bash", "-c", f"{sys.executable} {TOOL} {path} --out >(wc -c > {d}/count); wait; sleep 0.2; cat {d}/count"],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            os.symlink("/dev/stdout", os.path.join(d, "to_stdout"))
            r2 = subprocess.run([sys.executable, TOOL, path, "--out", os.path.join(d, "to_stdout")], capture_output=True, text=True)
            self.assertEqual((r2.returncode, int(r.stdout.split()[-1])), (0, len(r2.stdout.encode())), (r.stderr, r2.stderr))
            # a descriptor open for reading only, or closed: one line, exit 2
            r = subprocess.run(f"{sys.executable} {TOOL} {path} --out /dev/fd/5 5<{path}", shell=True, capture_output=True, text=True)
            self.assertEqual((r.returncode, r.stderr.count("\n")), (2, 1), r.stderr)
            self.assertIn("/dev/fd/5: expected a writable file, found a descriptor open for reading only", r.stderr)
            # standard output closed (not a pipe: no file at all): one line, exit 2
            r = subprocess.run(f"{sys.executable} {TOOL} {path} >&-", shell=True, capture_output=True, text=True)
            self.assertEqual((r.returncode, r.stderr.count("\n")), (2, 1), r.stderr)
            self.assertIn("standard output: expected an open file, found it closed", r.stderr)
            # standard output a closed pipe: one line, exit 2, no traceback
            with subprocess.Popen([sys.executable, TOOL, path], stdout=subprocess.PIPE, stderr=subprocess.PIPE) as proc:
                proc.stdout.close()
                err = proc.stderr.read().decode()
                self.assertEqual(proc.wait(), 2, err)
                self.assertNotIn("Traceback", err)

    def test_nearly_parallel_axes(self):
        # joint 2's axis 1e-5 rad off joint 1's, 0.1 m away: the common normal lies about 1e4 m out
        def tilted(angle):
            return ('<robot name="p"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>'
                    '<joint name="j1" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>'
                    f'<joint name="j2" type="continuous"><parent link="b"/><child link="c"/><origin xyz="0.1 0 0.2"/>'
                    f'<axis xyz="{math.sin(angle)!r} 0 {math.cos(angle)!r}"/></joint>'
                    '<joint name="t" type="fixed"><parent link="c"/><child link="d"/><origin xyz="0.1 0 0"/></joint></robot>')
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "p.urdf")
            with open(path, "w") as f:
                f.write(tilted(1e-5))
            r = run([sys.executable, TOOL, path])
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("warning: joints 1 and 2 ('j1', 'j2') have nearly parallel axes", r.stderr)
            with open(path, "w") as f:
                f.write(tilted(1e-8))  # 1e7 m out: beyond what a robot file holds
            r = run([sys.executable, TOOL, path])
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("give --parallel-within RAD to take such axes as parallel", r.stderr)
            out = os.path.join(d, "p.yaml")
            r = run([sys.executable, TOOL, path, "--parallel-within", "1e-7", "--out", out])
            self.assertEqual(r.returncode, 0, r.stderr)
            # an approximation, said so on stderr and in the file, with the gap measured (a review: 1.1 mm, silent)
            self.assertIn("warning: --parallel-within took axes up to 1e-08 rad apart as parallel: the table approximates the URDF, "
                          "whose FK it misses by up to ", r.stderr)
            with open(out) as f:
                head = f.read().splitlines()[1]
            self.assertRegex(head, r"^# approximate: --parallel-within 1e-07 took axes up to 1e-08 rad apart as parallel; the URDF's FK "
                                   r"is missed by up to [0-9.e-]+ m / [0-9.e-]+ rad$")
            chain = u.Chain(path, u.read_xml(path))
            rows = [([0.3, -1.2], ["revolute", "revolute"])]
            Distances.assert_poses_near(self, evoik_fk(out, rows)[0], chain.fk([0.3, -1.2]), 1e-7, "taken as parallel")

    def test_limits_are_never_rounded_outward(self):
        # written to 15 digits, 2.5 rad was 143.239448782706 deg, which evoik reads as 2.5000000000000036 rad:
        # answers a hair past the URDF's limit (a review). Every limit as evoik reads it lies within the URDF's.
        # (evoik reads a file's number with strtod and multiplies it by its unit, pi / 180 or 1e-3 in double: what
        # float() and these products give: the test holds only while it does; RandomTrees reads such files through evoik)
        per = {"deg": math.pi / 180.0, "rad": 1.0, "mm": 1e-3, "m": 1.0}
        values = [2.5, 6.283185307179586, 1.0000000000000002, 0.1, 1.2345678901234567, math.pi / 3, 3.0543261909900763, 0.7]
        for kind, unit_flag in (("revolute", "--angle"), ("prismatic", "--length")):
            for unit in (("deg", "rad") if kind == "revolute" else ("mm", "m")):
                for v in values:
                    text = self.BASE.replace('type="revolute"', f'type="{kind}"').replace('lower="-1" upper="1"', f'lower="{-v!r}" upper="{v!r}"')
                    with tempfile.TemporaryDirectory() as d:
                        path = os.path.join(d, "l.urdf")
                        with open(path, "w") as f:
                            f.write(text)
                        yaml = convert(path, unit_flag, unit)
                    line = next(x for x in yaml.splitlines() if "min:" in x)
                    lo = float(line.split("min: ")[1].split(",")[0])
                    hi = float(line.split("max: ")[1].split("}")[0])
                    self.assertGreaterEqual(lo * per[unit], -v, f"{kind} {unit} {v!r}: {line}")
                    self.assertLessEqual(hi * per[unit], v, f"{kind} {unit} {v!r}: {line}")
                    self.assertLess(v - hi * per[unit], 4 * v * 2.0 ** -52, f"{kind} {unit} {v!r}: at most a few roundings inside: {line}")

    def test_unreadable_and_empty(self):
        with tempfile.TemporaryDirectory() as d:
            missing = os.path.join(d, "none.urdf")
            r = run([sys.executable, TOOL, missing])
            self.assertEqual(r.returncode, 2)
            self.assertIn(f"{missing}: expected a readable URDF file, found no such file or directory", r.stderr)
            empty = os.path.join(d, "empty.urdf")
            open(empty, "w").close()
            r = run([sys.executable, TOOL, empty])
            self.assertEqual(r.returncode, 2)
            self.assertIn(f"{empty}:1: expected a URDF (<robot>), found an empty file", r.stderr)
            r = run([sys.executable, TOOL, d])
            self.assertEqual(r.returncode, 2)
            self.assertIn(f"{d}: expected a readable URDF file, found a directory\n", r.stderr)


if __name__ == "__main__":
    EVOIK = sys.argv.pop(1)
    unittest.main(verbosity=2)
