#!/usr/bin/python3
"""One markdown row per finished run of a collected study (results/paper-dc0.05/README.md): the end time,
gamma at the end, the eps_v minimum and the rise after it, and the log slope of gamma over three windows,
read from each run's uniform_csv/macro.csv.gz (the dense macroscopic series to the end of the run).

    paper_runs_table.py RESULTS_DIR [--tau1 T] [--windows 1,10,100,110,1100]

RESULTS_DIR holds GROUP/RUN/uniform_csv/macro.csv.gz (scripts/collect_results.sh) and, where it has them,
creepkit-study's stamps state/GROUP.RUN.creep.json: steps, force evaluations (steps x the RKC2 stages of the
command; 2 for Heun), CPU and wall seconds and peak memory of the creep step's last invocation (a run resumed
after a stop counts only its last part; "—" without a stamp). Times in t_0; tau_1 from
RESULTS_DIR/GROUP/tau1.json when it is there, else --tau1. The windows are in tau_1, as pairs (a, b):
(1, 10), (10, 100), (110, 1100) by default; each slope is (gamma(b) - gamma(a)) / ln(b/a) / gamma(end), at
the samples nearest a tau_1 and b tau_1. The last row sums the cost columns over the stamped runs (the largest
peak); † marks a run resumed from a checkpoint, whose CPU and wall seconds cover its last piece.
rise = (eps_v(end) - eps_v,min) / |eps_v,min| (0 when the minimum is
the last sample).
"""
import argparse
import csv
import gzip
import json
import math
import os


def series(path):
    with gzip.open(path, "rt") as f:
        rows = list(csv.DictReader(f))
    return [float(r["time"]) for r in rows], [float(r["gamma"]) for r in rows], [float(r["eps_v"]) for r in rows]


def nearest(t, x):
    return min(range(len(t)), key=lambda k: abs(t[k] - x))


def sci(x, digits=4):
    """x as m·10ⁿ with `digits` significant digits (the tables' notation)."""
    if x == 0:
        return "0"
    e = math.floor(math.log10(abs(x)))
    m = f"{x / 10 ** e:.{digits - 1}f}".replace("-", "−")
    return f"{m}·10{superscript(e)}"


def superscript(e):
    return str(e).translate(str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹"))


def cost(stamp):
    """(steps, evaluations, CPU s, wall s, peak MiB) of a creep step's stamp, or None without one."""
    if not os.path.exists(stamp):
        return None
    j = json.load(open(stamp))
    cmd = j.get("command", "").split()
    integ = cmd[cmd.index("--integrator") + 1] if "--integrator" in cmd else "heun"
    stages = int(integ.split(":")[1]) if integ.startswith("rkc2:") else 2
    steps = int(j["final_step"])
    resumed = float(j.get("steps_run", steps)) < steps
    return steps, steps * stages, float(j["cpu_seconds"]), float(j["wall_seconds"]), float(j["peak_rss_mb"]), resumed


def cost_cells(c):
    """Table cells of a cost; † marks the CPU and wall seconds of a run resumed from a checkpoint (its last
    piece only)."""
    if c is None:
        return ["—"] * 5
    mark = " †" if c[5] else ""
    return [f"{c[0]}", f"{c[1]}", f"{c[2]:.0f}{mark}", f"{c[3]:.0f}{mark}", f"{c[4]:.0f}"]


def total_row(costs):
    """Sums of steps, evaluations, CPU and wall seconds over the stamped runs; the largest peak."""
    have = [c for c in costs if c is not None]
    resumed = sum(1 for c in have if c[5])
    cells = ["—"] * 5 if not have else [f"{sum(c[0] for c in have)}", f"{sum(c[1] for c in have)}",
                                        f"{sum(c[2] for c in have):.0f}", f"{sum(c[3] for c in have):.0f}",
                                        f"{max(c[4] for c in have):.0f} (largest)"]
    note = f"; CPU and wall: {resumed} runs (†) count their last piece only" if resumed else ""
    return f"| total, {len(have)} stamped runs{note} | | | | | | {' | '.join(cells)} |"


def row(name, path, tau1, windows, c):
    t, g, ev = series(path)
    k = min(range(len(ev)), key=lambda i: ev[i])
    rise = (ev[-1] - ev[k]) / abs(ev[k]) if k < len(ev) - 1 and ev[k] != 0 else 0.0
    slopes = []
    for a, b in windows:
        if b * tau1 > t[-1] * (1 + 1e-9):
            slopes.append("—")
            continue
        ia, ib = nearest(t, a * tau1), nearest(t, b * tau1)
        slopes.append(f"{(g[ib] - g[ia]) / math.log(t[ib] / t[ia]) / g[-1]:.3f}")
    return (f"| {name} | {sci(t[-1], 2)} | {sci(g[-1])} | {sci(ev[k])} at {t[k]:.0f} | {rise:.3f} | "
            f"{', '.join(slopes)} | {' | '.join(cost_cells(c))} |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results")
    p.add_argument("--tau1", type=float, default=900.0, help="tau_1 [t_0] where GROUP/tau1.json is missing")
    p.add_argument("--windows", default="1,10,10,100,110,1100",
                   help="window bounds in tau_1, in pairs a1,b1,a2,b2,... (default 1,10,10,100,110,1100)")
    o = p.parse_args(argv)
    w = [float(x) for x in o.windows.split(",")]
    if len(w) % 2:
        p.error("--windows takes pairs of bounds")
    windows = list(zip(w[::2], w[1::2]))
    head = ", ".join(f"{a:g}–{b:g} τ_1" for a, b in windows)
    print("| run | t_end [t_0] | γ(end) | ε_v minimum, at t [t_0] | rise after it / \\|ε_v,min\\| | "
          f"dγ/d ln t / γ(end): {head} | steps | evaluations | CPU [s] | wall [s] | peak [MiB] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    costs = []
    for group in sorted(os.listdir(o.results)):
        gdir = os.path.join(o.results, group)
        if not os.path.isdir(gdir) or group == "state":
            continue
        tj = os.path.join(gdir, "tau1.json")
        tau1 = json.load(open(tj))["tau1"] if os.path.exists(tj) else o.tau1
        for run in sorted(os.listdir(gdir)):
            path = os.path.join(gdir, run, "uniform_csv", "macro.csv.gz")
            if os.path.exists(path):
                c = cost(os.path.join(o.results, "state", f"{group}.{run}.creep.json"))
                costs.append(c)
                print(row(f"{group}/{run}", path, tau1, windows, c))
    print(total_row(costs))


if __name__ == "__main__":
    main()
