#!/usr/bin/env python3
"""Writes examples/robots/hrp2c.urdf and tests/data/robots/biped.urdf.

Both models are written by the mcmotion authors (approximate public figures, not any
manufacturer's data). Every link's mass sits at the centre of its single box or cylinder
primitive and its rotational inertia is that of the solid primitive, so inertias are
positive definite and satisfy the triangle inequality by construction. All joint origins
have rpy = 0, so at q = 0 every link frame is parallel to the world frame.

Usage (from the repository root): python3 examples/robots/generate.py
It also prints a summary (total mass, CoM, heights, densities) used in the README.
"""

import math
import os
import sys

DEG = math.pi / 180.0
ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def fmt(x):
    s = "%.9g" % x
    return "0" if s == "-0" else s


def vec(v):
    return " ".join(fmt(x) for x in v)


class Robot:
    def __init__(self, name, root):
        self.name = name
        self.root = root
        self.links = {}  # name -> dict
        self.order = []  # document order of links
        self.joints = []  # dicts in document order
        self.add_link(root, None)

    def add_link(self, name, shape, mass=0.0, xyz=(0, 0, 0)):
        """shape: ("box", (sx, sy, sz)) or ("cyl", radius, length, axis 'x'|'y'|'z')."""
        self.links[name] = {"shape": shape, "mass": mass, "xyz": xyz}
        self.order.append(name)

    def set_root(self, shape, mass, xyz):
        self.links[self.root].update(shape=shape, mass=mass, xyz=xyz)

    def joint(self, name, kind, parent, child, xyz, axis=None, limit=None):
        self.joints.append(
            {"name": name, "type": kind, "parent": parent, "child": child, "xyz": xyz,
             "axis": axis, "limit": limit}
        )

    # --- mass properties ---------------------------------------------------------------
    @staticmethod
    def inertia(shape, m):
        if shape[0] == "box":
            a, b, c = shape[1]
            return (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)
        _, r, h, ax = shape
        radial = m * (3 * r * r + h * h) / 12
        along = m * r * r / 2
        return {"x": (along, radial, radial), "y": (radial, along, radial),
                "z": (radial, radial, along)}[ax]

    @staticmethod
    def volume(shape):
        if shape[0] == "box":
            a, b, c = shape[1]
            return a * b * c
        _, r, h, _ = shape
        return math.pi * r * r * h

    def world_origins(self):
        """Link origins in the root frame at q = 0 (all joint rotations are identity)."""
        pos = {self.root: (0.0, 0.0, 0.0)}
        for j in self.joints:
            p = pos[j["parent"]]
            pos[j["child"]] = tuple(p[i] + j["xyz"][i] for i in range(3))
        return pos

    # --- output ---------------------------------------------------------------------------
    def geometry(self, shape):
        if shape[0] == "box":
            return '<box size="%s"/>' % vec(shape[1]), (0, 0, 0)
        _, r, h, ax = shape
        rpy = {"x": (0, math.pi / 2, 0), "y": (math.pi / 2, 0, 0), "z": (0, 0, 0)}[ax]
        return '<cylinder radius="%s" length="%s"/>' % (fmt(r), fmt(h)), rpy

    def urdf(self, header):
        out = ['<?xml version="1.0"?>', header, '<robot name="%s">' % self.name]
        children = {}
        for j in self.joints:
            children.setdefault(j["parent"], []).append(j)

        def link_xml(name):
            lk = self.links[name]
            out.append('  <link name="%s">' % name)
            if lk["mass"] > 0:
                ixx, iyy, izz = self.inertia(lk["shape"], lk["mass"])
                out.append("    <inertial>")
                out.append('      <origin xyz="%s" rpy="0 0 0"/>' % vec(lk["xyz"]))
                out.append('      <mass value="%s"/>' % fmt(lk["mass"]))
                out.append(
                    '      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>'
                    % (fmt(ixx), fmt(iyy), fmt(izz))
                )
                out.append("    </inertial>")
            geom, rpy = self.geometry(lk["shape"])
            out.append("    <visual>")
            out.append('      <origin xyz="%s" rpy="%s"/>' % (vec(lk["xyz"]), vec(rpy)))
            out.append("      <geometry>%s</geometry>" % geom)
            out.append("    </visual>")
            out.append("  </link>")

        # Links and joints interleaved in depth-first order, so the file reads top-down.
        def walk(name):
            link_xml(name)
            for j in children.get(name, []):
                out.append('  <joint name="%s" type="%s">' % (j["name"], j["type"]))
                out.append('    <parent link="%s"/>' % j["parent"])
                out.append('    <child link="%s"/>' % j["child"])
                out.append('    <origin xyz="%s" rpy="0 0 0"/>' % vec(j["xyz"]))
                if j["axis"] is not None:
                    out.append('    <axis xyz="%s"/>' % vec(j["axis"]))
                if j["limit"] is not None:
                    lo, hi, vel, eff = j["limit"]
                    out.append(
                        '    <limit lower="%s" upper="%s" velocity="%s" effort="%s"/>'
                        % (fmt(lo), fmt(hi), fmt(vel), fmt(eff))
                    )
                out.append("  </joint>")
                walk(j["child"])

        walk(self.root)
        out.append("</robot>")
        return "\n".join(out) + "\n"

    def summary(self, sole, top=None):
        pos = self.world_origins()
        m = 0.0
        c = [0.0, 0.0, 0.0]
        rows = []
        for name in self.order:
            lk = self.links[name]
            if lk["mass"] <= 0:
                continue
            p = [pos[name][i] + lk["xyz"][i] for i in range(3)]
            m += lk["mass"]
            for i in range(3):
                c[i] += lk["mass"] * p[i]
            rows.append((name, lk["mass"], lk["mass"] / self.volume(lk["shape"])))
        c = [x / m for x in c]
        z0 = pos[sole][2]
        print("%s: total mass %.3f kg" % (self.name, m))
        print("  CoM above soles: x %.4f y %.4f z %.4f" % (c[0], c[1], c[2] - z0))
        print("  root frame above soles: %.4f" % (-z0))
        if top:
            print("  %s above soles: %.4f" % (top, pos[top][2] - z0))
        for name, mass, rho in rows:
            print("  %-14s %6.2f kg  %6.0f kg/m^3" % (name, mass, rho))


