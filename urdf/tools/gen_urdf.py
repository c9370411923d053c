#!/usr/bin/env python3
"""Generate urdf/popup_prototype.urdf and urdf/popup_space7.urdf.

Python 3 standard library only. Run from anywhere:

    python3 urdf/tools/gen_urdf.py

Every number is either traced to the thesis (/work/shared/thesis.txt, section /
table named in the comment that is written into the URDF) or marked
`ASSUMPTION:` with the reasoning. Edit this script, not the generated URDF.

Inertials: each link's inertial is the composite of the primitive solids listed
in its comment (parallel-axis theorem), expressed at the composite COM with
rpy = 0, i.e. the tensor is given in the link-frame axes (off-diagonal terms
written out where they are non-zero).
"""

import math
import os

PI = math.pi

# --------------------------------------------------------------------------
# primitive solids -> composite inertial
# --------------------------------------------------------------------------

AXES = {"x": 0, "y": 1, "z": 2}


def solid_cylinder(m, r, h, axis, center):
    """Uniform solid cylinder; principal inertia about its own centre."""
    ia = m * r * r / 2.0
    ip = m * (3.0 * r * r + h * h) / 12.0
    d = [ip, ip, ip]
    d[AXES[axis]] = ia
    return (m, list(center), d)


def thin_tube(m, r, h, axis, center):
    """Thin-walled cylindrical shell (the inflatable wall), no end caps."""
    ia = m * r * r
    ip = m * (r * r / 2.0 + h * h / 12.0)
    d = [ip, ip, ip]
    d[AXES[axis]] = ia
    return (m, list(center), d)


def box(m, sx, sy, sz, center):
    return (
        m,
        list(center),
        [m * (sy * sy + sz * sz) / 12.0, m * (sx * sx + sz * sz) / 12.0, m * (sx * sx + sy * sy) / 12.0],
    )


def composite(parts):
    mass = sum(p[0] for p in parts)
    com = [sum(p[0] * p[1][k] for p in parts) / mass for k in range(3)]
    inertia = [[0.0] * 3 for _ in range(3)]
    for m, c, diag in parts:
        d = [c[k] - com[k] for k in range(3)]
        dd = sum(x * x for x in d)
        for i in range(3):
            inertia[i][i] += diag[i]
            for j in range(3):
                inertia[i][j] += m * ((dd if i == j else 0.0) - d[i] * d[j])
    # clean numerical noise
    for i in range(3):
        for j in range(3):
            if abs(inertia[i][j]) < 1e-12:
                inertia[i][j] = 0.0
    return mass, com, inertia


def check_inertia(name, inertia):
    ixx, iyy, izz = inertia[0][0], inertia[1][1], inertia[2][2]
    assert ixx > 0 and iyy > 0 and izz > 0, name
    assert ixx + iyy >= izz and iyy + izz >= ixx and izz + ixx >= iyy, name


# --------------------------------------------------------------------------
# XML emission
# --------------------------------------------------------------------------


def f(x):
    """Compact float formatting, 12 significant digits."""
    if x == 0.0:
        return "0"
    s = "%.12g" % x
    return s


def xml_comment_safe(text):
    """XML forbids '--' inside comments."""
    while "--" in text:
        text = text.replace("--", "-")
    return text


def v3(v):
    return " ".join(f(x) for x in v)


class Urdf:
    def __init__(self, name, header):
        self.lines = ['<?xml version="1.0"?>', "<!--"]
        self.lines += ["  " + xml_comment_safe(h) if h else "" for h in header]
        self.lines += ["-->", '<robot name="%s">' % name]
        self.masses = {}

    def comment(self, text, indent=2):
        pad = " " * indent
        self.lines.append(pad + "<!--")
        for t in text:
            self.lines.append(pad + "  " + xml_comment_safe(t) if t else "")
        self.lines.append(pad + "-->")

    def material(self, name, rgba):
        self.lines.append('  <material name="%s"><color rgba="%s"/></material>' % (name, v3(rgba)))

    def link(self, name, comment=None, parts=None, shapes=(), material=None):
        """shapes: list of (kind, dims, xyz, rpy); kind in cylinder/box/sphere."""
        self.lines.append("")
        if comment:
            self.comment(comment)
        self.lines.append('  <link name="%s">' % name)
        if parts:
            m, com, inertia = composite(parts)
            check_inertia(name, inertia)
            self.masses[name] = m
            self.lines.append("    <inertial>")
            self.lines.append('      <origin xyz="%s" rpy="0 0 0"/>' % v3(com))
            self.lines.append('      <mass value="%s"/>' % f(m))
            self.lines.append(
                '      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>'
                % (
                    f(inertia[0][0]),
                    f(inertia[0][1]),
                    f(inertia[0][2]),
                    f(inertia[1][1]),
                    f(inertia[1][2]),
                    f(inertia[2][2]),
                )
            )
            self.lines.append("    </inertial>")
        for tag in ("visual", "collision"):
            for kind, dims, xyz, rpy in shapes:
                self.lines.append("    <%s>" % tag)
                self.lines.append('      <origin xyz="%s" rpy="%s"/>' % (v3(xyz), v3(rpy)))
                if kind == "cylinder":
                    geo = '<cylinder radius="%s" length="%s"/>' % (f(dims[0]), f(dims[1]))
                elif kind == "box":
                    geo = '<box size="%s"/>' % v3(dims)
                else:
                    geo = '<sphere radius="%s"/>' % f(dims[0])
                self.lines.append("      <geometry>%s</geometry>" % geo)
                if tag == "visual" and material:
                    self.lines.append('      <material name="%s"/>' % material)
                self.lines.append("    </%s>" % tag)
        self.lines.append("  </link>")

    def joint(self, name, kind, parent, child, xyz, rpy, axis=None, limit=None, comment=None):
        self.lines.append("")
        if comment:
            self.comment(comment)
        self.lines.append('  <joint name="%s" type="%s">' % (name, kind))
        self.lines.append('    <parent link="%s"/>' % parent)
        self.lines.append('    <child link="%s"/>' % child)
        self.lines.append('    <origin xyz="%s" rpy="%s"/>' % (v3(xyz), v3(rpy)))
        if axis is not None:
            self.lines.append('    <axis xyz="%s"/>' % v3(axis))
        if limit is not None:
            lo, hi, eff, vel = limit
            assert lo < hi and eff > 0 and vel > 0, name
            self.lines.append(
                '    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>' % (f(lo), f(hi), f(eff), f(vel))
            )
        self.lines.append("  </joint>")

    def text(self):
        return "\n".join(self.lines + ["</robot>", ""])


