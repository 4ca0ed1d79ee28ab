#!/usr/bin/python3
"""Tests of the figure scripts scripts/plots/fig*.py.

Builds small synthetic creepkit-analyze result files with h5py in a temporary directory, in the layout of
docs/analysis-output.md, a synthetic creepkit-fit JSON (the contract of docs/fit-and-export.md) and a
synthetic creepkit H5MD trajectory (docs/file-format.md), then
- runs every script as a program and checks that PREFIX.png and PREFIX.pdf exist and are non-trivial;
- runs every script's main() in-process and checks the plotted numbers against answers computed here
  independently (Eq. 3 fit curves, Gaussian curves, zero-crossing markers, slab membership, ...);
- checks the one-line error and exit status 1 on a missing file, dataset or fit entry, and --help.

Run: /usr/bin/python3 -W ignore tests/python/test_plots.py   (unittest; no pytest needed)
"""
import contextlib
import importlib.util
import io
import json
import os
import subprocess
import sys
import tempfile
import unittest
from unittest import mock

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PLOTS = os.path.join(ROOT, "scripts", "plots")
PY = "/usr/bin/python3"
sys.path.insert(0, PLOTS)
import creepkit_plot  # noqa: E402  (the module every script imports as cp: the same object in-process)

TAU1 = 500.0  # t_0, the synthetic runs' tau_1
LAW = {"gamma_0": 2.0e-4, "tau_1": TAU1, "gamma_1": 3.0e-5, "tau_2": 800.0}


def eq3(t, gamma_0, tau_1, gamma_1, tau_2):
    """Seed Eq. 3, written here independently of scripts/plots/creepkit_plot.py."""
    return np.array([gamma_0 * (1.0 - np.exp(-x / tau_1)) + gamma_1 * np.log(x / tau_2 + 1.0) for x in t])


