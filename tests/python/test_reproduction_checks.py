#!/usr/bin/python3
"""Tests of the dilation check of scripts/reproduction_checks.py (result 2, judged to the common end of the
runs or to --until) and of scripts/reproduction_side_by_side.py, on a synthetic study directory written
with h5py: eps_v(t) = -1e-6 + 1e-8 ln²(t / 5 tau_1), whose minimum is at 5 tau_1 and whose rise after it
by t = X tau_1 is 1e-8 ln²(X/5) / 1e-6, known in closed form. The same study collected as CSV tables and
step stamps (scripts/collect_results.sh layout) must give the same numbers bit for bit
(scripts/reproduction_data.py).

Run: /usr/bin/python3 -W ignore tests/python/test_reproduction_checks.py   (unittest)
"""
import importlib.util
import json
import math
import os
import sys
import tempfile
import unittest

import gzip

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
data = load("scripts/reproduction_data.py", "reproduction_data")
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


def write_table(path, columns):
    """A gzipped CSV table; 17 significant digits hold every double exactly, as the shortest form creepkit-analyze
    --csv writes does."""
    keys = list(columns)
    with gzip.open(path, "wt") as f:
        f.write(",".join(keys) + "\n")
        for i in range(len(columns[keys[0]])):
            f.write(",".join(f"{float(columns[k][i]):.17g}" for k in keys) + "\n")


def write_stamps(state, group, run, command, final_time, duration, stale=()):
    """creepkit-study's stamps of a finished run: the creep step, then its three analyses (each `finished`
    after the creep step's, except those in `stale`, which predate it: tables of an earlier creep)."""
    with open(os.path.join(state, f"{group}.{run}.creep.json"), "w") as f:
        json.dump({"command": command, "final_time": final_time, "final_step": 10, "wall_seconds": 3.0,
                   "peak_rss_mb": 50.0, "finished": "2026-12-24T10:00:00Z"}, f)
    for a in ("uniform", "log", "intervals"):
        with open(os.path.join(state, f"{group}.{run}.analyze-{a}.json"), "w") as f:
            json.dump({"wall_seconds": 1.0, "peak_rss_mb": 70.0,
                       "finished": "2026-12-24T09:00:00Z" if a in stale else "2026-12-24T11:00:00Z"}, f)


def collect(src, dest, x_end, short=(), stale=()):
    """The study of write_study in the layout of a collected results directory: per run the macro table, the
    pairs tables of its analyses and its stamps (creep final time = x_end tau_1, or half the duration for the
    runs in `short`; the intervals analysis older than the creep step for the runs in `stale`)."""
    os.makedirs(os.path.join(dest, "state"))
    os.makedirs(os.path.join(dest, "g"))
    with open(os.path.join(dest, "g", "tau1.json"), "w") as f:
        json.dump({"tau1": TAU1, "pressure": 1e-4, "D_c": 0.05}, f)
    for row in json.load(open(os.path.join(src, "summary.json")))["rows"]:
        run = row["run"]
        with h5py.File(os.path.join(src, "g", run, "uniform.h5"), "r") as f:
            cols = {k: f["macro/" + k][()] for k in data.MACRO_KEYS}
        for a in ("uniform", "log", "intervals"):
            os.makedirs(os.path.join(dest, "g", run, f"{a}_csv"))
            write_table(os.path.join(dest, "g", run, f"{a}_csv", "pairs.csv.gz"), {"t_b": [1.0]})
        write_table(os.path.join(dest, "g", run, "uniform_csv", "macro.csv.gz"), cols)
        duration = x_end * TAU1
        write_stamps(os.path.join(dest, "state"), "g", run,
                     f"creepkit-creep packings/{row['packing']}.h5 -o g/{run}/traj.h5 --sigma-ext "
                     f"{row['sigma_ext']:g} --duration {duration:g} --D-c 0.05",
                     duration / 2 if run in short else duration, duration,
                     stale=("intervals",) if run in stale else ())


