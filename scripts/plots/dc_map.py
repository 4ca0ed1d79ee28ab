#!/usr/bin/python3
"""The D_c map: gamma(t) and eps_v(t) of one packing under one sigma_ext for every cell dissipation
constant D_c, against t in t_0 and against t/tau_1 (four panels: PREFIX_curves.png/.pdf), and the map
itself (PREFIX_map.png/.pdf): against D_c, the log-creep slope of gamma over the last decade of each run (relative to
gamma at the end) and the volumetric rise after the eps_v minimum, (eps_v(end) - eps_v,min)/|eps_v,min|."""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import creepkit_plot as cp  # noqa: E402
from creepkit_plot import plt  # noqa: E402  (imported on first use)

NEEDS = """\
  SUMMARY.csv   results/dc-map/summary.csv (scripts/dc-map/analyze_map.py): D_c, tau_1_t0, the map's columns;
  RUNDIR        the runs' directory: RUNDIR/dc<D_c>_s<packing_seed>/traj.h5 (dense series gamma, eps_v)."""


def series(path, name):
    """The dense series merged with the frames' observable (log-spaced frames resolve early times)."""
    f = cp.open_h5(path)
    with f:
        t = np.concatenate([f["creepkit/series/%s/time" % name][()], f["creepkit/frames/time"][()]])
        v = np.concatenate([f["creepkit/series/%s/value" % name][()], f["observables/%s/value" % name][()]])
    t, first = np.unique(t, return_index=True)
    return t, v[first]


def curves(rows, rundir, out):
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 6.4), sharex="col")
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(rows)))
    for r, c in zip(rows, colours):
        traj = os.path.join(rundir, "dc%g_s%d" % (float(r["D_c"]), int(r["packing_seed"])), "traj.h5")
        tau1 = float(r["tau_1_t0"])
        label = r"$D_c = %g$, packing %d ($\tau_1 = %s\,t_0$)" % (float(r["D_c"]), int(r["packing_seed"]), cp.sci(tau1))
        for row, name in enumerate(("gamma", "eps_v")):
            t, v = series(traj, name)
            keep = t > 0
            axes[row][0].plot(t[keep], v[keep], color=c, lw=1.2, label=label)
            axes[row][1].plot(t[keep] / tau1, v[keep], color=c, lw=1.2, label=label)
    for row, ylab in enumerate((r"$\gamma$", r"$\epsilon_v$")):
        for col in (0, 1):
            axes[row][col].set_xscale("log")
            axes[row][col].set_ylabel(ylab)
            cp.sci_ticks(axes[row][col])
    axes[1][0].set_xlabel(r"$t$ [$t_0$]")
    axes[1][1].set_xlabel(r"$t/\tau_1$")
    for col in (0, 1):
        axes[1][col].axhline(0.0, color="0.6", lw=0.6)
    axes[0][0].legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    cp.save(fig, out + "_curves", "dc_map")


def the_map(rows, out):
    dc = np.array([float(r["D_c"]) for r in rows])
    slope = np.array([float(r["log_slope_last_decade_rel"]) for r in rows])
    rise = np.array([float(r["eps_v_rise_rel"]) for r in rows])
    fig, ax = plt.subplots(figsize=(5.4, 4.0))
    ax.plot(dc, slope, "o-", color="C0", label=r"$(d\gamma/d\ln t)/\gamma_{\rm end}$, last decade")
    ax.set_xscale("log")
    ax.set_xlabel(r"$D_c$")
    ax.set_ylabel(r"log-creep slope / $\gamma_{\rm end}$", color="C0")
    ax2 = ax.twinx()
    ax2.plot(dc, rise, "s--", color="C3", label=r"$(\epsilon_v^{\rm end}-\epsilon_v^{\min})/|\epsilon_v^{\min}|$")
    ax2.set_ylabel(r"dilation after the $\epsilon_v$ minimum", color="C3")
    ax.set_ylim(bottom=min(0.0, float(slope.min())))  # both axes from zero: the sizes compare directly
    ax2.set_ylim(bottom=min(0.0, float(rise.min())))
    ax.axhline(0.0, color="0.6", lw=0.6)
    lines = ax.get_lines()[:1] + ax2.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], fontsize=7, loc="upper center")
    fig.tight_layout()
    cp.save(fig, out + "_map", "dc_map")


def main(argv=None):
    p = cp.parser(__doc__, NEEDS)
    p.add_argument("summary", metavar="SUMMARY.csv")
    p.add_argument("rundir", metavar="RUNDIR")
    a = p.parse_args(argv)
    cp.style()
    with open(a.summary) as f:
        rows = sorted(csv.DictReader(f), key=lambda r: float(r["D_c"]))
    if not rows:
        raise cp.PlotError(f"{a.summary}: no runs")
    curves(rows, a.rundir, a.out)
    the_map(rows, a.out)


if __name__ == "__main__":
    cp.run(main)
