#!/usr/bin/python3
"""Tests of the dilation check of scripts/reproduction_checks.py (result 2, judged to the common end of the
runs or to --until) and of scripts/reproduction_side_by_side.py, on a synthetic study directory written
with h5py: eps_v(t) = -1e-6 + 1e-8 ln²(t / 5 tau_1), whose minimum is at 5 tau_1 and whose rise after it
by t = X tau_1 is 1e-8 ln²(X/5) / 1e-6, known in closed form.

Run: /usr/bin/python3 -W ignore tests/python/test_reproduction_checks.py   (unittest)
"""
import importlib.util
import json
import math
import os
import sys
import tempfile
import unittest

import h5py
import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
TAU1 = 10.0  # [t_0]


def load(path, name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(ROOT, path))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


checks = load("scripts/reproduction_checks.py", "reproduction_checks")
side = load("scripts/reproduction_side_by_side.py", "reproduction_side_by_side")


def eps_v(x):
    return -1e-6 + 1e-8 * np.log(x / 5.0) ** 2


def rise(x_end):
    return 1e-8 * math.log(x_end / 5.0) ** 2 / 1e-6


def write_study(root, x_end, sigmas=(1e-7, 2e-7), packings=None):
    """One group "g": a main run per sigma_ext (eps_v scaled by sigma_ext/1e-7), dense log-spaced /macro;
    packings = {sigma_ext: [names]} gives a sigma_ext several packings with the same curves."""
    rows = []
    x = np.logspace(-4, math.log10(x_end), 4000)
    for s, pk in [(s, pk) for s in sigmas for pk in (packings or {}).get(s, ["p1"])]:
        name = f"sigma{s:g}" if pk == "p1" else f"sigma{s:g}_{pk}"
        os.makedirs(os.path.join(root, "g", name))
        k = s / 1e-7
        with h5py.File(os.path.join(root, "g", name, "uniform.h5"), "w") as f:
            f["macro/time"] = x * TAU1
            f["macro/eps_v"] = k * eps_v(x)
            f["macro/gamma"] = k * 1e-4 * np.log1p(x)
            f["macro/eps_xx"] = -k * 1e-4 * np.log1p(x)
            f["macro/eps_transverse"] = k * 1e-4 * np.log1p(x) * x / (1.0 + x)
        rows.append({"group": "g", "kind": "main", "run": name, "status": "done", "sigma_ext": s, "packing": pk})
    with open(os.path.join(root, "summary.json"), "w") as f:
        json.dump({"rows": rows, "description": "synthetic"}, f)
    with open(os.path.join(root, "g", "tau1.json"), "w") as f:
        json.dump({"tau1": TAU1}, f)


