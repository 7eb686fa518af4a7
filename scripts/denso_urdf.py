#!/usr/bin/python3
"""Writes scenes/denso_vm6083.urdf, scenes/denso_vm6083_spheres.urdf,
scenes/denso_vm6083_meshes.urdf (with its binary STL files in scenes/meshes/denso/) and
scenes/denso_vm6083_curobo.yml: the built-in Denso DH model (robot_model.cpp) as URDF joints.

URDF link k is DH frame k-1 turned by joint k (X_{k-1} Rz(q_k + offset_k)); DH frame k is then
fixed on URDF link k at B_k = Tz(d_k) Tx(a_k) Rx(alpha_k), so joint k's origin is
B_{k-1} Rz(offset_k) about axis z, and a fixed joint B_6 gives the flange. Points given in DH frame
k (the paper spheres, the link capsules of docs/robot.md) map to URDF link k by B_k.
Run from the repository root: /usr/bin/python3 scripts/denso_urdf.py
"""
import math
import os
import struct

PI = math.pi
# a, alpha, d, offset, min_deg, max_deg (robot_model.cpp, denso_vm6083_dh)
DH = [(0.180, -PI / 2, 0.475, 0.0, -170, 170), (0.385, 0.0, 0.0, -PI / 2, -90, 135),
      (-0.100, PI / 2, 0.0, PI / 2, -10, 165), (0.0, -PI / 2, 0.445, 0.0, -185, 185),
      (0.0, PI / 2, 0.0, 0.0, -120, 120), (0.0, 0.0, 0.090, 0.0, -360, 360)]


def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def rot(axis, t):
    c, s = math.cos(t), math.sin(t)
    if axis == 'x':
        R = [[1, 0, 0], [0, c, -s], [0, s, c]]
    else:
        R = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    return [R[0] + [0], R[1] + [0], R[2] + [0], [0, 0, 0, 1]]


def trans(x, y, z):
    return [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]


def B(k):  # DH frame k in URDF link k (k = 1..6); B(0) = identity
    if k == 0:
        return trans(0, 0, 0)
    a, alpha, d = DH[k - 1][0], DH[k - 1][1], DH[k - 1][2]
    return matmul(matmul(trans(0, 0, d), trans(a, 0, 0)), rot('x', alpha))


def apply(T, p):
    return [sum(T[i][k] * p[k] for k in range(3)) + T[i][3] for i in range(3)]


def rpy(T):  # R = Rz(yaw) Ry(pitch) Rx(roll)
    pitch = math.asin(max(-1.0, min(1.0, -T[2][0])))
    if abs(math.cos(pitch)) > 1e-9:
        roll, yaw = math.atan2(T[2][1], T[2][2]), math.atan2(T[1][0], T[0][0])
    else:
        roll, yaw = math.atan2(-T[1][2], T[1][1]), 0.0
    return roll, pitch, yaw


def num(x):
    x = 0.0 if abs(x) < 1e-15 else x
    return repr(round(x, 17))


def origin(T):
    r = rpy(T)
    return '<origin xyz="%s %s %s" rpy="%s %s %s"/>' % tuple(num(v) for v in
                                                            [T[0][3], T[1][3], T[2][3], *r])


def urdf(name, collisions, comment):
    out = ['<?xml version="1.0"?>', '<!-- ' + comment + ' -->', '<robot name="%s">' % name]
    links = ['base_link'] + ['link%d' % k for k in range(1, 7)] + ['flange']
    order = collisions.get('order', links)
    for link in order:
        items = collisions.get(link, [])
        if not items:
            out.append('  <link name="%s"/>' % link)
            continue
        out.append('  <link name="%s">' % link)
        for item in items:
            out.append('    <collision name="%s">' % item[0])
            out.append('      ' + item[1])
            out.append('      <geometry>' + item[2] + '</geometry>')
            out.append('    </collision>')
        out.append('  </link>')
    for k in range(1, 7):
        T = matmul(B(k - 1), rot('z', DH[k - 1][3]))
        parent = 'base_link' if k == 1 else 'link%d' % (k - 1)
        out.append('  <joint name="j%d" type="revolute">' % k)
        out.append('    <parent link="%s"/>' % parent)
        out.append('    <child link="link%d"/>' % k)
        out.append('    ' + origin(T))
        out.append('    <axis xyz="0 0 1"/>')
        out.append('    <limit lower="%s" upper="%s" effort="100" velocity="3"/>' %
                   (num(math.radians(DH[k - 1][4])), num(math.radians(DH[k - 1][5]))))
        out.append('  </joint>')
    out.append('  <joint name="flange_joint" type="fixed">')
    out.append('    <parent link="link6"/>')
    out.append('    <child link="flange"/>')
    out.append('    ' + origin(B(6)))
    out.append('  </joint>')
    out.append('</robot>')
    return '\n'.join(out) + '\n'


