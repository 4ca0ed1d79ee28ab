#!/usr/bin/python3
"""Tests of the D_c map's analysis (scripts/dc-map/analyze_map.py) and figure (scripts/plots/dc_map.py) on
synthetic trajectories written with h5py in the creepkit layout (docs/file-format.md): the series merged
with the frames' observables, the contact changes between frames, the dt/2 comparison, and the plotted
curves and map values against answers computed here.

Run: /usr/bin/python3 -W ignore tests/python/test_dc_map.py   (unittest)
"""
import csv
import importlib.util
import os
import sys
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def load(path, name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(ROOT, path))
    m = importlib.util.module_from_spec(spec)
    sys.path.insert(0, os.path.dirname(os.path.join(ROOT, path)))
    spec.loader.exec_module(m)
    return m


def write_traj(path, scale=1.0):
    """Dense series at t = 10, 20, ..., 100; frames at t = 0, 1, 10, 100 (10 and 100 shared); gamma = scale
    * ln(1 + t), eps_v = -t/1000; contacts per frame: {(0,1),(1,2)}, {(0,1),(2,3)}, {(2,3)}, {(0,2),(2,3)}."""
    ts = np.arange(10.0, 101.0, 10.0)
    tf = np.array([0.0, 1.0, 10.0, 100.0])
    pairs = [[(0, 1), (1, 2)], [(0, 1), (2, 3)], [(2, 3)], [(0, 2), (2, 3)]]
    with h5py.File(path, "w") as f:
        for name, fn in (("gamma", lambda t: scale * np.log1p(t)), ("eps_v", lambda t: -t / 1000.0)):
            f["creepkit/series/%s/time" % name] = ts
            f["creepkit/series/%s/value" % name] = fn(ts)
            f["observables/%s/value" % name] = fn(tf)
        f["creepkit/frames/time"] = tf
        flat = np.array([p for fr in pairs for p in fr], dtype=np.int64)
        f["creepkit/contacts/pairs"] = flat
        f["creepkit/contacts/offset"] = np.cumsum([0] + [len(fr) for fr in pairs]).astype(np.int64)
        f["creepkit/contacts/stored"] = np.ones(len(pairs), dtype=np.uint8)
        f["particles/grains/position/value"] = np.zeros((len(tf), 4, 3))
    return ts, tf


class DcMapAnalysis(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.am = load("scripts/dc-map/analyze_map.py", "analyze_map")

    def test_SeriesMergeTheFramesBeforeTheFirstDenseEntryEachTimeOnce(self):
        p = os.path.join(self.tmp.name, "a.h5")
        write_traj(p)
        with h5py.File(p, "r") as f:
            t, g = self.am.series(f, "gamma")
        want_t = np.array([0.0, 1.0] + list(np.arange(10.0, 101.0, 10.0)))
        np.testing.assert_array_equal(t, want_t)
        np.testing.assert_allclose(g, np.log1p(want_t), rtol=0, atol=0)

    def test_ContactChangesCountPairsLostAndGainedBetweenConsecutiveFrames(self):
        p = os.path.join(self.tmp.name, "b.h5")
        write_traj(p)
        with h5py.File(p, "r") as f:
            broken, made = self.am.contact_changes(f)
        # (1,2) lost, (2,3) made; (0,1) lost; (0,2) made
        self.assertEqual((broken, made), (2, 2))

    def test_DtCheckIsTheLargestGammaDifferenceOverTheLargestGamma(self):
        d1, d2 = os.path.join(self.tmp.name, "r1"), os.path.join(self.tmp.name, "r2")
        os.makedirs(d1, exist_ok=True)
        os.makedirs(d2, exist_ok=True)
        write_traj(os.path.join(d1, "traj.h5"), 1.0)
        write_traj(os.path.join(d2, "traj.h5"), 1.01)
        ts = np.arange(10.0, 101.0, 10.0)
        want = np.max(np.abs(0.01 * np.log1p(ts))) / np.max(np.log1p(ts))
        self.assertAlmostEqual(self.am.dt_check(d1, d2), want, places=14)


class DcMapFigure(unittest.TestCase):
    def test_CurvesAreTheMergedSeriesAndTheMapTheSummaryColumns(self):
        tmp = tempfile.TemporaryDirectory()
        rows = [{"D_c": "0.05", "packing_seed": "7", "tau_1_t0": "10", "log_slope_last_decade_rel": "0.07",
                 "eps_v_rise_rel": "0.05"},
                {"D_c": "0.1", "packing_seed": "7", "tau_1_t0": "50", "log_slope_last_decade_rel": "0.01",
                 "eps_v_rise_rel": "0.08"}]
        for r, scale in zip(rows, (1.0, 2.0)):
            d = os.path.join(tmp.name, "dc%g_s%d" % (float(r["D_c"]), int(r["packing_seed"])))
            os.makedirs(d)
            write_traj(os.path.join(d, "traj.h5"), scale)
        summary = os.path.join(tmp.name, "summary.csv")
        with open(summary, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        m = load("scripts/plots/dc_map.py", "dc_map")
        import matplotlib.pyplot as plt
        figs = []
        orig = plt.subplots

        def keep(*a, **k):
            fig, ax = orig(*a, **k)
            figs.append(fig)
            return fig, ax
        plt.subplots = keep
        try:
            m.main([summary, tmp.name, "--out", os.path.join(tmp.name, "fig")])
        finally:
            plt.subplots = orig
        self.assertTrue(os.path.getsize(os.path.join(tmp.name, "fig_curves.png")) > 1000)
        self.assertTrue(os.path.getsize(os.path.join(tmp.name, "fig_map.png")) > 1000)
        curves, the_map = figs
        ax_gamma_t, ax_gamma_tau = curves.axes[0], curves.axes[1]
        t_want = np.array([1.0] + list(np.arange(10.0, 101.0, 10.0)))  # t > 0 only on log axes
        for k, (r, scale) in enumerate(zip(rows, (1.0, 2.0))):
            x, y = ax_gamma_t.get_lines()[k].get_data()
            np.testing.assert_array_equal(x, t_want)
            np.testing.assert_allclose(y, scale * np.log1p(t_want), rtol=1e-15)
            x2, _ = ax_gamma_tau.get_lines()[k].get_data()
            np.testing.assert_allclose(x2, t_want / float(r["tau_1_t0"]), rtol=1e-15)
        x, y = the_map.axes[0].get_lines()[0].get_data()
        np.testing.assert_array_equal(x, [0.05, 0.1])
        np.testing.assert_array_equal(y, [0.07, 0.01])
        _, y2 = the_map.axes[1].get_lines()[0].get_data()
        np.testing.assert_array_equal(y2, [0.05, 0.08])


if __name__ == "__main__":
    unittest.main()