def mirror_limit(lo, hi, axis):
    """Right-side limits of a joint given the left ones: a reflection y -> -y flips the
    sense of rotations about x and z, keeps rotations about y."""
    if axis[1] != 0:
        return lo, hi
    return -hi, -lo


AXES = {"yaw": (0, 0, 1), "roll": (1, 0, 0), "pitch": (0, 1, 0)}


def hrp2c():
    r = Robot("hrp2c", "waist")
    # Root: pelvis, origin 0.10 m above the hip roll/pitch axes.
    r.set_root(("box", (0.20, 0.26, 0.16)), 8.0, (0, 0, -0.02))

    # --- legs: (joint kind, origin in parent link, link shape, mass, shape centre, limits)
    # Limits of the LEFT leg [lower, upper] (rad), velocity (rad/s), effort (N m).
    leg = [
        ("yaw", (0, 0.06, -0.05), ("cyl", 0.05, 0.08, "z"), 1.2, (0, 0, -0.01),
         (-30 * DEG, 45 * DEG, 4.0, 80.0)),
        ("roll", (0, 0, -0.05), ("box", (0.10, 0.08, 0.08)), 1.2, (0, 0, 0),
         (-20 * DEG, 35 * DEG, 4.0, 160.0)),
        ("pitch", (0, 0, 0), ("box", (0.12, 0.12, 0.30)), 4.6, (0, 0, -0.15),
         (-125 * DEG, 42 * DEG, 5.0, 200.0)),
        ("pitch", (0, 0, -0.30), ("box", (0.10, 0.10, 0.30)), 2.8, (0, 0, -0.15),
         (0 * DEG, 150 * DEG, 5.0, 200.0)),
        ("pitch", (0, 0, -0.30), ("cyl", 0.035, 0.09, "y"), 0.6, (0, 0, 0),
         (-75 * DEG, 42 * DEG, 5.0, 150.0)),
        ("roll", (0, 0, 0), ("box", (0.23, 0.14, 0.05)), 1.5, (0.015, 0.015, -0.08),
         (-20 * DEG, 35 * DEG, 5.0, 100.0)),
    ]
    for side, s in (("L", 1.0), ("R", -1.0)):
        parent = "waist"
        for i, (kind, xyz, shape, mass, centre, lim) in enumerate(leg):
            link = "%sLEG_LINK%d" % (side, i)
            axis = AXES[kind]
            r.add_link(link, shape, mass, (centre[0], s * centre[1], centre[2]))
            lo, hi, vel, eff = lim
            if s < 0:
                lo, hi = mirror_limit(lo, hi, axis)
            r.joint("%sLEG_JOINT%d" % (side, i), "revolute", parent, link,
                    (xyz[0], s * xyz[1], xyz[2]), axis, (lo, hi, vel, eff))
            parent = link
        sole = "%s_sole" % side.lower()
        # Sole centre: 0.105 m below the ankle axes, 15 mm forward and 15 mm outward.
        r.add_link(sole, ("box", (0.23, 0.14, 0.002)), 0.0, (0, 0, 0.001))
        r.joint("%s_sole_joint" % side.lower(), "fixed", parent, sole, (0.015, s * 0.015, -0.105))

    # --- chest and head
    r.add_link("CHEST_LINK0", ("cyl", 0.06, 0.06, "z"), 1.0, (0, 0, 0))
    r.joint("CHEST_JOINT0", "revolute", "waist", "CHEST_LINK0", (0.03, 0, 0.10), AXES["yaw"],
            (-45 * DEG, 45 * DEG, 3.0, 100.0))
    r.add_link("CHEST_LINK1", ("box", (0.24, 0.32, 0.38)), 12.2, (-0.02, 0, 0.17))
    r.joint("CHEST_JOINT1", "revolute", "CHEST_LINK0", "CHEST_LINK1", (0, 0, 0), AXES["pitch"],
            (-5 * DEG, 60 * DEG, 3.0, 150.0))
    r.add_link("HEAD_LINK0", ("cyl", 0.045, 0.035, "z"), 0.4, (0, 0, 0.0175))
    r.joint("HEAD_JOINT0", "revolute", "CHEST_LINK1", "HEAD_LINK0", (0, 0, 0.40), AXES["yaw"],
            (-45 * DEG, 45 * DEG, 4.0, 10.0))
    r.add_link("HEAD_LINK1", ("box", (0.18, 0.16, 0.20)), 2.0, (0.01, 0, 0.10))
    r.joint("HEAD_JOINT1", "revolute", "HEAD_LINK0", "HEAD_LINK1", (0, 0, 0.035), AXES["pitch"],
            (-30 * DEG, 45 * DEG, 4.0, 10.0))
    r.add_link("head_top", ("cyl", 0.01, 0.002, "z"), 0.0, (0, 0, -0.001))
    r.joint("head_top_joint", "fixed", "HEAD_LINK1", "head_top", (0, 0, 0.20))

    # --- arms (left limits; the right ones are mirrored)
    arm = [
        ("pitch", (0, 0.22, 0.33), ("cyl", 0.045, 0.10, "y"), 1.1, (0, 0, 0),
         (-180 * DEG, 60 * DEG, 4.0, 80.0)),
        ("roll", (0, 0, 0), ("box", (0.08, 0.08, 0.10)), 0.9, (0, 0, -0.05),
         (-10 * DEG, 95 * DEG, 4.0, 80.0)),
        ("yaw", (0, 0, -0.10), ("box", (0.08, 0.08, 0.15)), 1.4, (0, 0, -0.075),
         (-90 * DEG, 90 * DEG, 4.0, 50.0)),
        ("pitch", (0, 0, -0.15), ("box", (0.07, 0.07, 0.15)), 0.9, (0, 0, -0.075),
         (-135 * DEG, 0 * DEG, 4.0, 60.0)),
        ("yaw", (0, 0, -0.15), ("box", (0.06, 0.06, 0.10)), 0.5, (0, 0, -0.05),
         (-90 * DEG, 90 * DEG, 6.0, 20.0)),
        ("pitch", (0, 0, -0.10), ("box", (0.08, 0.05, 0.14)), 0.4, (0, 0, -0.07),
         (-90 * DEG, 90 * DEG, 6.0, 20.0)),
    ]
    for side, s in (("L", 1.0), ("R", -1.0)):
        parent = "CHEST_LINK1"
        for i, (kind, xyz, shape, mass, centre, lim) in enumerate(arm):
            link = "%sARM_LINK%d" % (side, i)
            axis = AXES[kind]
            r.add_link(link, shape, mass, (centre[0], s * centre[1], centre[2]))
            lo, hi, vel, eff = lim
            if s < 0:
                lo, hi = mirror_limit(lo, hi, axis)
            r.joint("%sARM_JOINT%d" % (side, i), "revolute", parent, link,
                    (xyz[0], s * xyz[1], xyz[2]), axis, (lo, hi, vel, eff))
            parent = link
        # Gripper finger on the inner face of the hand, rotating about x: 0 is closed
        # against the palm, the left finger opens with negative angles (the right mirrors).
        finger = "%sHAND_LINK0" % side
        r.add_link(finger, ("box", (0.04, 0.015, 0.09)), 0.1, (0, 0, -0.045))
        lo, hi = -60 * DEG, 0.0
        if s < 0:
            lo, hi = mirror_limit(lo, hi, AXES["roll"])
        r.joint("%sHAND_JOINT0" % side, "revolute", parent, finger, (0, -s * 0.035, -0.05),
                AXES["roll"], (lo, hi, 3.0, 10.0))
        tip = "%s_hand_tip" % side.lower()
        r.add_link(tip, ("cyl", 0.01, 0.002, "z"), 0.0, (0, 0, 0.001))
        r.joint("%s_hand_tip_joint" % side.lower(), "fixed", parent, tip, (0, 0, -0.14))
    return r