def sphere(name, link, p_dh, r):
    T = B(6) if link == 'flange' else B(int(link[4:]))
    T = trans(0, 0, 0) if link == 'flange' else T  # the flange link is DH frame 6 itself
    p = apply(T, p_dh)
    return (name, '<origin xyz="%s %s %s"/>' % tuple(num(v) for v in p),
            '<sphere radius="%s"/>' % num(r))


def cylinder(name, xyz, rpy_, r, length):
    return (name, '<origin xyz="%s %s %s" rpy="%s %s %s"/>' % tuple(num(v) for v in xyz + rpy_),
            '<cylinder radius="%s" length="%s"/>' % (num(r), num(length)))


def box(name, xyz, size):
    return (name, '<origin xyz="%s %s %s"/>' % tuple(num(v) for v in xyz),
            '<box size="%s %s %s"/>' % tuple(num(v) for v in size))


# Simple solids in URDF link frames after docs/robot.md's capsule estimates (not a datasheet).
solids = {
    'link1': [cylinder('turret', [0, 0, 0.2875], [0, 0, 0], 0.10, 0.575),
              box('shoulder', [0.09, 0, 0.475], [0.38, 0.20, 0.20])],
    'link2': [cylinder('upper_arm', [0.1925, 0, 0], [0, PI / 2, 0], 0.08, 0.545)],
    'link3': [box('elbow', [-0.05, 0, 0], [0.26, 0.16, 0.16]),
              cylinder('forearm', [-0.1, -0.2225, 0], [PI / 2, 0, 0], 0.06, 0.445)],
    'link5': [cylinder('wrist', [0, -0.045, 0], [PI / 2, 0, 0], 0.05, 0.19)],
    'flange': [cylinder('nozzle', [0, 0, 0.075], [0, 0, 0], 0.02, 0.15)],
}
# The paper's five spheres (paper_spheres); the flange link comes before link5 in the file so that
# the file order is the paper's d1..d5.
paper = {
    'order': ['base_link', 'link1', 'link2', 'link3', 'link4', 'flange', 'link5', 'link6'],
    'link1': [sphere('shoulder', 'link1', [0, 0, 0], 0.20)],
    'link2': [sphere('elbow', 'link2', [0, 0, 0], 0.18)],
    'link3': [sphere('forearm', 'link3', [0, 0, 0.2225], 0.10)],
    'flange': [sphere('nozzle', 'flange', [0, 0, 0.110], 0.044)],
    'link5': [sphere('wrist', 'link5', [0, 0, 0], 0.11)],
}

# covering_spheres(denso_link_capsules()) with the default margin 0.01, in URDF link frames.
capsules = [('turret', 1, (-0.180, 0.375, 0.0), (-0.180, 0.0, 0.0), 0.10),
            ('shoulder', 1, (-0.180, 0.0, 0.0), (0.0, 0.0, 0.0), 0.10),
            ('upper_arm', 2, (-0.385, 0.0, 0.0), (0.0, 0.0, 0.0), 0.08),
            ('elbow', 3, (0.100, 0.0, 0.0), (0.0, 0.0, 0.0), 0.08),
            ('forearm', 3, (0.0, 0.0, 0.0), (0.0, 0.0, 0.445), 0.06),
            ('wrist', 5, (0.0, 0.0, 0.0), (0.0, 0.0, 0.090), 0.05),
            ('nozzle', 6, (0.0, 0.0, 0.0), (0.0, 0.0, 0.130), 0.02)]
curobo = {}
for name, k, a, b, rc in capsules:
    rho = rc + 0.01
    h = 2 * math.sqrt((rho - rc) * (rho + rc))
    length = math.dist(a, b)
    n = max(1, math.ceil(length / h - 1e-12))
    link = 'flange' if k == 6 else 'link%d' % k
    T = trans(0, 0, 0) if k == 6 else B(k)
    for i in range(n + 1):
        p = [a[j] + i / n * (b[j] - a[j]) for j in range(3)]
        curobo.setdefault(link, []).append((apply(T, p), rho))

