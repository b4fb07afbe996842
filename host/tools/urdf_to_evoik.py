#!/usr/bin/env python3
"""urdf_to_evoik: an evoik robot file (standard D-H table, base, tool) from a URDF chain.

    python3 urdf_to_evoik.py ROBOT.urdf [--base LINK] [--tip LINK] [--name NAME]
                             [--length m|mm] [--angle deg|rad] [--out FILE|-]

The chain runs from --base (default: the URDF's root link) to --tip (default:
the one leaf link under the base; a tree with several asks for --tip). Its
revolute, continuous and prismatic joints become the D-H rows, in order; fixed
joints are folded into the geometry. Any chain has a D-H table: each joint's
axis becomes a frame's z axis and the common normal of two successive axes its
x axis (Denavit and Hartenberg's construction), with frame 0 on the first
joint's axis placed in the base link's frame by `base`, and the tip link's frame
reached from the last D-H frame by `tool`. Joint values are the URDF's: zero is
the URDF's zero configuration and each joint turns (or slides) the URDF's way.

Every file written is checked before it is written: the D-H chain, rebuilt from
the numbers as printed, must give the URDF's own forward kinematics (the
product of its joints' origin and motion transforms) within 1e-9 m and
1e-9 rad at the zero configuration and at 64 random ones; otherwise nothing is
written and the exit code is 4.

Exit codes: 0 written; 2 bad input (one line: PATH:LINE: what was expected,
what was found); 4 an internal error (a bug: please report it).
Only Python's standard library is used (xml.parsers.expat reads the XML).
"""
import argparse
import errno
import json
import math
import os
import random
import re
import stat
import sys
import tempfile
import xml.parsers.expat

MAX_JOINTS = 32  # evoik's kMaxJoints
CHECK_TOLERANCE = 1e-9  # m and rad, URDF FK against the written D-H chain (more with --parallel-within)


class InputError(Exception):
    """Bad input: the message is the whole line (PATH:LINE: expected ..., found ...)."""


# --- 3-vectors and rigid transforms (R as three rows, p as a list) ---------------

def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def add(a, b):
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def scale(a, k):
    return [a[0] * k, a[1] * k, a[2] * k]


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    n = norm(a)
    return [a[0] / n, a[1] / n, a[2] / n]


def mat_vec(R, v):
    return [dot(R[0], v), dot(R[1], v), dot(R[2], v)]


def mat_mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(R):
    return [[R[j][i] for j in range(3)] for i in range(3)]


def column(R, j):
    return [R[0][j], R[1][j], R[2][j]]


def from_columns(x, y, z):
    return [[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]]


IDENTITY = ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0, 0.0, 0.0])


def compose(A, B):
    """A * B for transforms (R, p)."""
    return (mat_mul(A[0], B[0]), add(mat_vec(A[0], B[1]), A[1]))


def inverse(A):
    Rt = transpose(A[0])
    return (Rt, scale(mat_vec(Rt, A[1]), -1.0))


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]


def rot_axis(u, a):
    """Rotation by angle a about the unit axis u (Rodrigues)."""
    c, s, k = math.cos(a), math.sin(a), 1.0 - math.cos(a)
    x, y, z = u
    return [[c + x * x * k, x * y * k - z * s, x * z * k + y * s],
            [y * x * k + z * s, c + y * y * k, y * z * k - x * s],
            [z * x * k - y * s, z * y * k + x * s, c + z * z * k]]


def rpy_matrix(rpy):
    """URDF's rpy: fixed-axis roll about x, then pitch about y, then yaw about z: Rz(y) Ry(p) Rx(r)."""
    return mat_mul(rot_z(rpy[2]), mat_mul(rot_y(rpy[1]), rot_x(rpy[0])))


def zyx_angles(R):
    """(a, b, c) with R = Rz(a) Ry(b) Rx(c), evoik's ZYX angles (radians), as evoik's zyx_from_rotation.

    c comes from Rx(c) = Ry(b)^T Rz(a)^T R, not from R[2][1], R[2][2] = cos b (sin c, cos c): near the
    gimbal lock those are tiny, and a and c would carry independent rounding errors of order eps / cos b."""
    cb = math.hypot(R[0][0], R[1][0])
    b = math.atan2(max(-1.0, min(1.0, -R[2][0])), cb)
    if cb <= 1e-12:  # gimbal lock: only a - c or a + c is defined; put it in a (an error of 2 cb rad at most)
        return (math.atan2(-R[0][1], R[1][1]), b, 0.0)
    a = math.atan2(R[1][0], R[0][0])
    sa, ca = math.sin(a), math.cos(a)
    return (a, b, math.atan2(sa * R[0][2] - ca * R[1][2], ca * R[1][1] - sa * R[0][1]))


def translation(p):
    return (IDENTITY[0], list(p))


def dh_standard(a, alpha, d, theta):
    """Rz(theta) Tz(d) Tx(a) Rx(alpha), evoik's standard D-H row."""
    return compose(compose((rot_z(theta), [0.0, 0.0, 0.0]), translation([0.0, 0.0, d])),
                   compose(translation([a, 0.0, 0.0]), (rot_x(alpha), [0.0, 0.0, 0.0])))


def pose_distance(A, B):
    """(metres between the origins, radians between the rotations)."""
    dp = norm(sub(A[1], B[1]))
    Rd = mat_mul(transpose(A[0]), B[0])
    c = max(-1.0, min(1.0, (Rd[0][0] + Rd[1][1] + Rd[2][2] - 1.0) / 2.0))
    s = norm([Rd[2][1] - Rd[1][2], Rd[0][2] - Rd[2][0], Rd[1][0] - Rd[0][1]]) / 2.0
    return dp, math.atan2(s, c)