class DilationWindow(unittest.TestCase):
    def judge(self, x_end, until=None):
        with tempfile.TemporaryDirectory() as d:
            write_study(d, x_end)
            c = checks.Checks(d, "g", None, None, until=until)
            c.c2_c3_strain("g")
            return c.results[0]

    def test_judged_to_the_end_of_the_runs(self):
        r = self.judge(1000.0)
        self.assertTrue(r["reproduced"])
        for s, v in r["numbers"]["per_sigma"].items():
            k = s / 1e-7
            self.assertAlmostEqual(v["t_end_over_tau1"], 1000.0, places=6)
            self.assertLess(abs(v["t_min_over_tau1"] / 5.0 - 1.0), 0.05)  # the grid's 1/24 decade
            self.assertAlmostEqual(v["eps_v_min"] / (-1e-6 * k), 1.0, places=4)
            self.assertAlmostEqual(v["rise_over_abs_min"], rise(1000.0), delta=1e-3 * rise(1000.0))
            self.assertAlmostEqual(v["rise_within_100_over_abs_min"], rise(100.0), delta=1e-3 * rise(100.0))
            self.assertAlmostEqual(v["eps_v_100"] / (k * eps_v(100.0)), 1.0, places=5)

    def test_until_cuts_the_window(self):
        r = self.judge(1000.0, until=100.0)
        v = r["numbers"]["per_sigma"][1e-7]
        self.assertAlmostEqual(v["t_end_over_tau1"], 100.0, places=9)
        self.assertAlmostEqual(v["rise_over_abs_min"], rise(100.0), delta=1e-3 * rise(100.0))
        self.assertTrue(r["reproduced"])  # 9.0% >= 5%
        r = self.judge(1000.0, until=10.0)  # 0.48% < 5%
        self.assertAlmostEqual(r["numbers"]["per_sigma"][1e-7]["rise_over_abs_min"], rise(10.0),
                               delta=2e-2 * rise(10.0))
        self.assertFalse(r["reproduced"])

    def test_a_study_that_ends_at_100_tau1_is_judged_on_the_old_121_points(self):
        with tempfile.TemporaryDirectory() as d:
            write_study(d, 100.0)
            c = checks.Checks(d, "g", None, None)
            c.c2_c3_strain("g")
            v = c.results[0]["numbers"]["per_sigma"][1e-7]
            x = np.logspace(-3, 2, 121)
            k = int(np.argmin(eps_v(x)))
            self.assertAlmostEqual(v["t_min_over_tau1"], x[k], places=9)
            self.assertAlmostEqual(v["rise_over_abs_min"], rise(100.0), delta=1e-3 * rise(100.0))


class XiBeyondFirstPeak(unittest.TestCase):
    def test_a_negative_bin_below_contact_does_not_set_it(self):
        # C = NaN below 0.75, -0.1 in the bin of overlapping pairs (0.875), a peak at 1.125, then linear
        # to zero at 4.6: the first crossing from (0, 1) is at 0.875/1.1 = 0.795, the one after the peak 4.6.
        r = np.arange(0.125, 8.0, 0.25)
        c = np.where(r < 0.75, np.nan, 0.5 * (4.6 - r) / (4.6 - 1.125))
        c[r == 0.875] = -0.1
        self.assertAlmostEqual(checks.xi_beyond_first_peak(r, c), 4.6, places=12)

    def test_no_crossing_after_the_peak_is_nan(self):
        r = np.arange(0.125, 8.0, 0.25)
        self.assertTrue(math.isnan(checks.xi_beyond_first_peak(r, 1.0 / (1.0 + r))))
        self.assertTrue(math.isnan(checks.xi_beyond_first_peak(r, np.full_like(r, np.nan))))


