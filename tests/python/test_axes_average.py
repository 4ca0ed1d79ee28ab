#!/usr/bin/python3
"""Tests of scripts/axes_average.py on synthetic dense series written with h5py: eps_v along x is
-(1 - e^-t) + 0.5 (1 - e^(-t/10)), along z and y the same with -0.25 in place of 0.5, so the mean over the
axes is -(1 - e^-t), which never rises; the minimum along x is at t* = ln(20)/0.9, in closed form.

Run: /usr/bin/python3 -W ignore tests/python/test_axes_average.py   (unittest)
"""
import importlib.util
import math
import os
import subprocess
import tempfile
import unittest

import h5py
import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SCRIPT = os.path.join(ROOT, "scripts", "axes_average.py")
spec = importlib.util.spec_from_file_location("axes_average", SCRIPT)
aa = importlib.util.module_from_spec(spec)
spec.loader.exec_module(aa)

T = np.linspace(0.0, 100.0, 100001)


def eps(t, c):
    return -(1.0 - np.exp(-t)) + c * (1.0 - np.exp(-t / 10.0))


def write(path, c, t=T):
    with h5py.File(path, "w") as f:
        for name, v in (("eps_v", eps(t, c)), ("gamma", -2.0 * eps(t, c))):
            f[f"creepkit/series/{name}/time"] = t
            f[f"creepkit/series/{name}/value"] = v


class AxesAverage(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.p = {k: os.path.join(self.dir.name, f"{k}.h5") for k in "xzy"}
        write(self.p["x"], 0.5)
        write(self.p["z"], -0.25)
        write(self.p["y"], -0.25)

    def tearDown(self):
        self.dir.cleanup()

    def test_the_anisotropic_rise_cancels_in_the_mean(self):
        j = os.path.join(self.dir.name, "out.json")
        aa.main([self.p["x"], self.p["z"], self.p["y"], "--at", "1,50", "--json", j])
        import json
        out = json.load(open(j))
        ts = math.log(20.0) / 0.9
        self.assertAlmostEqual(out["x"]["t_min"], ts, delta=1e-3)
        emin = eps(np.array(ts), 0.5)
        self.assertAlmostEqual(out["x"]["eps_v_min"], float(emin), delta=1e-7)  # the grid: 1e-3 apart
        self.assertAlmostEqual(out["x"]["rise_after_min_rel"], float((eps(np.array(100.0), 0.5) - emin) / -emin),
                               delta=1e-7)
        self.assertAlmostEqual(out["x"]["largest_rise_rel"], out["x"]["rise_after_min_rel"], delta=1e-12)
        self.assertEqual(out["z"]["largest_rise_rel"], 0.0)
        self.assertLess(out["mean"]["largest_rise_rel"], 1e-12)  # round-off of the mean
        self.assertGreater(out["mean"]["t_min"], 30.0)  # flat to round-off beyond: e^-30
        self.assertAlmostEqual(out["mean"]["eps_v_at"]["1"], -(1.0 - math.exp(-1.0)), delta=1e-12)
        self.assertAlmostEqual(out["mean"]["gamma_at"]["50"], 2.0 * (1.0 - math.exp(-50.0)), delta=1e-12)

    def test_largest_rise_is_the_largest_increase_in_time_order(self):
        self.assertEqual(aa.largest_rise(np.array([3.0, 1.0, 2.0, 0.0, 1.5])), 1.5)
        self.assertEqual(aa.largest_rise(np.array([3.0, 2.0, 1.0])), 0.0)

    def test_series_at_other_times_are_refused_with_the_file_named(self):
        write(self.p["y"], -0.25, t=T * 1.0000001)
        r = subprocess.run(["/usr/bin/python3", SCRIPT, self.p["x"], self.p["z"], self.p["y"]],
                           capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(self.p["y"], r.stderr)
        self.assertIn("other times", r.stderr)


if __name__ == "__main__":
    unittest.main()