# cylinder orientation helpers: URDF cylinders are along their local z
RPY_X = (0.0, PI / 2.0, 0.0)  # local z -> parent x
RPY_Y = (PI / 2.0, 0.0, 0.0)  # local z -> parent -y (same line as y)
RPY_Z = (0.0, 0.0, 0.0)


def cyl(r, x0, x1, axis, off=(0.0, 0.0)):
    """Cylinder of radius r spanning [x0, x1] along `axis`, axis line through off."""
    h = x1 - x0
    c = (x0 + x1) / 2.0
    if axis == "x":
        return ("cylinder", (r, h), (c, off[0], off[1]), RPY_X)
    if axis == "y":
        return ("cylinder", (r, h), (off[0], c, off[1]), RPY_Y)
    return ("cylinder", (r, h), (off[0], off[1], c), RPY_Z)


def boxs(lo, hi):
    size = tuple(hi[k] - lo[k] for k in range(3))
    c = tuple((hi[k] + lo[k]) / 2.0 for k in range(3))
    return ("box", size, c, (0.0, 0.0, 0.0))


def tube_mass(r, t, length, rho):
    return 2.0 * PI * r * t * length * rho


# ==========================================================================
# 1. laboratory prototype (Sec. 3.2, Tables 3.3 / 3.4)
# ==========================================================================


