#!/usr/bin/python3
"""Tests of scripts/relaxation.py on synthetic fixed-cell trajectories with known answers.

Writes small creepkit H5MD files with h5py (the datasets the script reads: /parameters/creep, the dense
/creepkit/series/sigma_int and energy, /observables/sigma_int and the grain frames) whose stress relaxes by
a chosen law, and checks the summary against that law: σ∞, the exponential tail time, the half and mean
times, the power-law exponent and that the power law beats the logarithm on a power-law run, the moduli
and the self-consistent cell time t_c = D_c L / G(t_c), the MSD, a chain of legs giving the same numbers as
the whole run, linearity between two steps, and the one-line error on a file that is not a fixed-cell run.

Run: /usr/bin/python3 -W ignore tests/python/test_relaxation.py   (unittest)
"""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "scripts", "relaxation.py")
PY = "/usr/bin/python3"

P = 1e-4
L = 10.0
N = 8


def write_traj(path, t, sxx, strans, eps, packing, frame_t, disp, dt=0.5, t_offset=0.0):
    """A fixed-cell trajectory: σ_xx(t), σ_yy = σ_zz = strans(t) on the dense grid t, frames at frame_t with
    grain i displaced by disp(t) along x."""
    with h5py.File(path, "w") as f:
        c = f.create_group("parameters/creep")
        c["fixed_cell"] = np.uint8(1)
        c["fixed_cell"].attrs["creepkit_type"] = "bool"
        c["step_strain_xx"] = float(eps)
        c["pressure"] = P
        c["dt"] = float(dt)
        c["integrator"] = "heun"
        c["packing"] = packing
        if eps != 0.0:
            c["sigma_int_before_step"] = np.array([P, P, P, 0.0, 0.0, 0.0])
        f["parameters/seed"] = 7

        def tensor(tt):
            m = np.zeros((len(tt), 3, 3))
            m[:, 0, 0] = np.interp(tt, t, sxx)
            m[:, 1, 1] = m[:, 2, 2] = np.interp(tt, t, strans)
            return m

        s = f.create_group("creepkit/series")
        s["sigma_int/time"] = t - t_offset
        s["sigma_int/value"] = tensor(t)
        s["energy/time"] = t - t_offset
        s["energy/value"] = np.zeros_like(t)
        f["observables/sigma_int/time"] = frame_t - t_offset
        f["observables/sigma_int/value"] = tensor(frame_t)
        g = f.create_group("particles/grains")
        base = np.stack([np.linspace(0.5, 9.5, N), np.full(N, 5.0), np.full(N, 5.0)], axis=1)
        pos = np.repeat(base[None], len(frame_t), axis=0)
        pos[:, :, 0] += disp(frame_t)[:, None]
        g["position/time"] = frame_t - t_offset
        g["position/value"] = pos
        g["image/value"] = np.zeros(pos.shape, dtype=np.int32)
        g["box/edges/value"] = np.repeat((L * np.eye(3))[None], len(frame_t), axis=0)


def grid(T):
    return np.unique(np.concatenate([[0.0], np.arange(1.0, 50.0, 0.5), np.geomspace(50.0, T, 4000)]))


def run(args):
    return subprocess.run([PY, "-W", "ignore", SCRIPT] + args, capture_output=True, text=True)


def summary(path):
    with open(path) as f:
        return {r["label"]: r for r in csv.DictReader(f)}


