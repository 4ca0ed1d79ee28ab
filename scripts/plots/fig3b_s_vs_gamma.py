#!/usr/bin/python3
"""Fig. 3b: cumulative non-affine motion S (docs/model.md §7.6, [d_p^2]) against the macroscopic deviatoric
strain gamma at one pressure, one curve per sigma_ext, with the linear fits S = a gamma + b of creepkit-fit
(over t >= t_min = 2 tau_1; drawn over that range, in black above the points, which are thinned to at most
MAX_MARKERS per curve so that the lines stay visible; the data behind the markers are all the points). Inset: S/sigma_ext against gamma for every run of every
pressure (one line per pressure expected)."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import creepkit_plot as cp  # noqa: E402
from creepkit_plot import plt  # noqa: E402  (imported on first use)

NEEDS = """\
  ANALYSIS.h5 ...  creepkit-analyze results of consecutive pairs over the uniform frames, one per run and
                   pressure: creepkit-analyze TRAJ.h5 -o s.h5 --pairs consecutive --frames uniform
                   (reads /stats/S at each /pairs/frame_b and gamma = /macro/gamma[frame_b]);
  --fit FIT.json ...  the creepkit-fit output for these files: "s_vs_gamma" {a, b, t_min} of each run
                   (matched by "input"), and sigma_ext and pressure of each run; one file per pressure
                   when each was fitted in its own tau_1 (creepkit-fit --tau1)."""
MARKERS = ["o", "s", "^", "v", "D", "<", ">"]
MAX_MARKERS = 40


def thinned(n):
    """markevery for a curve of n points: every k-th point, so that at most MAX_MARKERS are drawn."""
    return max(1, -(-n // MAX_MARKERS))


def s_gamma(an):
    """(t_b, gamma(t_b), S(t_b)) of a uniform-consecutive analysis, with S(0) = 0 at gamma(0) prepended."""
    if not an.has("stats/S"):
        note = an.attr("stats", "S_note")
        why = f" ({note.decode() if isinstance(note, bytes) else note})" if note is not None else ""
        raise cp.PlotError(f"{an.path}: missing dataset /stats/S{why}; "
                           "analyse with --pairs consecutive --frames uniform")
    S = an.get("stats/S")
    fb = an.get("pairs/frame_b").astype(int)
    fa = an.get("pairs/frame_a").astype(int)
    g = an.get("macro/gamma")
    t = an.get("macro/time")
    if fb.max(initial=-1) >= len(g) or fa.min(initial=0) < 0:
        raise cp.PlotError(f"{an.path}: /pairs/frame_b indexes past /macro/gamma ({len(g)} frames)")
    tb, gb = t[fb], g[fb]
    if len(fa) and fa[0] == 0:
        tb, gb, S = np.r_[t[0], tb], np.r_[g[0], gb], np.r_[0.0, S]
    return tb, gb, S


def main(argv=None):
    p = cp.parser(__doc__, NEEDS)
    p.add_argument("analysis", nargs="+", metavar="ANALYSIS.h5")
    p.add_argument("--fit", required=True, nargs="+", metavar="FIT.json",
                   help="creepkit-fit JSON (several: their runs joined)")
    p.add_argument("--pressure", type=float,
                   help="pressure [Y] of the main panel (default: the smallest pressure among the runs)")
    p.add_argument("--sigma-ext", type=cp.float_list, metavar="S1,S2,...", help="sigma_ext [Y] per file")
    a = p.parse_args(argv)
    cp.style()
    infos = cp.run_infos(a.analysis, a.fit, None, a.sigma_ext, need_fit=True)
    fits = ", ".join(a.fit)
    for ri in infos:
        if ri.sigma_ext is None or ri.pressure is None:
            raise cp.PlotError(f"{fits}: sigma_ext or pressure of {ri.analysis.path} unknown")
    pressures = sorted({ri.pressure for ri in infos})
    P = a.pressure if a.pressure is not None else pressures[0]
    main_runs = [ri for ri in infos if np.isclose(ri.pressure, P, rtol=1e-6, atol=0.0)]
    if not main_runs:
        raise cp.PlotError(f"--pressure {P:g}: no run at this pressure (have {', '.join(f'{x:g}' for x in pressures)})")
    main_runs.sort(key=lambda ri: ri.sigma_ext)
    fig, ax = plt.subplots(figsize=(5.2, 4.0))
    for n, ri in enumerate(main_runs):
        an = ri.analysis
        tb, gb, S = s_gamma(an)
        color = f"C{n % 10}"
        pts, = ax.plot(gb, S, "o", color=color, mfc="none", label=ri.label(), markevery=thinned(len(gb)), zorder=2)
        pts.set_gid(f"S:{an.path}")
        where = f"{fits} run {an.path}"
        sg = cp.need_key(ri.fit, ["s_vs_gamma"], where)
        fa = sg.get("a") if isinstance(sg, dict) else None
        fb = sg.get("b") if isinstance(sg, dict) else None
        if not (isinstance(fa, (int, float)) and isinstance(fb, (int, float))):
            cp.warn(f"{fits}: no S = a gamma + b fit for {an.path}: points drawn without a line")
            continue
        tmin = sg.get("t_min")
        sel = tb >= float(tmin) if isinstance(tmin, (int, float)) else np.ones(len(tb), bool)
        if np.any(sel) and np.isfinite(fa) and np.isfinite(fb):
            gg = np.linspace(np.nanmin(gb[sel]), np.nanmax(gb[sel]), 50)
            line, = ax.plot(gg, fa * gg + fb, "-", color="k", lw=1.0, zorder=3)
            line.set_gid(f"fit:{an.path}")
    ax.set_xlabel(r"deviatoric strain $\gamma$")
    ax.set_ylabel(r"cumulative non-affine motion $S$ [$d_p^2$]")
    cp.sci_ticks(ax)
    cp.sci_ticks(ax, "x")
    ins, _ = cp.inset_in_empty_corner(ax, 0.34, 0.32, margin=(0.1, 0.1))
    cp.legend_best(ax, title=cp.pressure_label(P) + "; lines: $S = a\\gamma + b$",
                              fontsize=7, title_fontsize=7)
    for m, Pk in enumerate(pressures):
        runs = sorted([ri for ri in infos if np.isclose(ri.pressure, Pk, rtol=1e-6, atol=0.0) and ri.sigma_ext > 0],
                      key=lambda ri: ri.sigma_ext)
        for n, ri in enumerate(runs):
            tb, gb, S = s_gamma(ri.analysis)
            line, = ins.plot(gb, S / ri.sigma_ext, MARKERS[n % len(MARKERS)] + "-", color=f"C{m % 10}", ms=2,
                             lw=0.6, mfc="none", markevery=thinned(len(gb)),
                             label=cp.pressure_label(Pk) if n == 0 else None)
            line.set_gid(f"collapse:{ri.analysis.path}")
    ins.set_xlabel(r"$\gamma$", fontsize=7, labelpad=1)
    ins.set_ylabel(r"$S/\sigma_{ext}$ [$d_p^2/Y$]", fontsize=7, labelpad=1)
    ins.tick_params(which="both", labelsize=6)
    ins.legend(fontsize=6, loc="upper left")
    cp.sci_ticks(ins, "x", fontsize=6)
    cp.sci_ticks(ins, "y", fontsize=6)
    fig.tight_layout()
    cp.save(fig, a.out, "fig3b_s_vs_gamma")
    return fig


if __name__ == "__main__":
    cp.run(main)
