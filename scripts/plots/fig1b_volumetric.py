#!/usr/bin/python3
"""Fig. 1b: volumetric strain eps_v = tr(E)/3 of the cell against time for several runs; inset: the axial
strain E_xx and the transverse strain E_yy + E_zz (Green-Lagrange E of the cell against frame 0,
tension-positive: E_xx < 0 = shortened along x). Log t axis."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import creepkit_plot as cp  # noqa: E402
from creepkit_plot import plt  # noqa: E402  (imported on first use)

NEEDS = """\
  ANALYSIS.h5 ...  creepkit-analyze results, one per run (any --pairs/--frames: /macro/time, /macro/eps_v
                   and /macro/strain [F][3][3] are read; every input frame is in /macro);
  --fit FIT.json   optional creepkit-fit output: its tau_1 scales the time axis to t/tau_1 and it gives
                   sigma_ext (else the files' /parameters/trajectory, or --sigma-ext); without --fit or
                   --tau1 the axis is t in t_0."""


def main(argv=None):
    p = cp.parser(__doc__, NEEDS)
    p.add_argument("analysis", nargs="+", metavar="ANALYSIS.h5")
    p.add_argument("--fit", nargs="+", metavar="FIT.json",
                   help="creepkit-fit JSON (tau_1 and sigma_ext per run; several: their runs joined)")
    p.add_argument("--tau1", type=float, help="one tau_1 [t_0] for every run")
    p.add_argument("--sigma-ext", type=cp.float_list, metavar="S1,S2,...", help="sigma_ext [Y] per file")
    p.add_argument("--linear-t", action="store_true", help="linear time axis (default: log)")
    p.add_argument("--mean", action="store_true",
                   help="also draw the mean of eps_v over the runs of each sigma_ext (packings, seeds), on the "
                        "times of its first run (the others interpolated in t), where it has two or more runs")
    a = p.parse_args(argv)
    cp.style()
    infos = cp.run_infos(a.analysis, a.fit, a.tau1, a.sigma_ext)
    have_tau = all(ri.tau1 for ri in infos)
    if a.fit and not have_tau:
        missing = [ri.analysis.path for ri in infos if not ri.tau1]
        raise cp.PlotError(f"{', '.join(a.fit)}: no tau_1 for {missing[0]}")
    infos.sort(key=lambda ri: (ri.sigma_ext is None, ri.sigma_ext or 0.0))
    colours = cp.colours_by_sigma(infos)
    fig, ax = plt.subplots(figsize=(5.4, 4.0))
    xlabel = r"$t/\tau_1$" if have_tau else r"$t$ [$t_0$]"
    series = []
    for k, ri in enumerate(infos):
        an = ri.analysis
        t = an.get("macro/time")
        ev = an.get("macro/eps_v")
        E = an.get("macro/strain")
        if E.ndim != 3 or E.shape[1:] != (3, 3) or E.shape[0] != len(t):
            raise cp.PlotError(f"{an.path}: /macro/strain has shape {E.shape}, expected [{len(t)}][3][3]")
        scale = 1.0 / ri.tau1 if have_tau else 1.0
        keep = t > 0 if not a.linear_t else np.ones(len(t), bool)
        color, label = colours[k]
        line, = ax.plot(t[keep] * scale, ev[keep], "o-", color=color, ms=2.5, lw=1, label=label)
        line.set_gid(f"eps_v:{an.path}")
        series.append((an.path, t[keep] * scale, E[keep], color))
    if a.mean:
        draw_means(ax, infos, colours, scale_of=lambda ri: 1.0 / ri.tau1 if have_tau else 1.0, linear_t=a.linear_t)
    if not a.linear_t:
        ax.set_xscale("log")
    ins, _ = cp.inset_in_empty_corner(ax, 0.36, 0.34)
    for path, x, E, color in series:
        l1, = ins.plot(x, E[:, 0, 0], "-", color=color, lw=1)
        l1.set_gid(f"E_xx:{path}")
        l2, = ins.plot(x, E[:, 1, 1] + E[:, 2, 2], "--", color=color, lw=1)
        l2.set_gid(f"E_t:{path}")
    if not a.linear_t:
        ins.set_xscale("log")
    ax.axhline(0, color="k", lw=0.5)
    ins.axhline(0, color="k", lw=0.4)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(r"volumetric strain $\varepsilon_v = \mathrm{tr}\,E/3$")
    ins.set_xlabel(xlabel, fontsize=7, labelpad=1)
    ins.set_ylabel("cell strain", fontsize=7, labelpad=1)
    ins.tick_params(which="both", labelsize=6)
    cp.sci_ticks(ax)
    cp.sci_ticks(ins, fontsize=6)
    ins.plot([], [], "k-", lw=1, label=r"$E_{xx}$")
    ins.plot([], [], "k--", lw=1, label=r"$E_{yy}+E_{zz}$")
    ins.legend(fontsize=6, loc="best")
    ps = {ri.pressure for ri in infos if ri.pressure is not None}
    cp.legend_best(ax, title=cp.pressure_label(ps.pop()) if len(ps) == 1 else None)
    fig.tight_layout()
    cp.save(fig, a.out, "fig1b_volumetric")
    return fig


def draw_means(ax, infos, colours, scale_of, linear_t):
    """The mean eps_v(t) of the runs that share a colour (one sigma_ext), where there are two or more: a
    thick black line on the first run's times [its time unit], gid "eps_v_mean:<first file>"."""
    groups = {}
    for ri, (color, _) in zip(infos, colours):
        groups.setdefault(color, []).append(ri)
    for color, rs in groups.items():
        if len(rs) < 2:
            continue
        t0 = rs[0].analysis.get("macro/time")
        keep = t0 > 0 if not linear_t else np.ones(len(t0), bool)
        x = t0[keep] * scale_of(rs[0])
        curves = []
        for ri in rs:
            t, ev = ri.analysis.get("macro/time") * scale_of(ri), ri.analysis.get("macro/eps_v")
            if x[0] < t[0] or x[-1] > t[-1]:
                raise cp.PlotError(f"{ri.analysis.path}: its times do not cover those of {rs[0].analysis.path}, "
                                   "so the mean over the runs is undefined there")
            curves.append(np.interp(x, t, ev))
        line, = ax.plot(x, np.mean(curves, axis=0), "-", color="k", lw=2.2,
                        label=f"mean over {len(rs)} runs" + (f", {rs[0].label()}" if len(groups) > 1 else ""))
        line.set_gid(f"eps_v_mean:{rs[0].analysis.path}")


if __name__ == "__main__":
    cp.run(main)