# --- reading the URDF -------------------------------------------------------------

class Element:
    def __init__(self, tag, attrs, line, parent):
        self.tag, self.attrs, self.line, self.parent, self.children = tag, attrs, line, parent, []

    def find(self, tag):
        return [c for c in self.children if c.tag == tag]


def read_xml(path):
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_URDF_BYTES + 1)  # (all of /dev/zero was read, until memory ran out)
    except OSError as e:
        found = "a directory" if isinstance(e, IsADirectoryError) else (e.strerror or str(e)).lower()
        raise InputError(f"{path}: expected a readable URDF file, found {found}")
    if len(data) > MAX_URDF_BYTES:
        raise InputError(f"{path}: expected a URDF of at most {MAX_URDF_BYTES >> 20} MiB, found more")
    if not data.strip():
        raise InputError(f"{path}:1: expected a URDF (<robot>), found an empty file")
    parser = xml.parsers.expat.ParserCreate()
    root, stack = [], []

    def start(tag, attrs):
        # a xacro element left in (a macro, a condition, an include) would drop what it holds from the chain
        if tag.startswith("xacro:"):
            raise InputError(f"{path}:{parser.CurrentLineNumber}: expected plain URDF, found <{tag}> (a xacro file: expand it "
                             f"with xacro first, e.g. `xacro robot.urdf.xacro > robot.urdf`)")
        e = Element(tag, attrs, parser.CurrentLineNumber, stack[-1] if stack else None)
        (stack[-1].children if stack else root).append(e)
        stack.append(e)

    def end(tag):
        stack.pop()

    parser.StartElementHandler, parser.EndElementHandler = start, end
    try:
        parser.Parse(data, True)
    except xml.parsers.expat.ExpatError as e:
        raise InputError(f"{path}:{e.lineno}: expected well-formed XML, found {xml.parsers.expat.ErrorString(e.code)}")
    if root[0].tag != "robot":
        raise InputError(f"{path}:{root[0].line}: expected the root element <robot>, found <{root[0].tag}>")
    return root[0]


class Joint:
    """A URDF joint: its origin (parent link to joint frame), axis, type and limits."""

    def __init__(self, path, e):
        self.line = e.line
        self.name = attribute(path, e, "name")
        self.type = attribute(path, e, "type")
        if self.type not in ("revolute", "continuous", "prismatic", "fixed", "floating", "planar"):
            raise InputError(f"{path}:{e.line}: expected a joint type (revolute, continuous, prismatic, fixed, floating, planar), "
                             f"found '{self.type}'")
        self.parent = link_of(path, e, "parent")
        self.child = link_of(path, e, "child")
        origin = one_child(path, e, "origin")
        xyz = numbers(path, origin, "xyz", 3) if origin is not None else [0.0, 0.0, 0.0]
        rpy = numbers(path, origin, "rpy", 3) if origin is not None else [0.0, 0.0, 0.0]
        self.origin = (rpy_matrix(rpy), xyz)
        axis = one_child(path, e, "axis")
        self.axis = numbers(path, axis, "xyz", 3) if axis is not None else [1.0, 0.0, 0.0]
        self.axis_line = axis.line if axis is not None else e.line
        self.mimic = one_child(path, e, "mimic")
        self.lower = self.upper = None
        limit = one_child(path, e, "limit")
        if limit is not None:
            self.lower = number(path, limit, "lower", 0.0)
            self.upper = number(path, limit, "upper", 0.0)
            self.limit_line = limit.line
            self.limit_bounds_given = "lower" in limit.attrs or "upper" in limit.attrs

    def moves(self):
        return self.type in ("revolute", "continuous", "prismatic")

    def motion(self, q):
        """The joint frame to the child link at joint value q (rad or m)."""
        if self.type in ("revolute", "continuous"):
            return (rot_axis(self.axis, q), [0.0, 0.0, 0.0])
        if self.type == "prismatic":
            return translation(scale(self.axis, q))
        return IDENTITY


def attribute(path, e, name):
    v = e.attrs.get(name)
    if v is None or not v.strip():
        raise InputError(f"{path}:{e.line}: expected a '{name}' attribute on <{e.tag}>, found none")
    return v.strip()


def link_of(path, joint, tag):
    found = joint.find(tag)
    if len(found) != 1:
        raise InputError(f"{path}:{joint.line}: expected one <{tag} link=\"...\"/> in joint '{joint.attrs.get('name', '')}', "
                         f"found {len(found)}")
    return attribute(path, found[0], "link")


def one_child(path, e, tag):
    found = e.find(tag)
    if len(found) > 1:
        raise InputError(f"{path}:{found[1].line}: expected at most one <{tag}> in <{e.tag}>, found {len(found)}")
    return found[0] if found else None


# A plain decimal number, as evoik's robot files and flags take them: optional sign, ASCII digits, an optional
# fraction and exponent. Python's float() alone also reads 1_0 (as 10), other scripts' digits ("\u0661" as 1),
# inf, nan and infinity.
DECIMAL = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


def xacro_problem(path, e, name, text):
    """The error for a xacro expression (${...}, $(arg ...)) in an attribute: the file was not expanded."""
    return InputError(f"{path}:{e.line}: expected finite numbers in {name}=\"...\" of <{e.tag}>, found '{text}' (a xacro "
                      f"property: expand the file with xacro first)")