class CollectedTables(unittest.TestCase):
    def test_the_tables_give_the_numbers_of_the_hdf5_files(self):
        with tempfile.TemporaryDirectory() as d:
            src, dest = os.path.join(d, "study"), os.path.join(d, "results")
            os.makedirs(src)
            write_study(src, 1000.0, packings={1e-7: ["p1", "p2"]})
            collect(src, dest, 1000.0)
            a = checks.Checks(src, "g", None, None)
            a.c2_c3_strain("g")
            b = checks.Checks(dest, "g", None, None)
            b.c2_c3_strain("g")
            self.assertTrue(b.summary["rebuilt_from_stamps"])
            self.assertEqual(json.dumps(a.results), json.dumps(b.results))  # bit for bit, not approximately

    def test_rows_come_from_the_stamps(self):
        with tempfile.TemporaryDirectory() as d:
            src, dest = os.path.join(d, "study"), os.path.join(d, "results")
            os.makedirs(src)
            write_study(src, 1000.0, sigmas=(1e-7, 2e-7, 3e-7, 4e-7),
                        packings={s: ["oct_s1"] for s in (1e-7, 2e-7, 3e-7, 4e-7)})
            collect(src, dest, 1000.0, short=("sigma2e-07_oct_s1",), stale=("sigma3e-07_oct_s1",))
            os.remove(os.path.join(dest, "state", "g.sigma4e-07_oct_s1.analyze-log.json"))
            rows = {r["run"]: r for r in data.study_summary(dest)["rows"]}
            r = rows["sigma1e-07_oct_s1"]
            self.assertEqual((r["kind"], r["status"], r["sigma_ext"], r["packing"]), ("main", "done", 1e-7, "oct_s1"))
            self.assertEqual((r["pressure"], r["t_over_tau1"], r["D_c"], r["tau1"]), (1e-4, 1000.0, 0.05, TAU1))
            self.assertEqual((r["wall_seconds"], r["peak_rss_mb"]), (6.0, 70.0))  # summed; the largest
            with h5py.File(os.path.join(src, "g", "sigma1e-07_oct_s1", "uniform.h5"), "r") as f:
                self.assertEqual(r["gamma_final"], float(f["macro/gamma"][-1]))
            # short of its duration; an analysis older than the creep step; an analysis missing
            for run in ("sigma2e-07_oct_s1", "sigma3e-07_oct_s1", "sigma4e-07_oct_s1"):
                self.assertEqual(rows[run]["status"], "incomplete", run)
                self.assertNotIn("gamma_final", rows[run])
            c = checks.Checks(dest, "g", None, None)
            self.assertEqual([x.name for x in c.group_runs("g")], ["sigma1e-07_oct_s1"])

    def test_a_dc_sensitivity_run_is_timed_in_its_own_tau1_and_a_dt_check_is_measured(self):
        with tempfile.TemporaryDirectory() as d:
            dest = os.path.join(d, "results")
            os.makedirs(os.path.join(dest, "state"))
            os.makedirs(os.path.join(dest, "g.2"))  # a group name with a dot
            with open(os.path.join(dest, "g.2", "tau1.json"), "w") as f:
                json.dump({"tau1": TAU1, "pressure": 1e-4, "D_c": 0.05}, f)
            t = np.array([0.0, 1.0, 2.0, 3.0]) * TAU1
            runs = {"sigma1e-07_p": 1e-4 * np.array([0.0, 1.0, 2.0, 4.0]),
                    "dtcheck_sigma1e-07_p": 1e-4 * np.array([0.0, 1.0, 2.1, 4.0]),
                    "sens-dc0.1_sigma1e-07_p": 1e-4 * np.array([0.0, 1.0, 2.0, 4.0])}
            for run, g in runs.items():
                os.makedirs(os.path.join(dest, "g.2", run, "uniform_csv"))
                write_table(os.path.join(dest, "g.2", run, "uniform_csv", "macro.csv.gz"),
                            {"time": t, "gamma": g, "eps_v": g, "eps_xx": g, "eps_transverse": g})
                for a in ("uniform", "log", "intervals"):
                    os.makedirs(os.path.join(dest, "g.2", run, f"{a}_csv"), exist_ok=True)
                    write_table(os.path.join(dest, "g.2", run, f"{a}_csv", "pairs.csv.gz"), {"t_b": [1.0]})
                d_c = 0.005 if run.startswith("sens") else 0.05
                write_stamps(os.path.join(dest, "state"), "g.2", run,
                             f"creepkit-creep p.h5 -o t.h5 --sigma-ext 1e-07 --duration {3 * TAU1:g} --D-c {d_c:g}",
                             3 * TAU1, 3 * TAU1)
            rows = {r["run"]: r for r in data.study_summary(dest)["rows"]}
            self.assertEqual({r["group"] for r in rows.values()}, {"g.2"})
            self.assertEqual({r["status"] for r in rows.values()}, {"done"})
            self.assertEqual(rows["sens-dc0.1_sigma1e-07_p"]["tau1"], 0.1 * TAU1)
            self.assertEqual(rows["sens-dc0.1_sigma1e-07_p"]["t_over_tau1"], 30.0)
            self.assertEqual(rows["sigma1e-07_p"]["tau1"], TAU1)
            self.assertAlmostEqual(rows["dtcheck_sigma1e-07_p"]["dt_check_rel_diff"], 0.1 / 4.0, places=15)

    def test_run_names_give_kind_and_packing(self):
        for name, kind, packing in (("sigma4e-07_oct_n4096_p1e-4_s4098", "main", "oct_n4096_p1e-4_s4098"),
                                    ("control_seed4100", "control", "seed4100"),
                                    ("dtcheck_sigma8e-08_oct_n4096_p2e-5_s4097", "dt-check", "oct_n4096_p2e-5_s4097"),
                                    ("sens-dc_sigma1e-07_seed7", "sensitivity", "seed7")):
            self.assertEqual(data.run_kind(name), kind)
            self.assertEqual(data.packing_label(name, kind), packing)

    def test_no_summary_and_no_stamps_is_an_error_naming_the_file(self):
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaises(OSError) as e:
                data.study_summary(d)
            self.assertIn(os.path.join(d, "summary.json"), str(e.exception))