class RelaxationScript(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def out(self, *names):
        return [os.path.join(self.d, n) for n in names]

    def analyse(self, runs, extra=()):
        csv_, lin, cells, fig = self.out("s.csv", "lin.csv", "cells.csv", "fig")
        r = run(list(runs) + ["--csv", csv_, "--linearity", lin, "--cell-times", cells, "--figure", fig,
                              "--dc", "0.01,0.1", "--tables", self.d] + list(extra))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.getsize(fig + ".png") > 10000 and os.path.exists(fig + ".pdf"))
        return summary(csv_), cells, lin

    def exponential_run(self, name, eps=-1e-5, tau=1000.0, T=2e4, g_inf=2e-4, g0=2e-3):
        """Δσ_xx = d0 e^(−t/τ) on top of the relaxed stress, with G(t) = g_inf + (g0 − g_inf) e^(−t/τ)."""
        t = grid(T)
        c11_inf, c12 = 3e-3, 2e-3
        d0 = -(2 * (g0 - g_inf)) * eps  # Δσ_xx(0⁺): the relaxing part of C11 = C12 + 2G
        s_inf = P - (c12 + 2 * g_inf) * eps
        sxx = s_inf + d0 * np.exp(-t / tau)
        strans = P - c12 * eps + 0.0 * t
        ft = np.concatenate([[0.0], np.geomspace(0.5, T, 40)])
        path = os.path.join(self.d, name)
        write_traj(path, t, sxx, strans, eps, "/packings/a.h5", ft, lambda x: abs(eps) * np.sqrt(x))
        return path, dict(tau=tau, d0=d0, s_inf=s_inf, c11_aff=c12 + 2 * g0, c11_rel=c11_inf, g0=g0, g_inf=g_inf)

    def test_exponential_tail_times_and_moduli(self):
        path, k = self.exponential_run("e.h5")
        row = self.analyse([f"e={path}"])[0]["e"]
        self.assertAlmostEqual(float(row["tau_tail"]) / k["tau"], 1.0, delta=0.02)
        self.assertAlmostEqual(float(row["sigma_inf"]), k["s_inf"], delta=1e-5 * k["d0"])
        self.assertAlmostEqual(float(row["delta_sigma0"]) / k["d0"], 1.0, delta=1e-5)
        self.assertAlmostEqual(float(row["t_half"]), k["tau"] * np.log(2.0), delta=0.01 * k["tau"])
        self.assertAlmostEqual(float(row["tau_mean"]) / k["tau"], 1.0, delta=0.02)
        self.assertAlmostEqual(float(row["G_aff"]), k["g0"], delta=1e-9)
        self.assertAlmostEqual(float(row["G_rel"]), k["g_inf"], delta=1e-6)
        self.assertEqual(row["tail_is_lower_bound"], "False")
        # MSD of disp = |ε| √t: ⟨Δx²⟩/ε² = t at the last frame
        self.assertAlmostEqual(float(row["msd_end_per_eps2"]) / 2e4, 1.0, delta=1e-6)

    def test_cell_time_solves_t_equals_dc_l_over_g(self):
        path, k = self.exponential_run("e.h5")
        _, cells, _ = self.analyse([f"e={path}"])
        with open(cells) as f:
            got = {float(r["D_c"]): float(r["t_cell"]) for r in csv.DictReader(f)}
        tt = np.linspace(1.0, 2e4, 2000001)
        G = k["g_inf"] + (k["g0"] - k["g_inf"]) * np.exp(-tt / k["tau"])
        for D_c, t_c in got.items():
            want = tt[np.argmax(tt >= D_c * L / G)]
            self.assertAlmostEqual(t_c / want, 1.0, delta=0.03, msg=f"D_c = {D_c}")

    def test_power_law_window_prefers_power_over_log(self):
        eps, T = -1e-5, 2e6
        t = grid(T)
        d0 = 1e-7
        sxx = P + 5e-8 + d0 * (1.0 + t) ** -0.4 * np.exp(-t / 2e5)
        path = os.path.join(self.d, "p.h5")
        write_traj(path, t, sxx, P + 0 * t, eps, "/packings/b.h5", np.array([0.0, 1.0, T]), lambda x: 0 * x)
        row = self.analyse([f"p={path}"])[0]["p"]
        self.assertAlmostEqual(float(row["power_n"]), 0.4, delta=0.05)
        self.assertLess(float(row["rms_power"]), float(row["rms_log"]))
        self.assertLess(float(row["pl_window_lo"]), 20.0)
        self.assertGreater(float(row["pl_window_hi"]), 1000.0)

    def test_chain_of_legs_equals_the_whole_run(self):
        path, _ = self.exponential_run("whole.h5")
        with h5py.File(path) as f:
            t = f["creepkit/series/sigma_int/time"][()]
            s = f["creepkit/series/sigma_int/value"][()]
        legs = []
        for k, (lo, hi) in enumerate(((0.0, 600.0), (600.0, 2e4))):
            m = (t >= lo) & (t <= hi)
            ft = np.concatenate([[lo], np.geomspace(max(lo, 0.5) * 1.0001, hi, 20)]) if k else \
                np.concatenate([[0.0], np.geomspace(0.5, hi, 20)])
            p = os.path.join(self.d, f"leg{k}.h5")
            write_traj(p, t[m], s[m, 0, 0], s[m, 1, 1], -1e-5 if k == 0 else 0.0,
                       "/packings/a.h5" if k == 0 else legs[-1], ft, lambda x: 1e-5 * np.sqrt(x), t_offset=lo)
            legs.append(p)
        rows = self.analyse([f"whole={path}", "chain=" + ">".join(legs)])[0]
        for key in ("tau_tail", "sigma_inf", "t_half", "tau_mean", "G_rel", "msd_end_per_eps2"):
            self.assertAlmostEqual(float(rows["chain"][key]) / float(rows["whole"][key]), 1.0, delta=2e-3, msg=key)

    def test_linearity_of_two_steps(self):
        a, _ = self.exponential_run("a.h5", eps=-1e-5)
        b, _ = self.exponential_run("b.h5", eps=-2e-5)
        _, _, lin = self.analyse([f"a={a}", f"b={b}"])
        with open(lin) as f:
            r = next(csv.DictReader(f))
        self.assertAlmostEqual(float(r["jump_per_eps_ratio"]), 1.0, delta=1e-9)
        self.assertLess(float(r["max_dev_R_rel_to_relaxing_part"]), 1e-6)

    def test_refuses_a_run_with_a_moving_cell(self):
        path, _ = self.exponential_run("m.h5")
        with h5py.File(path, "a") as f:
            f["parameters/creep/fixed_cell"][()] = np.uint8(0)
        csv_, fig = self.out("s.csv", "fig")
        r = run([path, "--csv", csv_, "--figure", fig, "--linearity", csv_ + ".l", "--cell-times", csv_ + ".c"])
        self.assertEqual(r.returncode, 1)
        self.assertIn("not a --fixed-cell run", r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1)


if __name__ == "__main__":
    unittest.main()