def underflows(text, v):
    """Whether a decimal `text` that is not 0 read as 0 (1e-400): not the number written, as evoik refuses it."""
    return v == 0 and re.search(r"[1-9]", re.split(r"[eE]", text)[0]) is not None


def parse_number(path, e, name, text):
    v = float(text) if DECIMAL.fullmatch(text) else math.nan  # (1e400 reads as inf: not finite either)
    if not math.isfinite(v):
        if "${" in text or "$(" in text:
            raise xacro_problem(path, e, name, text)
        raise InputError(f"{path}:{e.line}: expected finite numbers in {name}=\"...\" of <{e.tag}>, found '{text}'")
    if underflows(text, v):
        raise InputError(f"{path}:{e.line}: expected numbers a double holds in {name}=\"...\" of <{e.tag}>, found '{text}', "
                         "which underflows a double to 0 (write 0 for zero)")
    return v


def numbers(path, e, name, count):
    text = e.attrs.get(name)
    if text is None:
        return [0.0] * count
    if "${" in text or "$(" in text:  # ($(arg x) holds a space: before the count)
        raise xacro_problem(path, e, name, text)
    words = text.split()
    if len(words) != count:
        raise InputError(f"{path}:{e.line}: expected {count} numbers in {name}=\"...\" of <{e.tag}>, found {len(words)}")
    return [parse_number(path, e, name, w) for w in words]


def number(path, e, name, default):
    text = e.attrs.get(name)
    return default if text is None else parse_number(path, e, name, text.strip())


class Chain:
    """The joints from a base link to a tip link, in order, with what the file says of each."""

    def __init__(self, path, robot, base=None, tip=None):
        self.path = path
        self.robot_name = robot.attrs.get("name", "").strip()
        self.robot_line = robot.line
        links = {}
        for e in robot.find("link"):
            name = attribute(path, e, "name")
            if name in links:
                raise InputError(f"{path}:{e.line}: expected link names to be unique, found '{name}' again")
            links[name] = e
        by_child, children, joint_names = {}, {name: [] for name in links}, set()
        for e in robot.find("joint"):
            j = Joint(path, e)
            if j.name in joint_names:
                raise InputError(f"{path}:{e.line}: expected joint names to be unique, found '{j.name}' again")
            joint_names.add(j.name)
            if j.parent == j.child:
                raise InputError(f"{path}:{e.line}: expected joint '{j.name}' to join two links, found '{j.parent}' as "
                                 f"its parent and child")
            for role, link in (("parent", j.parent), ("child", j.child)):
                if link not in links:
                    raise InputError(f"{path}:{e.line}: expected joint '{j.name}''s {role} to be a link of the robot, found '{link}'")
            if j.child in by_child:
                raise InputError(f"{path}:{e.line}: expected one joint per child link (a tree), found a second parent for '{j.child}'")
            by_child[j.child] = j
            children[j.parent].append(j.child)
        if not links:
            raise InputError(f"{path}:{robot.line}: expected <link> elements in <robot>, found none")
        roots = [n for n in links if n not in by_child]
        if len(roots) != 1:
            raise InputError(f"{path}:{robot.line}: expected one root link (a tree), found {len(roots)}" +
                             (": " + ", ".join(roots) if roots else " (the joints form a loop)"))
        reached, todo = {roots[0]}, [roots[0]]
        while todo:
            for c in children[todo.pop()]:
                reached.add(c)
                todo.append(c)
        for n in links:  # a link the root does not reach hangs on a loop of joints
            if n not in reached:
                raise InputError(f"{path}:{by_child[n].line}: expected the joints to form a tree, found joint "
                                 f"'{by_child[n].name}' on a loop of joints that the root '{roots[0]}' does not reach")
        self.base = base if base is not None else roots[0]
        if self.base not in links:
            raise InputError(f"{path}: --base: expected a link of the robot, found '{self.base}'")
        if tip is None and not children[self.base]:  # (it said "expected a moving joint between 'b' and 'b'")
            raise InputError(f"{path}: --base: expected a link with joints below it, found '{self.base}', a leaf")
        if tip is None:
            leaves, todo = [], [self.base]
            while todo:
                n = todo.pop()
                if not children[n]:
                    leaves.append(n)
                todo.extend(reversed(children[n]))
            if len(leaves) != 1:
                raise InputError(f"{path}: --tip: expected the link the chain ends at; the tree under '{self.base}' has "
                                 f"{len(leaves)} leaves: {', '.join(leaves)}")
            tip = leaves[0]
        if tip not in links:
            below = list(links)  # (in the file's order)
            listed = ", ".join(below[:30]) + (f", and {len(below) - 30} more" if len(below) > 30 else "")
            raise InputError(f"{path}: --tip: expected a link of the robot ({listed}), found '{tip}'")
        self.tip = tip
        chain, n = [], tip
        while n != self.base:
            if n not in by_child:
                raise InputError(f"{path}: --tip: expected a link below --base '{self.base}', found '{tip}', which is not")
            chain.append(by_child[n])
            n = by_child[n].parent
        self.joints = list(reversed(chain))  # every joint from base to tip, fixed ones included
        self.moving = [j for j in self.joints if j.moves()]
        for j in self.joints:
            if j.type in ("floating", "planar"):
                raise InputError(f"{path}:{j.line}: expected revolute, continuous, prismatic or fixed joints along the chain, "
                                 f"found joint '{j.name}' of type {j.type}" +
                                 (f" (a mobile base's: --base '{j.child}' starts the chain past it)" if j is self.joints[0] else ""))
            if j.mimic is not None and j.moves():
                raise InputError(f"{path}:{j.mimic.line}: expected independent joints along the chain, found joint '{j.name}' "
                                 f"mimicking another (<mimic>)")
            if j.moves():
                if norm(j.axis) < 1e-9:
                    raise InputError(f"{path}:{j.axis_line}: expected a non-zero axis for joint '{j.name}', found {j.axis}")
                j.axis = unit(j.axis)
            if j.type in ("revolute", "prismatic"):
                if j.lower is None:
                    raise InputError(f"{path}:{j.line}: expected a <limit lower=\"...\" upper=\"...\"/> for {j.type} joint "
                                     f"'{j.name}', found none")
                if not j.lower < j.upper and not j.limit_bounds_given:
                    raise InputError(f"{path}:{j.limit_line}: expected lower=\"...\" and upper=\"...\" in the <limit> of {j.type} "
                                     f"joint '{j.name}' (URDF's defaults, 0 and 0, are no range), found neither")
                if not j.lower < j.upper:
                    raise InputError(f"{path}:{j.limit_line}: expected lower < upper for joint '{j.name}', found lower {j.lower} "
                                     f">= upper {j.upper}")
        if not self.moving:
            raise InputError(f"{path}: expected a moving joint between '{self.base}' and '{self.tip}', found none")
        if len(self.moving) > MAX_JOINTS:
            raise InputError(f"{path}: expected at most {MAX_JOINTS} moving joints between '{self.base}' and '{self.tip}', "
                             f"found {len(self.moving)}")

    def fk(self, q):
        """The tip link's frame in the base link's at the moving joints' values q (rad, m): the URDF's own product."""
        T, k = IDENTITY, 0
        for j in self.joints:
            T = compose(T, j.origin)
            if j.moves():
                T = compose(T, j.motion(q[k]))
                k += 1
        return T

    def axes(self):
        """At the zero configuration: per moving joint, (a point on its axis, its direction), base-link frame."""
        T, out = IDENTITY, []
        for j in self.joints:
            T = compose(T, j.origin)
            if j.moves():
                out.append((T[1], mat_vec(T[0], j.axis)))
        return out