class SideBySide(unittest.TestCase):
    def test_rows_carry_each_studys_verdict_and_numbers(self):
        with tempfile.TemporaryDirectory() as d:
            write_study(d, 1000.0)
            a = checks.Checks(d, "g", None, None, until=10.0)
            a.c2_c3_strain("g")
            b = checks.Checks(d, "g", None, None)
            b.c2_c3_strain("g")
            text = side.table({"results": a.results}, "A", {"results": b.results}, "B")
        lines = text.splitlines()
        self.assertEqual(lines[0], "| # | result | A | B |")
        self.assertEqual(len(lines), 10)  # header, rule, eight results
        row2 = lines[3]
        self.assertTrue(row2.startswith("| 2 |"))
        cells = [c.strip() for c in row2[1:-1].split(" | ")]  # "\\|" inside a cell is not a separator
        self.assertTrue(cells[2].startswith("**no**"))
        self.assertIn("by 10 τ_1", cells[2])
        self.assertTrue(cells[3].startswith("yes"))
        self.assertIn(f"{100 * rise(1000.0):.2g}% of", cells[3])
        self.assertIn(f"({100 * rise(100.0):.2g}% within 100 τ_1)", cells[3])
        self.assertIn("| 1 |", lines[2])
        self.assertEqual(side.g(1100.0, 2), "1100")
        self.assertEqual(side.g(0.0523, 2), "0.052")
        r8 = {"result": 8, "reproduced": False, "title": "S", "numbers": {
            "per_group": {"p1e-4": {"a_over_sigma": {1e-7: 31.0}, "min_r2": 0.99}}, "slope_ratio_main_over_other": None}}
        self.assertTrue(side.cell(r8).startswith("not judged (needs both pressures)"))
        self.assertEqual(lines[2][1:-1].split(" | ")[2].strip(), "—")  # result 1 was checked by neither

    def test_a_running_study_says_how_many_packings_each_mean_has(self):
        with tempfile.TemporaryDirectory() as d:
            write_study(d, 1000.0, packings={1e-7: ["p1", "p2", "p3"]})
            c = checks.Checks(d, "g", None, None)
            c.c2_c3_strain("g")
        per = c.results[0]["numbers"]["per_sigma"]
        self.assertEqual({s: v["packings"] for s, v in per.items()}, {1e-7: 3, 2e-7: 1})
        # identical curves: the mean over three packings is the curve itself
        self.assertAlmostEqual(per[1e-7]["rise_over_abs_min"], rise(1000.0), delta=1e-3 * rise(1000.0))
        self.assertTrue(side.r2(c.results[0]["numbers"]).endswith("; means over 1–3 packings per σ_ext"))
        with tempfile.TemporaryDirectory() as d:
            write_study(d, 1000.0)
            c = checks.Checks(d, "g", None, None)
            c.c2_c3_strain("g")
        self.assertNotIn("packings", side.r2(c.results[0]["numbers"]))

    def test_two_main_groups_share_a_title_without_group_and_sigma(self):
        self.assertEqual(side.common_title("local eps_xx maps in p1e-4, sigma_ext = 4e-07: same-sign regions grow",
                                           "local eps_xx maps in p2e-5, sigma_ext = 8e-08: same-sign regions grow"),
                         "local eps_xx maps: same-sign regions grow")
        self.assertEqual(side.common_title("eps_v in p1e-4: compaction", "eps_v in p1e-4: compaction"),
                         "eps_v in p1e-4: compaction")
        self.assertEqual(side.common_title(None, "PDF in p2e-5: broadens"), "PDF in p2e-5: broadens")


class SlopeOrdering(unittest.TestCase):
    """Result 8 compares the higher pressure with the lower, whichever group is the main one."""

    def write(self, root):
        rows = []
        for g, p, a_over_sigma in (("hi", 1e-4, 40.0), ("lo", 2e-5, 20.0)):
            run = os.path.join(root, g, "r")
            os.makedirs(run)
            open(os.path.join(run, "uniform.h5"), "w").close()
            with open(os.path.join(root, g, "fit_partial.json"), "w") as f:
                json.dump({"runs": [{"input": os.path.join(run, "uniform.h5"),
                                     "s_vs_gamma": {"a": a_over_sigma * 1e-7, "r2": 0.999}}]}, f)
            rows.append({"group": g, "kind": "main", "run": "r", "status": "done", "sigma_ext": 1e-7,
                         "packing": "p1", "pressure": p})
        with open(os.path.join(root, "summary.json"), "w") as f:
            json.dump({"rows": rows, "description": "synthetic"}, f)

    def test_the_ratio_is_higher_over_lower_pressure_for_either_main_group(self):
        with tempfile.TemporaryDirectory() as d:
            self.write(d)
            for main, other in (("hi", "lo"), ("lo", "hi")):
                c = checks.Checks(d, main, other, None)
                c.c8_s_gamma()
                n = c.results[0]["numbers"]
                self.assertAlmostEqual(n["slope_ratio_higher_over_lower_P"], 2.0, places=12)
                self.assertTrue(c.results[0]["reproduced"])
                self.assertIn("(a/σ_ext collapse not tested: one σ_ext)", side.r8(n))
        self.assertEqual(side.slope_ratio({"slope_ratio_main_over_other": 0.5}), 0.5)  # files written before


if __name__ == "__main__":
    unittest.main()
