#!/usr/bin/python3
"""Tests of scripts/permute_axes.py on a shipped test packing (64 octahedra, P = 1e-4): the cell, positions,
images and orientations of the output are those of the input turned by the permutation P, shift 1 followed
by shift 2 gives the input back, every minimum-image pair distance is kept, and (with CREEPKIT_BIN_DIR, the
directory of creepkit-creep) the output has the input's energy, pressure and contact number while its
internal stress is the input's turned by P.

Run: CREEPKIT_BIN_DIR=build/release/bin /usr/bin/python3 -W ignore tests/python/test_permute_axes.py
"""
import importlib.util
import os
import subprocess
import tempfile
import unittest

import h5py
import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
PACKING = os.path.join(ROOT, "tests", "data", "packings", "oct_n64_p1e-4_s4.h5")

spec = importlib.util.spec_from_file_location("permute_axes", os.path.join(ROOT, "scripts", "permute_axes.py"))
pa = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pa)


def state(path):
    """Simulation-frame h, r, image counters and rotation matrices of a packing (docs/file-format.md)."""
    with h5py.File(path, "r") as f:
        Q = f["creepkit/frames/rotation"][0]
        h = f["creepkit/frames/h"][0]
        g = f["particles/grains"]
        r = g["position/value"][0] @ Q.T
        q = pa.quat_mul(pa.quat_of(Q), g["orientation/value"][0])
        n = g["image/value"][0]
    return h, r, n, np.array([rotation(x) for x in q])


def rotation(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def min_image_distances(h, r):
    d = r[:, None, :] - r[None, :, :]
    s = d @ np.linalg.inv(h).T
    s -= np.round(s)
    return np.linalg.norm(s @ h.T, axis=-1)


def run(*args):
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "permute_axes.py"), *args], check=True)


class PermuteAxes(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        d = cls.dir.name
        cls.out = {s: os.path.join(d, f"shift{s}.h5") for s in (1, 2)}
        for s, p in cls.out.items():
            run(PACKING, p, "--shift", str(s))
        cls.back = os.path.join(d, "back.h5")
        run(cls.out[1], cls.back, "--shift", "2")

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_the_state_is_turned_by_the_permutation(self):
        h, r, n, R = state(PACKING)
        for s, path in self.out.items():
            P = pa.permutation(s)
            h2, r2, n2, R2 = state(path)
            np.testing.assert_array_equal(h2, P @ h @ P.T)
            np.testing.assert_allclose(r2, r @ P.T, rtol=0, atol=4e-15 * np.abs(h).max())
            np.testing.assert_array_equal(n2, n @ P.T.astype(n.dtype))
            np.testing.assert_allclose(R2, P @ R, rtol=0, atol=1e-14)
        self.assertTrue(np.array_equal(pa.permutation(1) @ np.array([1.0, 0, 0]), [0, 1.0, 0]))

    def test_shift_one_then_two_is_the_input(self):
        h, r, n, R = state(PACKING)
        h2, r2, n2, R2 = state(self.back)
        np.testing.assert_array_equal(h2, h)
        np.testing.assert_allclose(r2, r, rtol=0, atol=8e-15 * np.abs(h).max())
        np.testing.assert_array_equal(n2, n)
        np.testing.assert_allclose(R2, R, rtol=0, atol=2e-14)

    def test_pair_distances_are_kept(self):
        h, r, _, _ = state(PACKING)
        h2, r2, _, _ = state(self.out[1])
        np.testing.assert_allclose(min_image_distances(h2, r2), min_image_distances(h, r), rtol=0, atol=1e-13)

    def test_the_output_is_a_packing_of_the_same_energy(self):
        b = os.environ.get("CREEPKIT_BIN_DIR")
        if not b:
            self.fail("CREEPKIT_BIN_DIR is not set: the directory of creepkit-creep")
        obs = {}
        for name, path in (("in", PACKING), ("out", self.out[1])):
            traj = os.path.join(self.dir.name, f"{name}_traj.h5")
            subprocess.run([os.path.join(b, "creepkit-creep"), path, "-o", traj, "--sigma-ext", "0", "--duration",
                            "0.5", "--dt", "0.5", "--threads", "1", "-q"], check=True)
            with h5py.File(traj, "r") as f:
                o = f["observables"]
                Q = f["creepkit/frames/rotation"][0]
                obs[name] = {k: o[k + "/value"][0] for k in ("energy", "pressure_internal", "z")}
                obs[name]["sigma"] = Q @ o["sigma_int/value"][0] @ Q.T  # file frame -> simulation frame
        self.assertAlmostEqual(obs["out"]["energy"] / obs["in"]["energy"], 1.0, delta=1e-12)
        self.assertAlmostEqual(obs["out"]["pressure_internal"] / obs["in"]["pressure_internal"], 1.0, delta=1e-12)
        self.assertEqual(obs["out"]["z"], obs["in"]["z"])
        P = pa.permutation(1)
        np.testing.assert_allclose(obs["out"]["sigma"], P @ obs["in"]["sigma"] @ P.T, rtol=0,
                                   atol=1e-10 * obs["in"]["pressure_internal"])

    def test_refuses_to_overwrite_its_input_and_leaves_nothing_for_a_missing_one(self):
        d = self.dir.name
        r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "permute_axes.py"), PACKING, PACKING,
                            "--shift", "1"], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("must not be the input", r.stderr)
        missing = os.path.join(d, "missing.h5")
        r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "permute_axes.py"), missing,
                            os.path.join(d, "x.h5"), "--shift", "1"], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(missing, r.stderr)
        self.assertFalse(any(n.startswith("x.h5") for n in os.listdir(d)))


if __name__ == "__main__":
    unittest.main()