# --- the D-H table ------------------------------------------------------------------

MEET = 1e-12  # metres: axes nearer than this meet
PARALLEL = 1e-9  # radians: axes within this angle are parallel (a common normal through the previous origin); --parallel-within
MAX_LENGTH = 1e6  # metres: evoik's kMaxLength, the largest length a robot file holds
MAX_FILE_BYTES = 1 << 20  # evoik's kMaxRobotFileBytes, the largest robot file it reads
MAX_URDF_BYTES = 64 << 20  # a URDF read: meshes are files of their own, and the largest robots' URDFs are a few MB
MAX_ANGLE = 1e6  # radians: evoik's kMaxAngle


def perpendicular_part(v, z):
    return sub(v, scale(z, dot(v, z)))


def signed_angle(a, b, axis):
    """The angle turning unit vector a onto b about the axis (both normal to it)."""
    return math.atan2(dot(cross(a, b), axis), dot(a, b))


def dh_table(chain, parallel=PARALLEL):
    """(rows [(a, alpha, d, theta)], T_base_0, T_n_tip, the largest angle between axes taken as parallel)
    for the standard convention, SI units.

    Frame i-1's z axis is joint i's axis; frame i's x axis lies along the common
    normal of axes i and i+1, from axis i to axis i+1 (across the two axes
    where they meet; along frame i-1's x where they coincide); frame i's origin
    is where that normal meets axis i+1 (for parallel axes the normal is taken
    through frame i-1's origin). Frame 0 sits on the first axis at its point
    nearest the base link's origin, its x axis the base link's x made normal to
    the axis (its y where the x is within 30 degrees of the axis, or of its
    opposite); frame n keeps frame n-1's z axis, and its x points at the
    tip link's origin where it can."""
    axes = chain.axes()
    tip = chain.fk([0.0] * len(axes))
    p1, z0 = axes[0]
    o0 = sub(p1, scale(z0, dot(p1, z0)))  # the point of the first axis nearest the base origin
    # the base's x made normal to the axis where it is more than 30 degrees off it, else its y: near the axis the
    # difference cancels (an axis 1e-5 rad off the base's x, a rounded 1.5708 in an rpy, once left frame 0 a few
    # 1e-11 rad from orthonormal, 1e-9 m at 40 m, and the check refused the file as a bug)
    x0 = perpendicular_part([1.0, 0.0, 0.0], z0)
    if norm(x0) < 0.5:
        x0 = perpendicular_part([0.0, 1.0, 0.0], z0)
    x0 = unit(x0)
    base = (from_columns(x0, cross(z0, x0), z0), o0)
    frame, rows, snapped = base, [], 0.0
    n = len(axes)
    for i in range(n):
        R, o = frame
        x, z = column(R, 0), column(R, 2)
        if i + 1 < n:
            p, u = axes[i + 1]
            c = cross(z, u)
            if norm(c) > parallel:  # skew or intersecting: the common normal
                w = sub(p, o)
                # the closest points o + t z and p + s u, from cross products (1 - (z.u)^2 would lose the
                # digits of nearly parallel axes); the normal is along z x u, which way the gap says
                cc = dot(c, c)
                t = dot(cross(w, u), c) / cc
                s = dot(cross(w, z), c) / cc
                gap = sub(add(p, scale(u, s)), add(o, scale(z, t)))
                normal = unit(c)
                a = dot(gap, normal)
                xn = normal if a >= 0 or abs(a) <= MEET else scale(normal, -1.0)
                zn, d, a = u, t, abs(a) if abs(a) > MEET else 0.0
            else:  # parallel (within `parallel`): the normal through o
                snapped = max(snapped, norm(c))
                gap = perpendicular_part(sub(p, o), z)
                xn = unit(gap) if norm(gap) > MEET else x
                zn, d, a = u, 0.0, dot(gap, xn)
        else:  # the last frame: z along the last axis, origin nearest the tip, x towards it
            w = sub(tip[1], o)
            d = dot(w, z)
            gap = perpendicular_part(w, z)
            if norm(gap) > 1e-9:
                xn = unit(gap)
            else:
                xn = perpendicular_part(column(tip[0], 0), z)
                xn = unit(xn) if norm(xn) > 1e-6 else x
            zn, a = z, 0.0
        theta = signed_angle(x, xn, z)
        alpha = signed_angle(z, zn, xn)
        rows.append([a, alpha, d, theta])
        frame = compose(frame, dh_standard(a, alpha, d, theta))  # the frame as the table gives it, not as constructed
    tool = compose(inverse(frame), tip)
    return rows, base, tool, snapped