class FitBatches(unittest.TestCase):
    def write(self, root, name, runs):
        os.makedirs(os.path.join(root, "g"), exist_ok=True)
        with open(os.path.join(root, "g", name), "w") as f:
            json.dump({"runs": [{"input": f"/elsewhere/g/{r}/uniform.h5", "s_vs_gamma": {"a": a}} for r, a in runs]}, f)

    def test_partial_fits_are_joined_by_run_name(self):
        with tempfile.TemporaryDirectory() as d:
            self.write(d, "fit_partial.json", [("r1", 1.0), ("r2", 2.0)])
            self.write(d, "fit_partial.2.json", [("r3", 3.0), ("r2", 2.0)])  # r2 in both, the same entry
            f = data.fit_entries(d, "g")
            self.assertEqual({k: v["s_vs_gamma"]["a"] for k, v in f.items()}, {"r1": 1.0, "r2": 2.0, "r3": 3.0})
            self.write(d, "fit.json", [("r1", 5.0)])  # the study's group fit supersedes the batches
            self.assertEqual(list(data.fit_entries(d, "g")), ["r1"])

    def test_a_run_fitted_differently_in_two_batches_is_an_error(self):
        with tempfile.TemporaryDirectory() as d:
            self.write(d, "fit_partial.json", [("r1", 1.0)])
            self.write(d, "fit_partial.2.json", [("r1", 1.5)])
            with self.assertRaises(ValueError) as e:
                data.fit_entries(d, "g")
            self.assertIn("r1", str(e.exception))


def write_contacts(path):
    """A traj.h5 with the contact network of 4 grains at t = 0, 1, 20, 100 tau_1 (grain ids permuted per
    frame): (0,1) (1,2) (2,3) at first; at 20 tau_1 (1,2) is broken and (0,3) made; at 100 tau_1 also (2,3)."""
    frames = [[(0, 1), (1, 2), (2, 3)], [(0, 1), (1, 2), (2, 3)], [(0, 1), (2, 3), (0, 3)], [(0, 1), (0, 3)]]
    ids = np.array([[0, 1, 2, 3], [3, 2, 1, 0], [1, 0, 3, 2], [0, 1, 2, 3]])
    pairs, off = [], [0]
    for k, fr in enumerate(frames):
        where = {g: i for i, g in enumerate(ids[k])}
        pairs += [(where[a], where[b]) for a, b in fr]
        off.append(len(pairs))
    with h5py.File(path, "w") as f:
        f["creepkit/frames/time"] = np.array([0.0, 1.0, 20.0, 100.0]) * TAU1
        f["creepkit/contacts/offset"] = np.array(off)
        f["creepkit/contacts/stored"] = np.ones(4, dtype=np.uint8)
        f["creepkit/contacts/pairs"] = np.array(pairs)
        f["particles/grains/id/value"] = ids
        f["observables/z/value"] = np.array([1.5, 1.5, 1.5, 1.0])


class ContactChanges(unittest.TestCase):
    def test_counted_by_grain_id_and_kept_by_the_collector(self):
        import contextlib
        import io
        with tempfile.TemporaryDirectory() as d:
            run = os.path.join(d, "g", "r")
            os.makedirs(run)
            write_contacts(os.path.join(run, "traj.h5"))
            c = data.Run(d, "g", {"run": "r", "kind": "main"}).contact_changes(TAU1)
            self.assertEqual(c, {"contacts_0": 3, "broken_0_1": 0, "made_0_1": 0, "z_1": 1.5, "broken_0_20": 1,
                                 "made_0_20": 1, "z_20": 1.5, "broken_0_100": 2, "made_0_100": 1, "z_100": 1.0,
                                 "z_0": 1.5})
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                data.main(["contacts", run, str(TAU1)])
            kept = os.path.join(d, "kept", "g", "r")
            os.makedirs(kept)
            with open(os.path.join(kept, "contacts.json"), "w") as f:
                f.write(out.getvalue())
            r = data.Run(os.path.join(d, "kept"), "g", {"run": "r", "kind": "main"})
            self.assertEqual(r.contact_changes(TAU1), c)
            with self.assertRaises(ValueError):
                r.contact_changes(2 * TAU1)  # kept for another tau_1: refused, not reinterpreted
            with self.assertRaises(OSError):
                data.Run(os.path.join(d, "kept"), "g", {"run": "none", "kind": "main"}).contact_changes(TAU1)