# The same solids as triangle meshes in their geometry frames: boxes as 12 triangles, cylinders as
# 48-sided prisms whose sides touch the circle (the prism contains the cylinder), in binary STL.
SIDES = 48


def write_stl(path, triangles):
    with open(path, 'wb') as f:
        f.write(b'sphereguard scripts/denso_urdf.py'.ljust(80, b' '))
        f.write(struct.pack('<I', len(triangles)))
        for t in triangles:
            f.write(struct.pack('<3f', 0.0, 0.0, 0.0))
            for v in t:
                f.write(struct.pack('<3f', *v))
            f.write(b'\0\0')


def box_triangles(size):
    h = [0.5 * v for v in size]
    c = [[(1 if i & 1 else -1) * h[0], (1 if i & 2 else -1) * h[1], (1 if i & 4 else -1) * h[2]]
         for i in range(8)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    return [tri for q in quads for tri in ((c[q[0]], c[q[1]], c[q[2]]), (c[q[0]], c[q[2]], c[q[3]]))]


def cylinder_triangles(r, length):
    R = r / math.cos(PI / SIDES)  # the polygon's sides touch the circle
    ring = [(R * math.cos(2 * PI * i / SIDES), R * math.sin(2 * PI * i / SIDES))
            for i in range(SIDES)]
    lo, hi = -0.5 * length, 0.5 * length
    out = []
    for i in range(SIDES):
        (x0, y0), (x1, y1) = ring[i], ring[(i + 1) % SIDES]
        out += [((x0, y0, lo), (x1, y1, lo), (x1, y1, hi)), ((x0, y0, lo), (x1, y1, hi), (x0, y0, hi)),
                ((0, 0, hi), (x0, y0, hi), (x1, y1, hi)), ((0, 0, lo), (x1, y1, lo), (x0, y0, lo))]
    return out


os.makedirs('scenes/meshes/denso', exist_ok=True)
mesh_solids = {}
for link, items in solids.items():
    for name, origin_xml, geometry in items:
        if geometry.startswith('<box'):
            size = [float(v) for v in geometry.split('"')[1].split()]
            write_stl('scenes/meshes/denso/%s.stl' % name, box_triangles(size))
        else:
            r, length = float(geometry.split('"')[1]), float(geometry.split('"')[3])
            write_stl('scenes/meshes/denso/%s.stl' % name, cylinder_triangles(r, length))
        mesh_solids.setdefault(link, []).append(
            (name, origin_xml, '<mesh filename="meshes/denso/%s.stl"/>' % name))

with open('scenes/denso_vm6083.urdf', 'w') as f:
    f.write(urdf('denso_vm6083', solids,
                 'Denso VM-6083 as URDF joints (the built-in DH teaching model, not a datasheet); '
                 'simple collision solids after docs/robot.md. Written by scripts/denso_urdf.py.'))
with open('scenes/denso_vm6083_spheres.urdf', 'w') as f:
    f.write(urdf('denso_vm6083', paper,
                 'Spherized Denso VM-6083: the paper\'s five spheres (docs/robot.md) as sphere '
                 'collision elements. Written by scripts/denso_urdf.py.'))
with open('scenes/denso_vm6083_meshes.urdf', 'w') as f:
    f.write(urdf('denso_vm6083', mesh_solids,
                 'Denso VM-6083 with the collision solids of denso_vm6083.urdf as STL meshes '
                 '(scenes/meshes/denso/, paths relative to this file; cylinders as 48-sided prisms '
                 'around them). Written by scripts/denso_urdf.py.'))
with open('scenes/denso_vm6083_curobo.yml', 'w') as f:
    f.write('# cuRobo-style collision spheres for scenes/denso_vm6083.urdf: covering_spheres of the\n'
            '# Denso link capsules (docs/robot.md, margin 0.01 m) in URDF link frames (m).\n'
            '# Written by scripts/denso_urdf.py.\ncollision_spheres:\n')
    for link, items in curobo.items():
        f.write('  %s:\n' % link)
        for p, r in items:
            f.write('    - center: [%s, %s, %s]\n      radius: %s\n' % (num(p[0]), num(p[1]),
                                                                      num(p[2]), num(r)))