def prototype():
    # --- thesis numbers ---------------------------------------------------
    d1, d2, d3 = 0.1527, 0.0394, 0.1578  # Table 3.4 rows 0, 1, 2: d_i
    a_hub = 0.094  # Table 3.4 rows 1 and 2: a_i (joint axis -> virtual joint)
    a1_vj, a2_vj = 0.634, 0.590  # Table 3.4 rows 1.2 and 2.2: a_i (virtual joint -> next frame)
    l1 = 0.030  # Sec. 3.1.1 / 3.1.2: virtual hinge 30 mm from the clamped face
    L = 0.600  # Sec. 3.2.1, Table 3.3: L1 = L2 = 600 mm
    r1, r2 = 0.085, 0.055  # Sec. 3.2.1, Table 3.3
    t = 0.0005  # Sec. 3.1.1: t = 0.5 mm (link v1/v2); ASSUMPTION: same wall for link 1
    rho_pvc = 1350.0  # ASSUMPTION: PVC-coated fabric, thesis gives no density
    m_motor = 0.8  # Sec. 3.2.1: "mass of about 0.8 kg each"
    r_motor, h_motor = 0.049, 0.062  # Sec. 3.2.1: motor radius 49 mm, thickness 62 mm

    root_x = a_hub - l1  # 0.064 m: joint axis -> tube clamped face
    tip_to_next = a1_vj - (L - l1)  # 0.064 m: tube tip -> joint-3 axis (link 1)
    flange_len = a2_vj - (L - l1)  # 0.020 m: tube tip -> D-H frame 2.2 (flange face)
    assert abs(root_x - 0.064) < 1e-12 and abs(tip_to_next - 0.064) < 1e-12
    assert abs(flange_len - 0.020) < 1e-12

    m_t1 = tube_mass(r1, t, L, rho_pvc)
    m_t2 = tube_mass(r2, t, L, rho_pvc)

    # ASSUMPTION: PLA part masses (thesis: "the biggest contribution to the mass is due to
    # the motors, the robot mass is under 4 kg", Sec. 3.2.1) -- chosen so the total stays
    # under the 4 kg of Table 3.3.
    m_base_housing = 0.15
    m_shoulder_bracket = 0.25
    m_cap1 = 0.08
    m_elbow_bracket = 0.15
    m_cap2 = 0.05
    m_flange = 0.10

    header = [
        "popup_prototype: the 3-DOF laboratory prototype of POPUP (thesis Sec. 3.2, 3.2.1).",
        "GENERATED by urdf/tools/gen_urdf.py; edit the script, not this file.",
        "",
        "Kinematics: rigid body model (RBM) of Table 3.4, i.e. the D-H rows read as STANDARD",
        "D-H (T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)) with the virtual joints",
        "delta_1..delta_4 fixed at 0. Rows 1 + 1.1 + 1.2 combine to Tz(39.4 mm) Tx(94+634 mm)",
        "Rx(pi) after Rz(theta_2); rows 2 + 2.1 + 2.2 combine to Tz(157.8 mm) Tx(94+590 mm)",
        "after Rz(theta_3). Fully stretched length 728 + 684 = 1412 mm (Sec. 3.2.1: 1.4 m).",
        "",
        "JOINT ZERO CONVENTION (Sec. 4.2 does not state it): q1 = theta_1, q2 = theta_2,",
        "q3 = theta_3 - pi/2, i.e. the +90 deg offset of joint 3 is in joint3's <origin rpy>.",
        "q = 0: link 1 horizontal along base +x, link 2 hanging straight down (-z).",
        "q0 = [0, 60, -120] deg (Sec. 4.2): link 1 raised 60 deg, link 2 vertical up (Fig. 4.5).",
        "Joint axes: joint1 = base +z; joint2 = horizontal, positive raises link 1;",
        "joint3 antiparallel to joint2 (alpha = pi in row 1.2).",
        "",
        "Frames: base_link = D-H frame 0 (joint-1 axis, robot mounting face); ee = D-H frame",
        "2.2 of the RBM at the flange (x along link 2, z parallel to joint 3); camera = EE",
        "camera of Sec. 4.2 at the flange, optical axis (z) along link 2.",
        "",
        "Inflatable tubes (link1, link2) are their own links with x along the tube and the",
        "origin at the clamped (root) face; housings/motors are separate links. The 2 kg",
        "payload of Sec. 4.2 is NOT in this file (scenes add it at `ee`).",
        "Masses: motors 0.8 kg each (Sec. 3.2.1); total %.3f kg < 4 kg (Table 3.3)." % 0.0,
    ]
    u = Urdf("popup_prototype", header)
    u.material("pla", (0.85, 0.85, 0.85, 1.0))
    u.material("motor", (0.15, 0.15, 0.15, 1.0))
    u.material("pvc", (0.95, 0.95, 0.9, 0.6))

    # joint limits ---------------------------------------------------------
    eff = 144.0  # Sec. 3.2.1: peak torque 144 N m (rated 48 N m is in the sidecar)
    vel = 0.5  # ASSUMPTION: 5x the +-0.1 rad/s teleoperation range of Sec. 3.2.4
    lim1 = (-PI, PI, eff, vel)  # ASSUMPTION: targets A/B need q1 ~ 135 deg; +-180 deg
    lim2 = (math.radians(-40.0), math.radians(165.0), eff, vel)
    lim3 = (math.radians(-250.0), math.radians(70.0), eff, vel)

    # base ------------------------------------------------------------------
    u.link(
        "base_link",
        comment=[
            "Base: motor 1 stator (0.8 kg, r 49 mm, h 62 mm, Sec. 3.2.1) + PLA base housing 0.15 kg",
            "(ASSUMPTION), below D-H frame 0: origin = D-H frame 0 (Table 3.4) on the joint-1 axis at",
            "motor 1's output face; the mounting face is at z = -62 mm (ASSUMPTION: the thesis does",
            "not place frame 0; this keeps link 1 free down to about -40 deg, needed for target A).",
        ],
        parts=[
            solid_cylinder(m_motor, r_motor, h_motor, "z", (0, 0, -h_motor / 2)),
            solid_cylinder(m_base_housing, 0.055, h_motor, "z", (0, 0, -h_motor / 2)),
        ],
        shapes=[cyl(0.055, -h_motor, 0.0, "z")],
        material="motor",
    )
    u.joint(
        "joint1",
        "revolute",
        "base_link",
        "shoulder_link",
        (0, 0, 0),
        (0, 0, 0),
        axis=(0, 0, 1),
        limit=lim1,
        comment=[
            "joint1 = theta_1 about z0 (Table 3.4 row 0). Limit ASSUMPTION: +-180 deg (targets A",
            "and B of Sec. 4.2 need about 135 deg). effort = peak 144 N m (Sec. 3.2.1);",
            "velocity ASSUMPTION 0.5 rad/s (5x the +-0.1 rad/s teleoperation range, Sec. 3.2.4).",
        ],
    )

    # shoulder: motor 2 stator + bracket ---------------------------------
    # shoulder_link axes: joint-2 axis z1 = -y; link-1 tube plane at z1 = +39.4 mm (y = -0.0394)
    y_m2 = -d2
    u.link(
        "shoulder_link",
        comment=[
            "Shoulder (turns with joint1): motor 2 stator 0.8 kg (Sec. 3.2.1) coaxial with",
            "joint 2 at height d_0 = 152.7 mm (Table 3.4 row 0), centred in the link-1 plane",
            "(z1 = d_1 = 39.4 mm, i.e. y = -39.4 mm here); PLA bracket 0.25 kg (ASSUMPTION) as a",
            "side plate beyond the link-1 tube (y < -135 mm, tube edge at -124.4 mm) and a 13 mm foot",
            "on motor 1's output face (z = 0).",
            "Joint-2 axis z1 = -y of this frame (Rx(pi/2) of row 0).",
        ],
        parts=[
            solid_cylinder(m_motor, r_motor, h_motor, "y", (0, y_m2, d1)),
            box(m_shoulder_bracket * 0.5, 0.08, 0.015, 0.2, (0, -0.1425, 0.1)),
            box(m_shoulder_bracket * 0.3, 0.06, 0.15, 0.013, (0, -0.075, 0.0065)),
            solid_cylinder(m_shoulder_bracket * 0.2, r_motor, 0.1266, "y", (0, -0.0717, d1)),
        ],
        shapes=[
            cyl(r_motor, -0.135, -0.0084, "y", (0.0, d1)),  # motor 2 + hub to the side plate
            boxs((-0.04, -0.15, 0.0), (0.04, -0.135, 0.2)),  # side plate, 10 mm clear of tube 1
            boxs((-0.03, -0.15, 0.0), (0.03, 0.0, 0.013)),  # foot arm
            cyl(0.045, 0.0, 0.013, "z"),  # foot disc on motor 1's output
        ],
        material="motor",
    )
    u.joint(
        "joint2",
        "revolute",
        "shoulder_link",
        "link1_mount",
        (0, 0, d1),
        (PI / 2, 0, 0),
        axis=(0, 0, 1),
        limit=lim2,
        comment=[
            "joint2 = theta_2 (Table 3.4 row 0 -> row 1): origin Tz(d_0 = 152.7 mm) Rx(alpha_0 = pi/2).",
            "q2 = 0: link 1 horizontal; q2 > 0 raises it. Limit ASSUMPTION: -40..165 deg (target A",
            "reached from q0 on the same elbow branch needs q2 = -21.7 deg; > 165 deg is overhead).",
        ],
    )

    u.link(
        "link1_mount",
        comment=[
            "Link-1 root cap (PLA ring glued to the tube, Sec. 3.2.1 / Fig. 3.17), 0.08 kg ASSUMPTION,",
            "on motor 2's output. Frame = D-H frame 1 turned by theta_2: x along link 1, z = joint-2",
            "axis. Cap between the motor radius (49 mm) and the tube root face at",
            "a_1 - l_1 = 94 - 30 = 64 mm (Table 3.4 a_1; l_1 = 30 mm, Sec. 3.1.1-3.1.2).",
        ],
        parts=[solid_cylinder(m_cap1, r1, root_x - r_motor, "x", ((root_x + r_motor) / 2, 0, d2))],
        shapes=[cyl(r1, r_motor, root_x, "x", (0.0, d2))],
        material="pla",
    )
    u.joint(
        "link1_mount_to_tube",
        "fixed",
        "link1_mount",
        "link1",
        (root_x, 0, d2),
        (0, 0, 0),
        comment=["Tube 1 root face: 64 mm along link 1, d_1 = 39.4 mm along the joint-2 axis (Table 3.4 row 1)."],
    )
    u.link(
        "link1",
        comment=[
            "Inflatable link 1 (tube wall only): r = 85 mm, L = 600 mm (Sec. 3.2.1, Table 3.3),",
            "t = 0.5 mm (Sec. 3.1.1; ASSUMPTION: same sheet as link v1/v2), PVC 1350 kg/m^3",
            "(ASSUMPTION: PVC-coated fabric, density not in the thesis).",
            "m = 2 pi r t L rho = %.6f kg, thin shell, COM at mid-length on the tube axis (x)." % m_t1,
            "Air mass (~0.03 kg at 60 kPa) neglected.",
        ],
        parts=[thin_tube(m_t1, r1, L, "x", (L / 2, 0, 0))],
        shapes=[cyl(r1, 0.0, L, "x")],
        material="pvc",
    )
    u.joint(
        "link1_tube_to_elbow",
        "fixed",
        "link1",
        "elbow_link",
        (L + tip_to_next, 0, 0),
        (PI, 0, 0),
        comment=[
            "Tube 1 tip -> D-H frame 1.2 (joint-3 axis): a_1 + a_1.2 = 94 + 634 = 728 mm from the",
            "joint-2 axis, i.e. 64 mm past the tube tip; Rx(pi) = alpha_1 + alpha_1.1 + alpha_1.2",
            "= -pi/2 + pi/2 + pi (Table 3.4).",
        ],
    )

    u.link(
        "elbow_link",
        comment=[
            "Elbow housing: link-1 distal cap 0.08 kg + PLA bracket 0.15 kg (ASSUMPTION) + motor 3",
            "stator 0.8 kg (Sec. 3.2.1). Frame = D-H frame 1.2: origin on the joint-3 axis on the",
            "link-1 centre line, x along link 1, z = joint-3 axis (antiparallel to joint 2).",
            "Motor 3 centred in the link-2 plane z = d_2 = 157.8 mm (Table 3.4 row 2).",
        ],
        parts=[
            solid_cylinder(m_cap1, r1, root_x - r_motor, "x", (-(root_x + r_motor) / 2, 0, 0)),
            box(m_elbow_bracket, 0.064, 0.1, 0.015, (-0.032, 0, 0.0925)),
            solid_cylinder(m_motor, r_motor, h_motor, "z", (0, 0, d3)),
        ],
        shapes=[
            cyl(r1, -root_x, -r_motor, "x"),  # link-1 distal cap
            boxs((-root_x, -0.05, 0.085), (0.0, 0.05, 0.1)),  # bracket plate
            cyl(r_motor, 0.085, d3 + h_motor / 2, "z"),  # hub + motor 3
        ],
        material="motor",
    )
    u.joint(
        "joint3",
        "revolute",
        "elbow_link",
        "link2_mount",
        (0, 0, 0),
        (0, 0, PI / 2),
        axis=(0, 0, 1),
        limit=lim3,
        comment=[
            "joint3: theta_3 = q3 + pi/2 (ZERO CONVENTION, see header; VALIDATION.md convention",
            "note: +90 deg offset on joint 3). q3 = -pi/2 is the straight elbow.",
            "Limit ASSUMPTION: straight +-160 deg, i.e. q3 in [-250, 70] deg (links fold past",
            "each other laterally, d_1 - d_2 = -118.4 mm; the collision model limits the fold).",
        ],
    )

    u.link(
        "link2_mount",
        comment=[
            "Link-2 root cap 0.05 kg (ASSUMPTION) on motor 3's output. Frame = D-H frame 1.2 turned",
            "by theta_3: x along link 2, z = joint-3 axis. Link 2 lies at z = d_2 = 157.8 mm,",
            "tube root face at a_2 - l_1 = 94 - 30 = 64 mm (Table 3.4 row 2; Sec. 3.1.2).",
        ],
        parts=[solid_cylinder(m_cap2, r2, root_x - r_motor, "x", ((root_x + r_motor) / 2, 0, d3))],
        shapes=[cyl(r2, r_motor, root_x, "x", (0.0, d3))],
        material="pla",
    )
    u.joint("link2_mount_to_tube", "fixed", "link2_mount", "link2", (root_x, 0, d3), (0, 0, 0))
    u.link(
        "link2",
        comment=[
            "Inflatable link 2 (tube wall only): r = 55 mm, L = 600 mm (Sec. 3.2.1, Table 3.3; same",
            "as the tested link v2, Sec. 3.1.2), t = 0.5 mm (Sec. 3.1.1), PVC 1350 kg/m^3 (ASSUMPTION).",
            "m = 2 pi r t L rho = %.6f kg, thin shell, COM at mid-length on the tube axis (x)." % m_t2,
        ],
        parts=[thin_tube(m_t2, r2, L, "x", (L / 2, 0, 0))],
        shapes=[cyl(r2, 0.0, L, "x")],
        material="pvc",
    )
    u.joint("link2_tube_to_flange", "fixed", "link2", "flange", (L, 0, 0), (0, 0, 0))
    u.link(
        "flange",
        comment=[
            "Link-2 distal cap + EE flange (Sec. 3.2: 'The end-effector (EE) has a flange'),",
            "0.10 kg ASSUMPTION, from the tube tip to D-H frame 2.2: a_2 + a_2.2 - (a_2 - l_1) - L",
            "= 94 + 590 - 64 - 600 = 20 mm (Table 3.4).",
        ],
        parts=[solid_cylinder(m_flange, r2, flange_len, "x", (flange_len / 2, 0, 0))],
        shapes=[cyl(r2, 0.0, flange_len, "x")],
        material="pla",
    )
    u.joint(
        "flange_to_ee",
        "fixed",
        "flange",
        "ee",
        (flange_len, 0, 0),
        (0, 0, 0),
        comment=["ee = D-H frame 2.2 of the RBM (alpha_2 + alpha_2.1 + alpha_2.2 = 0): x along link 2, z parallel to joint 3."],
    )
    u.link("ee", comment=["End-effector frame (massless). Payload (2 kg, Sec. 4.2) is added by scenes here."])
    # camera: z_c = x_ee, x_c = y_ee, y_c = z_ee  -> R = [[0,0,1],[1,0,0],[0,1,0]] -> rpy
    u.joint(
        "ee_to_camera",
        "fixed",
        "ee",
        "camera",
        (0, 0, 0),
        (PI / 2, 0, PI / 2),
        comment=[
            "EE camera of Sec. 4.2 (Fig. 4.10; RealSense on the EE, Sec. 3.2.3), at the flange centre.",
            "Optical frame: z (optical axis) = ee x (along link 2, outward), x = ee y, y = ee z.",
            "ASSUMPTION: no mounting offset (Sec. 4.2 gives none; target is measured in the EE frame).",
        ],
    )
    u.link("camera", comment=["Camera optical frame (massless): z forward, pinhole model of Sec. 4.3.2."])

    total = sum(u.masses.values())
    assert total < 4.0, total
    u.lines = [
        ln.replace("total 0.000 kg", "total %.3f kg" % total) for ln in u.lines
    ]
    return u, total


