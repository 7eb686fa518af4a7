"""Runs the C++ examples (examples/, built by tests/consumer against the installed package) and
checks what they print against the Python module (the staged install) and NumPy brute force:
distances and collisions at a free and at a colliding configuration, a solved pose re-verified
from forward kinematics and an unreachable target refused, the bridge job's trajectory checked
SAFE and the same with a colliding configuration UNSAFE. Exit code 0 when all agree.

Usage: check_examples.py <examples build dir> <scratch dir>  (sphereguard importable)
"""
import math
import os
import re
import subprocess
import sys

import numpy as np

import sphereguard as sg

bin_dir, scratch = sys.argv[1], sys.argv[2]
failures = []


def run(name, *args):
    """(exit code, {key: rest of line}) of one example, its stdout echoed."""
    done = subprocess.run([os.path.join(bin_dir, name), *map(str, args)], capture_output=True,
                          text=True, timeout=300)
    print(f"$ {name} {' '.join(map(str, args))}  -> exit {done.returncode}\n{done.stdout}{done.stderr}")
    lines = {}
    for line in done.stdout.splitlines():
        key, _, rest = line.partition(": ")
        lines[key] = rest
    return done.returncode, lines


def numbers(text):
    return [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text)]


def expect(condition, what):
    if not condition:
        failures.append(what)


robot, spheres = sg.Robot(), sg.spherize()
env = spheres.centers

# (a) distance_collide: the default configuration is free, the zero pose collides.
for q_deg, colliding in [(None, False), ([0] * 6, True)]:
    code, out = run("distance_collide", *(q_deg or []))
    q = np.radians(q_deg if q_deg else numbers(out["q_deg"]))
    centers = robot.sphere_centers(q)
    d = np.linalg.norm(centers[:, None, :] - env[None, :, :], axis=2).min(axis=1)
    want = d - robot.sphere_radii - spheres.radius  # brute force over every environment sphere
    for i, name in enumerate(robot.sphere_names):
        got = numbers(out.get(f"sphere {name}", ""))
        expect(len(got) == 5 and np.allclose(got[:3], centers[i], atol=1e-7)
               and abs(got[4] - want[i]) < 2e-6, f"distance_collide {q_deg}: sphere {name}")
    minimum, body = numbers(out["min clearance"])
    expect(abs(minimum - want.min()) < 2e-6 and int(body) == int(np.argmin(want)),
           f"distance_collide {q_deg}: min clearance {minimum} body {body}, want {want.min()}")
    expect((want.min() < 0) == colliding, f"distance_collide {q_deg}: the reference disagrees")
    expect(out["collide"] == ("yes" if colliding else "no") and code == int(colliding),
           f"distance_collide {q_deg}: collide {out['collide']}, exit {code}")
    expect(numbers(out["environment"])[0] == len(spheres), "distance_collide: sphere count")

# (b) solve_pose: the default target solves and verifies here; a target 10 m away does not.
code, out = run("solve_pose")
target, normal = np.array(numbers(out["target"])[:3]), np.array(numbers(out["target"])[3:])
q = np.array(numbers(out["q"]))
X = robot.tool_pose(q)
tip, axis = X[:3, 3], X[:3, 2]
to_target = target - tip
expect(code == 0 and out["success"] == "yes", f"solve_pose: exit {code}")
expect(np.linalg.norm(to_target - np.dot(to_target, axis) * axis) < 0.002, "solve_pose: aim")
expect(abs(np.linalg.norm(to_target) - 0.10) < 0.005, "solve_pose: stand-off")
expect(math.degrees(math.acos(np.clip(np.dot(axis, -normal), -1, 1))) <= 45 + 1e-9,
       "solve_pose: cone")
lo, hi = robot.joint_limits.T
expect(((q >= lo) & (q <= hi)).all(), "solve_pose: joint limits")
expect(not sg.SphereIndex(spheres).collide(robot.sphere_centers(q), robot.sphere_radii),
       "solve_pose: collides")
expect(sg.PoseSolver().verify(q, target, normal).success, "solve_pose: PoseSolver.verify")
code, out = run("solve_pose", 10, 0, 0, 0, 0, 1)
expect(code == 1 and out["success"] == "no" and out["failure"].startswith("out of reach"),
       f"solve_pose 10 m away: exit {code}, {out.get('failure')}")

# (c) check_trajectory: the job's trajectory.csv is SAFE; with the zero pose at row 5, UNSAFE.
job, solver = sg.run_bridge(), sg.PoseSolver()  # the job writes the CSV a planner would
job.write(os.path.join(scratch, "job"), report=False)
good = os.path.join(scratch, "job", "trajectory.csv")
with open(good) as f:
    rows = f.read().splitlines()
header = rows[0].split(",")
bad_rows = list(rows)
cells = bad_rows[5].split(",")
bad_rows[5] = ",".join("0" if h.startswith("q") else c for h, c in zip(header, cells))
bad = os.path.join(scratch, "bad_trajectory.csv")
with open(bad, "w") as f:
    f.write("\n".join(bad_rows) + "\n")
# the reference reads the same file: the waypoints and the planned home motions, in degrees
columns = [k for k, h in enumerate(header) if re.fullmatch(r"q\d+_deg", h)]
qs_good = np.radians([[float(r.split(",")[k]) for k in columns] for r in rows[1:]])
qs_bad = qs_good.copy()
qs_bad[4] = 0.0
expect(len(columns) == 6 and len(qs_good) > 88, f"{good}: {len(columns)} joint columns")
for path, qs, safe in [(good, qs_good, True), (bad, qs_bad, False)]:
    code, out = run("check_trajectory", path)
    want = solver.check_trajectory(qs)
    expect(want.safe == safe, f"check_trajectory {path}: the reference says {want.verdict}")
    expect(code == (0 if safe else 1) and out["verdict"] == want.verdict,
           f"check_trajectory {path}: exit {code}, verdict {out.get('verdict')}")
    expect(numbers(out["configurations"]) == [len(qs), want.collision_free, want.joints_in_limits],
           f"check_trajectory {path}: counts")
    expect(numbers(out["segments"]) == [len(qs) - 1, want.segments_certified],
           f"check_trajectory {path}: segments")
    minimum, at = numbers(out["min clearance"])
    expect(abs(minimum - want.min_clearance_m) < 1e-9 and int(at) == want.min_clearance_at[0],
           f"check_trajectory {path}: min clearance {minimum} at {at}")
    expect(("configuration 5" in out) == (not safe), f"check_trajectory {path}: row 5 named")
code, out = run("check_trajectory", os.path.join(scratch, "no_such.csv"))
expect(code == 2, f"check_trajectory without a file: exit {code}")

if failures:
    print("examples: FAILED\n  " + "\n  ".join(failures), file=sys.stderr)
    sys.exit(1)
print("examples: all outputs agree with the Python module and brute force")