def load_script(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(PLOTS, name + ".py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


# ------------------------------------------------------------------------------------------ synthetic files

def _unit(ds, unit):
    ds.attrs["creepkit_unit"] = unit


def write_analysis(path, times, kinds, pairs, n_grains, seed, sigma_ext, pressure, gamma_scale=1.0,
                   pairs_mode="consecutive", uniform_consecutive=False, with_rotation=True, bins=60):
    """A creepkit-analyze result file (format version 1) with every documented dataset.

    times/kinds: the input frames; pairs: list of (frame_a, frame_b). Returns the dict of written arrays."""
    rng = np.random.default_rng(seed)
    times = np.asarray(times, float)
    F, P, N = len(times), len(pairs), n_grains
    fa = np.array([p[0] for p in pairs], np.int64)
    fb = np.array([p[1] for p in pairs], np.int64)
    ta, tb = times[fa], times[fb]
    out = {}
    with h5py.File(path, "w") as f:
        f.attrs["creepkit_analysis_format_version"] = np.int64(1)
        g = f.create_group("pairs")
        g["frame_a"], g["frame_b"] = fa, fb
        g["step_a"], g["step_b"] = (ta * 2).astype(np.int64), (tb * 2).astype(np.int64)
        for name, v in (("t_a", ta), ("t_b", tb), ("t_mid", np.sqrt(ta * tb))):
            _unit(g.create_dataset(name, data=v), "t_0")
        g["n_neighbor_pairs"] = np.full(P, 5 * N, np.int64)
        out.update(t_a=ta, t_b=tb, t_mid=np.sqrt(ta * tb), frame_a=fa, frame_b=fb)
        gr = f.create_group("grains")
        gr["id"] = np.arange(1, N + 1, dtype=np.int64) * 3  # ascending, not 1..N
        Fm = np.eye(3) + 1e-3 * rng.standard_normal((P, N, 3, 3))
        strain = 0.5 * (np.einsum("pnki,pnkj->pnij", Fm, Fm) - np.eye(3))
        valid = np.ones((P, N), np.uint8)
        valid[:, 0] = 0  # grain 0 invalid everywhere
        strain[valid == 0] = np.nan
        Fm[valid == 0] = np.nan
        d2 = np.abs(rng.standard_normal((P, N))) * 1e-6 * (1 + np.arange(P))[:, None]
        d2[valid == 0] = np.nan
        tr = np.trace(strain, axis1=2, axis2=3) / 3
        e = strain - tr[..., None, None] * np.eye(3)
        gam = np.sqrt(1.5 * np.sum(e * e, axis=(2, 3)))
        exx = strain[..., 0, 0]
        gr["F"], gr["strain"] = Fm, strain
        _unit(gr.create_dataset("D2", data=d2), "d_p^2")
        _unit(gr.create_dataset("D", data=np.sqrt(d2)), "d_p")
        gr["n_neighbors"] = np.full((P, N), 10, np.int64)
        gr["gamma"], gr["eps_xx"], gr["valid"] = gam, exx, valid
        out.update(eps_xx=exx, gamma_i=gam, ids=gr["id"][()])
        st = f.create_group("stats")
        st["n_invalid"] = np.sum(valid == 0, axis=1).astype(np.int64)
        _unit(st.create_dataset("mean_D2", data=np.nanmean(d2, axis=1)), "d_p^2")
        st["mean_gamma"] = np.nanmean(gam, axis=1)
        m, s = np.nanmean(exx, axis=1), np.nanstd(exx, axis=1, ddof=1)
        st["mean_eps_xx"], st["std_eps_xx"] = m, s
        x = exx - m[:, None]
        st["alpha_eps_xx"] = np.nanmean(x ** 4, axis=1) / (3 * np.nanmean(x ** 2, axis=1) ** 2) - 1
        edges = np.array([np.linspace(m[k] - 5 * s[k], m[k] + 5 * s[k], bins + 1) for k in range(P)])
        pdf = np.array([np.histogram(exx[k][np.isfinite(exx[k])], bins=edges[k])[0]
                        / ((N - 1) * (edges[k][1] - edges[k][0])) for k in range(P)])
        st["pdf_edges"], st["pdf"] = edges, pdf
        st["gauss_mu"], st["gauss_w"] = m * 1.01, s * 0.98
        dt = tb - ta
        rg = np.nanmean(gam, axis=1) / dt
        rD = np.nanmean(np.sqrt(d2), axis=1) / dt
        rR = (np.abs(rng.standard_normal(P)) * 1e-3 + 1e-4) / dt if with_rotation else np.full(P, np.nan)
        _unit(st.create_dataset("rate_gamma", data=rg), "1/t_0")
        _unit(st.create_dataset("rate_D", data=rD), "d_p/t_0")
        _unit(st.create_dataset("rate_R", data=rR), "rad/t_0")
        _unit(st.create_dataset("rate_misorientation", data=1.5 * rR), "rad/t_0")
        out.update(rate_gamma=rg, rate_D=rD, rate_R=rR)
        if uniform_consecutive:
            S = np.cumsum(np.nanmean(d2, axis=1))
            _unit(st.create_dataset("S", data=S), "d_p^2")
            st.attrs["uniform_consecutive"] = np.uint8(1)
            out["S"] = S
        else:
            st.attrs["S_note"] = "S needs uniformly spaced consecutive pairs"
        # correlation: C(r) = cos(pi r / (2 xi_k)) exp(-r/3), crossing zero at xi_k (pair 0: no crossing)
        r = 0.125 + 0.25 * np.arange(12)
        xi_true = np.linspace(1.2, 2.4, P)
        C = np.array([np.cos(np.pi * r / (2 * xk)) * np.exp(-r / 3) for xk in xi_true])
        xi = np.empty(P)
        flag = np.zeros(P, np.uint8)
        for k in range(P):
            j = np.nonzero((C[k][:-1] > 0) & (C[k][1:] <= 0))[0]
            j = j[0]
            xi[k] = r[j] + C[k][j] * (r[j + 1] - r[j]) / (C[k][j] - C[k][j + 1])
        if P > 1:  # the first pair: no crossing below r_max
            C[0] = np.exp(-r / 2)
            xi[0], flag[0] = r[-1], 1
        co = f.create_group("correlation")
        _unit(co.create_dataset("r", data=r), "d_p")
        co["C"] = C
        _unit(co.create_dataset("xi", data=xi), "d_p")
        co["xi_flag"] = flag
        for k_, v_ in (("estimator", "fft"), ("r_max", r[-1] + 0.125), ("bin_width", 0.25), ("r_direct", 3.0),
                       ("w_min_half", 3.0)):
            co.attrs[k_] = v_
        out.update(r=r, C=C, xi=xi, xi_flag=flag)
        ma = f.create_group("macro")
        _unit(ma.create_dataset("time", data=times), "t_0")
        ma["step"] = (times * 2).astype(np.int64)
        gam_m = gamma_scale * eq3(times, **LAW) + 1e-7 * rng.standard_normal(F)
        gam_m[0] = 0.0
        # axisymmetric E = diag(E_xx, E_t/2, E_t/2) with gamma = |E_xx - E_t/2| and a small shear
        Et = 0.3 * gam_m * np.tanh(times / (3 * TAU1))
        Exx = -(gam_m - Et / 2)
        E = np.zeros((F, 3, 3))
        E[:, 0, 0] = Exx
        E[:, 1, 1] = 0.6 * Et
        E[:, 2, 2] = 0.4 * Et
        E[:, 0, 1] = E[:, 1, 0] = 1e-7
        ev = np.trace(E, axis1=1, axis2=2) / 3
        ma["strain"], ma["eps_v"], ma["gamma"] = E, ev, gam_m
        ma["eps_xx"], ma["eps_transverse"] = Exx, E[:, 1, 1] + E[:, 2, 2]
        ma["volume_ratio"] = 1 + 3 * ev
        ma["kind"] = np.asarray(kinds, np.int64)
        out.update(time=times, gamma=gam_m, strain=E, eps_v=ev)
        pa = f.create_group("parameters")
        sd = h5py.string_dtype("utf-8")
        pa.create_dataset("analysis", data=json.dumps({"version": 1, "pairs": pairs_mode, "input": "traj.h5",
                                                       "length_scale": 1.0, "frames": "all", "warnings": []}), dtype=sd)
        pa.create_dataset("trajectory", data=json.dumps({"pressure": pressure, "creep": {
            "sigma_ext": sigma_ext, "pressure": pressure, "duration": float(times[-1])}}), dtype=sd)
    return out


def write_trajectory(path, frames_s, h, seed):
    """A creepkit H5MD trajectory: per frame lattice coordinates s [N][3] (unwrapped), cell h (columns =
    lattice vectors, simulation frame). Stored as the writer does: r_file = Q^T r with h = Q h_tri."""
    rng = np.random.default_rng(seed)
    Q, R = np.linalg.qr(h)
    D = np.diag(np.sign(np.diag(R)))
    Q, R = Q @ D, D @ R  # h = Q R, R upper triangular with a positive diagonal
    assert np.linalg.det(Q) > 0
    F, N = len(frames_s), frames_s[0].shape[0]
    perm = rng.permutation(N)  # ids stored in a scrambled order
    with h5py.File(path, "w") as f:
        f.attrs["complete"] = np.int64(1)
        f.create_group("h5md").attrs["version"] = np.array([1, 1], np.int32)
        g = f.create_group("particles/grains")
        pos = np.array([(s @ h.T) @ Q for s in frames_s])  # rows: r_file = Q^T r
        g["position/value"] = pos[:, perm]
        g["position/step"] = np.arange(F, dtype=np.int64) * 100
        g["position/time"] = np.arange(F, dtype=float) * 50.0
        g["id/value"] = np.tile((np.arange(1, N + 1, dtype=np.int64) * 3)[perm], (F, 1))
        g["box/edges/value"] = np.tile(R.T, (F, 1, 1))
        cf = f.create_group("creepkit/frames")
        cf["h"] = np.tile(h, (F, 1, 1))
        cf["rotation"] = np.tile(Q, (F, 1, 1))
        cf["kind"] = np.ones(F, np.uint8)


def write_fit(path, runs):
    """creepkit-fit JSON (contract keys) for runs = list of (input, pressure, sigma_ext, law, a, b, t_min)."""
    doc = {"runs": [], "groups": []}
    for inp, P, s, law, a, b, tmin in runs:
        doc["runs"].append({
            "input": inp, "pressure": P, "sigma_ext": s,
            "creep_law": dict(law, stderr={k: 0.01 * v for k, v in law.items()}, rms=1e-7, n=40, converged=True),
            "s_vs_gamma": {"a": a, "b": b, "stderr": {"a": 0.01 * abs(a), "b": 1e-9}, "r2": 0.99, "n": 10,
                           "t_min": tmin}})
    with open(path, "w") as fh:
        json.dump(doc, fh)


# ------------------------------------------------------------------------------------------ the tests

def all_axes(fig):
    """The figure's axes and their insets (inset_axes are children, not in fig.axes)."""
    out = []
    for ax in fig.axes:
        out.append(ax)
        out.extend(ax.child_axes)
    return out


def line_by_gid(fig, gid):
    for ax in all_axes(fig):
        for ln in ax.get_lines():
            if ln.get_gid() == gid:
                return ln
    raise AssertionError(f"no line with gid {gid}")


class FigureScripts(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="creepkit_plots_")
        d = cls.d = cls.tmp.name
        # log frames 0.01..100 tau_1 (kind 2) merged with uniform frames every 2 tau_1 (kind 4)
        tlog = TAU1 * np.logspace(-2, 2, 41)
        tuni = TAU1 * np.arange(2.0, 101.0, 2.0)
        allt = np.unique(np.r_[0.0, tlog, tuni])
        kinds = [1 if t == 0 else (2 if np.any(np.isclose(t, tlog)) else 0) | (4 if np.any(np.isclose(t, tuni)) else 0)
                 for t in allt]
        cls.runs = {}
        uni_idx = [0] + [i for i, t in enumerate(allt) if np.any(np.isclose(t, tuni))]
        log_idx = [0] + [i for i, t in enumerate(allt) if np.any(np.isclose(t, tlog))]
        cls.fit_runs = []
        for P, sigmas, ss in ((1e-4, (1e-7, 2e-7, 4e-7), 3.0), (2e-5, (2e-8, 4e-8), 1.0)):
            for k, s in enumerate(sigmas):
                path = os.path.join(d, f"s_p{P:g}_{s:g}.h5")
                pairs = list(zip(uni_idx[:-1], uni_idx[1:]))
                cls.runs[(P, s)] = write_analysis(path, allt, kinds, pairs, 30, seed=10 + k, sigma_ext=s, pressure=P,
                                                  gamma_scale=s / sigmas[0], uniform_consecutive=True)
                law = dict(LAW, gamma_0=LAW["gamma_0"] * s / sigmas[0], tau_1=TAU1 * (1 + 0.1 * k))
                cls.fit_runs.append((path, P, s, law, ss * s * 1e5, -1e-6 * (k + 1), 2 * TAU1))
        cls.fit = os.path.join(d, "fit.json")
        write_fit(cls.fit, cls.fit_runs)
        # consecutive log pairs for the rates
        cls.rates_path = os.path.join(d, "rates.h5")
        cls.rates = write_analysis(cls.rates_path, allt, kinds, list(zip(log_idx[:-1], log_idx[1:])), 30, seed=3,
                                   sigma_ext=4e-7, pressure=1e-4)
        cls.rates_fit = os.path.join(d, "rates_fit.json")
        write_fit(cls.rates_fit, [(cls.rates_path, 1e-4, 4e-7, LAW, 1.0, 0.0, 2 * TAU1)])
        # reference analysis: t_a = 20 tau_1, t_b = 21..100 tau_1 (log grid), including 30, 60, 100
        tref = np.unique(np.r_[0.0, TAU1 * 20, TAU1 * (20 + np.array([1, 2, 5, 10, 20, 40, 60, 80]))])
        cls.ref_t = tref
        ia = int(np.argmin(np.abs(tref - 20 * TAU1)))
        cls.ref_path = os.path.join(d, "ref.h5")
        # 64 grains on a 4x4x4 lattice
        n = 4
        grid = np.array([(i, j, k) for i in range(n) for j in range(n) for k in range(n)], float)
        rng = np.random.default_rng(7)
        cls.ref = write_analysis(cls.ref_path, tref, [1] + [8] * (len(tref) - 1),
                                 [(ia, j) for j in range(ia + 1, len(tref))], n ** 3, seed=5, sigma_ext=4e-7,
                                 pressure=1e-4, pairs_mode="reference")
        cls.ref_fit = os.path.join(d, "ref_fit.json")
        write_fit(cls.ref_fit, [(cls.ref_path, 1e-4, 4e-7, LAW, 1.0, 0.0, 2 * TAU1)])
        cls.h = np.array([[4.8, 0.05, 0.02], [0.05, 4.7, 0.03], [0.02, 0.03, 4.9]])
        s0 = (grid + 0.03) / n + 0.004 * rng.standard_normal(grid.shape)
        img = rng.integers(-1, 2, size=grid.shape)  # unwrapped: random image offsets
        frames_s = [s0 + img + 1e-4 * f_ * rng.standard_normal(grid.shape) for f_ in range(len(tref))]
        cls.frames_s = frames_s
        cls.ia = ia
        cls.traj = os.path.join(d, "traj.h5")
        write_trajectory(cls.traj, frames_s, cls.h, seed=9)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        # In-process main() calls are checked on the figure they return. Writing PREFIX.png and PREFIX.pdf is
        # checked by the command-line runs (every script: test_EveryScriptWritesNonTrivialPngAndPdf), so here
        # save() only records its prefix: each write renders the figure four times (two formats, each with a
        # tight bounding box), about 0.6 s, and there are 17 in-process calls.
        self.saved = []
        patcher = mock.patch.object(creepkit_plot, "save",
                                    side_effect=lambda fig, prefix, name: self.saved.append((prefix, name)))
        patcher.start()
        self.addCleanup(patcher.stop)

    def tearDown(self):
        plt.close("all")

    # ---- helpers
    def run_cli(self, script, args):
        p = subprocess.run([PY, "-W", "ignore", os.path.join(PLOTS, script + ".py")] + args,
                           capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="Agg"), timeout=120)
        return p

    def assert_outputs(self, prefix):
        png, pdf = prefix + ".png", prefix + ".pdf"
        self.assertTrue(os.path.isfile(png), png)
        self.assertTrue(os.path.isfile(pdf), pdf)
        with open(png, "rb") as fh:
            self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n")
        with open(pdf, "rb") as fh:
            self.assertEqual(fh.read(5), b"%PDF-")
        self.assertGreater(os.path.getsize(png), 20000)
        self.assertGreater(os.path.getsize(pdf), 8000)
        img = plt.imread(png)
        self.assertGreater(float(np.std(img[..., :3])), 0.05)  # not a blank canvas

    def out(self, name):
        return os.path.join(self.d, "fig", name)

    def s_files(self, P=None):
        return [r[0] for r in self.fit_runs if P is None or r[1] == P]

    # ---- every script as a program
    def test_EveryScriptWritesNonTrivialPngAndPdf(self):
        cases = {
            "fig1a_gamma": self.s_files(1e-4) + ["--fit", self.fit],
            "fig1b_volumetric": self.s_files(1e-4) + ["--fit", self.fit],
            "fig2a_maps": [self.ref_path, "--trajectory", self.traj, "--fit", self.ref_fit],
            "fig2b_pdfs": [self.ref_path, "--fit", self.ref_fit],
            "fig2c_correlation": [self.ref_path, "--fit", self.ref_fit],
            "fig3a_rates": [self.rates_path, "--fit", self.rates_fit],
            "fig3b_s_vs_gamma": self.s_files() + ["--fit", self.fit],
        }
        for script, args in cases.items():
            with self.subTest(script=script):
                prefix = self.out("cli_" + script)
                p = self.run_cli(script, args + ["--out", prefix])
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertEqual(p.stderr.strip(), "")
                self.assert_outputs(prefix)

    def test_HelpNamesTheNeededFilesAndTheAnalyzeOptions(self):
        for script in ("fig1a_gamma", "fig1b_volumetric", "fig2a_maps", "fig2b_pdfs", "fig2c_correlation",
                       "fig3a_rates", "fig3b_s_vs_gamma"):
            with self.subTest(script=script):
                p = self.run_cli(script, ["--help"])
                self.assertEqual(p.returncode, 0)
                self.assertIn("Needs:", p.stdout)
                self.assertIn("creepkit-", p.stdout)
                self.assertIn("--out PREFIX", p.stdout)
        self.assertIn("--pairs consecutive --frames log", self.run_cli("fig3a_rates", ["--help"]).stdout)
        self.assertIn("--pairs consecutive --frames uniform", self.run_cli("fig3b_s_vs_gamma", ["--help"]).stdout)
        self.assertIn("--t-a", self.run_cli("fig2a_maps", ["--help"]).stdout)

    # ---- errors
    def test_MissingFileGivesOneLineErrorAndExitOne(self):
        missing = os.path.join(self.d, "nope.h5")
        p = self.run_cli("fig2b_pdfs", [missing, "--out", self.out("x")])
        self.assertEqual(p.returncode, 1)
        self.assertEqual(p.stderr.strip(), f"fig2b_pdfs: error: {missing}: no such file")
        p = self.run_cli("fig1a_gamma", [self.s_files()[0], "--fit", missing, "--out", self.out("x")])
        self.assertEqual(p.returncode, 1)
        self.assertEqual(p.stderr.strip(), f"fig1a_gamma: error: {missing}: no such file")
        p = self.run_cli("fig2a_maps", [self.ref_path, "--trajectory", missing, "--out", self.out("x")])
        self.assertEqual(p.returncode, 1)
        self.assertEqual(p.stderr.strip(), f"fig2a_maps: error: {missing}: no such file")

    def test_MissingDatasetIsNamedInTheError(self):
        bad = os.path.join(self.d, "no_corr.h5")
        with h5py.File(self.ref_path, "r") as src, h5py.File(bad, "w") as dst:
            for k in src:
                if k != "correlation":
                    src.copy(k, dst)
        p = self.run_cli("fig2c_correlation", [bad, "--out", self.out("x")])
        self.assertEqual(p.returncode, 1)
        self.assertEqual(p.stderr.strip(), f"fig2c_correlation: error: {bad}: missing dataset /correlation/r")
        self.assertEqual(len(p.stderr.strip().splitlines()), 1)
        # /stats/S absent (not a uniform-consecutive analysis): the error says how to get it
        p = self.run_cli("fig3b_s_vs_gamma", [self.rates_path, "--fit", self.rates_fit, "--out", self.out("x")])
        self.assertEqual(p.returncode, 1)
        self.assertIn(f"{self.rates_path}: missing dataset /stats/S", p.stderr)
        self.assertIn("--pairs consecutive --frames uniform", p.stderr)

    def test_RunMissingFromFitJsonIsAnError(self):
        p = self.run_cli("fig1a_gamma", [self.rates_path, "--fit", self.fit, "--out", self.out("x")])
        self.assertEqual(p.returncode, 1)
        self.assertEqual(p.stderr.strip(), f"fig1a_gamma: error: {self.fit}: no run with \"input\" = {self.rates_path}")

    def test_NullFitValuesDrawDataWithoutLinesAndWarn(self):
        # creepkit-fit writes NaN as null (JSON has no NaN) and "s_vs_gamma": null without /stats/S
        path, P, s, law, *_ = self.fit_runs[0]
        bad = os.path.join(self.d, "fit_null.json")
        with open(self.fit) as fh:
            doc = json.load(fh)
        doc["runs"][0]["creep_law"]["gamma_1"] = None  # the run at sigma_ext = 1e-7
        doc["runs"][0]["s_vs_gamma"] = None
        with open(bad, "w") as fh:
            json.dump(doc, fh)
        p = self.run_cli("fig1a_gamma", [path, "--fit", bad, "--out", self.out("null1a")])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("fig1a_gamma: warning:", p.stderr)
        mod = load_script("fig1a_gamma")
        fig = mod.main([path, "--fit", bad, "--out", self.out("null1a")])
        gids = [ln.get_gid() for ln in fig.axes[0].get_lines()]
        self.assertIn(f"data:{path}", gids)
        self.assertNotIn(f"fit:{path}", gids)
        p = self.run_cli("fig3b_s_vs_gamma", [path, "--fit", bad, "--out", self.out("null3b")])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("no S = a gamma + b fit", p.stderr)
        self.assert_outputs(self.out("null3b"))

    def test_RatesRefuseReferencePairs(self):
        p = self.run_cli("fig3a_rates", [self.ref_path, "--tau1", "500", "--out", self.out("x")])
        self.assertEqual(p.returncode, 1)
        self.assertIn("--pairs reference", p.stderr)

    # ---- numbers
    def test_Fig1aFitCurveEqualsEq3AndDataAreGammaAgainstTOverTau1(self):
        mod = load_script("fig1a_gamma")
        files = self.s_files(1e-4)
        fig = mod.main(files + ["--fit", self.fit, "--out", self.out("fig1a")])
        self.assertEqual(self.saved, [(self.out("fig1a"), "fig1a_gamma")])
        self.assertEqual(fig.axes[0].get_xscale(), "log")
        for path, P, s, law, *_ in self.fit_runs[:3]:
            fit = line_by_gid(fig, f"fit:{path}")
            x, y = fit.get_xdata(), fit.get_ydata()
            np.testing.assert_allclose(y, eq3(x * law["tau_1"], **law), rtol=1e-12, atol=1e-18)
            data = line_by_gid(fig, f"data:{path}")
            run = self.runs[(P, s)]
            keep = run["time"] > 0
            np.testing.assert_allclose(data.get_xdata(), run["time"][keep] / law["tau_1"], rtol=1e-14)
            np.testing.assert_allclose(data.get_ydata(), run["gamma"][keep], rtol=1e-14)
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        self.assertIn(r"$\sigma_{ext} = 4\times10^{-7}$", labels)
        self.assertIn(r"$\sigma_{ext} = 10^{-7}$", labels)
        self.assertIn("t/", fig.axes[0].get_xlabel())

    def test_Fig1aCommonTau1OptionScalesEveryRun(self):
        mod = load_script("fig1a_gamma")
        path, P, s, law, *_ = self.fit_runs[1]
        fig = mod.main([path, "--fit", self.fit, "--tau1", "250", "--out", self.out("fig1a_tau")])
        fit = line_by_gid(fig, f"fit:{path}")
        np.testing.assert_allclose(fit.get_ydata(), eq3(fit.get_xdata() * 250.0, **law), rtol=1e-12, atol=1e-18)

    def test_Fig1bSeedsOfOneSigmaShareColourAndLegendEntry(self):
        path, P, s, law, *_ = self.fit_runs[2]
        seed2 = os.path.join(self.d, "seed2.h5")
        t = TAU1 * np.logspace(-2, 1, 20)
        write_analysis(seed2, np.r_[0.0, t], [1] + [2] * 20, [(0, 1)], 10, seed=99, sigma_ext=s, pressure=P)
        mod = load_script("fig1b_volumetric")
        fig = mod.main([path, seed2, "--tau1", "500", "--out", self.out("seeds")])
        c1 = line_by_gid(fig, f"eps_v:{path}").get_color()
        c2 = line_by_gid(fig, f"eps_v:{seed2}").get_color()
        self.assertEqual(c1, c2)
        labels = [t_.get_text() for t_ in fig.axes[0].get_legend().get_texts()]
        self.assertEqual(labels, [r"$\sigma_{ext} = 4\times10^{-7}$"])

    def test_Fig1bMeanIsTheMeanOfTheRunsOfOneSigma(self):
        path, P, s, law, *_ = self.fit_runs[2]
        seed2 = os.path.join(self.d, "seed2_mean.h5")
        t_first = h5py.File(path, "r")["macro/time"][()]
        # the second run on finer times over the same span: interpolated onto the first run's times
        t2 = np.r_[0.0, np.logspace(np.log10(t_first[t_first > 0][0]), np.log10(t_first[-1]), 57)]
        t2[1], t2[-1] = t_first[t_first > 0][0], t_first[-1]  # the same span exactly (logspace rounds)
        w = write_analysis(seed2, t2, [1] + [2] * 57, [(0, 1)], 10, seed=98, sigma_ext=s, pressure=P)
        mod = load_script("fig1b_volumetric")
        fig = mod.main([path, seed2, "--tau1", "500", "--mean", "--out", self.out("mean")])
        mean = line_by_gid(fig, f"eps_v_mean:{path}")
        ev1 = h5py.File(path, "r")["macro/eps_v"][()][t_first > 0]
        want = 0.5 * (ev1 + np.interp(t_first[t_first > 0], t2, w["eps_v"]))
        np.testing.assert_allclose(mean.get_xdata(), t_first[t_first > 0] / 500.0, rtol=1e-15)
        np.testing.assert_allclose(mean.get_ydata(), want, rtol=1e-12, atol=0)
        self.assertIn("mean over 2 runs", [t_.get_text() for t_ in fig.axes[0].get_legend().get_texts()])
        fig = mod.main([path, "--tau1", "500", "--mean", "--out", self.out("mean1")])  # one run: no mean
        self.assertFalse([l for l in fig.axes[0].get_lines() if str(l.get_gid()).startswith("eps_v_mean:")])

    def test_Fig1bInsetIsExxAndEyyPlusEzzFromMacroStrain(self):
        mod = load_script("fig1b_volumetric")
        files = self.s_files(1e-4)
        fig = mod.main(files + ["--fit", self.fit, "--out", self.out("fig1b")])
        for path, P, s, law, *_ in self.fit_runs[:3]:
            run = self.runs[(P, s)]
            keep = run["time"] > 0
            ev = line_by_gid(fig, f"eps_v:{path}")
            np.testing.assert_allclose(ev.get_xdata(), run["time"][keep] / law["tau_1"], rtol=1e-14)
            np.testing.assert_allclose(ev.get_ydata(), np.trace(run["strain"], axis1=1, axis2=2)[keep] / 3, rtol=1e-12)
            exx = line_by_gid(fig, f"E_xx:{path}")
            np.testing.assert_allclose(exx.get_ydata(), run["strain"][keep, 0, 0], rtol=1e-14)
            et = line_by_gid(fig, f"E_t:{path}")
            np.testing.assert_allclose(et.get_ydata(), run["strain"][keep, 1, 1] + run["strain"][keep, 2, 2],
                                       rtol=1e-14)
        self.assertEqual(fig.axes[0].get_xscale(), "log")

    def test_Fig1bWithoutTau1PlotsTimeInT0(self):
        mod = load_script("fig1b_volumetric")
        path = self.s_files()[0]
        fig = mod.main([path, "--out", self.out("fig1b_t0")])
        run = self.runs[(1e-4, 1e-7)]
        ev = line_by_gid(fig, f"eps_v:{path}")
        np.testing.assert_allclose(ev.get_xdata(), run["time"][run["time"] > 0], rtol=1e-14)
        self.assertIn("t_0", fig.axes[0].get_xlabel())
        # sigma_ext from the file's /parameters/trajectory
        self.assertIn(r"$\sigma_{ext} = 10^{-7}$", [t.get_text() for t in fig.axes[0].get_legend().get_texts()])

    def slab_expectation(self, frame):
        """Indices (analysis order) of the grains in |z - z0| <= 0.5, computed from the simulation-frame
        lattice coordinates directly (no rotation, no file)."""
        s = self.frames_s[frame] - np.floor(self.frames_s[frame])
        r = s @ self.h.T
        z0 = (self.h @ np.full(3, 0.5))[2]
        sel = np.nonzero(np.abs(r[:, 2] - z0) <= 0.5)[0]
        return sel, r[sel, :2]

    def test_Fig2aMapsShowSlabGrainsWithTheirStrainAndOneSymmetricColourScale(self):
        mod = load_script("fig2a_maps")
        fig = mod.main([self.ref_path, "--trajectory", self.traj, "--fit", self.ref_fit, "--out", self.out("fig2a")])
        colls = [c for ax in fig.axes for c in ax.collections if (c.get_gid() or "").startswith("map:")]
        self.assertEqual(len(colls), 3)
        # default intervals: t_a = 20 tau_1, t_b = 30, 60, 100 tau_1
        tb_want = [30 * TAU1, 60 * TAU1, 100 * TAU1]
        ks = [int(c.get_gid().split(":")[1]) for c in colls]
        np.testing.assert_allclose(self.ref["t_b"][ks], tb_want, rtol=1e-12)
        sel, xy = self.slab_expectation(self.ia)
        self.assertEqual(len(sel), 16)  # one lattice layer of the 4x4x4 grains
        norms = {(c.norm.vmin, c.norm.vmax) for c in colls}
        self.assertEqual(len(norms), 1)  # shared
        vmin, vmax = norms.pop()
        self.assertEqual(vmin, -vmax)
        self.assertGreater(vmax, 0)
        for c, k in zip(colls, ks):  # deviations from the packing mean (every valid grain, not the slab's)
            arr = np.ma.filled(c.get_array().astype(float), np.nan)
            want = self.ref["eps_xx"][k, sel] - np.nanmean(self.ref["eps_xx"][k])
            np.testing.assert_allclose(arr, want, rtol=1e-12, atol=1e-15)
            np.testing.assert_allclose(c.get_offsets(), xy, rtol=1e-12, atol=1e-12)
            self.assertEqual(c.get_cmap().name, "RdBu_r")
        cbars = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]
        self.assertEqual(len(cbars), 1)

    def test_Fig2aExplicitIntervalsAndSlabCentre(self):
        mod = load_script("fig2a_maps")
        z0 = float((np.array([0.0, 0.0, 1 / 4 + 0.03]) @ self.h.T)[2])  # the second lattice layer
        fig = mod.main([self.ref_path, "--trajectory", self.traj, "--show", "0,3", "--z0", f"{z0:.6f}",
                        "--vmax", "0.01", "--raw", "--out", self.out("fig2a_b")])
        colls = [c for ax in fig.axes for c in ax.collections if (c.get_gid() or "").startswith("map:")]
        self.assertEqual([c.get_gid() for c in colls], ["map:0", "map:3"])
        self.assertEqual((colls[0].norm.vmin, colls[0].norm.vmax), (-0.01, 0.01))
        s = self.frames_s[self.ia] - np.floor(self.frames_s[self.ia])
        z = (s @ self.h.T)[:, 2]
        want = np.nonzero(np.abs(z - z0) <= 0.5)[0]
        self.assertEqual(len(want), 16)
        np.testing.assert_allclose(np.ma.filled(colls[1].get_array().astype(float), np.nan),
                                   self.ref["eps_xx"][3, want], rtol=1e-14)

    def test_Fig2bGaussianCurvesAndAlphaInset(self):
        mod = load_script("fig2b_pdfs")
        fig = mod.main([self.ref_path, "--fit", self.ref_fit, "--out", self.out("fig2b")])
        with h5py.File(self.ref_path, "r") as f:
            mu, w = f["stats/gauss_mu"][()], f["stats/gauss_w"][()]
            alpha, pdf, edges = f["stats/alpha_eps_xx"][()], f["stats/pdf"][()], f["stats/pdf_edges"][()]
        ks = [k for k in range(len(mu)) if any(ln.get_gid() == f"gauss:{k}" for ln in fig.axes[0].get_lines())]
        np.testing.assert_allclose(self.ref["t_b"][ks], [30 * TAU1, 60 * TAU1, 100 * TAU1], rtol=1e-12)
        for k in ks:
            g = line_by_gid(fig, f"gauss:{k}")
            x = g.get_xdata()
            want = [np.exp(-(v - mu[k]) ** 2 / (2 * w[k] ** 2)) / (w[k] * np.sqrt(2 * np.pi)) for v in x]
            np.testing.assert_allclose(g.get_ydata(), want, rtol=1e-12)
            pts = line_by_gid(fig, f"pdf:{k}")
            c = 0.5 * (edges[k][1:] + edges[k][:-1])
            np.testing.assert_allclose(pts.get_xdata(), c[pdf[k] > 0], rtol=1e-12)
            np.testing.assert_allclose(pts.get_ydata(), pdf[k][pdf[k] > 0], rtol=1e-14)
        a = line_by_gid(fig, "alpha")
        dt = self.ref["t_b"] - self.ref["t_a"]
        o = np.argsort(dt)
        np.testing.assert_allclose(a.get_xdata(), dt[o] / TAU1, rtol=1e-12)
        np.testing.assert_allclose(a.get_ydata(), alpha[o], rtol=1e-14)
        self.assertEqual(fig.axes[0].get_yscale(), "log")

    def test_Fig2cZeroCrossingMarkersAreXi(self):
        mod = load_script("fig2c_correlation")
        fig = mod.main([self.ref_path, "--fit", self.ref_fit, "--show", "0,3,7", "--out", self.out("fig2c")])
        for k in (0, 3, 7):
            m = line_by_gid(fig, f"xi:{k}")
            self.assertEqual(m.get_xdata()[0], self.ref["xi"][k])
            self.assertEqual(m.get_ydata()[0], 0.0)
            self.assertEqual(m.get_marker(), "x" if self.ref["xi_flag"][k] else "o")
            c = line_by_gid(fig, f"C:{k}")
            np.testing.assert_array_equal(c.get_xdata(), self.ref["r"])
            np.testing.assert_array_equal(c.get_ydata(), self.ref["C"][k])
            if not self.ref["xi_flag"][k]:
                # the marker lies on the straight line between the two bins where C changes sign
                r, C = self.ref["r"], self.ref["C"][k]
                j = int(np.nonzero(r <= self.ref["xi"][k])[0][-1])
                self.assertGreater(C[j], 0)
                self.assertLessEqual(C[j + 1], 0)
                np.testing.assert_allclose(np.interp(self.ref["xi"][k], r[j:j + 2], C[j:j + 2]), 0.0, atol=1e-14)
        xi = line_by_gid(fig, "xi")
        dt = self.ref["t_b"] - self.ref["t_a"]
        o = np.argsort(dt)
        np.testing.assert_allclose(xi.get_xdata(), dt[o] / TAU1, rtol=1e-12)
        np.testing.assert_array_equal(xi.get_ydata(), self.ref["xi"][o])

    def test_Fig3aRatesTimesTau1AgainstTmidOverTau1LogLog(self):
        mod = load_script("fig3a_rates")
        fig = mod.main([self.rates_path, "--fit", self.rates_fit, "--out", self.out("fig3a")])
        ax = fig.axes[0]
        self.assertEqual((ax.get_xscale(), ax.get_yscale()), ("log", "log"))
        for name in ("rate_gamma", "rate_D", "rate_R"):
            ln = line_by_gid(fig, f"{name}:{self.rates_path}")
            good = self.rates["t_mid"] > 0  # the first pair starts at t = 0: not on a log axis
            self.assertEqual(int(np.sum(~good)), 1)
            np.testing.assert_allclose(ln.get_xdata(), self.rates["t_mid"][good] / TAU1, rtol=1e-14)
            np.testing.assert_allclose(ln.get_ydata(), self.rates[name][good] * TAU1, rtol=1e-14)

    def test_Fig3aLeavesOutNanRotationRates(self):
        path = os.path.join(self.d, "rates_norot.h5")
        t = TAU1 * np.logspace(-2, 1, 13)
        run = write_analysis(path, t, [2] * len(t), list(zip(range(12), range(1, 13))), 20, seed=4, sigma_ext=1e-7,
                             pressure=1e-4, with_rotation=False)
        mod = load_script("fig3a_rates")
        fig = mod.main([path, "--out", self.out("fig3a_norot")])
        gids = [ln.get_gid() for ln in fig.axes[0].get_lines()]
        self.assertIn(f"rate_gamma:{path}", gids)
        self.assertNotIn(f"rate_R:{path}", gids)
        ln = line_by_gid(fig, f"rate_D:{path}")
        np.testing.assert_allclose(ln.get_xdata(), run["t_mid"], rtol=1e-14)
        np.testing.assert_allclose(ln.get_ydata(), run["rate_D"], rtol=1e-14)  # no tau_1: t in t_0
        self.assertIn("t_0", fig.axes[0].get_xlabel())

    def test_Fig3bFitLinesAreAGammaPlusBAndInsetIsSOverSigma(self):
        mod = load_script("fig3b_s_vs_gamma")
        fig = mod.main(self.s_files() + ["--fit", self.fit, "--out", self.out("fig3b")])
        # main panel: the smallest pressure (2e-5) by default
        main_gids = [ln.get_gid() for ln in fig.axes[0].get_lines()]
        for path, P, s, law, a, b, tmin in self.fit_runs:
            run = self.runs[(P, s)]
            gb = np.r_[run["gamma"][0], run["gamma"][run["frame_b"]]]
            S = np.r_[0.0, run["S"]]
            if P == 2e-5:
                pts = line_by_gid(fig, f"S:{path}")
                np.testing.assert_allclose(pts.get_xdata(), gb, rtol=1e-14)
                np.testing.assert_allclose(pts.get_ydata(), S, rtol=1e-14)
                ln = line_by_gid(fig, f"fit:{path}")
                np.testing.assert_allclose(ln.get_ydata(), a * ln.get_xdata() + b, rtol=1e-12)
                tb = np.r_[0.0, run["t_b"]]
                np.testing.assert_allclose([ln.get_xdata().min(), ln.get_xdata().max()],
                                           [gb[tb >= tmin].min(), gb[tb >= tmin].max()], rtol=1e-12)
                # the fit line is drawn above its points, and at most MAX_MARKERS of them carry a marker
                self.assertGreater(ln.get_zorder(), pts.get_zorder())
                self.assertLessEqual(len(range(0, len(gb), pts.get_markevery())), mod.MAX_MARKERS)
            else:
                self.assertNotIn(f"S:{path}", main_gids)
            col = line_by_gid(fig, f"collapse:{path}")
            np.testing.assert_allclose(col.get_ydata(), S / s, rtol=1e-14)
        # same pressure, same colour in the inset; different pressures differ
        c = {P: {line_by_gid(fig, f"collapse:{p}").get_color() for p, P_, *_ in self.fit_runs if P_ == P}
             for P in (1e-4, 2e-5)}
        self.assertEqual(len(c[1e-4]), 1)
        self.assertEqual(len(c[2e-5]), 1)
        self.assertNotEqual(c[1e-4], c[2e-5])

    def test_Fig3bReadsOneFitFilePerPressureAsTheirJoinedRuns(self):
        """Each pressure fitted in its own tau_1 (creepkit-fit --tau1): two files give the lines of one."""
        mod = load_script("fig3b_s_vs_gamma")
        with open(self.fit) as fh:
            whole = json.load(fh)
        parts = []
        for P in (1e-4, 2e-5):
            part = dict(whole, runs=[r for r in whole["runs"] if r["pressure"] == P])
            parts.append(os.path.join(self.d, f"fit_{P:g}.json"))
            with open(parts[-1], "w") as fh:
                json.dump(part, fh)
        one = mod.main(self.s_files() + ["--fit", self.fit, "--out", self.out("fig3b_one")])
        two = mod.main(self.s_files() + ["--fit"] + parts + ["--out", self.out("fig3b_two")])
        for path, *_ in self.fit_runs:
            for gid in (f"collapse:{path}",) + ((f"fit:{path}", f"S:{path}") if path in self.s_files(2e-5) else ()):
                np.testing.assert_array_equal(line_by_gid(two, gid).get_xydata(), line_by_gid(one, gid).get_xydata())
        # a run in none of the given files is an error naming them
        p = self.run_cli("fig3b_s_vs_gamma", self.s_files() + ["--fit", parts[0], "--out", self.out("x")])
        self.assertEqual(p.returncode, 1)
        self.assertIn(parts[0], p.stderr)

    def test_LegendAndInsetDoNotOverlap(self):
        cases = [("fig1b_volumetric", self.s_files(1e-4) + ["--fit", self.fit]),
                 ("fig2b_pdfs", [self.ref_path, "--fit", self.ref_fit]),
                 ("fig2c_correlation", [self.ref_path, "--fit", self.ref_fit]),
                 ("fig3b_s_vs_gamma", self.s_files() + ["--fit", self.fit])]
        for script, args in cases:
            with self.subTest(script=script):
                fig = load_script(script).main(args + ["--out", self.out("overlap_" + script)])
                ax = fig.axes[0]
                self.assertEqual(len(ax.child_axes), 1)
                fig.canvas.draw()  # places the legend (loc="best") as a saved figure has it
                r = fig.canvas.get_renderer()
                leg = ax.get_legend().get_window_extent(r)
                ins = ax.child_axes[0].get_position().transformed(fig.transFigure)
                self.assertFalse(leg.overlaps(ins), f"legend {leg} overlaps inset {ins}")
                plt.close(fig)

    def test_AnalysisOverviewPlotsTheFileAndReportsAMissingDatasetInOneLine(self):
        # scripts/plots/analysis_overview.py (make demo's one-file overview), in-process: the panels carry
        # the file's numbers; a missing file or dataset is one line and exit status 1 (creepkit_plot.run).
        mod = load_script("analysis_overview")
        out = self.out("overview.png")
        fig = mod.main([self.ref_path, out])
        self.assertTrue(os.path.isfile(out))
        with open(out, "rb") as fh:
            self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n")
        a = fig.axes[0]
        np.testing.assert_array_equal(a.get_lines()[0].get_xdata(), self.ref["time"])
        np.testing.assert_array_equal(a.get_lines()[3].get_ydata(), self.ref["gamma"])
        plt.close(fig)
        bad = os.path.join(self.d, "no_pdf.h5")
        with h5py.File(self.ref_path, "r") as src, h5py.File(bad, "w") as dst:
            for k in src:
                src.copy(k, dst)
            del dst["stats/pdf"]
        for argv, message in (([os.path.join(self.d, "nope.h5"), out], "nope.h5: no such file"),
                              ([bad, out], f"{bad}: missing dataset /stats/pdf")):
            with self.subTest(argv=argv):
                err = io.StringIO()
                saved, sys.argv = sys.argv, ["analysis_overview.py"]  # run() names the script after argv[0]
                try:
                    with contextlib.redirect_stderr(err), self.assertRaises(SystemExit) as ex:
                        mod.run(mod.main, argv)
                finally:
                    sys.argv = saved
                self.assertEqual(ex.exception.code, 1)
                self.assertEqual(len(err.getvalue().strip().splitlines()), 1, err.getvalue())
                self.assertIn(message, err.getvalue())
                self.assertTrue(err.getvalue().startswith("analysis_overview: error: "), err.getvalue())

    def test_Fig3bPressureOptionSelectsTheMainPanel(self):
        mod = load_script("fig3b_s_vs_gamma")
        fig = mod.main(self.s_files() + ["--fit", self.fit, "--pressure", "1e-4", "--out", self.out("fig3b_p")])
        gids = [ln.get_gid() for ln in fig.axes[0].get_lines()]
        self.assertEqual(sorted(g for g in gids if g and g.startswith("S:")),
                         sorted(f"S:{p}" for p in self.s_files(1e-4)))


if __name__ == "__main__":
    unittest.main(verbosity=2)