class CollectAPiece(unittest.TestCase):
    """scripts/collect_results.sh --piece on a study directory: the runs' tables (gzipped), their stamps and
    contact changes are kept; the summary, the group fit and the group steps' stamps are not."""

    def test_a_piece_keeps_what_the_checks_need_and_nothing_of_the_group(self):
        import subprocess
        with tempfile.TemporaryDirectory() as d:
            out, dest = os.path.join(d, "out"), os.path.join(d, "results")
            os.makedirs(out)
            write_study(out, 1000.0, packings={1e-7: ["p1", "p2"]})
            os.makedirs(os.path.join(out, "state"))
            with open(os.path.join(out, "g", "fit.json"), "w") as f:
                json.dump({"runs": []}, f)
            rows = json.load(open(os.path.join(out, "summary.json")))["rows"]
            for row in rows:
                run = os.path.join(out, "g", row["run"])
                with h5py.File(os.path.join(run, "uniform.h5"), "r") as f:
                    cols = {k: f["macro/" + k][()] for k in data.MACRO_KEYS}
                os.makedirs(os.path.join(run, "uniform_csv"))
                with open(os.path.join(run, "uniform_csv", "macro.csv"), "w") as f:
                    f.write(",".join(cols) + "\n")
                    for i in range(len(cols["time"])):
                        f.write(",".join(f"{cols[k][i]:.17g}" for k in cols) + "\n")
                write_stamps(os.path.join(out, "state"), "g", row["run"],
                             f"creepkit-creep x.h5 -o t.h5 --sigma-ext {row['sigma_ext']:g} --duration {1000 * TAU1:g}",
                             1000 * TAU1, 1000 * TAU1)
                for a in ("uniform", "log", "intervals"):
                    os.makedirs(os.path.join(run, f"{a}_csv"), exist_ok=True)
                    with open(os.path.join(run, f"{a}_csv", "pairs.csv"), "w") as f:
                        f.write("t_b\n1\n")
            # a run still creeping: a started stamp only, and a trajectory being written
            with open(os.path.join(out, "state", "g.running.creep.started.json"), "w") as f:
                json.dump({}, f)
            write_contacts(os.path.join(out, "g", rows[0]["run"], "traj.h5"))
            # a run whose creep step is still running: its trajectory is not read
            os.makedirs(os.path.join(out, "g", "running"))
            write_contacts(os.path.join(out, "g", "running", "traj.h5"))
            with open(os.path.join(out, "state", "g.fit.json"), "w") as f:
                json.dump({"wall_seconds": 1.0}, f)
            with open(os.path.join(out, "g", "tau1.json"), "w") as f:
                json.dump({"tau1": TAU1, "pressure": 1e-4}, f)
            subprocess.run(["bash", os.path.join(ROOT, "scripts", "collect_results.sh"), "--piece", out, dest],
                           check=True, capture_output=True)
            self.assertFalse(os.path.exists(os.path.join(dest, "summary.json")))
            self.assertFalse(os.path.exists(os.path.join(dest, "g", "fit.json")))
            self.assertEqual(sorted(os.listdir(os.path.join(dest, "state"))),
                             sorted(f"g.{r['run']}.{step}.json" for r in rows
                                    for step in ("creep", "analyze-uniform", "analyze-log", "analyze-intervals")))
            self.assertTrue(os.path.exists(os.path.join(dest, "g", rows[0]["run"], "contacts.json")))
            self.assertFalse(os.path.exists(os.path.join(dest, "g", "running")))
            a = checks.Checks(out, "g", None, None)
            a.c2_c3_strain("g")
            b = checks.Checks(dest, "g", None, None)
            b.c2_c3_strain("g")
            self.assertEqual(json.dumps(a.results), json.dumps(b.results))
            r = data.Run(dest, "g", {"run": rows[0]["run"], "kind": "main"})
            self.assertEqual(r.contact_changes(TAU1)["broken_0_100"], 2)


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
