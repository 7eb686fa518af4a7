"""The Python examples (python/examples/*.py): each runs as written from the repository root and
prints values that the module and NumPy brute force confirm here; docs/python.md shows each one
exactly as the file holds it.

Run by ctest `python_examples` with Debian's /usr/bin/python3 and PYTHONPATH=<build>/python (the
examples inherit both).
"""
import math
import os
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import sphereguard as sg

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = os.path.join(ROOT, "python", "examples")
Q = np.radians([90, -10, 75, 0, 90, 0])  # the configuration the examples query (rad)


def run_example(name, *args):
    """Runs python/examples/<name> from the repository root; its stdout as {key: rest of line}."""
    done = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)
    if done.returncode != 0:
        raise AssertionError(f"{name} exited {done.returncode}:\n{done.stdout}\n{done.stderr}")
    lines = {}
    for line in done.stdout.splitlines():
        key, _, rest = line.partition(": ") if not line.startswith("<") else (line, "", "")
        lines[key] = rest
    return lines


def numbers(text):
    return [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text)]


def brute_clearance(centers, radii, env, radius):
    """Clearance of each body to its nearest environment sphere: min_j |c - e_j| - r - R."""
    d = np.linalg.norm(centers[:, None, :] - env[None, :, :], axis=2)
    return d.min(axis=1) - radii - radius


def doc_mismatches(markdown, examples_dir):
    """Where the "## Examples" part of docs/python.md and the example files differ: a section whose
    python block is not its linked file's text, a file no section shows, a section without one."""
    part = markdown.split("\n## Examples\n", 1)[-1].split("\n## ", 1)[0]
    problems, shown = [], set()
    for section in part.split("\n### ")[1:]:
        title = section.splitlines()[0]
        link = re.search(r"\(\.\./python/examples/(\w+\.py)\)", section)
        block = re.search(r"```python\n(.*?)```", section, re.S)
        if not link or not block:
            problems.append(f"{title}: no example link and python block")
            continue
        shown.add(link.group(1))
        with open(os.path.join(examples_dir, link.group(1))) as f:
            if f.read() != block.group(1):
                problems.append(f"{title}: the block is not {link.group(1)}")
    for name in sorted(set(os.listdir(examples_dir)) - shown):
        if name.endswith(".py"):
            problems.append(f"{name}: in no section")
    return problems


class DocsShowTheExamplesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(os.path.join(ROOT, "docs", "python.md")) as f:
            cls.markdown = f.read()

    def test_every_example_is_shown_as_written(self):
        self.assertEqual(doc_mismatches(self.markdown, EXAMPLES), [])
        self.assertGreaterEqual(self.markdown.count("](../python/examples/"), 5)

    def test_a_changed_or_missing_example_is_seen(self):
        # negative controls: one changed line, and one section less
        changed = self.markdown.replace("robot = sg.Robot(scene)", "robot = sg.Robot()", 1)
        self.assertNotEqual(changed, self.markdown)
        self.assertEqual(len(doc_mismatches(changed, EXAMPLES)), 1)
        start = self.markdown.index("\n### ", self.markdown.index("\n## Examples\n"))
        end = self.markdown.index("\n### ", start + 1)
        self.assertEqual(len(doc_mismatches(self.markdown[:start] + self.markdown[end:], EXAMPLES)),
                         1)


class ExamplesRunTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.robot = sg.Robot()
        cls.spheres = sg.spherize()
        cls.index = sg.SphereIndex(cls.spheres)

    def test_queries(self):
        out = run_example("queries.py")
        self.assertEqual(numbers(out["spheres"])[0], len(self.spheres))
        want = brute_clearance(self.robot.sphere_centers(Q), self.robot.sphere_radii,
                               self.spheres.centers, self.spheres.radius)
        np.testing.assert_allclose(numbers(out["clearance"]), want, atol=2e-6)
        self.assertEqual(out["collide"], str(bool(want.min() < 0)))
        minimum, body = numbers(out["min clearance"])
        self.assertAlmostEqual(minimum, want.min(), delta=2e-6)
        self.assertEqual(int(body), int(np.argmin(want)))
        zero = brute_clearance(self.robot.sphere_centers(np.zeros(6)), self.robot.sphere_radii,
                               self.spheres.centers, self.spheres.radius)
        self.assertEqual(out["zero pose collides"], "True")  # negative case: the zero pose
        self.assertLess(zero.min(), 0.0)

    def test_batches(self):
        out = run_example("batches.py")
        lo, hi = self.robot.joint_limits.T
        qs = np.random.default_rng(0).uniform(lo, hi, size=(10000, 6))
        batch = self.robot.sphere_centers_batch(qs)
        free = sum(not self.index.collide(c, self.robot.sphere_radii) for c in batch)
        self.assertEqual(numbers(out["configurations"]), [10000, free])
        self.assertTrue(0 < free < 10000)
        clearest, value = numbers(out["clearest"])
        want = brute_clearance(batch[int(clearest)], self.robot.sphere_radii,
                               self.spheres.centers, self.spheres.radius)
        self.assertAlmostEqual(value, want.min(), delta=2e-6)

    def test_bridge_job(self):
        job = sg.run_bridge()
        with tempfile.TemporaryDirectory() as tmp:
            out = run_example("bridge_job.py", tmp)
            files = set(os.listdir(tmp))
        self.assertEqual(out["verdict"], job.verdict)
        self.assertTrue(out["verdict"].startswith("SAFE"))
        self.assertEqual(out["trajectory"], "(88, 6)")
        self.assertAlmostEqual(float(out["min distance"]), np.nanmin(job.distances[:, :5]),
                               delta=1e-6)
        self.assertEqual(set(out["files"].split()), files - {".sphereguard.lock"})
        self.assertTrue({"report.html", "joints.svg", "distances.svg", "trajectory.csv",
                         "certificate.json"} <= files)

    def test_poses(self):
        out = run_example("poses.py")
        q = np.array(numbers(out["q"]))
        target, normal = np.array([0.0, 0.76, 0.50]), np.array([0.0, 0.0, -1.0])
        # the pose re-checked here from forward kinematics and the index (docs/bridge.md)
        X = self.robot.tool_pose(q)
        tip, axis = X[:3, 3], X[:3, 2]
        to_target = target - tip
        self.assertLess(np.linalg.norm(to_target - np.dot(to_target, axis) * axis), 0.002)
        self.assertLess(abs(np.linalg.norm(to_target) - 0.10), 0.005)
        self.assertLess(math.degrees(math.acos(np.clip(np.dot(axis, -normal), -1, 1))), 45 + 1e-9)
        lo, hi = self.robot.joint_limits.T
        self.assertTrue(((q >= lo) & (q <= hi)).all())
        self.assertGreater(brute_clearance(self.robot.sphere_centers(q), self.robot.sphere_radii,
                                           self.spheres.centers, self.spheres.radius).min(), 0.0)
        self.assertEqual(out["verified"], "True")
        solver = sg.PoseSolver()
        check = solver.check_trajectory(np.stack([solver.home, q]))
        self.assertEqual(out["check"], f"{check.safe} {check.verdict}")
        self.assertTrue(out["plan"].startswith("solved "))
        self.assertEqual(out["planned check"], "True")

    def test_urdf_robot(self):
        out = run_example("urdf_robot.py")
        # the flange of the default scene's DH arm, 0.30 m higher (the URDF's base is at the origin)
        flange = self.robot.link_poses(Q)[-1][:3, 3] + [0.0, 0.0, 0.30]
        np.testing.assert_allclose(numbers(out["flange"]), flange, atol=2e-6)
        # the same clearance as the scene's arm against the bridge where it stands
        want = self.index.distance(self.robot.sphere_centers(Q), self.robot.sphere_radii)
        minimum, body = numbers(out["min clearance"])
        self.assertAlmostEqual(minimum, want.min_clearance, delta=2e-6)
        self.assertEqual(int(body), want.min_body)


if __name__ == "__main__":
    unittest.main()