def biped():
    r = Robot("biped", "torso")
    r.set_root(("box", (0.18, 0.24, 0.30)), 9.0, (0, 0, 0.15))
    leg = [
        ("roll", (0, 0.07, -0.05), ("box", (0.07, 0.07, 0.07)), 0.6, (0, 0, 0),
         (-0.3, 0.6, 6.0, 60.0), "hip_roll", "hip"),
        ("pitch", (0, 0, 0), ("box", (0.08, 0.08, 0.22)), 2.6, (0, 0, -0.11),
         (-2.0, 0.6, 6.0, 80.0), "hip_pitch", "thigh"),
        ("pitch", (0, 0, -0.22), ("box", (0.07, 0.07, 0.22)), 1.5, (0, 0, -0.11),
         (0.0, 2.4, 6.0, 80.0), "knee", "shin"),
        ("pitch", (0, 0, -0.22), ("box", (0.05, 0.05, 0.05)), 0.2, (0, 0, 0),
         (-1.2, 0.8, 6.0, 60.0), "ankle_pitch", "ankle"),
        ("roll", (0, 0, 0), ("box", (0.16, 0.08, 0.03)), 0.6, (0, 0, -0.045),
         (-0.4, 0.4, 6.0, 40.0), "ankle_roll", "foot"),
    ]
    for side, s in (("l", 1.0), ("r", -1.0)):
        parent = "torso"
        for kind, xyz, shape, mass, centre, lim, jname, lname in leg:
            link = "%s_%s" % (side, lname)
            axis = AXES[kind]
            r.add_link(link, shape, mass, (centre[0], s * centre[1], centre[2]))
            lo, hi, vel, eff = lim
            if s < 0:
                lo, hi = mirror_limit(lo, hi, axis)
            r.joint("%s_%s" % (side, jname), "revolute", parent, link,
                    (xyz[0], s * xyz[1], xyz[2]), axis, (lo, hi, vel, eff))
            parent = link
        sole = "%s_sole" % side
        r.add_link(sole, ("box", (0.16, 0.08, 0.002)), 0.0, (0, 0, 0.001))
        r.joint("%s_sole_joint" % side, "fixed", parent, sole, (0, 0, -0.06))
    return r