# --- writing ------------------------------------------------------------------------

def clean(v, exact=False):
    """v as written: 15 significant digits (90, not 90.00000000000001), or with `exact` all of its digits
    (where a common normal lies far out, the last digits of an angle move the tool by its lever); no -0;
    without `exact`, rounding noise below 1e-12 as 0."""
    if exact:
        return repr(v + 0.0)  # (-0.0 + 0.0 is 0.0)
    return "0" if abs(v) < 1e-12 else "%.15g" % v


def limit_text(v, k, exact, upper):
    """A limit v (SI) in a unit of 1/k SI, as clean() writes it, but never past v as evoik reads it back (the
    text times the unit in SI): a limit rounded outward would let evoik return joints a hair past the URDF's,
    which a bounds check without a margin refuses. The digits that keep it within, else the nearest double
    inside."""
    per = 1.0 if k == 1.0 else (1e-3 if k == 1000.0 else math.pi / 180.0)  # (evoik's metres and radians per unit)
    inside = (lambda t: float(t) * per <= v) if upper else (lambda t: float(t) * per >= v)
    for text in (clean(v * k, exact), repr(v * k + 0.0)):
        if inside(text):
            return text
    x = v * k
    while not inside(repr(x)):
        x = math.nextafter(x, -math.inf if upper else math.inf)
    return repr(x + 0.0)


def transform_text(T, L, A, exact):
    a, b, c = zyx_angles(T[0])
    xyz = ", ".join(clean(v * L, exact) for v in T[1])
    zyx = ", ".join(clean(v * A, exact) for v in (a, b, c))
    return "{xyz: [" + xyz + "], zyx: [" + zyx + "]}"


def is_identity(T):
    d = pose_distance(T, IDENTITY)
    return d[0] < 1e-12 and d[1] < 1e-12


def is_control(ch):
    """What evoik refuses in a name (host/src/errors.cpp, is_control): C0, DEL and C1 controls, the byte order
    mark, the zero-width space, the direction marks (U+200E, U+200F, U+061C), embeddings, overrides and isolates (a name with U+202E shows
    reversed), the line and paragraph separators, the word joiner and its kin; not U+200C and U+200D, which
    Persian spelling and emoji sequences need. (The converter refused fewer, and wrote files evoik refused.)"""
    o = ord(ch)
    return (o < 0x20 or 0x7F <= o < 0xA0 or o in (0xFEFF, 0x200B, 0x200E, 0x200F, 0x061C) or 0x2028 <= o <= 0x202E
            or 0x2060 <= o <= 0x2069)


def printable(s):
    """s for a YAML comment: control characters (a newline would end the comment) and text that is not
    UTF-8 (bytes of a command line that Python keeps as surrogates) as '?'."""
    return "".join("?" if is_control(ch) or 0xD800 <= ord(ch) <= 0xDFFF else ch for ch in s)


def name_problem(name):
    """Why evoik would refuse the robot name, or None."""
    if not name:
        return "expected a non-empty name, found none"
    try:
        name.encode("utf-8")
    except UnicodeEncodeError:
        return f"expected a UTF-8 name, found {ascii(name)}"
    if any(is_control(ch) for ch in name):
        return f"expected a name without control characters, found {json.dumps(name)}"
    if not name.strip(" \t"):
        return f"expected a name of more than blanks, found {json.dumps(name)}"
    return None


def chain_size(chain):
    """The chain's extent at its zero configuration (m): the farthest joint origin or tip from the base."""
    return max([norm(p) for p, _ in chain.axes()] + [norm(chain.fk([0.0] * len(chain.moving))[1]), 1e-3])


def far_offsets(chain, rows, base, tool):
    """Rows whose a or d lies far beyond the chain's own size: two nearly parallel axes, whose common
    normal lies far away. Exact in double, but float kernels (OpenCL) lose digits to it. Beyond the
    lengths a robot file holds (MAX_LENGTH), bad input: naming --parallel-within where nearly parallel
    axes put it there."""
    size = chain_size(chain)
    axes = chain.axes()
    far = []
    for i, (a, _, d, _) in enumerate(rows):
        v = max(abs(a), abs(d))
        if v > MAX_LENGTH:
            if i + 1 < len(rows) and norm(cross(axes[i][1], axes[i + 1][1])) < 1e-3:
                raise InputError(f"{chain.path}: expected a D-H table within {MAX_LENGTH:g} m, found joints "
                                 f"'{chain.moving[i].name}' and '{chain.moving[i + 1].name}' with axes so nearly parallel "
                                 f"that their common normal lies {v:.3g} m away; give --parallel-within RAD to take such "
                                 f"axes as parallel")
            raise InputError(f"{chain.path}: expected a chain within {MAX_LENGTH:g} m (the lengths a robot file holds), "
                             f"found D-H row {i + 1} ('{chain.moving[i].name}') with {'a' if abs(a) >= abs(d) else 'd'} = "
                             f"{v:.10g} m")
        if v > 100.0 * size:
            far.append(i)
    for T, what in ((base, f"frame 0 (the base) from '{chain.base}''s origin"), (tool, f"'{chain.tip}' from the last D-H frame")):
        v = max(abs(x) for x in T[1])
        if v > MAX_LENGTH:
            raise InputError(f"{chain.path}: expected a chain within {MAX_LENGTH:g} m (the lengths a robot file holds), "
                             f"found {what} {v:.10g} m out")
    return far


