#!/usr/bin/python3
"""The figure scripts read a creepkit-analyze result from its CSV tables (scripts/plots/analysis_tables.py) as
from its HDF5 file: on real creepkit-analyze output (the 64-grain creep trajectory of the Python module
suites), every dataset the tables hold equals the file's bit for bit, NaN for NaN, plain and gzipped; what
they do not hold is refused in one line naming it; a collected run gets sigma_ext and P from its stamp and
tau1.json; a fit entry of RUN/uniform.h5 is found for RUN/uniform_csv. The verdict scripts' run reader
(scripts/reproduction_data.py) gives the same numbers from a run's tables as from its HDF5 files.

Run (after the python_module_trajectory fixture): CREEPKIT_BIN_DIR=build/release/bin
CREEPKIT_MODULE_WORK=build/release/tests/python_module /usr/bin/python3 tests/python/test_plot_tables.py
"""
import gzip
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts", "plots"))
import analysis_tables  # noqa: E402
import creepkit_plot as cp  # noqa: E402

sys.path.insert(0, os.path.join(ROOT, "scripts"))
import reproduction_data  # noqa: E402

BIN = os.environ.get("CREEPKIT_BIN_DIR", os.path.join(ROOT, "build", "release", "bin"))
WORK = os.environ.get("CREEPKIT_MODULE_WORK", "/tmp/creepkit_module_tests")
TRAJ = os.path.join(WORK, "creep_n64.h5")

MACRO = ["macro/" + k for k in ("time", "step", "eps_v", "gamma", "eps_xx", "eps_transverse", "volume_ratio",
                                "strain")]
PAIRS = ["pairs/" + k for k in ("frame_a", "frame_b", "t_a", "t_b", "t_mid", "w_min_half")]
STATS = ["stats/" + k for k in ("n_invalid", "mean_D2", "alpha_eps_xx", "mean_eps_xx", "std_eps_xx", "gauss_mu",
                                "gauss_w", "mean_gamma", "rate_gamma", "rate_D", "rate_R", "rate_misorientation",
                                "pdf", "pdf_edges")]
CORR = ["correlation/" + k for k in ("r", "C", "pair_count", "xi", "xi_flag")]


def analyze(out_dir, name, *args):
    h5 = os.path.join(out_dir, name + ".h5")
    subprocess.run([os.path.join(BIN, "creepkit-analyze"), TRAJ, "-o", h5, "--csv", os.path.join(out_dir, name + "_csv"),
                    "--quiet", *args], check=True)
    return h5, os.path.join(out_dir, name + "_csv")


def same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")


