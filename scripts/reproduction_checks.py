#!/usr/bin/python3
"""The eight qualitative results of docs/model.md §8.3, each checked by numbers, on the output directory of a
creepkit-study run of data/paper.ini or data/paper-dc0.01.ini (docs/reproduction.md).

    reproduction_checks.py OUTDIR [--main p1e-4] [--other p2e-5] [--shown 4e-7] [--extra GROUP ...]
                          [--compare GROUP_A:GROUP_B ...] [--until X] [--json OUT.json] [--markdown OUT.md]

Reads OUTDIR/summary.json (run status, kinds), OUTDIR/GROUP/tau1.json, OUTDIR/GROUP/fit.json and, per run,
uniform.h5 (/macro: gamma, eps_v, eps_xx, eps_transverse against time), log.h5 (mean rates at t_mid) and
intervals.h5 (std and alpha of eps_xx,i, xi, from t_a = 20 tau_1). OUTDIR may also be a collected results
directory (scripts/collect_results.sh, e.g. results/paper-dc0.05): then the same numbers come from its CSV
tables and step stamps (scripts/reproduction_data.py says which, what the tables lack, and when a collected run
counts as done; a collected directory lists only the runs it holds). Only runs with status "done" enter
the checks; the others are listed with the t/tau_1 they reached. Curves are averaged over the packings of
each sigma_ext on a common log grid of t/tau_1. Every criterion is printed with the numbers it judges, and
was fixed before the runs were looked at (docs/reproduction.md "Criteria").

--compare A:B compares each done run of group A with the run of group B on the same packing at the same
sigma_ext, at equal t/tau_1 (each group's own tau_1): gamma_A/gamma_B and eps_v of both at 0.1 ... 100 tau_1,
max |gamma_A - gamma_B| / max gamma_B over B's frames (the Delta t-halving measure of docs/model.md §5.3), and
the contact changes of both. Use it for an integrator check (same tau_1: equal times) or a D_c comparison.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reproduction_data import Run, fit_entries, load_json, study_summary  # noqa: E402


def fnum(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}g}"


def xi_beyond_first_peak(r, c, r_min=1.0):
    """The first zero crossing of C(r) after its largest value over r >= r_min [d_p], by linear interpolation
    (NaN without one). Not a criterion: beside xi, the first crossing from (0, 1), it shows whether xi is set
    by the bins of overlapping pairs (r < d_p), which hold few pairs in a soft packing."""
    k = [i for i in range(len(r)) if r[i] >= r_min and np.isfinite(c[i])]
    if not k:
        return float("nan")
    top = max(k, key=lambda i: c[i])
    k = [i for i in k if i >= top]
    for a, b in zip(k, k[1:]):
        if c[a] > 0 >= c[b]:
            return float(r[a] + c[a] * (r[b] - r[a]) / (c[a] - c[b]))
    return float("nan")


def at(curve, key, t):
    """Linear interpolation of curve[key] at time t [t_0] (frames are dense: 0.1 tau_1 apart)."""
    return float(np.interp(t, curve["time"], curve[key]))


def log_at(x, y, t):
    """Interpolation in log t of a positive-time series."""
    good = (x > 0) & np.isfinite(y)
    return float(np.interp(math.log(t), np.log(x[good]), y[good]))


def mean_curve(runs, tau1, key, x):
    """Packing mean of one /macro series at t = x tau_1."""
    vals = []
    for r in runs:
        m = r.macro()
        vals.append(np.array([at(m, key, xi * tau1) for xi in x]))
    return np.mean(vals, axis=0)


class Checks:
    def __init__(self, outdir, main, other, shown, extra=(), compare=(), until=None):
        self.outdir = outdir
        self.until = until  # result 2 judged up to this t/tau_1 (None: the common end of the runs)
        self.extra = list(extra)
        self.compare = list(compare)
        self.summary = study_summary(outdir)
        self.rows = self.summary["rows"]
        self.main, self.other, self.shown = main, other, shown
        self.results = []
        self.notes = []

    def group_runs(self, group, kind="main"):
        return [Run(self.outdir, group, r) for r in self.rows
                if r["group"] == group and r["kind"] == kind and r.get("status") == "done"]

    def tau1(self, group):
        p = os.path.join(self.outdir, group, "tau1.json")
        return load_json(p)["tau1"] if os.path.exists(p) else None

    def fit_runs(self, group):
        """{run name: fit entry}: the group fit, or the fits of a study stopped before it (fit_partial*.json:
        creepkit-fit over the complete main runs, docs/reproduction.md)."""
        return fit_entries(self.outdir, group)

    def by_sigma(self, runs):
        out = {}
        for r in runs:
            out.setdefault(r.sigma, []).append(r)
        return dict(sorted(out.items()))

    def add(self, number, title, ok, numbers, criterion):
        self.results.append({"result": number, "title": title, "reproduced": bool(ok), "numbers": numbers,
                             "criterion": criterion})

    # ---- the checks ---------------------------------------------------------------------------------------
    def status(self):
        lines = []
        for r in self.rows:
            if r["kind"] in ("main", "control", "dt-check", "sensitivity", "pilot"):
                t = r.get("t_over_tau1")
                lines.append({"group": r["group"], "kind": r["kind"], "run": r["run"], "status": r.get("status"),
                              "t_over_tau1": t if isinstance(t, (int, float)) else None,
                              "wall_seconds": r.get("wall_seconds"), "peak_rss_mb": r.get("peak_rss_mb")})
        return lines

    def c1_gamma(self, group):
        runs, tau1 = self.group_runs(group), self.tau1(group)
        fits = self.fit_runs(group)
        conv, r2, unfitted = [], [], []
        for r in runs:
            f = fits.get(r.name)
            if f:
                conv.append(bool(f["creep_law"].get("converged")))
                r2.append(float(f["creep_law"].get("r2", float("nan"))))
            else:
                unfitted.append(r.name)  # a finished run no fit file holds: counted as not converged
        per = {}
        for s, rs in self.by_sigma(runs).items():
            g = mean_curve(rs, tau1, "gamma", [1, 10, 30, 100])
            s1 = (g[2] - g[1]) / math.log(3.0)
            s2 = (g[3] - g[2]) / math.log(100.0 / 30.0)
            per[s] = {"gamma_tau1_over_gamma_100": g[0] / g[3], "late_growth_10_100": (g[3] - g[1]) / g[3],
                      "log_slope_ratio": s2 / s1 if s1 > 0 else float("nan"), "gamma_100_over_sigma": g[3] / s,
                      "packings": len(rs)}
        gs = [v["gamma_100_over_sigma"] for v in per.values()]
        spread = max(gs) / min(gs) - 1.0 if gs else float("nan")
        late = [v["late_growth_10_100"] for v in per.values()]
        ratio = [v["log_slope_ratio"] for v in per.values()]
        ok = (bool(conv) and all(conv) and not unfitted and min(r2) >= 0.99 and min(late) >= 0.05 and
              all(0.5 <= x <= 2.0 for x in ratio) and spread < 0.25)
        self.add(1, f"gamma(t) in {group}: fast rise on tau_1, then logarithmic growth; gamma ~ sigma_ext", ok,
                 {"fits_converged": f"{sum(conv)}/{len(runs)}", "runs_without_fit": unfitted,
                  "min_r2": min(r2) if r2 else None,
                  "per_sigma": per, "spread_gamma100_over_sigma": spread},
                 "every Eq. 3 fit converged with R^2 >= 0.99; gamma grows by >= 5% of gamma(100 tau_1) from 10 to "
                 "100 tau_1 at a steady log slope (slope over 30-100 tau_1 / slope over 10-30 tau_1 in [0.5, 2]); "
                 "gamma(100 tau_1)/sigma_ext within 25% across sigma_ext")

    def c2_c3_strain(self, group):
        runs, tau1 = self.group_runs(group), self.tau1(group)
        controls = self.group_runs(group, "control")
        # Judged to the common end of the runs (100 tau_1 in a study that stops there): 24 points per decade
        # of t/tau_1 from 1e-3, so a 100 tau_1 study is judged on the same 121 points as before.
        x_end = min([r.macro()["time"][-1] / tau1 for r in runs + controls] or [100.0])
        x_end = min(x_end, self.until) if self.until else x_end
        x = np.logspace(-3, math.log10(x_end), 1 + int(round(24 * (math.log10(x_end) + 3))))
        per2, per3, ok2, ok3 = {}, {}, True, True
        ctrl = abs(mean_curve(controls, tau1, "eps_v", [x_end])[0]) if controls else float("nan")
        for s, rs in self.by_sigma(runs).items():
            ev = mean_curve(rs, tau1, "eps_v", x)
            k = int(np.argmin(ev))
            rise = ev[-1] - ev[k]
            k100 = int(np.argmin(ev[x <= 100 * (1 + 1e-9)]))
            ev100 = mean_curve(rs, tau1, "eps_v", [100])[0]
            per2[s] = {"eps_v_min": ev[k], "t_min_over_tau1": x[k], "rise_after_min": rise,
                       "rise_over_abs_min": rise / abs(ev[k]) if ev[k] != 0 else float("nan"),
                       "t_end_over_tau1": x_end, "eps_v_end": ev[-1], "eps_v_100": ev100,
                       "rise_within_100_over_abs_min": (ev100 - ev[k100]) / abs(ev[k100]) if ev[k100] != 0
                       else float("nan"), "packings": len(rs)}
            ok2 = ok2 and ev[k] < 0 and x[k] <= 50 and rise >= 0.05 * abs(ev[k]) and (
                not math.isfinite(ctrl) or rise > 10 * ctrl)
            pts = [0.01, 0.1, 1, 10, 20, 100]
            exx = mean_curve(rs, tau1, "eps_xx", pts)
            etr = mean_curve(rs, tau1, "eps_transverse", pts)
            per3[s] = {f"transverse_over_abs_axial_at_{p:g}": etr[i] / abs(exx[i]) for i, p in enumerate(pts)}
            per3[s]["transverse_100"] = etr[-1]
            per3[s]["packings"] = len(rs)
            per3[s]["transverse_20"] = etr[4]
            ok3 = ok3 and abs(etr[0] / exx[0]) < 0.1 and etr[-1] > 0 and etr[-1] > etr[4]
        self.add(2, f"eps_v in {group}: compaction, then dilation", ok2 and bool(per2),
                 {"per_sigma": per2, "control_abs_eps_v_end": ctrl},
                 "packing-mean eps_v has a negative minimum at t <= 50 tau_1 and rises after it, by the end of the "
                 "runs, by >= 5% of |minimum| and by > 10x the control's |eps_v| at the end")
        self.add(3, f"strain partition in {group}: axial early, transverse tensile and growing later",
                 ok3 and bool(per3), {"per_sigma": per3},
                 "|E_yy+E_zz|/|E_xx| < 0.1 at 0.01 tau_1; E_yy+E_zz > 0 at 100 tau_1 and larger than at 20 tau_1")

    def c4_c6_local(self, group):
        runs = [r for r in self.group_runs(group) if r.sigma == self.shown]
        tau1 = self.tau1(group)
        rows, ok4, ok5, ok6, fs = [], True, True, True, []
        for r in runs:
            iv = r.intervals()
            dt = (iv["t_b"] - iv["t_a"]) / tau1
            pick = {d: int(np.argmin(abs(dt - d))) for d in (10, 40, 80)}
            sd = {d: float(iv["std"][k]) for d, k in pick.items()}
            al = {d: float(iv["alpha"][k]) for d, k in pick.items()}
            xi = {d: float(iv["xi"][k]) for d, k in pick.items()}
            flag = {d: int(iv["xi_flag"][k]) for d, k in pick.items()}
            first = [i for i in range(len(iv["r"])) if np.isfinite(iv["C"][0][i])]
            rows.append({"packing": r.packing, "dt_over_tau1": [float(v) for v in dt], "std_eps_xx": sd,
                         "alpha": al, "xi": xi, "xi_flag": flag,
                         "xi_beyond_first_peak": {d: xi_beyond_first_peak(iv["r"], iv["C"][k]) for d, k in pick.items()},
                         "C_first_bin": {"r": float(iv["r"][first[0]]) if first else None,
                                         **{d: float(iv["C"][k][first[0]]) if first else None for d, k in pick.items()},
                                         "pairs": {d: float(iv["pair_count"][k][first[0]])
                                                   if first and iv["pair_count"] is not None else None
                                                   for d, k in pick.items()}},
                         "xi_over_half_wmin": {d: xi[d] / iv["w_min_half"] for d in xi},
                         "all_dt": {"std": iv["std"].tolist(), "alpha": iv["alpha"].tolist(), "xi": iv["xi"].tolist()}})
            fs.append(max(xi.values()) / iv["w_min_half"])
            ok4 = ok4 and sd[80] > sd[40] > sd[10] and xi[80] > xi[10] and xi[80] >= 2.0
            ok5 = ok5 and sd[80] > sd[10] and al[10] > 0 and al[80] > al[10]
            ok6 = ok6 and all(f == 0 for f in flag.values()) and xi[80] > xi[10]
        have = bool(rows)
        self.add(4, f"local eps_xx maps in {group}, sigma_ext = {self.shown:g}: same-sign regions grow",
                 ok4 and have, {"per_packing": [{k: v for k, v in r.items() if k != "all_dt"} for r in rows]},
                 "std(eps_xx,i) increases over Delta t = 10, 40, 80 tau_1 and xi(80) > xi(10) with xi(80) >= 2 d_p")
        self.add(5, f"PDF of eps_xx,i in {group}: broadens, alpha > 0 and rising", ok5 and have,
                 {"per_packing": [{"packing": r["packing"], "std_eps_xx": r["std_eps_xx"], "alpha": r["alpha"]}
                                  for r in rows]},
                 "std(80) > std(10); alpha(10) > 0; alpha(80) > alpha(10)")
        self.add(6, f"C_gamma(r) in {group}: zero crossing at finite xi, xi grows with Delta t", ok6 and have,
                 {"per_packing": [{"packing": r["packing"], "xi": r["xi"], "xi_flag": r["xi_flag"],
                                   "xi_over_half_wmin": r["xi_over_half_wmin"],
                                   "xi_beyond_first_peak": r["xi_beyond_first_peak"],
                                   "C_first_bin": r["C_first_bin"]} for r in rows],
                  "max_xi_over_half_wmin": max(fs) if fs else None},
                 "a crossing below r_max (xi_flag = 0) at Delta t = 10, 40, 80 tau_1 and xi(80) > xi(10)")
        return rows

    def c7_rates(self, group):
        runs = [r for r in self.group_runs(group) if r.sigma == self.shown]
        tau1 = self.tau1(group)
        rows, ok = [], True
        for r in runs:
            q = r.rates()
            v = {k: {p: log_at(q["t"], q[k], p * tau1) for p in (0.01, 1, 3, 30)} for k in ("gamma", "D", "R")}
            kD = int(np.nanargmax(q["D"]))
            kR = int(np.nanargmax(q["R"]))
            rows.append({"packing": r.packing, "rates": v, "t_peak_D_over_tau1": float(q["t"][kD] / tau1),
                         "t_peak_R_over_tau1": float(q["t"][kR] / tau1)})
            ok = ok and (v["gamma"][1] < v["gamma"][0.01] and v["D"][1] > v["D"][0.01] and
                         v["R"][1] > v["R"][0.01] and all(v[k][30] < v[k][3] for k in v))
        self.add(7, f"mean rates in {group}, sigma_ext = {self.shown:g}: affine first, non-affine near tau_1",
                 ok and bool(rows), {"per_packing": rows},
                 "rate_gamma(tau_1) < rate_gamma(0.01 tau_1) while rate_D and rate_R at tau_1 exceed their values at "
                 "0.01 tau_1; all three smaller at 30 tau_1 than at 3 tau_1")

    def c8_s_gamma(self):
        per_group = {}
        for g in (self.main, self.other):
            fits = self.fit_runs(g)
            runs = self.group_runs(g)
            if not runs:
                continue
            a, r2, unfitted = {}, [], []
            for r in runs:
                f = fits.get(r.name)
                if f and "s_vs_gamma" in f:
                    a.setdefault(r.sigma, []).append(float(f["s_vs_gamma"]["a"]))
                    r2.append(float(f["s_vs_gamma"]["r2"]))
                else:
                    unfitted.append(r.name)
            a = dict(sorted(a.items()))
            am = {s: float(np.mean(v)) for s, v in a.items()}
            over = {s: am[s] / s for s in am}
            spread = max(over.values()) / min(over.values()) - 1.0 if over else float("nan")
            per_group[g] = {"pressure": float(runs[0].row["pressure"]), "a_mean": am, "a_over_sigma": over,
                            "packings": {s: len(v) for s, v in a.items()}, "spread_a_over_sigma": spread,
                            "min_r2": min(r2) if r2 else None, "runs_without_fit": unfitted, "monotone_in_sigma":
                            all(x < y for x, y in zip(list(am.values()), list(am.values())[1:]))}
        ok = bool(per_group) and all(v["min_r2"] is not None and v["min_r2"] >= 0.98 and v["monotone_in_sigma"]
                                     and not v["runs_without_fit"]
                                     and v["spread_a_over_sigma"] < 0.2 for v in per_group.values())
        steeper = None
        if self.main in per_group and self.other in per_group:
            # the higher pressure over the lower, whichever group is the main one
            hi, lo = sorted((self.main, self.other), key=lambda k: per_group[k]["pressure"], reverse=True)
            m = np.mean(list(per_group[hi]["a_over_sigma"].values()))
            o = np.mean(list(per_group[lo]["a_over_sigma"].values()))
            steeper = float(m / o)
            ok = ok and steeper > 1.0
        else:
            ok = False
        self.add(8, "S(gamma) linear, slope falls with sigma_ext, S/sigma_ext collapses per P, steeper at higher P", ok,
                 {"per_group": per_group, "slope_ratio_higher_over_lower_P": steeper},
                 "S = a gamma + b over t >= 2 tau_1 with R^2 >= 0.98 for every run; a increases with sigma_ext; "
                 "a/sigma_ext within 20% across sigma_ext at each P; mean a/sigma_ext larger at the higher P "
                 "(needs both pressures)")

    def controls(self):
        out = {}
        for g in (self.main, self.other):
            c, m = self.group_runs(g, "control"), self.group_runs(g)
            if not c or not m:
                continue
            smallest = min(r.sigma for r in m)
            gm = np.mean([r.row["gamma_final"] for r in m if r.sigma == smallest])
            out[g] = {"control_gamma_final": c[0].row["gamma_final"], "smallest_sigma_gamma_final": float(gm),
                      "ratio": abs(c[0].row["gamma_final"]) / gm}
        return out

    def dt_and_sensitivity(self):
        out = {}
        for g in (self.main, self.other, *self.extra):
            for r in self.rows:
                if r["group"] == g and r["kind"] == "dt-check" and r.get("status") == "done":
                    out.setdefault(g, {})["dt_check_rel_diff"] = r.get("dt_check_rel_diff")
            sens = self.group_runs(g, "sensitivity")
            tau1 = self.tau1(g)
            for s in sens:
                main = [r for r in self.group_runs(g) if r.sigma == s.sigma and r.packing == s.packing]
                if not main:
                    continue
                ms, mm = s.macro(), main[0].macro()
                ts = s.row["tau1"]
                cmp = {}
                for x in (0.1, 1, 3, 10, 30):
                    gs, gm = at(ms, "gamma", x * ts), at(mm, "gamma", x * tau1)
                    es, em = at(ms, "eps_v", x * ts), at(mm, "eps_v", x * tau1)
                    cmp[x] = {"gamma_sens_over_main": gs / gm, "eps_v_sens": es, "eps_v_main": em}
                out.setdefault(g, {})["sensitivity"] = {"run": s.name, "D_c": s.row.get("D_c"), "tau1": ts,
                                                        "at_t_over_tau1": cmp}
        return out

    def plasticity(self):
        """Contact changes of the runs at the largest sigma_ext and of the control (a plastic event breaks
        contacts; a linear viscoelastic response keeps the contact network)."""
        out = {}
        for g in (self.main, self.other, *self.extra):
            runs = self.group_runs(g)
            if not runs:
                continue
            top = max(r.sigma for r in runs)
            tau1 = self.tau1(g)
            for r in [r for r in runs if r.sigma == top] + self.group_runs(g, "control"):
                try:
                    out[f"{g}/{r.name}"] = r.contact_changes(tau1)
                except (OSError, KeyError, ValueError) as e:
                    out[f"{g}/{r.name}"] = {"error": str(e)}
        return out

    def comparison(self, ga, gb):
        """Group A's runs against group B's on the same packing and sigma_ext, at equal t/tau_1."""
        ta, tb = self.tau1(ga), self.tau1(gb)
        out = {"tau1_a": ta, "tau1_b": tb, "runs": {}}
        for a in self.group_runs(ga):
            b = [r for r in self.group_runs(gb) if r.sigma == a.sigma and r.packing == a.packing]
            if not b:
                continue
            b = b[0]
            ma, mb = a.macro(), b.macro()
            xb = mb["time"] / tb
            keep = (xb > 0) & (xb <= ma["time"][-1] / ta + 1e-9)
            ga_on_b = np.interp(xb[keep] * ta, ma["time"], ma["gamma"])
            rel = float(np.max(np.abs(ga_on_b - mb["gamma"][keep])) / np.max(np.abs(mb["gamma"][keep])))
            at_x = {}
            for x in (0.1, 1, 3, 10, 30, 100):
                if x * ta > ma["time"][-1] or x * tb > mb["time"][-1]:
                    continue
                at_x[x] = {"gamma_a_over_b": at(ma, "gamma", x * ta) / at(mb, "gamma", x * tb),
                           "eps_v_a": at(ma, "eps_v", x * ta), "eps_v_b": at(mb, "eps_v", x * tb)}
            ev = np.interp(xb[keep] * ta, ma["time"], ma["eps_v"])
            k = int(np.argmin(ev))
            entry = {"b_run": b.name, "max_abs_gamma_diff_over_max_gamma_b": rel, "at_t_over_tau1": at_x,
                     "eps_v_a_min": float(ev[k]), "eps_v_a_t_min_over_tau1": float(xb[keep][k]),
                     "eps_v_a_rise_after_min": float(ev[-1] - ev[k]),
                     "wall_seconds_a": a.row.get("wall_seconds"), "wall_seconds_b": b.row.get("wall_seconds")}
            for tag, r, t1 in (("a", a, ta), ("b", b, tb)):
                try:
                    entry[f"contacts_{tag}"] = r.contact_changes(t1)
                except (OSError, KeyError, ValueError) as e:
                    entry[f"contacts_{tag}"] = {"error": str(e)}
            out["runs"][a.name] = entry
        return out

    def run_all(self):
        for g in (self.main,):
            if self.group_runs(g):
                self.c1_gamma(g)
                self.c2_c3_strain(g)
                self.c4_c6_local(g)
                self.c7_rates(g)
        self.c8_s_gamma()
        extra = {"controls": self.controls(), "dt_check_and_sensitivity": self.dt_and_sensitivity(),
                 "plasticity": self.plasticity()}
        if self.group_runs(self.other):
            sub = Checks(self.outdir, self.other, self.main, None, until=self.until)
            sub.shown = max(r.sigma for r in self.group_runs(self.other))
            sub.c1_gamma(self.other)
            sub.c2_c3_strain(self.other)
            extra["other_pressure"] = sub.results
        extra["extra_groups"] = {}
        for g in self.extra:
            if not self.group_runs(g):
                continue
            sub = Checks(self.outdir, g, self.main, None, until=self.until)
            sub.c1_gamma(g)
            sub.c2_c3_strain(g)
            extra["extra_groups"][g] = sub.results
        extra["comparisons"] = {f"{a}:{b}": self.comparison(a, b) for a, b in self.compare}
        return {"outdir": self.outdir, "description": self.summary.get("description"), "results": self.results,
                "status": self.status(), **extra}


def finite_or_none(x):
    """Strict JSON: NaN and infinities become null, numpy scalars plain numbers, keys strings."""
    if isinstance(x, dict):
        return {(k if isinstance(k, str) else f"{k:g}"): finite_or_none(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [finite_or_none(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    return x


def markdown(rep):
    out = ["| # | result | reproduced | criterion |", "|---|---|---|---|"]
    for r in rep["results"]:
        out.append(f"| {r['result']} | {r['title']} | {'yes' if r['reproduced'] else '**no**'} | {r['criterion']} |")
    for g, res in rep.get("extra_groups", {}).items():
        for r in res:
            out.append(f"| {r['result']} ({g}) | {r['title']} | {'yes' if r['reproduced'] else '**no**'} | {r['criterion']} |")
    for r in rep.get("other_pressure", []):
        out.append(f"| {r['result']}' | {r['title']} | {'yes' if r['reproduced'] else '**no**'} | {r['criterion']} |")
    return "\n".join(out) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("outdir")
    p.add_argument("--main", default="p1e-4", help="group of Figs. 1-3a (default p1e-4)")
    p.add_argument("--other", default="p2e-5", help="the second pressure of Fig. 3b (default p2e-5)")
    p.add_argument("--shown", type=float, default=4e-7, help="sigma_ext of the run of Figs. 2 and 3a [Y]")
    p.add_argument("--extra", action="append", default=[], metavar="GROUP",
                   help="also judge results 1-3 and the contact changes of this group (repeatable)")
    p.add_argument("--compare", action="append", default=[], metavar="A:B",
                   help="compare group A's runs with group B's (same packing and sigma_ext, equal t/tau_1; repeatable)")
    p.add_argument("--until", type=float, metavar="X",
                   help="judge result 2 (the dilation) up to t = X tau_1 (default: the common end of the runs)")
    p.add_argument("--json", help="write the full report (every number) here")
    p.add_argument("--markdown", help="write the verdict table here")
    a = p.parse_args(argv)
    try:
        study_summary(a.outdir)
    except OSError as e:
        sys.exit(f"reproduction_checks.py: error: {e}")
    pairs = []
    for c in a.compare:
        if c.count(":") != 1 or not all(c.split(":")):
            p.error(f"--compare {c}: expected GROUP_A:GROUP_B")
        pairs.append(tuple(c.split(":")))
    rep = finite_or_none(Checks(a.outdir, a.main, a.other, a.shown, a.extra, pairs, a.until).run_all())
    text = json.dumps(rep, indent=1, allow_nan=False)
    if a.json:
        tmp = a.json + ".tmp"
        with open(tmp, "w") as f:
            f.write(text + "\n")
        os.replace(tmp, a.json)
    table = markdown(rep)
    if a.markdown:
        tmp = a.markdown + ".tmp"
        with open(tmp, "w") as f:
            f.write(table)
        os.replace(tmp, a.markdown)
    print(table)
    for r in rep["results"] + rep.get("other_pressure", []):
        print(f"result {r['result']}: {json.dumps(r['numbers'])[:600]}")
    print("controls:", json.dumps(rep["controls"]))
    print("plasticity (contact changes):", json.dumps(rep["plasticity"]))
    print("dt-check and sensitivity:", json.dumps(rep["dt_check_and_sensitivity"])[:800])
    for k, v in rep["comparisons"].items():
        print(f"compare {k}:", json.dumps(v)[:1200])


if __name__ == "__main__":
    main()