def robot_file(chain, path, name, length, angle, parallel=PARALLEL):
    """The robot file's text and the rows far out (far_offsets)."""
    rows, base, tool, snapped = dh_table(chain, parallel)
    far = far_offsets(chain, rows, base, tool)
    exact = bool(far)
    L = 1000.0 if length == "mm" else 1.0
    A = 180.0 / math.pi if angle == "deg" else 1.0
    lines = [
        f"# {name}: converted from a URDF by evoik's host/tools/urdf_to_evoik.py",
        printable(f"# source: {os.path.basename(path)}, chain '{chain.base}' -> '{chain.tip}'"
                  + (f" (robot '{chain.robot_name}')" if chain.robot_name else "")),
        "# joint values are the URDF's (its zero configuration, its directions); base is the D-H frame 0 in",
        printable(f"# '{chain.base}''s frame, tool is '{chain.tip}''s frame in the last D-H frame"),
    ]
    fixed = [j.name for j in chain.joints if not j.moves()]
    if fixed:
        lines.append(printable("# fixed joints folded in: " + ", ".join(fixed)))
    lines += [f"name: {json.dumps(name, ensure_ascii=False)}", "convention: standard",
              f"units: {{length: {length}, angle: {angle}}}", "joints:"]
    home, notes = [], []
    for j, (a, alpha, d, theta) in zip(chain.moving, rows):
        kind = "prismatic" if j.type == "prismatic" else "revolute"
        k = L if kind == "prismatic" else A
        text = (f"  - {{type: {kind}, a: {clean(a * L, exact)}, alpha: {clean(alpha * A, exact)}, d: {clean(d * L, exact)}, "
                f"theta: {clean(theta * A, exact)}")
        h = 0.0
        if j.type != "continuous":
            bound = MAX_LENGTH if kind == "prismatic" else MAX_ANGLE
            if max(abs(j.lower), abs(j.upper)) > bound:
                raise InputError(f"{path}:{j.limit_line}: expected limits within {bound:g} {'m' if kind == 'prismatic' else 'rad'} "
                                 f"for joint '{j.name}' (what a robot file holds), found [{j.lower}, {j.upper}]")
            lo, hi = limit_text(j.lower, k, exact, False), limit_text(j.upper, k, exact, True)
            if not float(lo) < float(hi):
                raise InputError(f"{path}:{j.limit_line}: expected limits for joint '{j.name}' that differ in 15 significant "
                                 f"digits, found [{j.lower!r}, {j.upper!r}]")
            text += f", min: {lo}, max: {hi}"
            if not j.lower <= 0.0 <= j.upper:
                h = 0.5 * (j.lower + j.upper)
                notes.append(j.name)
        lines.append(text + printable(f"}}   # {j.name} ({j.type})"))
        home.append(clean(h * k, exact))
    if notes:
        lines.append(printable("# home: the URDF's zero lies outside these joints' limits, so home is their midpoint: " + ", ".join(notes)))
    lines.append("home: [" + ", ".join(home) + "]")
    lines.append("tool: " + transform_text(tool, L, A, exact))
    if not is_identity(base):
        lines.append("base: " + transform_text(base, L, A, exact))
    return "\n".join(lines) + "\n", far, snapped


def written_chain(text):
    """The chain the robot file text describes, read back from its numbers (standard D-H, base, tool): for the check."""
    L = A = 1.0
    rows, base, tool, kinds = [], IDENTITY, IDENTITY, []

    def values(s):
        return [float(v) for v in s[s.index("[") + 1:s.index("]")].split(",")]

    def transform(s):
        xyz = values(s[s.index("xyz:"):])
        a, b, c = values(s[s.index("zyx:"):])
        return (mat_mul(rot_z(a * A), mat_mul(rot_y(b * A), rot_x(c * A))), scale(xyz, L))

    for line in text.split("\n"):  # (not splitlines, which would also split at separators a name may hold)
        if line.startswith("units:"):
            L = 1e-3 if "length: mm" in line else 1.0
            A = math.pi / 180.0 if "angle: deg" in line else 1.0
        elif line.startswith("  - {type:"):
            fields = dict(f.split(": ") for f in line[line.index("{") + 1:line.index("}")].split(", "))
            kinds.append(fields["type"])
            rows.append([float(fields["a"]) * L, float(fields["alpha"]) * A, float(fields["d"]) * L, float(fields["theta"]) * A])
        elif line.startswith("tool:"):
            tool = transform(line)
        elif line.startswith("base:"):
            base = transform(line)
    return rows, kinds, base, tool