class Tables(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.path.exists(TRAJ):
            raise AssertionError(f"{TRAJ}: missing (the python_module_trajectory fixture makes it)")
        cls.tmp = tempfile.mkdtemp()
        cls.uniform = analyze(cls.tmp, "uniform", "--frames", "uniform")
        cls.intervals = analyze(cls.tmp, "intervals", "--t-a", "2", "--t-b", "6,10,20")
        cls.log = analyze(cls.tmp, "log", "--frames", "log")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def check(self, h5, tables, names):
        a, t = cp.Analysis(h5), cp.open_analysis(tables)
        self.assertIsInstance(t, analysis_tables.TableAnalysis)
        for n in names:
            with self.subTest(n):
                self.assertTrue(same(a.get(n), t.get(n)), n)
        return a, t

    def test_every_dataset_in_the_tables_is_the_files_bit_for_bit(self):
        a, t = self.check(*self.uniform, MACRO + PAIRS + STATS + ["stats/S"])
        self.assertTrue(np.isfinite(a.get("stats/S")).all())  # uniform consecutive pairs: S defined
        self.check(*self.intervals, MACRO + PAIRS + STATS + CORR)

    def test_the_verdict_scripts_read_a_run_from_its_tables_as_from_its_files(self):
        with tempfile.TemporaryDirectory() as d:
            full, tables = os.path.join(d, "study", "g", "r"), os.path.join(d, "results", "g", "r")
            os.makedirs(full)
            for h5, csv_dir in (self.uniform, self.intervals, self.log):
                name = os.path.basename(h5)[:-3]
                shutil.copy(h5, full)
                shutil.copytree(csv_dir, os.path.join(full, name + "_csv"))
                shutil.copytree(csv_dir, os.path.join(tables, name + "_csv"))
            a = reproduction_data.Run(os.path.join(d, "study"), "g", {"run": "r", "kind": "main"})
            b = reproduction_data.Run(os.path.join(d, "results"), "g", {"run": "r", "kind": "main"})
            for what in ("macro", "intervals", "rates"):
                x, y = getattr(a, what)(), getattr(b, what)()
                self.assertEqual(set(x), set(y), what)
                for k in x:
                    with self.subTest(what=what, key=k):
                        self.assertTrue(same(x[k], y[k]), f"{what} {k}")
            self.assertGreater(a.intervals()["w_min_half"], 0)
            self.assertGreater(a.intervals()["pair_count"].sum(), 0)
            # tables written before pairs.csv had the w_min_half column: the checks report it as unknown
            p = os.path.join(d, "results", "g", "r", "intervals_csv", "pairs.csv")
            rows = [line.rstrip("\n").split(",") for line in open(p)]
            k = rows[0].index("w_min_half")
            with open(p, "w") as f:
                f.writelines(",".join(r[:k] + r[k + 1:]) + "\n" for r in rows)
            self.assertTrue(np.isnan(b.intervals()["w_min_half"]))
            self.assertTrue(same(a.intervals()["xi"], b.intervals()["xi"]))

    def test_gzipped_tables_read_the_same(self):
        gz = os.path.join(self.tmp, "gz_csv")
        os.makedirs(gz, exist_ok=True)
        for f in os.listdir(self.intervals[1]):
            with open(os.path.join(self.intervals[1], f), "rb") as src, gzip.open(os.path.join(gz, f + ".gz"), "wb") as dst:
                dst.write(src.read())
        self.check(self.intervals[0], gz, MACRO + PAIRS + STATS + CORR)

    def test_what_the_tables_lack_is_refused_in_one_line(self):
        t = cp.open_analysis(self.intervals[1])
        self.assertFalse(t.has("macro/kind"))
        with self.assertRaises(analysis_tables.TableError) as e:
            t.get("grains/eps_xx")
        self.assertIn("/grains/eps_xx", str(e.exception))
        # w_min/2 of the correlation is the smallest of the pairs' (an attribute of the HDF5 file)
        self.assertEqual(t.attr("correlation", "w_min_half"), cp.Analysis(self.intervals[0]).attr("correlation", "w_min_half"))
        self.assertEqual(cp.open_analysis(self.uniform[1]).attr("correlation", "w_min_half"),
                         cp.Analysis(self.uniform[0]).attr("correlation", "w_min_half"))
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaises(cp.PlotError) as e:
                cp.open_analysis(d)
            self.assertIn("neither macro.csv nor pairs.csv", str(e.exception))
            with open(os.path.join(d, "macro.csv"), "w") as f:
                f.write("time,gamma\n0,1\n2\n")
            with self.assertRaises(cp.PlotError) as e:
                cp.open_analysis(d)
            self.assertIn("macro.csv: row 3 has 1 fields, the header 2", str(e.exception))

    def test_a_collected_run_knows_its_sigma_and_pressure_and_its_fit_entry(self):
        with tempfile.TemporaryDirectory() as d:
            run = os.path.join(d, "p1e-4", "sigma2e-05_x")
            shutil.copytree(self.uniform[1], os.path.join(run, "uniform_csv"))
            os.makedirs(os.path.join(d, "state"))
            with open(os.path.join(d, "state", "p1e-4.sigma2e-05_x.creep.json"), "w") as f:
                json.dump({"command": "creepkit-creep in.h5 -o t.h5 --sigma-ext 2e-05 --duration 20"}, f)
            with open(os.path.join(d, "p1e-4", "tau1.json"), "w") as f:
                json.dump({"tau1": 5.0, "pressure": 1e-4}, f)
            t = cp.open_analysis(os.path.join(run, "uniform_csv"))
            self.assertEqual((t.sigma_ext(), t.pressure()), (2e-05, 1e-4))
            fit = {"runs": [{"input": "/elsewhere/p1e-4/sigma2e-05_x/uniform.h5", "tag": 1},
                            {"input": "/elsewhere/p1e-4/other/uniform.h5", "tag": 2},
                            {"input": "/elsewhere/p2e-5/sigma2e-05_x/uniform.h5", "tag": 3},  # another group
                            {"input": "/batch2/p1e-4/sigma2e-05_x/uniform.h5", "tag": 1}],  # a batch repeating it
                   "_path": "/elsewhere/fit.json"}
            self.assertEqual(cp.fit_run(fit, os.path.join(run, "uniform_csv"))["tag"], 1)
            self.assertIsNone(cp.fit_run(fit, os.path.join(run, "log_csv")))
            fit["runs"][3]["tag"] = 4  # two batches that disagree: no entry, not either of them
            self.assertIsNone(cp.fit_run(fit, os.path.join(run, "uniform_csv")))


if __name__ == "__main__":
    unittest.main()
