#!/usr/bin/python3
"""Writes the example scans of scenes/scan_example.yaml (standard library only, deterministic).

Two scanner stations look at the inner face of the right I-beam of the default bridge, 0.25 to
0.75 m along it (away from the cleaning path in the plane x = 0). The real beam there carries a
refurbishment the drawings miss: a vertical stiffener plate, 12 mm thick, welded to the web at
x = 0.5 m between the flanges and reaching the bottom flange's tip. Each station samples what it
sees on a 6 mm grid (occlusion by the stiffener included) and adds range noise along its beams
(sigma 0.5 mm, clipped at 3 sigma). The points are stored in each station's own frame (the
scanner at the origin, axes parallel to the world's), so the scene places them with `position`.

    /usr/bin/python3 scripts/make_example_scan.py [OUT_DIR]   (default: scenes/scans)

writes bridge_scan_a.ply (binary little-endian PLY) and bridge_scan_b.pcd (binary PCD with the
station as VIEWPOINT).
"""
import math
import os
import random
import struct
import sys

SPACING = 0.006  # m, the scan grid
SIGMA = 0.0005  # m, range noise
X_RANGE = (0.25, 0.75)  # m, the scanned stretch of the beam
WEB_FACE_Y = 0.694  # inner face of the right beam's web (web centre y = 0.70, 12 mm thick)
FLANGE_TOP_Z = 0.52  # top face of the bottom flange
FLANGE_TIP_Y = 0.55
WEB_TOP_Z = 1.08  # underside of the top flange
# The stiffener (missing from the drawings): an axis-aligned box in W.
STIFFENER = ((0.494, FLANGE_TIP_Y, FLANGE_TOP_Z), (0.506, WEB_FACE_Y, WEB_TOP_Z))
STATIONS = {"a": (0.20, 0.25, 0.75), "b": (0.80, 0.25, 0.75)}


def grid(a0, a1, b0, b1):
    """Grid points (a, b) covering [a0, a1] x [b0, b1] at SPACING, ends included."""
    na = max(1, round((a1 - a0) / SPACING))
    nb = max(1, round((b1 - b0) / SPACING))
    for i in range(na + 1):
        for j in range(nb + 1):
            yield a0 + (a1 - a0) * i / na, b0 + (b1 - b0) * j / nb


def surface_points():
    """(point, outward normal) samples of every surface in the scanned region."""
    (sx0, sy0, sz0), (sx1, sy1, sz1) = STIFFENER
    for x, z in grid(X_RANGE[0], X_RANGE[1], FLANGE_TOP_Z, WEB_TOP_Z):  # web face
        if not sx0 < x < sx1:
            yield (x, WEB_FACE_Y, z), (0.0, -1.0, 0.0)
    for x, y in grid(X_RANGE[0], X_RANGE[1], FLANGE_TIP_Y, WEB_FACE_Y):  # flange top face
        if not sx0 < x < sx1:
            yield (x, y, FLANGE_TOP_Z), (0.0, 0.0, 1.0)
    for y, z in grid(sy0, sy1, sz0, sz1):  # the stiffener's two large faces
        yield (sx0, y, z), (-1.0, 0.0, 0.0)
        yield (sx1, y, z), (1.0, 0.0, 0.0)
    for x, z in grid(sx0, sx1, sz0, sz1):  # its free edge at the flange tip
        yield (x, sy0, z), (0.0, -1.0, 0.0)


def blocked(station, point):
    """True when the segment station -> point passes through the stiffener's interior."""
    lo, hi = STIFFENER
    t0, t1 = 0.0, 1.0 - 1e-9
    for k in range(3):
        d = point[k] - station[k]
        if abs(d) < 1e-12:
            if not lo[k] < station[k] < hi[k]:
                return False
            continue
        a, b = (lo[k] - station[k]) / d, (hi[k] - station[k]) / d
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
        if t0 >= t1:
            return False
    return True


def scan(station, rng):
    """Points seen from the station, in its frame, with clipped range noise."""
    out = []
    for p, n in surface_points():
        ray = [p[k] - station[k] for k in range(3)]
        length = math.sqrt(sum(c * c for c in ray))
        if sum(ray[k] * n[k] for k in range(3)) >= 0.0 or blocked(station, p):
            continue  # faces away from the station, or hidden behind the stiffener
        noise = max(-3 * SIGMA, min(3 * SIGMA, rng.gauss(0.0, SIGMA)))
        out.append(tuple(ray[k] * (1.0 + noise / length) for k in range(3)))
    return out


def write_binary(path, header, points):
    """The header text, then x y z of every point as little-endian float32."""
    with open(path, "wb") as f:
        f.write(header.encode())
        for p in points:
            f.write(struct.pack("<3f", *p))


def write_ply(path, points):
    write_binary(path, (
        "ply\nformat binary_little_endian 1.0\n"
        "comment sphereguard example scan, station frame (m); scripts/make_example_scan.py\n"
        f"element vertex {len(points)}\nproperty float x\nproperty float y\nproperty float z\n"
        "end_header\n"
    ), points)


def write_pcd(path, points):
    write_binary(path, (
        "# .PCD v0.7 - sphereguard example scan, station frame (m)\nVERSION 0.7\n"
        "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
        f"WIDTH {len(points)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(points)}\n"
        "DATA binary\n"
    ), points)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("scenes", "scans")
    os.makedirs(out, exist_ok=True)
    rng = random.Random(20240611)
    for name, writer, ext in (("a", write_ply, "ply"), ("b", write_pcd, "pcd")):
        points = scan(STATIONS[name], rng)
        path = os.path.join(out, f"bridge_scan_{name}.{ext}")
        writer(path, points)
        print(f"{path}: {len(points)} points, station at {STATIONS[name]} (world, m)")


if __name__ == "__main__":
    main()