# ==========================================================================
# 2. 7-DOF space arm (Sec. 4.3.2)
# ==========================================================================


def space7():
    L = 4.0  # Sec. 4.3.2: L = 4 m
    r = 0.085  # Sec. 4.3.2: r = 85 mm
    t = 0.002  # Sec. 4.3.2: thickness 2 mm
    rho = 1400.0  # Sec. 2.2: Kevlar/Vectran "both have density of 1.4 g/cm^3"
    m_tube = tube_mass(r, t, L, rho)

    # ASSUMPTION: actuator masses/sizes -- space-grade geared joint (motor, harmonic drive,
    # brake, encoder) sized so rated torque >= the wrinkling moment M_w = 39 N m
    # (Sec. 4.3.2) with margin: shoulder/elbow 5 kg (r 100 mm, 200 mm long),
    # wrist 2.5 kg (r 70 mm, 140 mm long).
    m_big, r_big, h_big = 5.0, 0.10, 0.20
    m_small, r_small, h_small = 2.5, 0.07, 0.14
    m_struct = 1.0  # ASSUMPTION: CFRP/Al housing per shoulder/elbow joint
    m_struct_w = 0.5  # ASSUMPTION: per wrist joint
    m_cap = 0.5  # ASSUMPTION: tube end cap (r 100 mm ring)
    m_gripper = 5.0  # ASSUMPTION: two-finger gripper + EE camera

    z_j1 = 0.20
    z_j2 = 0.30  # from joint1 frame
    z_j3 = 0.25  # from shoulder centre
    cap_len = 0.10  # joint-3 output / tube-1 root cap
    elbow_half = 0.25  # tube tip -> elbow axis, elbow axis -> tube-2 root
    z_j5 = 0.12
    z_j6 = 0.15
    z_j7 = 0.15
    tcp = 0.25

    header = [
        "popup_space7: the 7-DOF POPUP space arm of Sec. 4.3.2 (ADR debris capture).",
        "GENERATED by urdf/tools/gen_urdf.py; edit the script, not this file.",
        "",
        "Thesis: 3 shoulder axes, 1 elbow axis, 3 wrist axes (spherical wrist), two inflatable",
        "links L = 4 m, r = 85 mm, Vectran E = 75 GPa, t = 2 mm, p = 50 kPa, beta = 0.05 s,",
        "gripper at the EE, EE camera (eye-in-hand) + base camera (Sec. 4.3.2).",
        "ASSUMPTION (thesis gives no D-H table for this arm): S-R-S layout without offsets",
        "(like a scaled KUKA iiwa): joint1 yaw (z), joint2 pitch (y), joint3 roll about link 1",
        "(z) (so the '4 deg misalignment between joint 3 and link 1' of Sec. 4.3.2 is at the",
        "joint3 -> link1 interface), joint4 elbow pitch (y), joint5 forearm roll (z),",
        "joint6 wrist pitch (y), joint7 flange roll (z). Shoulder axes 1-3 meet at the shoulder",
        "centre (z = 0.50 m), wrist axes 5-7 at the wrist centre (spherical wrist).",
        "",
        "JOINT ZERO CONVENTION: q = 0 is the arm fully stretched along the base +z axis (the",
        "outward normal of the spacecraft mounting face); all link frames are then parallel",
        "to base_link, except the tube links (x along the tube).",
        "",
        "Frames: base_link at the mounting interface (z out of the spacecraft); ee = grasp",
        "point (TCP) between the fingers, z = approach axis; camera = eye-in-hand camera on the",
        "gripper palm, optical axis z parallel to the approach axis.",
        "Total mass %.3f kg (ASSUMPTION-dominated; the tubes are %.3f kg each)." % (0.0, m_tube),
    ]
    u = Urdf("popup_space7", header)
    u.material("white", (0.9, 0.9, 0.9, 1.0))
    u.material("grey", (0.4, 0.4, 0.45, 1.0))
    u.material("vectran", (0.95, 0.85, 0.5, 0.7))

    deg = math.radians
    lim_big = (deg(-170), deg(170), 180.0, 0.05)
    lim_w = (deg(-170), deg(170), 60.0, 0.10)
    lim_w6 = (deg(-120), deg(120), 60.0, 0.10)

    limit_comment = [
        "Limits ASSUMPTION: +-170 deg (wrist pitch +-120 deg); effort = peak torque (sidecar has",
        "rated/peak); velocity 0.05 rad/s shoulder/elbow, 0.10 rad/s wrist (EE speed at 9.5 m",
        "reach 0.5 m/s, well above v0 = 0.01 m/s and omega0 = 0.01 rad/s of Sec. 4.3.2).",
    ]

    u.link(
        "base_link",
        comment=[
            "Mounting interface on the chaser (z = outward normal) + joint-1 actuator stator:",
            "6 kg solid cylinder r 150 mm, h 200 mm (ASSUMPTION).",
        ],
        parts=[solid_cylinder(m_big + m_struct, 0.15, z_j1, "z", (0, 0, z_j1 / 2))],
        shapes=[cyl(0.15, 0.0, z_j1, "z")],
        material="grey",
    )
    u.joint("joint1", "revolute", "base_link", "shoulder_yaw_link", (0, 0, z_j1), (0, 0, 0), (0, 0, 1), lim_big,
            comment=["joint1: shoulder yaw about base z."] + limit_comment)
    u.link(
        "shoulder_yaw_link",
        comment=["Column 1 kg + joint-2 actuator 5 kg (axis y, centred on the shoulder centre) (ASSUMPTION)."],
        parts=[
            solid_cylinder(m_struct, r_big, 0.2, "z", (0, 0, 0.1)),
            solid_cylinder(m_big, r_big, h_big, "y", (0, 0, z_j2)),
        ],
        shapes=[cyl(r_big, 0.0, 0.2, "z"), cyl(r_big, -0.12, 0.12, "y", (0.0, z_j2))],
        material="white",
    )
    u.joint("joint2", "revolute", "shoulder_yaw_link", "shoulder_pitch_link", (0, 0, z_j2), (0, 0, 0), (0, 1, 0),
            lim_big, comment=["joint2: shoulder pitch about y through the shoulder centre."])
    u.link(
        "shoulder_pitch_link",
        comment=["Joint-3 actuator 5 kg + housing 1 kg as one cylinder r 100 mm, z 0.05..0.25 m (ASSUMPTION)."],
        parts=[solid_cylinder(m_big + m_struct, r_big, 0.2, "z", (0, 0, 0.15))],
        shapes=[cyl(r_big, 0.13, z_j3, "z")],
        material="white",
    )
    u.joint("joint3", "revolute", "shoulder_pitch_link", "link1_mount", (0, 0, z_j3), (0, 0, 0), (0, 0, 1), lim_big,
            comment=["joint3: roll about the link-1 axis (the joint of the 4 deg defect, Sec. 4.3.2)."])
    u.link(
        "link1_mount",
        comment=["Joint-3 output flange + tube-1 root cap, 0.5 + 0.5 kg, r 100 mm, 100 mm long (ASSUMPTION)."],
        parts=[solid_cylinder(m_cap + 0.5, 0.1, cap_len, "z", (0, 0, cap_len / 2))],
        shapes=[cyl(0.1, 0.0, cap_len, "z")],
        material="grey",
    )
    u.joint("link1_mount_to_tube", "fixed", "link1_mount", "link1", (0, 0, cap_len), (0, -PI / 2, 0),
            comment=["Tube 1 frame: origin at the root face, x along the tube (= link1_mount z)."])
    tube_comment = [
        "Inflatable link (tube wall only): L = 4 m, r = 85 mm, t = 2 mm (Sec. 4.3.2), Vectran",
        "rho = 1400 kg/m^3 (Sec. 2.2). m = 2 pi r t L rho = %.6f kg, thin shell, COM at mid-length" % m_tube,
        "on the tube axis (x). Gas mass (~0.05 kg at 50 kPa) neglected.",
    ]
    u.link("link1", comment=tube_comment, parts=[thin_tube(m_tube, r, L, "x", (L / 2, 0, 0))],
           shapes=[cyl(r, 0.0, L, "x")], material="vectran")
    u.joint("link1_tube_to_elbow", "fixed", "link1", "elbow_link", (L, 0, 0), (0, PI / 2, 0),
            comment=["Elbow frame at the tube-1 tip, axes parallel to link1_mount."])
    u.link(
        "elbow_link",
        comment=["Tube-1 distal cap 0.5 kg + housing 1 kg + joint-4 actuator 5 kg (axis y, 250 mm past the tip) (ASSUMPTION)."],
        parts=[
            solid_cylinder(m_cap, 0.1, 0.1, "z", (0, 0, 0.05)),
            solid_cylinder(m_struct, r_big, 0.1, "z", (0, 0, 0.1)),
            solid_cylinder(m_big, r_big, h_big, "y", (0, 0, elbow_half)),
        ],
        shapes=[cyl(0.1, 0.0, 0.13, "z"), cyl(r_big, -0.12, 0.12, "y", (0.0, elbow_half))],
        material="white",
    )
    u.joint("joint4", "revolute", "elbow_link", "link2_mount", (0, 0, elbow_half), (0, 0, 0), (0, 1, 0), lim_big,
            comment=["joint4: elbow pitch about y."])
    u.link(
        "link2_mount",
        comment=["Joint-4 output + tube-2 root cap, 1 kg, r 100 mm, z 0.13..0.25 m (ASSUMPTION)."],
        parts=[solid_cylinder(m_cap + 0.5, 0.1, 0.12, "z", (0, 0, 0.19))],
        shapes=[cyl(0.1, 0.13, elbow_half, "z")],
        material="grey",
    )
    u.joint("link2_mount_to_tube", "fixed", "link2_mount", "link2", (0, 0, elbow_half), (0, -PI / 2, 0))
    u.link("link2", comment=tube_comment, parts=[thin_tube(m_tube, r, L, "x", (L / 2, 0, 0))],
           shapes=[cyl(r, 0.0, L, "x")], material="vectran")
    u.joint("link2_tube_to_wrist", "fixed", "link2", "wrist_base_link", (L, 0, 0), (0, PI / 2, 0))
    u.link(
        "wrist_base_link",
        comment=["Tube-2 distal cap 0.5 kg + joint-5 actuator 2.5 kg as one cylinder r 100 mm, 120 mm (ASSUMPTION)."],
        parts=[solid_cylinder(m_cap + m_small, 0.1, z_j5, "z", (0, 0, z_j5 / 2))],
        shapes=[cyl(0.1, 0.0, z_j5, "z")],
        material="white",
    )
    u.joint("joint5", "revolute", "wrist_base_link", "wrist_roll_link", (0, 0, z_j5), (0, 0, 0), (0, 0, 1), lim_w,
            comment=["joint5: forearm roll about the link-2 axis (wrist axis 1)."])
    u.link(
        "wrist_roll_link",
        comment=["Column 0.5 kg + joint-6 actuator 2.5 kg (axis y through the wrist centre) (ASSUMPTION)."],
        parts=[
            solid_cylinder(m_struct_w, r_small, 0.08, "z", (0, 0, 0.04)),
            solid_cylinder(m_small, r_small, h_small, "y", (0, 0, z_j6)),
        ],
        shapes=[cyl(r_small, 0.0, 0.08, "z"), cyl(r_small, -0.08, 0.08, "y", (0.0, z_j6))],
        material="grey",
    )
    u.joint("joint6", "revolute", "wrist_roll_link", "wrist_pitch_link", (0, 0, z_j6), (0, 0, 0), (0, 1, 0), lim_w6,
            comment=["joint6: wrist pitch about y through the wrist centre (wrist axis 2). Limit +-120 deg ASSUMPTION."])
    u.link(
        "wrist_pitch_link",
        comment=["Joint-7 actuator 2.5 kg + housing 0.5 kg, cylinder r 70 mm, z 0.05..0.15 m (ASSUMPTION)."],
        parts=[solid_cylinder(m_small + m_struct_w, r_small, 0.1, "z", (0, 0, 0.1))],
        shapes=[cyl(r_small, 0.08, z_j7, "z")],
        material="grey",
    )
    u.joint("joint7", "revolute", "wrist_pitch_link", "gripper_link", (0, 0, z_j7), (0, 0, 0), (0, 0, 1), lim_w,
            comment=["joint7: flange roll about z (wrist axis 3); axes 5, 6, 7 meet at the wrist centre."])
    u.link(
        "gripper_link",
        comment=[
            "Two-finger gripper (Sec. 4.3.2: 'equipped with a gripper at the end-effector'):",
            "palm 160x160x80 mm 3.5 kg, fingers 30x50x200 mm 0.5 kg each, EE camera body 0.5 kg",
            "(ASSUMPTION). Frame at the joint-7 flange, z = approach axis.",
        ],
        parts=[
            box(3.5, 0.16, 0.16, 0.08, (0, 0, 0.04)),
            box(0.5, 0.03, 0.05, 0.2, (0.055, 0, 0.18)),
            box(0.5, 0.03, 0.05, 0.2, (-0.055, 0, 0.18)),
            box(0.5, 0.05, 0.08, 0.04, (0.105, 0, 0.06)),
        ],
        shapes=[
            boxs((-0.08, -0.08, 0.0), (0.08, 0.08, 0.08)),
            boxs((0.04, -0.025, 0.08), (0.07, 0.025, 0.28)),
            boxs((-0.07, -0.025, 0.08), (-0.04, 0.025, 0.28)),
            boxs((0.08, -0.04, 0.04), (0.13, 0.04, 0.08)),
        ],
        material="grey",
    )
    u.joint("gripper_to_ee", "fixed", "gripper_link", "ee", (0, 0, tcp), (0, 0, 0),
            comment=["ee (TCP) between the fingertips, 250 mm from the flange, z = approach (ASSUMPTION)."])
    u.link("ee", comment=["End-effector / grasp frame (massless)."])
    u.joint("gripper_to_camera", "fixed", "gripper_link", "camera", (0.105, 0, 0.08), (0, 0, 0),
            comment=[
                "Eye-in-hand camera (Sec. 4.3.2: 'located on the EE flange'), on the palm side,",
                "105 mm off the approach axis (ASSUMPTION), optical axis z parallel to the approach",
                "axis, x = gripper x, y = gripper y (pinhole model of Sec. 4.3.2, z orthogonal to the sensor).",
            ])
    u.link("camera", comment=["Camera optical frame (massless)."])

    total = sum(u.masses.values())
    u.lines = [ln.replace("Total mass 0.000 kg", "Total mass %.3f kg" % total) for ln in u.lines]
    return u, total


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = os.path.dirname(here)
    for fn, (u, total) in (("popup_prototype.urdf", prototype()), ("popup_space7.urdf", space7())):
        with open(os.path.join(out, fn), "w") as fh:
            fh.write(u.text())
        print("%s: total mass %.4f kg" % (fn, total))
        for k, v in u.masses.items():
            print("   %-20s %.4f" % (k, v))


if __name__ == "__main__":
    main()
