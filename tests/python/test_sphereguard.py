"""Tests of the `sphereguard` Python module against brute force (NumPy) and the C++ library's rules.

Run by ctest (tests/CMakeLists.txt): `python_module` with Debian's /usr/bin/python3 and
PYTHONPATH=<build>/python, `python_installed` with a venv's python into which pip installed the
package (no PYTHONPATH).
"""
import ast
import json
import math
import os
import pathlib
import pydoc
import re
import tempfile
import types
import unittest
import warnings

import numpy as np

import sphereguard as sg

R = 0.02  # the paper's environment radius (m)
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def brute_clearance(centers, radii, env, radius):
    """Clearance of each body to its nearest environment sphere: min_j |c - e_j| - r - R."""
    d = np.linalg.norm(centers[:, None, :] - env[None, :, :], axis=2)
    nearest = d.argmin(axis=1)
    return d[np.arange(len(centers)), nearest] - radii - radius, nearest


def box_signed_distance(box, points):
    """Exact signed distance from points (n, 3) to a scene.json box (negative inside)."""
    rotation = np.array(box["rotation"])
    p = (points - np.array(box["center"])) @ rotation  # rows: rotation^T (p - c)
    q = np.abs(p) - np.array(box["half_extents"])
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
    return outside + np.minimum(q.max(axis=1), 0.0)


class SpacingTest(unittest.TestCase):
    def test_paper_numbers(self):
        rule = sg.spacing(0.02, 0.044, 0.006)
        self.assertIsInstance(rule, sg.SpacingRule)
        self.assertAlmostEqual(rule.line_spacing, 0.0799, places=4)
        self.assertAlmostEqual(rule.square_spacing, 0.0565, places=4)
        self.assertAlmostEqual(rule.hex_spacing, 0.0692, places=4)
        self.assertAlmostEqual(rule.s, math.sqrt(0.064**2 - 0.05**2), places=12)
        self.assertEqual((rule.env_radius, rule.robot_radius, rule.safety), (0.02, 0.044, 0.006))
        self.assertEqual(repr(rule), "SpacingRule(env_radius=0.02, robot_radius=0.044, safety=0.006, "
                                     "s=0.03995, line_spacing=0.0798999, square_spacing=0.0564978, "
                                     "hex_spacing=0.0691954)")
        with self.assertRaises(AttributeError):  # read-only
            rule.s = 1.0

    def test_bad_values_raise_value_error(self):
        with self.assertRaisesRegex(ValueError, "must be larger than the safety distance"):
            sg.spacing(0.02, 0.044, 0.03)
        with self.assertRaises(sg.InputError):
            sg.spacing(float("nan"), 0.044, 0.006)


class SpherizeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.result = sg.spherize()

    def test_default_bridge_is_safe(self):
        r = self.result
        self.assertTrue(r.safe)
        self.assertEqual(r.radius, R)
        self.assertEqual(r.centers.shape, (len(r), 3))
        self.assertGreaterEqual(r.guaranteed_clearance, 0.006)
        cert = r.certificate
        self.assertEqual(cert["sphere_count"], len(r))
        self.assertTrue(cert["safe"])
        self.assertEqual(cert["guaranteed_clearance"], r.guaranteed_clearance)
        # every centre lies on the surface of some box of the structure (float storage rounding)
        boxes = sg.Scene.default().structure["boxes"]
        self.assertEqual(len(boxes), 7)
        sd = np.stack([box_signed_distance(b, r.centers) for b in boxes])
        self.assertLess(np.abs(sd).min(axis=0).max(), 1e-5)
        self.assertGreater(sd.min(axis=0).min(), -1e-5)  # none inside a box

    def test_square_layout_needs_more_spheres(self):
        square = sg.spherize(layout="square")
        self.assertTrue(square.safe)
        self.assertGreater(len(square), len(self.result))

    def test_unsafe_set_is_refused_unless_allowed(self):
        # The paper's square grid at its line spacing d = 0.08 m: the flaw of docs/safety.md.
        with self.assertRaisesRegex(ValueError, "below the requested safety"):
            sg.spherize(layout="square", spacing=0.08)
        flawed = sg.spherize(layout="square", spacing=0.08, allow_unsafe=True)
        self.assertFalse(flawed.safe)
        self.assertLess(flawed.guaranteed_clearance, 0.006)
        self.assertFalse(flawed.certificate["safe"])
        with self.assertRaisesRegex(ValueError, "must be larger than the safety distance"):
            sg.spherize(safety=0.05)  # Ds above R: no spacing can prove it
        scene = sg.Scene.default()
        self.assertEqual(scene.env_radius, R)
        self.assertIn("boxes", scene.structure)

    def test_spacing_follows_the_scenes_smallest_robot_sphere(self):
        # The covering model's smallest sphere is 0.030 m, below env_spheres.robot_radius 0.044 m:
        # the set is spaced (and certified) for 0.030 m, and a warning names both radii.
        text = ("structure:\n  boxes:\n    - {name: b, center: [0, 0, 0], "
                "half_extents: [0.2, 0.2, 0.2]}\n")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            covering = sg.spherize(sg.Scene.parse(text + "robot:\n  spheres: covering\n"))
            paper = sg.spherize(sg.Scene.parse(text))
        self.assertAlmostEqual(covering.certificate["robot_radius"], 0.030, places=12)
        self.assertEqual(paper.certificate["robot_radius"], 0.044)
        self.assertEqual(len(caught), 1)  # negative control: the paper's spheres agree, no warning
        self.assertIn("0.03 m", str(caught[0].message))
        self.assertIn("0.044 m", str(caught[0].message))
        self.assertGreater(len(covering), len(paper))

    def test_virtual_surface_lies_on_the_spheres(self):
        vertices, triangles = sg.virtual_surface(self.result, resolution=0.008)
        self.assertEqual(vertices.shape[1], 3)
        self.assertEqual(triangles.shape[1], 3)
        self.assertGreater(len(triangles), 10 * len(self.result))
        self.assertLess(triangles.max(), len(vertices))
        # f = min_j |x - e_j| - R is about zero at every vertex (within the grid's crease error)
        index = sg.SphereIndex(self.result)
        f = index.surface_distance(vertices).distance
        self.assertLess(np.abs(f).max(), 0.008)
        self.assertLess(np.median(np.abs(f)), 0.001)
        with self.assertRaisesRegex(ValueError, "resolution"):
            sg.virtual_surface(self.result, resolution=-1.0)

    def test_scene_errors_name_the_source(self):
        with self.assertRaisesRegex(ValueError, "my.yaml"):
            sg.Scene.parse("env_spheres: {radius: -1}\n", "my.yaml")
        with self.assertRaisesRegex(ValueError, "no_such_scene.yaml"):
            sg.Scene.load("no_such_scene.yaml")


class IndexTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rng = np.random.default_rng(4)
        cls.env = rng.uniform(-1.0, 1.0, size=(3000, 3))
        cls.index = sg.SphereIndex(cls.env, R)
        cls.rng = rng

    def test_index_holds_the_same_centres(self):
        self.assertEqual(len(self.index), len(self.env))
        got = np.sort(self.index.centers.view("f8,f8,f8"), axis=0)
        want = np.sort(self.env.astype(np.float32).astype(np.float64).view("f8,f8,f8"), axis=0)
        np.testing.assert_array_equal(got, want)

    def test_far_from_the_origin_centres_and_distances_keep_their_precision(self):
        # A georeferenced set (UTM): stored about its own origin, not as float world coordinates.
        utm = np.array([512345.6, 6012345.7, 45.2])
        far = sg.SphereIndex(self.env + utm, R)
        got = np.sort(far.centers.view("f8,f8,f8"), axis=0).view("f8").reshape(-1, 3)
        want = np.sort((self.env + utm).view("f8,f8,f8"), axis=0).view("f8").reshape(-1, 3)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-6)
        centers = self.rng.uniform(-1.3, 1.3, size=(200, 3)) + utm
        radii = self.rng.uniform(0.0, 0.2, size=200)
        want, _ = brute_clearance(centers, radii, far.centers, R)
        np.testing.assert_allclose(far.distance(centers, radii, cutoff=10.0).clearance, want,
                                   atol=1e-6)

    def test_distance_matches_brute_force(self):
        centers = self.rng.uniform(-1.3, 1.3, size=(200, 3))
        radii = self.rng.uniform(0.0, 0.2, size=200)
        got = self.index.distance(centers, radii, cutoff=10.0)
        want, _ = brute_clearance(centers, radii, self.index.centers, R)
        np.testing.assert_allclose(got.clearance, want, atol=1e-6)
        # witnesses are rows of index.centers at the nearest distance
        d_w = np.linalg.norm(centers - self.index.centers[got.witness], axis=1) - radii - R
        np.testing.assert_allclose(d_w, want, atol=1e-6)
        self.assertFalse(got.beyond_cutoff.any())
        self.assertAlmostEqual(got.min_clearance, want.min(), delta=1e-6)
        self.assertEqual(got.min_body, int(np.argmin(got.clearance)))

    def test_cutoff_reports_at_least_the_cutoff(self):
        far = np.array([[10.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
        got = self.index.distance(far, 0.05, cutoff=1.0)
        self.assertTrue(got.beyond_cutoff[0])
        self.assertEqual(got.clearance[0], 1.0)
        self.assertEqual(got.witness[0], -1)
        self.assertFalse(got.beyond_cutoff[1])

    def test_collide_matches_brute_force(self):
        for _ in range(50):
            centers = self.rng.uniform(-1.2, 1.2, size=(5, 3))
            radii = np.full(5, 0.03)
            want, _ = brute_clearance(centers, radii, self.index.centers, R)
            if abs(want.min()) < 1e-5:
                continue  # too close to contact to call
            self.assertEqual(self.index.collide(centers, radii), bool(want.min() < 0))

    def test_batches_match_single_queries(self):
        configs = self.rng.uniform(-1.2, 1.2, size=(64, 7, 3))
        radii = np.array([0.2, 0.18, 0.1, 0.044, 0.11, 0.0, 0.0])
        hits = self.index.collide_batch(configs, radii, threads=2)
        batch = self.index.distance_batch(configs, radii, threads=2)
        self.assertEqual(hits.shape, (64,))
        self.assertEqual(batch.clearance.shape, (64, 7))
        for c in range(64):
            self.assertEqual(hits[c], self.index.collide(configs[c], radii))
            one = self.index.distance(configs[c], radii)
            np.testing.assert_array_equal(batch.clearance[c], one.clearance)
            self.assertEqual(batch.min_body[c], one.min_body)
            self.assertEqual(batch.min_clearance[c], one.min_clearance)

    def test_negative_thread_counts_are_refused(self):
        configs = self.rng.uniform(-1.2, 1.2, size=(8, 3, 3))
        for threads in (-1, -2, -64):
            with self.assertRaisesRegex(ValueError, rf"threads: expected 0 \(all cores\) or a "
                                                    rf"positive count, got {threads}"):
                self.index.collide_batch(configs, 0.05, threads=threads)
            with self.assertRaisesRegex(ValueError, "threads"):
                self.index.distance_batch(configs, 0.05, threads=threads)
        # negative control: 0 (all cores) and 1 are accepted and agree
        np.testing.assert_array_equal(self.index.collide_batch(configs, 0.05, threads=0),
                                      self.index.collide_batch(configs, 0.05, threads=1))

    def test_surface_distance_and_gradient(self):
        points = self.rng.uniform(-1.2, 1.2, size=(100, 3))
        got = self.index.surface_distance(points, cutoff=10.0)
        want, nearest = brute_clearance(points, np.zeros(100), self.index.centers, R)
        np.testing.assert_allclose(got.distance, want, atol=1e-6)
        direction = points - self.index.centers[nearest]
        direction /= np.linalg.norm(direction, axis=1)[:, None]
        np.testing.assert_allclose(got.gradient, direction, atol=1e-5)

    def test_bad_input_raises(self):
        with self.assertRaisesRegex(ValueError, r"centers: expected .*\(n, 3\).*got shape \(4, 2\)"):
            self.index.distance(np.zeros((4, 2)))
        with self.assertRaisesRegex(ValueError, "radii"):
            self.index.distance(np.zeros((4, 3)), np.zeros(3))
        with self.assertRaises(ValueError):
            self.index.collide(np.array([[float("nan"), 0.0, 0.0]]))
        with self.assertRaises(ValueError):
            sg.SphereIndex(np.zeros((3, 3)), -1.0)

    def test_array_likes_are_accepted(self):
        centers = self.rng.uniform(-1.0, 1.0, size=(6, 3))
        want = self.index.distance(centers, 0.05).clearance
        for same in [centers.tolist(), np.asfortranarray(centers),
                     np.repeat(centers, 2, axis=0)[::2]]:
            np.testing.assert_array_equal(self.index.distance(same, 0.05).clearance, want)
        # a float32 NumPy scalar radius is a number (0.05 in float32)
        np.testing.assert_allclose(self.index.distance(centers, np.float32(0.05)).clearance, want,
                                   atol=1e-8)
        with self.assertRaisesRegex(TypeError, "radii"):
            self.index.distance(centers, "abc")

    def test_empty_set_and_no_bodies(self):
        empty = sg.SphereIndex(np.zeros((0, 3)), R)
        got = empty.distance(np.zeros((2, 3)), 0.1)
        self.assertTrue(got.beyond_cutoff.all())
        self.assertFalse(empty.collide(np.zeros((2, 3)), 0.1))
        none = self.index.distance(np.zeros((0, 3)))
        self.assertEqual(none.min_body, -1)


class LiveIndexTest(unittest.TestCase):
    """LiveIndex against NumPy brute force over the live parts, through adds and removals."""

    def check(self, live, parts, rng, origin):
        env = np.concatenate([parts[p] for p in sorted(parts)]) if parts else np.zeros((0, 3))
        bodies = origin + rng.uniform(-1.2, 1.2, size=(40, 3))
        radii = rng.uniform(0.0, 0.2, size=40)
        got = live.distance(bodies, radii)
        if len(env) == 0:
            self.assertTrue(got.beyond_cutoff.all())
            return
        want, _ = brute_clearance(bodies, radii, env, R)
        near = want < 0.99
        np.testing.assert_allclose(got.clearance[near], want[near], atol=2e-6)
        # The witness is a live id: part * 2**32 + row of part_centers(part).
        for i in np.flatnonzero(near):
            part, k = divmod(int(got.witness[i]), 2**32)
            e = live.part_centers(part)[k]
            self.assertAlmostEqual(np.linalg.norm(bodies[i] - e) - radii[i] - R,
                                   got.clearance[i], delta=1e-9)
        for i in range(len(bodies)):
            hit = live.collide(bodies[i:i + 1], radii[i])
            if want[i] < 0.0:
                self.assertTrue(hit, i)
            if want[i] > 2e-5:
                self.assertFalse(hit, i)

    def run_updates(self, origin, seed):
        rng = np.random.default_rng(seed)
        live = sg.LiveIndex(R, origin)
        parts = {}
        for step in range(120):
            if len(parts) < 4 or rng.uniform() < 0.5:
                centre = origin + rng.uniform(-1.0, 1.0, size=3)
                patch = centre + rng.uniform(-0.15, 0.15, size=(int(rng.integers(1, 400)), 3))
                part = live.add(patch)
                parts[part] = live.part_centers(part)
                np.testing.assert_allclose(parts[part], patch, atol=1e-5)
            else:
                part = int(rng.choice(sorted(parts)))
                live.remove(part)
                del parts[part]
            self.assertEqual(live.parts, sorted(parts))
            self.assertEqual(len(live), sum(len(c) for c in parts.values()))
            self.check(live, parts, rng, origin)
        live.wait_for_compaction()
        self.check(live, parts, rng, origin)
        live.compact()
        self.check(live, parts, rng, origin)

    def test_updates_match_brute_force(self):
        self.run_updates(np.zeros(3), 1)

    def test_updates_match_brute_force_at_utm_coordinates(self):
        self.run_updates(np.array([512345.6, 6012345.7, 45.2]), 2)

    def test_bad_calls(self):
        live = sg.LiveIndex(R)
        with self.assertRaises(ValueError):
            live.remove(0)
        with self.assertRaises(ValueError):
            live.add(np.zeros((0, 3)))
        with self.assertRaises(ValueError):
            live.add(np.zeros((4, 2)))
        with self.assertRaises(ValueError):
            sg.LiveIndex(R, [0.0, 1.0])
        self.assertIn("0 spheres", repr(live))


class RobotTest(unittest.TestCase):
    def test_denso_spheres_against_the_bridge(self):
        robot = sg.Robot()
        self.assertEqual(robot.dof, 6)
        self.assertEqual(robot.sphere_model, "paper")
        np.testing.assert_allclose(robot.sphere_radii, [0.20, 0.18, 0.10, 0.044, 0.11])
        limits = robot.joint_limits
        self.assertEqual(limits.shape, (6, 2))
        self.assertTrue((limits[:, 0] < limits[:, 1]).all())
        q = np.zeros(6)
        centers = robot.sphere_centers(q)
        self.assertEqual(centers.shape, (5, 3))
        # The flange (link 6) and the nozzle sphere move together with the tool frame.
        poses = robot.link_poses(q)
        self.assertEqual(len(poses), 7)
        np.testing.assert_allclose(poses[0][:3, 3], [0.0, 0.0, -0.30], atol=1e-12)
        tip = robot.tool_pose(q)
        self.assertLess(np.linalg.norm(tip[:3, 3] - centers[3]), 0.044)  # tip inside the nozzle

    def test_sphere_model_names(self):
        # The scene file's names are accepted; another is refused naming the argument and the names.
        covering = sg.Robot(sphere_model="covering")
        self.assertEqual(covering.sphere_model, "covering")
        self.assertGreater(len(covering.sphere_radii), 5)
        for bad in ("cubes", "", "Paper"):
            with self.assertRaises(ValueError) as caught:
                sg.Robot(sphere_model=bad)
            message = str(caught.exception)
            self.assertIn("sphere_model: expected 'paper', 'covering', 'urdf'", message)
            self.assertIn("got '%s'" % bad, message)
        with self.assertRaises(ValueError) as caught:
            sg.run_bridge(robot_spheres="cubes")
        self.assertIn("robot_spheres: expected 'paper'", str(caught.exception))

    def test_batch_centres_feed_the_batch_queries(self):
        robot = sg.Robot()
        rng = np.random.default_rng(9)
        lo, hi = robot.joint_limits.T
        qs = rng.uniform(lo, hi, size=(32, 6))
        batch = robot.sphere_centers_batch(qs)
        self.assertEqual(batch.shape, (32, 5, 3))
        for c in range(0, 32, 7):
            np.testing.assert_array_equal(batch[c], robot.sphere_centers(qs[c]))
        index = sg.SphereIndex(sg.spherize())
        hits = index.collide_batch(batch, robot.sphere_radii)
        for c in range(32):
            self.assertEqual(hits[c], index.collide(batch[c], robot.sphere_radii))
        with self.assertRaisesRegex(ValueError, r"q: expected an array of shape \(6,\)"):
            robot.sphere_centers(np.zeros(5))

    def test_configuration_queries_match_the_per_configuration_api(self):
        # FK + collide / distance of whole arrays against sphere_centers + collide / distance per
        # row, for the paper and the covering spheres, 1 and 2 threads.
        index = sg.SphereIndex(sg.spherize())
        rng = np.random.default_rng(15)
        for model in ("paper", "covering"):
            robot = sg.Robot(sphere_model=model)
            lo, hi = robot.joint_limits.T
            qs = rng.uniform(lo, hi, size=(203, 6))
            hits = robot.collide_configurations(index, qs, threads=1)
            self.assertEqual(hits.shape, (203,))
            self.assertEqual(hits.dtype, np.bool_)
            np.testing.assert_array_equal(hits, robot.collide_configurations(index, qs, threads=2))
            d = robot.distance_configurations(index, qs, cutoff=2.0)
            self.assertEqual(d.min_clearance.shape, (203,))
            agree = 0
            for c in range(203):
                centers = robot.sphere_centers(qs[c])
                single = index.distance(centers, robot.sphere_radii, cutoff=2.0)
                self.assertAlmostEqual(d.min_clearance[c], single.min_clearance, delta=1e-5)
                if abs(single.min_clearance) > 1e-4:  # the float kinematics may flip a touch
                    self.assertEqual(hits[c], index.collide(centers, robot.sphere_radii))
                    agree += 1
                if single.min_clearance < 0:
                    self.assertTrue(hits[c])
            self.assertGreater(agree, 190)
            self.assertTrue(hits.any() and not hits.all())
        # Negative control: other configurations give other clearances.
        other = robot.distance_configurations(index, qs[::-1].copy(), cutoff=2.0)
        self.assertFalse(np.allclose(other.min_clearance, d.min_clearance, atol=1e-3))
        with self.assertRaisesRegex(ValueError, r"qs: expected an array of shape \(configs, 6\)"):
            robot.collide_configurations(index, np.zeros((4, 5)))
        bad = np.zeros((2, 6))
        bad[1, 2] = np.nan
        with self.assertRaisesRegex(ValueError, "configuration 1 joint 3"):
            robot.distance_configurations(index, bad)
        self.assertEqual(robot.collide_configurations(index, np.zeros((0, 6))).shape, (0,))


class BridgeJobTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.job = sg.run_bridge()

    def test_default_bridge_is_safe_and_distances_match_the_index(self):
        run = self.job
        self.assertTrue(run.safe)
        self.assertTrue(run.verdict.startswith("SAFE"))
        self.assertEqual(run.summary["waypoints"], 88)
        self.assertTrue(run.solved.all())
        self.assertEqual(run.trajectory.shape, (88, 6))
        self.assertEqual(run.distances.shape, (88, 7))
        self.assertTrue(run.segments_certified.all())
        self.assertEqual(run.failures, [""] * 88)
        # d1..d5 recomputed here from the poses: the robot's spheres against a fresh index.
        robot, index = sg.Robot(), sg.SphereIndex(sg.spherize())
        for w in range(0, 88, 5):
            d = index.distance(robot.sphere_centers(run.trajectory[w]), robot.sphere_radii)
            np.testing.assert_allclose(run.distances[w, :5], d.clearance, atol=1e-9)
        self.assertGreaterEqual(np.nanmin(run.distances[:, :5]), 0.0)

    def test_outputs_are_written(self):
        with tempfile.TemporaryDirectory() as out:
            self.job.write(pathlib.Path(out))
            # the files of `sphereguard bridge --out` (docs/python.md), the report and plots included
            for name in ["trajectory.csv", "distances.csv", "summary.json", "certificate.json",
                         "env_spheres.csv", "scene.json", "report.html", "joints.svg",
                         "distances.svg"]:
                self.assertTrue(os.path.getsize(os.path.join(out, name)) > 0, name)
            with open(os.path.join(out, "report.html")) as f:
                self.assertIn(self.job.verdict.split(":")[0], f.read())
            with open(os.path.join(out, "distances.svg")) as f:
                self.assertTrue(f.read().startswith("<?xml"))
            # report=False: one output set without the report; the old report files are removed
            self.job.write(out, report=False)
            for name in ["report.html", "joints.svg", "distances.svg"]:
                self.assertFalse(os.path.exists(os.path.join(out, name)), name)
            self.assertTrue(os.path.exists(os.path.join(out, "trajectory.csv")))
            # The set reads back verified: the spheres are the run's, the certificate names them.
            read = sg.read_sphere_set(out)
            self.assertIsInstance(read, sg.SphereSetFiles)
            self.assertEqual(read.centers.shape, (self.job.summary["env_spheres"], 3))
            self.assertEqual(len(read), len(read.centers))
            self.assertEqual(read.radius, R)
            self.assertEqual(read.certificate["sphere_file"]["count"], len(read.centers))
            self.assertEqual(repr(read), f"SphereSetFiles({len(read)} spheres, radius=0.02)")
            csv = os.path.join(out, "env_spheres.csv")
            with open(csv) as f:
                rows = f.read().splitlines(keepends=True)
            with open(csv, "w") as f:  # one row missing: refused, naming both files
                f.writelines(rows[:-1])
            with self.assertRaisesRegex(ValueError, "certificate.json and .*env_spheres.csv"):
                sg.read_sphere_set(out)

    def test_failed_waypoints_are_nan_and_named(self):
        # The arm's base 1.5 m lower: the upper waypoints are out of reach and must fail.
        with open(os.path.join(ROOT, "scenes", "bridge.yaml")) as f:
            text = f.read()
        self.assertIn("base_position: [0.0, 0.0, -0.30]", text)
        scene = sg.Scene.parse(text.replace("base_position: [0.0, 0.0, -0.30]",
                                            "base_position: [0.0, 0.0, -1.80]"), "low_base.yaml")
        run = sg.run_bridge(scene)
        self.assertFalse(run.safe)
        self.assertTrue(run.verdict.startswith("UNSAFE"))
        failed = ~run.solved
        self.assertTrue(failed.any())
        self.assertTrue(np.isnan(run.trajectory[failed]).all())
        self.assertTrue(np.isnan(run.distances[failed]).all())
        self.assertFalse(np.isnan(run.trajectory[run.solved]).any())
        self.assertTrue(all(run.failures[w] for w in np.flatnonzero(failed)))
        self.assertFalse(run.segments_certified[failed[:-1] | failed[1:]].any())

    def test_own_targets_array_reproduces_the_corner_path(self):
        import json
        import tempfile

        # The default run's waypoints (scene.json, exact JSON doubles) as an (N, 6) array.
        with tempfile.TemporaryDirectory() as out:
            self.job.write(out)
            with open(os.path.join(out, "scene.json")) as f:
                waypoints = json.load(f)["path"]["waypoints"]
        targets = np.array([w["position"] + w["normal"] for w in waypoints])
        self.assertEqual(targets.shape, (88, 6))
        run = sg.run_bridge(targets=targets)
        self.assertTrue(run.safe, run.verdict)
        self.assertEqual(run.summary["waypoints"], 88)
        np.testing.assert_allclose(run.trajectory, self.job.trajectory, atol=1e-6)
        # A few targets of its own, normals of any length; bad arrays are refused by name.
        few = np.array([[0.0, 0.694, 1.0 - 0.08 * i, 0.0, -2.0, 0.0] for i in range(6)])
        small = sg.run_bridge(None, targets=few)
        self.assertEqual(small.trajectory.shape, (6, 6))
        self.assertTrue(small.solved.all(), small.failures)
        with self.assertRaisesRegex(ValueError, r"targets\[2\]: normal \(nx, ny, nz\) is zero"):
            bad = few.copy()
            bad[2, 3:] = 0.0
            sg.run_bridge(targets=bad)
        with self.assertRaisesRegex(ValueError, r"targets: expected an array of shape \(n, 6\)"):
            sg.run_bridge(targets=few[:, :5])
        with self.assertRaisesRegex(ValueError, "at least 2 targets"):
            sg.run_bridge(targets=few[:1])

    def test_scene_without_task_is_refused(self):
        plate = "structure:\n  plates:\n    - {name: p, center: [0, 0, 1], size: [1, 1], thickness: 0.1}\n"
        with self.assertRaisesRegex(ValueError, "task"):
            sg.run_bridge(sg.Scene.parse(plate, "no_task.yaml"))

class PoseSolverTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.solver = sg.PoseSolver()
        cls.robot = sg.Robot()
        cls.job = sg.run_bridge()

    def check_pose(self, q, target, normal):
        """The checks recomputed here from forward kinematics and the index."""
        X = self.robot.tool_pose(q)
        tip, axis = X[:3, 3], X[:3, 2]
        to_target = target - tip
        aim = np.linalg.norm(to_target - np.dot(to_target, axis) * axis)
        self.assertLess(aim, 0.002)
        self.assertLess(abs(np.linalg.norm(to_target) - 0.10), 0.005)
        self.assertLess(math.degrees(math.acos(np.clip(np.dot(axis, -normal), -1, 1))), 45.0 + 1e-9)
        lo, hi = self.robot.joint_limits.T
        self.assertTrue(((q >= lo) & (q <= hi)).all())
        self.assertFalse(self.solver.environment.collide(self.robot.sphere_centers(q),
                                                         self.robot.sphere_radii))

    def test_warm_and_cold_solves_pass_independent_checks(self):
        for w in range(5, 88, 10):
            # a target 0.10 m ahead of the job's nozzle, its normal 20 deg off the nozzle axis
            X = self.robot.tool_pose(self.job.trajectory[w])
            tip, axis, side = X[:3, 3], X[:3, 2], X[:3, 0]
            target = tip + 0.10 * axis
            normal = -math.cos(0.35) * axis + math.sin(0.35) * side
            warm = self.solver.solve(target, normal, self.job.trajectory[w - 1])
            self.assertTrue(warm.success, warm.failure)
            self.assertEqual(warm.failure, "")
            self.check_pose(warm.q, target, normal)
            cold = self.solver.solve_cold(target, normal, attempts=24)
            self.assertTrue(cold.success, cold.failure)
            self.check_pose(cold.q, target, normal)
            self.assertTrue(self.solver.verify(cold.q, target, normal).success)

    def test_check_trajectory_as_the_command_line(self):
        good = self.solver.check_trajectory(self.job.trajectory)
        self.assertIsInstance(good, sg.TrajectoryCheck)
        self.assertTrue(good.safe, good.verdict)
        self.assertEqual((good.configurations, good.segments), (88, 87))
        self.assertEqual(good.segments_certified, 87)
        self.assertEqual((good.collision_free, good.joints_in_limits), (88, 88))
        self.assertAlmostEqual(good.min_clearance_m, np.nanmin(self.job.distances[:, :5]),
                               delta=1e-9)
        at, sphere = good.min_clearance_at
        self.assertEqual(good.per_configuration[at - 1].min_clearance_m, good.min_clearance_m)
        self.assertEqual(good.per_configuration[at - 1].min_sphere, sphere)
        self.assertEqual(good.to_dict()["per_segment"][3]["from"], good.per_segment[3].from_)
        self.assertEqual((good.per_segment[3].from_, good.per_segment[3].to), (4, 5))
        self.assertTrue(all(s.checked and s.certified for s in good.per_segment))
        self.assertEqual(repr(good), f"TrajectoryCheck(88 configurations, 87 segments; {good.verdict})")
        qs = self.job.trajectory.copy()
        qs[4] = 0.0     # the zero pose collides
        qs[10] = np.nan  # a missing pose
        bad = self.solver.check_trajectory(qs)
        self.assertFalse(bad.safe)
        self.assertEqual(bad.collision_free, 86)
        missing = bad.per_configuration[10]
        self.assertEqual((missing.configuration, missing.present), (11, False))
        self.assertIsNone(missing.collision_free)
        self.assertIsNone(missing.min_clearance_m)
        self.assertIs(bad.per_configuration[4].collision_free, False)
        self.assertLess(bad.per_configuration[4].min_clearance_m, 0.0)
        self.assertFalse(bad.per_segment[9].checked)  # 10 -> 11: one end missing
        self.assertIsNone(bad.per_segment[9].min_clearance_m)
        self.assertTrue(bad.verdict.startswith("UNSAFE"))

    def test_plan_motion_returns_certified_segments(self):
        # home (the default scene's folded pose) to the job's first waypoint and on to its last:
        # every returned segment re-checks SAFE with check_trajectory, independently of the planner
        home = self.solver.home
        self.assertEqual(home.shape, (6,))
        for start, goal in [(home, self.job.trajectory[0]),
                            (self.job.trajectory[0], self.job.trajectory[-1])]:
            plan = self.solver.plan_motion(start, goal, seed=2)
            self.assertEqual(plan["status"], "solved", plan["message"])
            w = plan["waypoints"]
            self.assertEqual(w.ndim, 2)
            self.assertEqual(w.shape[1], 6)
            np.testing.assert_array_equal(w[0], start)
            np.testing.assert_array_equal(w[-1], goal)
            self.assertEqual(plan["min_clearance_m"].shape, (len(w) - 1,))
            self.assertEqual(plan["t_s"].shape, (len(w),))
            self.assertTrue((np.diff(plan["t_s"]) >= 0).all())
            self.assertGreater(plan["duration_s"], 0.0)
            self.assertGreaterEqual(plan["timings_ms"]["total"], plan["timings_ms"]["plan"])
            for k in range(len(w) - 1):
                check = self.solver.check_trajectory(w[k:k + 2])
                self.assertTrue(check.safe, check.verdict)
        # a colliding start (the zero pose) is refused, naming the robot sphere
        refused = self.solver.plan_motion(np.zeros(6), home)
        self.assertEqual(refused["status"], "start_invalid")
        self.assertIsNotNone(refused["invalid_sphere"])
        self.assertEqual(refused["waypoints"].shape, (0, 6))
        with self.assertRaises(ValueError):
            self.solver.plan_motion(np.zeros(3), home)

    def test_failures_are_reported(self):
        far = self.solver.solve_cold(np.array([10.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]),
                                     attempts=2)
        self.assertFalse(far.success)
        self.assertTrue(far.failure.startswith("out of reach (margin -"), far.failure)
        X = self.robot.tool_pose(self.job.trajectory[0])
        target = X[:3, 3] + 0.10 * X[:3, 2]
        bad = self.solver.verify(np.zeros(6), target, -X[:3, 2])
        self.assertFalse(bad.success)
        self.assertFalse(bad.collision_free)
        self.assertIn("collision", bad.failure)
        self.assertRegex(bad.failure, r"robot sphere '\w+' touches .* on '[\w/]+'")
        with self.assertRaisesRegex(ValueError, "unit normal"):
            self.solver.solve(target, np.array([0.0, 0.0, 2.0]))


class SevenJointArmTest(unittest.TestCase):
    """A 7-joint URDF arm (tests/data/arms/iiwa_like.yaml): every array has 7 joint columns."""

    @classmethod
    def setUpClass(cls):
        cls.scene = sg.Scene.load(os.path.join(ROOT, "tests", "data", "arms", "iiwa_like.yaml"))
        cls.robot = sg.Robot(cls.scene)
        cls.solver = sg.PoseSolver(cls.scene)
        cls.job = sg.run_bridge(cls.scene)

    def test_job_solver_and_check_take_seven_joints(self):
        self.assertEqual(self.robot.dof, 7)
        self.assertTrue(self.job.safe, self.job.verdict)
        self.assertEqual(self.job.trajectory.shape, (12, 7))
        self.assertEqual(self.job.summary["joints"], 7)
        self.assertEqual(self.job.summary["joint_names"], ["a%d" % k for k in range(1, 8)])
        X = self.robot.tool_pose(self.job.trajectory[3])
        target = X[:3, 3] + 0.10 * X[:3, 2]
        pose = self.solver.solve(target, -X[:3, 2], self.job.trajectory[2])
        self.assertTrue(pose.success, pose.failure)
        self.assertEqual(pose.q.shape, (7,))
        self.assertTrue(self.solver.check_trajectory(self.job.trajectory).safe)
        # Negative controls: six joint values are refused, and the arm lying in the block collides.
        with self.assertRaisesRegex(ValueError, "q_start: expected 7 joint values, got 6"):
            self.solver.solve(target, -X[:3, 2], np.zeros(6))
        with self.assertRaisesRegex(ValueError, r"shape \(configs, 7\)"):
            self.solver.check_trajectory(self.job.trajectory[:, :6])
        flat = np.radians([[0.0, 90.0, 0.0, 0.0, 0.0, 0.0, 0.0]])
        self.assertFalse(self.solver.check_trajectory(flat).safe)
        with self.assertRaisesRegex(ValueError, "no configurations"):
            self.solver.check_trajectory(np.zeros((0, 7)))


class PathArgumentTest(unittest.TestCase):
    """Scene arguments take a Scene, a file path (str or pathlib.Path) or None (the default)."""

    SCENE = os.path.join(ROOT, "scenes", "bridge.yaml")

    def test_spherize_robot_and_solver_take_paths(self):
        want = sg.spherize(sg.Scene.load(self.SCENE))
        for path in (self.SCENE, pathlib.Path(self.SCENE)):
            got = sg.spherize(path)
            np.testing.assert_array_equal(got.centers, want.centers)
            self.assertEqual(sg.Robot(path).dof, 6)
        # the default bridge is the same scene as its file
        self.assertEqual(len(sg.spherize()), len(want))
        arm = os.path.join(ROOT, "tests", "data", "arms", "iiwa_like.yaml")
        self.assertEqual(sg.Robot(pathlib.Path(arm)).dof, 7)  # negative control: another scene
        self.assertEqual(len(sg.PoseSolver(pathlib.Path(arm)).environment),
                         len(sg.spherize(sg.Scene.load(arm))))

    def test_run_bridge_takes_a_path(self):
        run = sg.run_bridge(pathlib.Path(self.SCENE))
        self.assertTrue(run.safe, run.verdict)
        np.testing.assert_array_equal(run.trajectory, sg.run_bridge().trajectory)

    def test_bad_paths_and_types_are_refused(self):
        for call in (sg.spherize, sg.run_bridge, sg.Robot, sg.PoseSolver):
            with self.assertRaisesRegex(ValueError, "no_such_scene.yaml"):
                call(pathlib.Path("no_such_scene.yaml"))
            with self.assertRaises(TypeError):
                call(42)


class ReplanTest(unittest.TestCase):
    """BridgeRun.replan: a bracket added on the web breaks some waypoints; only they change."""

    def test_replan_changes_only_what_the_bracket_broke(self):
        with open(os.path.join(ROOT, "scenes", "bridge.yaml")) as f:
            text = f.read()
        bracket = ("  boxes:\n    - name: bracket\n      center: [0.10, 0.60, 0.80]\n"
                   "      half_extents: [0.04, 0.09, 0.04]\n")
        text = re.sub(r"^  boxes: \[\].*\n", bracket, text, count=1, flags=re.M)
        self.assertIn("bracket", text)
        with tempfile.TemporaryDirectory() as tmp:
            scene = pathlib.Path(tmp) / "updated.yaml"
            scene.write_text(text)
            old = sg.run_bridge()
            r = old.replan(scene)
            changes = r.changes
            self.assertGreater(changes["added_spheres"], 0)
            self.assertTrue(changes["broken_waypoints"])  # the bracket is in the wrist's way
            self.assertEqual(changes["missed_by_lookup"], 0)
            self.assertTrue(r.run.safe, r.run.verdict)
            resolved = [w - 1 for w in changes["resolved_waypoints"]]
            kept = np.setdiff1d(np.arange(len(old.trajectory)), resolved)
            np.testing.assert_array_equal(r.run.trajectory[kept], old.trajectory[kept])
            self.assertFalse(np.array_equal(r.run.trajectory[resolved], old.trajectory[resolved]))
            r.write(pathlib.Path(tmp) / "out", report=False)
            with open(pathlib.Path(tmp) / "out" / "summary.json") as f:
                self.assertEqual(json.load(f)["replan"]["broken_waypoints"],
                                 changes["broken_waypoints"])
            self.assertFalse((pathlib.Path(tmp) / "out" / "report.html").exists())
            # With the report: the replan's page, the change drawn on it (the CLI's page).
            r.write(pathlib.Path(tmp) / "with_report")
            page = (pathlib.Path(tmp) / "with_report" / "report.html").read_text()
            self.assertIn('id="sg-changes"', page)
            self.assertIn('"added_u32"', page)
            old.write(pathlib.Path(tmp) / "old")  # negative control: the plain bridge page
            plain = (pathlib.Path(tmp) / "old" / "report.html").read_text()
            self.assertNotIn('id="sg-changes"', plain)
            self.assertNotIn('"added_u32"', plain)
        with self.assertRaisesRegex(ValueError, "no_such_scene.yaml"):
            old.replan(pathlib.Path("no_such_scene.yaml"))


class UrdfRobotTest(unittest.TestCase):
    """Robot.from_urdf: a URDF arm without a scene, its base frame the world frame."""

    URDF = os.path.join(ROOT, "scenes", "denso_vm6083_spheres.urdf")

    def test_the_denso_urdf_has_the_dh_models_spheres(self):
        # scenes/denso_vm6083_spheres.urdf is the built-in DH Denso with the paper's five spheres;
        # the default scene's base is 0.30 m below the world origin, the bare URDF's at it.
        dh = sg.Robot()
        rng = np.random.default_rng(17)
        for path in (self.URDF, pathlib.Path(self.URDF)):
            urdf = sg.Robot.from_urdf(path, "flange")
            self.assertEqual((urdf.dof, urdf.sphere_model), (6, "urdf"))
            np.testing.assert_allclose(urdf.sphere_radii, dh.sphere_radii)
            np.testing.assert_allclose(urdf.joint_limits, dh.joint_limits, atol=1e-12)
        lo, hi = dh.joint_limits.T
        for q in rng.uniform(lo, hi, size=(20, 6)):
            np.testing.assert_allclose(urdf.sphere_centers(q),
                                       dh.sphere_centers(q) + [0.0, 0.0, 0.30], atol=1e-9)
        np.testing.assert_allclose(urdf.link_poses(np.zeros(6))[0], np.eye(4), atol=1e-12)
        # the default tool: the tip at the flange's origin
        flange = urdf.link_poses(q)[-1]
        np.testing.assert_allclose(urdf.tool_pose(q), flange, atol=1e-12)

    def test_generated_spheres_and_errors(self):
        bare = os.path.join(ROOT, "scenes", "denso_vm6083.urdf")
        with warnings.catch_warnings(record=True):
            warnings.simplefilter("always")
            generated = sg.Robot.from_urdf(bare, "flange", sphere_model="generate")
        self.assertEqual(generated.sphere_model, "generate")
        self.assertGreater(len(generated.sphere_radii), 5)
        with self.assertRaisesRegex(ValueError, "no_such_link"):
            sg.Robot.from_urdf(self.URDF, "no_such_link")
        with self.assertRaisesRegex(ValueError, "no_such.urdf"):
            sg.Robot.from_urdf("no_such.urdf", "flange")
        with self.assertRaisesRegex(ValueError, "sphere_model: expected"):
            sg.Robot.from_urdf(self.URDF, "flange", sphere_model="cubes")
        with self.assertRaises(ValueError):  # a bare URDF has no <sphere> elements
            sg.Robot.from_urdf(bare, "flange")


class ReprTest(unittest.TestCase):
    """Every public class has a readable repr() with its key facts (not "<... object at 0x>")."""

    @classmethod
    def setUpClass(cls):
        job = sg.run_bridge()
        solver = sg.PoseSolver()
        index = sg.SphereIndex(sg.spherize())
        robot = sg.Robot()
        qs = job.trajectory[:3].copy()
        qs[1] = 0.0  # the zero pose collides
        check = solver.check_trajectory(qs)
        cls.tmp = tempfile.TemporaryDirectory()
        job.write(cls.tmp.name, report=False)
        cls.instances = {
            "SpacingRule": sg.spacing(), "Scene": sg.Scene.default(), "SpherizeResult": sg.spherize(),
            "SphereIndex": index, "Robot": robot, "BridgeRun": job, "PoseSolver": solver,
            "Clearances": index.distance(robot.sphere_centers(qs[1]), robot.sphere_radii),
            "SurfaceDistances": index.surface_distance(np.zeros((2, 3))),
            "PoseSolution": solver.verify(qs[1], np.array([0.0, 0.76, 0.5]), np.array([0, 0, -1.0])),
            "TrajectoryCheck": check, "ConfigurationCheck": check.per_configuration[1],
            "SegmentCheck": check.per_segment[0], "SphereSetFiles": sg.read_sphere_set(cls.tmp.name),
            "ConfigurationDistances": robot.distance_configurations(index, qs[:3]),
            "Replan": job.replan(None),
            "LiveIndex": sg.LiveIndex(R),
        }
        cls.instances["LiveIndex"].add(np.zeros((2, 3)))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_every_class_has_a_readable_repr(self):
        classes = {name for name in sg.__all__ if isinstance(getattr(sg, name), type)
                   and not issubclass(getattr(sg, name), Exception)}
        self.assertEqual(set(self.instances), classes)
        for name, obj in self.instances.items():
            self.assertIsInstance(obj, getattr(sg, name))
            text = repr(obj)
            self.assertNotIn("object at 0x", text, name)
            self.assertIn(name, text)
        # negative control: a class without its own __repr__ is seen
        self.assertIn("object at 0x", repr(type("X", (), {})()))

    def test_reprs_show_the_key_facts(self):
        i = self.instances
        self.assertEqual(repr(i["Robot"]), "<sphereguard.Robot denso_vm6083: 6 joints, 5 spheres "
                                           "(paper), smallest radius 0.044 m>")
        n = len(i["SpherizeResult"])
        self.assertRegex(repr(i["SpherizeResult"]), rf"^<sphereguard.SpherizeResult {n} spheres, "
                         r"radius 0.02 m, safe: guaranteed clearance 0.006\d* m>$")
        self.assertEqual(repr(i["SphereIndex"]), f"<sphereguard.SphereIndex {n} spheres, radius 0.02 m>")
        self.assertEqual(repr(i["LiveIndex"]), "<sphereguard.LiveIndex 2 spheres in 1 parts, 1 runs>")
        self.assertIn("7 boxes, 0 meshes, 0 clouds; robot denso_vm6083 (6 joints); a task",
                      repr(i["Scene"]))
        self.assertEqual(repr(i["BridgeRun"]), "<sphereguard.BridgeRun 88 waypoints, 5 robot "
                         f"spheres, {n} environment spheres; {i['BridgeRun'].verdict}>")
        self.assertEqual(repr(i["Replan"]), "<sphereguard.Replan 0 spheres added, 0 waypoints "
                         f"solved again, 0 motions planned; {i['BridgeRun'].verdict}>")
        self.assertIn("6 joints, 5 robot spheres", repr(i["PoseSolver"]))
        self.assertIn("standoff 0.1 m, cone 45 deg", repr(i["PoseSolver"]))
        c = i["Clearances"]
        self.assertEqual(repr(c), f"Clearances(bodies=5, min_clearance={c.min_clearance:.6g}, "
                                  f"min_body={c.min_body})")
        self.assertRegex(repr(i["PoseSolution"]), r"^<sphereguard.PoseSolution failed: .*; 6 joints")
        self.assertTrue(repr(i["TrajectoryCheck"]).startswith(
            "TrajectoryCheck(3 configurations, 2 segments; UNSAFE"))
        self.assertRegex(repr(i["ConfigurationCheck"]),
                         r"^ConfigurationCheck\(2: COLLIDES, in limits, min_clearance_m=-")
        self.assertTrue(repr(i["SegmentCheck"]).startswith("SegmentCheck(1 -> 2: "))
        self.assertEqual(repr(i["SurfaceDistances"]),
                         "SurfaceDistances(points=2, min_distance=%.6g)"
                         % i["SurfaceDistances"].distance.min())


# "name(params) -> result", "(self: X) -> float" (a property) or "name(*args, **kwargs)"
SIGNATURE_LINE = re.compile(r"^(\d+\. )?(\w*\(.*\) -> .+|\w+\(\*args, \*\*kwargs\))$")


def split_parameters(signature):
    """Parameter names of one pybind11 signature line, '*' marking the keyword-only ones."""
    start = signature.index("(") + 1
    depth, quote, pieces, current = 0, None, [], ""
    for ch in signature[start:]:
        if quote:
            quote = None if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch in "([{":
            depth += 1
        elif ch in ")]}":
            if depth == 0:
                break
            depth -= 1
        elif ch == "," and depth == 0:
            pieces.append(current)
            current = ""
            continue
        current += ch
    pieces.append(current)
    names = [p.split(":")[0].split("=")[0].strip() for p in pieces if p.strip()]
    return [n for n in names if n != "self"]


def runtime_signatures(obj, name):
    """The parameter lists of a pybind11 function, one per overload, from its docstring."""
    lines = (obj.__doc__ or "").splitlines()
    pattern = re.compile(rf"^(\d+\. )?{re.escape(name)}\(")
    found = [line for line in lines if pattern.match(line)]
    if len(found) > 1:  # "name(*args, **kwargs)" then "1. name(...)", "2. name(...)"
        found = [line for line in found if line[0].isdigit()]
    return [split_parameters(line) for line in found]


def stub_parameters(node):
    args = node.args
    names = [a.arg for a in args.posonlyargs + args.args if a.arg != "self"]
    if args.vararg:
        names.append("*" + args.vararg.arg)
    elif args.kwonlyargs:
        names.append("*")
    return names + [a.arg for a in args.kwonlyargs]


def decorators(node):
    return {d.id for d in node.decorator_list if isinstance(d, ast.Name)}


def stub_members(class_node):
    members = {}
    for node in class_node.body:
        if isinstance(node, ast.FunctionDef):
            members.setdefault(node.name, []).append(node)
    return members


BOUND_METHOD = type(vars(sg.SphereIndex)["collide"])  # pybind11's instancemethod


def bound_members(cls):
    """What the bindings define on a class: public names and the dunder methods they add
    (__init__, __len__, __repr__; not the slot wrappers every class has)."""
    return {name: value for name, value in vars(cls).items()
            if not name.startswith("_") or isinstance(value, BOUND_METHOD)}


def own_docs(doc):
    """The parts of a pybind11 docstring that are not signatures, one per overload."""
    if doc is None:
        return [""]
    chunks, current = [], []
    for line in doc.splitlines():
        if SIGNATURE_LINE.match(line.strip()):
            chunks.append(current)
            current = []
        elif line.strip() != "Overloaded function.":
            current.append(line)
    chunks.append(current)
    texts = ["\n".join(c).strip() for c in chunks]
    # a plain docstring, or one text after each signature line (the first, "name(*args,
    # **kwargs)" of an overloaded function, has none)
    if len(texts) > 2 and "Overloaded function." in doc:
        texts = texts[2:]
    elif len(texts) == 2:
        texts = [texts[0] + texts[1]]
    return texts


def public_names(names):
    return {n for n in names if not n.startswith("_")}


class StubTest(unittest.TestCase):
    """The shipped type stubs (__init__.pyi, PEP 561 py.typed) match the compiled module."""

    @classmethod
    def setUpClass(cls):
        package = os.path.dirname(sg.__file__)
        cls.stub_path = os.path.join(package, "__init__.pyi")
        cls.marker = os.path.join(package, "py.typed")
        with open(cls.stub_path) as f:
            cls.tree = ast.parse(f.read(), cls.stub_path)
        cls.top = {}
        for node in cls.tree.body:
            if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
                cls.top.setdefault(node.name, []).append(node)
            elif isinstance(node, ast.AnnAssign):
                cls.top.setdefault(node.target.id, []).append(node)

    def test_package_layout(self):
        self.assertTrue(os.path.isfile(self.marker), self.marker)
        self.assertEqual(sg.__version__, "0.1.0")
        # The kernels' instruction set: the forced one when SPHEREGUARD_ISA is set.
        forced = os.environ.get("SPHEREGUARD_ISA")
        self.assertIn(sg.kernel_isa(), ("avx512", "avx2", "scalar"))
        if forced:
            self.assertEqual(sg.kernel_isa(), forced)
        self.assertIn("__version__", self.top)
        self.assertEqual(set(sg.__all__), public_names(dir(sg._sphereguard)))
        for name in sg.__all__:
            self.assertEqual(getattr(sg, name).__module__, "sphereguard", name)

    def test_stub_names_the_public_names(self):
        self.assertEqual(public_names(self.top), public_names(dir(sg)))

    def test_stub_names_every_member_and_parameter(self):
        for name in public_names(dir(sg)):
            obj, nodes = getattr(sg, name), self.top[name]
            if isinstance(obj, type) and issubclass(obj, Exception):
                continue
            if isinstance(obj, type):
                members = stub_members(nodes[0])
                bound = bound_members(obj)
                self.assertEqual(set(members), set(bound), name)
                for member, value in bound.items():
                    where = f"{name}.{member}"
                    is_property = isinstance(value, property)
                    self.assertEqual(is_property, "property" in decorators(members[member][0]),
                                     where)
                    if not is_property:
                        self.assertEqual(isinstance(value, staticmethod),
                                         "staticmethod" in decorators(members[member][0]), where)
                        self.assertEqual(runtime_signatures(getattr(obj, member), member),
                                         [stub_parameters(n) for n in members[member]], where)
            else:
                self.assertEqual(runtime_signatures(obj, name),
                                 [stub_parameters(n) for n in nodes], name)

    def test_parameter_parsing_can_fail(self):
        # negative control: a renamed parameter or a lost keyword-only marker is seen
        sig = runtime_signatures(sg.SphereIndex.collide, "collide")
        self.assertEqual(sig, [["centers", "radii", "*", "padding", "contact_tolerance"]])
        self.assertNotEqual(sig, [["centers", "radius", "*", "padding", "contact_tolerance"]])
        self.assertEqual(len(runtime_signatures(sg.SphereIndex.__init__, "__init__")), 2)


# An entry of a docstring's "Args:" section (python/src/arrays.cpp, doc()).
ARGS_ENTRY = re.compile(r"^    (\w+): \S")


def documented_arguments(text):
    """The argument names of an own docstring's "Args:" section, in order ([] without one)."""
    lines = text.splitlines()
    if "Args:" not in lines:
        return []
    return [m.group(1) for m in map(ARGS_ENTRY.match, lines[lines.index("Args:") + 1:]) if m]


def undocumented(namespace):
    """What lacks documentation among a module's public classes, functions, methods and
    properties: a name without a docstring of its own, or "name(a, b)" where the "Args:" entries
    are not the arguments a, b (one per argument, in signature order)."""
    missing = []
    for name in sorted(public_names(dir(namespace))):
        obj = getattr(namespace, name)
        if isinstance(obj, type):
            if not (obj.__doc__ or "").strip():
                missing.append(name)
            if issubclass(obj, Exception):
                continue
            members = [(f"{name}.{m}", raw, getattr(obj, m)) for m, raw in bound_members(obj).items()]
        else:
            members = [(name, obj, obj)]
        for where, raw, value in members:
            if isinstance(raw, property):
                if not all(t.strip() for t in own_docs(raw.__doc__)):
                    missing.append(where)
                continue
            texts = own_docs(value.__doc__)
            if not all(t.strip() for t in texts):
                missing.append(where)
            for params, text in zip(runtime_signatures(value, where.split(".")[-1]), texts):
                arguments = [p for p in params if p != "*"]
                if documented_arguments(text) != arguments:
                    missing.append(f"{where}({', '.join(arguments)})")
    return missing


class DocstringTest(unittest.TestCase):
    """Every public class, function, method and property has a docstring of its own, and every
    argument an "Args:" entry: help() explains each."""

    def test_every_public_callable_and_argument_is_documented(self):
        self.assertTrue(sg.__doc__)
        self.assertEqual(undocumented(sg), [])
        self.assertEqual(documented_arguments(sg.SphereIndex.collide.__doc__),
                         ["centers", "radii", "padding", "contact_tolerance"])

    def test_the_checker_flags_an_undocumented_dummy(self):
        # negative control: a module whose functions lack a docstring or an argument's entry
        dummy = types.ModuleType("dummy")

        def function(doc):
            f = lambda *args: None  # noqa: E731
            f.__doc__ = doc
            return f

        dummy.documented = function("documented(x: float) -> float\n\nIt.\n\nArgs:\n    x: an x.")
        dummy.half = function("half(x: float, y: float) -> float\n\nIt.\n\nArgs:\n    x: an x.")
        dummy.swapped = function("swapped(x: float, y: float) -> float\n\nIt.\n\nArgs:\n"
                                 "    y: a y.\n    x: an x.")
        dummy.bare = function("bare(x: float) -> float\n")
        dummy.NoDoc = type("NoDoc", (), {"__doc__": None,
                                         "method": function("method(self: NoDoc, k: int) -> int\n\n"
                                                            "It.")})
        self.assertEqual(undocumented(dummy), ["NoDoc", "NoDoc.method(k)", "bare", "bare(x)",
                                               "half(x, y)", "swapped(x, y)"])

    def test_an_undocumented_function_is_caught(self):
        # negative control: pybind11's bare signature is not a docstring
        self.assertEqual(own_docs("f(x: float) -> float\n"), [""])
        self.assertEqual(own_docs("f(*args, **kwargs)\nOverloaded function.\n\n1. f(x: int) -> int"
                                  "\n\nDoc.\n\n2. f(x: str) -> str\n"), ["Doc.", ""])
        self.assertEqual(own_docs(None), [""])
        self.assertEqual(own_docs("(self: sphereguard.X) -> float\n"), [""])  # a bare property
        self.assertEqual(own_docs("sqrt(2) s, the spacing (m)"), ["sqrt(2) s, the spacing (m)"])

    def test_help_shows_units_and_frames(self):
        text = pydoc.render_doc(sg.SphereIndex, renderer=pydoc.plaintext)
        self.assertIn("world frame", text)
        self.assertIn("(m)", text)
        self.assertIn("rad", pydoc.render_doc(sg.Robot, renderer=pydoc.plaintext))


if __name__ == "__main__":
    unittest.main()