HEADER_HRP2C = """<!--
  hrp2c: an approximate humanoid of HRP-2's class (30 revolute joints, ~58 kg, 1.54 m),
  written by the mcmotion authors from approximate public figures. It is NOT HRP-2's
  model or data. Generated by examples/robots/generate.py; see examples/robots/README.md.
  SPDX-License-Identifier: MIT OR Apache-2.0
-->"""

HEADER_BIPED = """<!--
  biped: a small free-flyer biped (torso + 2 legs x 5 revolute joints, 20 kg) for fast
  tests, written by the mcmotion authors. Generated by examples/robots/generate.py.
  SPDX-License-Identifier: MIT OR Apache-2.0
-->"""


def main():
    h = hrp2c()
    b = biped()
    outputs = [
        (os.path.join(ROOT, "examples", "robots", "hrp2c.urdf"), h.urdf(HEADER_HRP2C)),
        (os.path.join(ROOT, "tests", "data", "robots", "biped.urdf"), b.urdf(HEADER_BIPED)),
    ]
    check = "--check" in sys.argv
    stale = False
    for path, text in outputs:
        if check:
            with open(path) as f:
                if f.read() != text:
                    print("stale: %s" % path)
                    stale = True
        else:
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(text)
    h.summary("l_sole", "head_top")
    b.summary("l_sole")
    sys.exit(1 if stale else 0)


if __name__ == "__main__":
    main()