def written_fk(written, q):
    rows, kinds, base, tool = written
    T = base
    for (a, alpha, d, theta), kind, v in zip(rows, kinds, q):
        T = compose(T, dh_standard(a, alpha, d + v, theta) if kind == "prismatic" else dh_standard(a, alpha, d, theta + v))
    return compose(T, tool)


CHECK_SAMPLES = 65  # joint vectors check() compares: zero and 64 random


def check(chain, text, samples=CHECK_SAMPLES - 1):
    """The worst (m, rad) gap between the URDF's FK and the written chain's, and where: zero and random joints."""
    written = written_chain(text)
    rng = random.Random(1)
    worst = (0.0, 0.0, None)
    for k in range(samples + 1):
        q = []
        for j in chain.moving:
            lo, hi = (-math.pi, math.pi) if j.type == "continuous" else (j.lower, j.upper)
            q.append(0.0 if k == 0 else rng.uniform(max(lo, -1e3), min(hi, 1e3)))
        dp, da = pose_distance(chain.fk(q), written_fk(written, q))
        if dp > worst[0] or da > worst[1]:
            worst = (max(dp, worst[0]), max(da, worst[1]), q)
    return worst


class Arguments(argparse.ArgumentParser):
    """argparse, with a bad flag as one line and exit 2, as every other bad input."""

    def error(self, message):
        print(printable(f"urdf_to_evoik: {message} (see --help)"), file=sys.stderr)
        sys.exit(2)


def own_descriptor(path):
    """The descriptor that an alias of one names, as evoik's own outputs take them: /dev/stdin, /dev/stdout,
    /dev/stderr, /dev/fd/N, /proc/self/fd/N (also /proc/thread-self/fd/N, and /proc/PID/fd/N or
    /proc/PID/task/TID/fd/N with this process's PID) give N; -1 for any other path. Such a path names whatever
    the descriptor is (a terminal, a pipe, or the file the shell redirected into, `>> x.yaml` appending)."""
    parts = os.path.normpath(os.path.abspath(path)).split("/")[1:]

    def number(s):
        return int(s) if s.isascii() and s.isdigit() and len(s) <= 9 else -1

    def fd_at(i):  # "fd", N as the last two parts from i
        return number(parts[i + 1]) if len(parts) == i + 2 and parts[i] == "fd" else -1

    if len(parts) == 2 and parts[0] == "dev" and parts[1] in ("stdin", "stdout", "stderr"):
        return ("stdin", "stdout", "stderr").index(parts[1])
    if len(parts) >= 2 and parts[0] == "dev":
        return fd_at(1)
    if len(parts) < 3 or parts[0] != "proc" or not (parts[1] in ("self", "thread-self") or number(parts[1]) == os.getpid()):
        return -1
    if len(parts) == 6 and parts[2] == "task" and number(parts[3]) >= 0:
        return fd_at(4)
    return fd_at(2)


