#!/usr/bin/python3
"""Writes an I-beam's exposed boundary as a closed triangle mesh in STL (binary by default).

The beam is in its own frame: length along x (centred), flange width along y (centred), depth along
z from the bottom face at z = 0, so a scene places it by the centre of its bottom face (as the
scene's `ibeams` do with `bottom_center`). Defaults: the default bridge's beams (docs/design.md
section 7). Units: metres. Every triangle is counter-clockwise seen from outside; the I-shaped end
faces are triangulated without T-junctions. Only the standard library is used.

  /usr/bin/python3 scripts/make_example_mesh.py scenes/example_mesh_beam.stl
"""
import argparse
import struct
import sys


def i_profile(width, depth, tf, tw):
    """The I outline in the (y, z) plane, counter-clockwise seen from +x (12 vertices)."""
    w, t = width / 2.0, tw / 2.0
    return [(-w, 0.0), (w, 0.0), (w, tf), (t, tf), (t, depth - tf), (w, depth - tf),
            (w, depth), (-w, depth), (-w, depth - tf), (-t, depth - tf), (-t, tf), (-w, tf)]


# Triangles of the I outline (indices into i_profile), counter-clockwise seen from +x: each flange
# is a fan from an outer corner (its inner edge holds the web's two corners), the web two triangles.
CAP = [(0, 1, 2), (0, 2, 3), (0, 3, 10), (0, 10, 11),
       (3, 4, 9), (3, 9, 10),
       (6, 7, 8), (6, 8, 9), (6, 9, 4), (6, 4, 5)]


def ibeam_triangles(length, width, depth, tf, tw):
    profile = i_profile(width, depth, tf, tw)
    x0, x1 = -length / 2.0, length / 2.0
    tris = []
    n = len(profile)
    # Sides: each outline edge swept along x. The outline runs counter-clockwise seen from +x, so
    # the outward normal of edge (a, b) is (b - a) rotated by -90 deg in (y, z).
    for i in range(n):
        (ya, za), (yb, zb) = profile[i], profile[(i + 1) % n]
        a0, b0, a1, b1 = (x0, ya, za), (x0, yb, zb), (x1, ya, za), (x1, yb, zb)
        tris.append((a0, b0, b1))
        tris.append((a0, b1, a1))
    for (i, j, k) in CAP:
        pi, pj, pk = profile[i], profile[j], profile[k]
        tris.append(((x1,) + pi, (x1,) + pj, (x1,) + pk))  # +x end: counter-clockwise from +x
        tris.append(((x0,) + pi, (x0,) + pk, (x0,) + pj))  # -x end: reversed
    return tris


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    ux, uy, uz, vx, vy, vz = bx - ax, by - ay, bz - az, cx - ax, cy - ay, cz - az
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    length = (nx * nx + ny * ny + nz * nz) ** 0.5
    return (nx / length, ny / length, nz / length)


def binary_stl(tris):
    out = [b"sphereguard I-beam (scripts/make_example_mesh.py), metres".ljust(80, b" ")]
    out.append(struct.pack("<I", len(tris)))
    for t in tris:
        out.append(struct.pack("<12fH", *normal(t), *t[0], *t[1], *t[2], 0))
    return b"".join(out)


def ascii_stl(tris):
    lines = ["solid ibeam"]
    for t in tris:
        lines.append("  facet normal %.9g %.9g %.9g" % normal(t))
        lines.append("    outer loop")
        for p in t:
            lines.append("      vertex %.9g %.9g %.9g" % p)
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid ibeam")
    return ("\n".join(lines) + "\n").encode()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("out", help="output .stl file")
    parser.add_argument("--length", type=float, default=2.0, help="along x (m)")
    parser.add_argument("--flange-width", type=float, default=0.30, help="along y (m)")
    parser.add_argument("--depth", type=float, default=0.60, help="along z (m)")
    parser.add_argument("--flange-thickness", type=float, default=0.02, help="(m)")
    parser.add_argument("--web-thickness", type=float, default=0.012, help="(m)")
    parser.add_argument("--ascii", action="store_true", help="ASCII STL instead of binary")
    args = parser.parse_args()
    if not (0 < args.web_thickness < args.flange_width and 0 < 2 * args.flange_thickness < args.depth
            and args.length > 0):
        sys.exit("make_example_mesh.py: expected 0 < web < flange width, 0 < 2 flange < depth")
    tris = ibeam_triangles(args.length, args.flange_width, args.depth, args.flange_thickness,
                           args.web_thickness)
    data = ascii_stl(tris) if args.ascii else binary_stl(tris)
    with open(args.out, "wb") as f:
        f.write(data)


if __name__ == "__main__":
    main()