def write_file(path, text):
    """text into path. A descriptor's alias (/dev/stdout, /dev/fd/N; also at a symbolic link's end) is written
    through the descriptor, in place; a regular file (new, or replaced: it keeps its permissions; a symbolic
    link keeps pointing at it) through a temporary file beside it, renamed into place, so that no partial file
    is left; anything else (a FIFO, /dev/null) is written in place, as evoik's own outputs are."""
    link, fd = path, own_descriptor(path)
    for _ in range(40):
        if fd >= 0 or not os.path.islink(link):
            break
        link = os.path.join(os.path.dirname(link), os.readlink(link))  # (an absolute link replaces the folder)
        fd = own_descriptor(link)
    if fd >= 0:
        import fcntl
        if fcntl.fcntl(fd, fcntl.F_GETFL) & os.O_ACCMODE == os.O_RDONLY:  # (a closed descriptor: OSError EBADF)
            raise OSError(errno.EBADF, "a descriptor open for reading only")
        data = text.encode("utf-8")
        while data:
            data = data[os.write(fd, data):]
        return
    target = os.path.realpath(path)
    try:
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise IsADirectoryError(errno.EISDIR, "a folder")
    if st is not None and not stat.S_ISREG(st.st_mode):
        with open(target, "w", encoding="utf-8") as f:
            f.write(text)
        return
    fd, tmp = tempfile.mkstemp(prefix=".urdf_to_evoik-", dir=os.path.dirname(target))
    try:
        if st is not None:
            mode = stat.S_IMODE(st.st_mode)
        else:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.fchmod(fd, mode)
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def main(argv=None):
    p = Arguments(description="An evoik robot file (standard D-H table, base, tool) from a URDF chain.")
    p.add_argument("urdf", help="the URDF file (plain XML: expand xacro files first, e.g. with `xacro`)")
    p.add_argument("--base", help="the link the chain starts at (default: the root link)")
    p.add_argument("--tip", help="the link the chain ends at (default: the one leaf under --base)")
    p.add_argument("--name", help="the robot's name in the file (default: the URDF's robot name)")
    p.add_argument("--length", choices=["m", "mm"], default="m", help="the file's length unit (default m)")
    p.add_argument("--angle", choices=["deg", "rad"], default="deg", help="the file's angle unit (default deg)")
    p.add_argument("--out", default="-", help="the robot file to write, or - for standard output (default)")
    def decimal(text):  # as the file's numbers: float() alone also takes 1_0, other scripts' digits, inf and nan
        if not DECIMAL.fullmatch(text.strip()):
            raise argparse.ArgumentTypeError(f"expected a decimal number, found '{text}'")
        if underflows(text.strip(), float(text)):
            raise argparse.ArgumentTypeError(f"expected a decimal number, found '{text}', which underflows a double to 0 (write 0 for zero)")
        return float(text)

    p.add_argument("--parallel-within", type=decimal, default=PARALLEL, metavar="RAD",
                   help="axes within this angle are taken as parallel (default 1e-9 rad); the FK check then allows "
                        "10 n A rad and 10 n A L m more, for n joints, A the largest angle taken so and L the chain's size")
    args = p.parse_args(argv)
    if args.out == "":  # (open('') said "no such file or directory", and a folder was blamed)
        print("urdf_to_evoik: --out: expected a file name (or - for standard output), found ''", file=sys.stderr)
        return 2
    try:
        chain = Chain(args.urdf, read_xml(args.urdf), args.base, args.tip)
        if args.name is not None:
            name, where = args.name, f"{args.urdf}: --name: "
        else:
            name = chain.robot_name or os.path.splitext(os.path.basename(args.urdf))[0]
            where = f"{args.urdf}:{chain.robot_line}: the robot's name: " if chain.robot_name else f"{args.urdf}: the file's name: "
        why = name_problem(name)
        if why:
            raise InputError(where + why + ("" if args.name is not None else "; give --name"))
        if not (math.isfinite(args.parallel_within) and 0 <= args.parallel_within <= 0.1):
            raise InputError(f"{args.urdf}: --parallel-within: expected an angle in [0, 0.1] rad, found {args.parallel_within}")
        text, far, snapped = robot_file(chain, args.urdf, name, args.length, args.angle, args.parallel_within)
    except InputError as e:
        print(f"urdf_to_evoik: {printable(str(e))}", file=sys.stderr)  # one line, whatever the names hold
        return 2
    dp, da, q = check(chain, text)
    # axes taken as parallel turn the chain by up to the angle between them, at each such joint
    slack = 10 * snapped * len(chain.moving)
    if dp > CHECK_TOLERANCE + slack * chain_size(chain) or da > CHECK_TOLERANCE + slack:
        print(f"urdf_to_evoik: internal error: the D-H chain misses the URDF's FK by {dp:.3g} m / {da:.3g} rad at joints "
              f"{q} (a bug: please report it with the URDF)", file=sys.stderr)
        return 4
    if snapped > PARALLEL:
        # the table is the URDF's with those axes made parallel: say by how much it misses, in the file too (the
        # stderr summary alone gave it, and the check's slack would pass far more)
        gap = f"{dp:.3g} m / {da:.3g} rad"
        print(f"urdf_to_evoik: warning: --parallel-within took axes up to {snapped:.3g} rad apart as parallel: the table "
              f"approximates the URDF, whose FK it misses by up to {gap} over {CHECK_SAMPLES} joint vectors (solves reach the "
              f"table's poses within the tolerances, the URDF's within that more)", file=sys.stderr)
        first, rest = text.split("\n", 1)
        text = (first + "\n" + f"# approximate: --parallel-within {args.parallel_within:g} took axes up to {snapped:.3g} rad apart as "
                f"parallel; the URDF's FK is missed by up to {gap}\n" + rest)
    size = len(text.encode("utf-8"))
    if size > MAX_FILE_BYTES:  # (a name of 2,000,000 characters, written three times: evoik reads at most 1 MiB)
        # (the names written into it make it so; the longest line says which, whatever holds it: it named the robot's
        # name where a fixed joint's was to blame)
        longest = max(text.split("\n"), key=len)
        print(printable(f"urdf_to_evoik: {args.urdf}: expected a robot file of at most 1 MiB, as evoik reads, found {size} bytes "
                        f"(its longest line, of {len(longest)} characters, is '{longest[:30]}...{longest[-30:]}': a name that long)"), file=sys.stderr)
        return 2
    for i in far:
        if i + 1 < len(chain.moving):
            print(f"urdf_to_evoik: warning: joints {i + 1} and {i + 2} ('{printable(chain.moving[i].name)}', "
                  f"'{printable(chain.moving[i + 1].name)}') have nearly parallel axes: D-H row {i + 1}'s common normal "
                  f"lies far out (the FK exact in double, but solves converge less often: 6 of 8 reachable targets on one such "
                  f"chain at 1 mm; the float kernels, --backend opencl, lose precision to it; --parallel-within RAD takes such "
                  f"axes as parallel)", file=sys.stderr)
        elif i - 1 not in far:  # (where the row before is far out, its warning says why)
            print(f"urdf_to_evoik: warning: '{printable(chain.tip)}' lies far along the last joint's axis: D-H row {i + 1}'s "
                  f"d is far beyond the chain's size (the float kernels, --backend opencl, lose precision to it)", file=sys.stderr)
    try:
        if args.out == "-":
            if sys.stdout is None:  # started with standard output closed
                print("urdf_to_evoik: standard output: expected an open file, found it closed", file=sys.stderr)
                return 2
            sys.stdout.write(text)
            sys.stdout.flush()
            return 0
        write_file(args.out, text)
    except BrokenPipeError:
        where = "standard output" if args.out == "-" else printable(args.out)
        sys.stderr.write(f"urdf_to_evoik: {where}: expected an open pipe, found it closed\n")
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # so that Python's own flush at exit is quiet
        return 2
    except OSError as e:
        print(printable(f"urdf_to_evoik: {args.out}: expected a writable file, found {(e.strerror or str(e)).lower()}"), file=sys.stderr)
        return 2
    print(printable(f"urdf_to_evoik: {args.out}: {len(chain.moving)} joint{'' if len(chain.moving) == 1 else 's'} ('{chain.base}' -> '{chain.tip}'), "
                    f"the URDF's FK matched within {dp:.1g} m / {da:.1g} rad"), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
