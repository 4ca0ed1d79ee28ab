#!/usr/bin/python3
"""Fig. 1a: macroscopic deviatoric strain gamma against t/tau_1 for several runs, with the creep-law fits
(the paper's Eq. 3, gamma(t) = gamma_0 (1 - exp(-t/tau_1)) + gamma_1 ln(t/tau_2 + 1)); log t axis."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import creepkit_plot as cp  # noqa: E402
from creepkit_plot import plt  # noqa: E402  (imported on first use)

NEEDS = """\
  ANALYSIS.h5 ...  creepkit-analyze results, one per run (any --pairs/--frames: only /macro/time and
                   /macro/gamma are read; every input frame is in /macro);
  --fit FIT.json   the creepkit-fit output for these files (creepkit-fit A.h5 B.h5 ... -o FIT.json): the
                   Eq. 3 parameters of each run, matched by the run's "input" = the analysis file, and
                   sigma_ext; each run's time axis is scaled by its own fitted tau_1 (or --tau1)."""


def main(argv=None):
    p = cp.parser(__doc__, NEEDS)
    p.add_argument("analysis", nargs="+", metavar="ANALYSIS.h5")
    p.add_argument("--fit", required=True, nargs="+", metavar="FIT.json",
                   help="creepkit-fit JSON (several: their runs joined)")
    p.add_argument("--tau1", type=float, help="one tau_1 [t_0] for every run instead of each run's fitted one")
    p.add_argument("--sigma-ext", type=cp.float_list, metavar="S1,S2,...",
                   help="sigma_ext [Y] per file, if neither the fit nor the files record it")
    p.add_argument("--log-frames-only", action="store_true",
                   help="draw only the log-spaced frames (the ones creepkit-fit fits)")
    a = p.parse_args(argv)
    cp.style()
    infos = cp.run_infos(a.analysis, a.fit, a.tau1, a.sigma_ext, need_tau1=True, need_fit=True)
    fits = ", ".join(a.fit)
    infos.sort(key=lambda ri: (ri.sigma_ext is None, ri.sigma_ext or 0.0))
    colours = cp.colours_by_sigma(infos)
    fig, ax = plt.subplots()
    tmin, tmax = np.inf, 0.0
    for k, ri in enumerate(infos):
        an = ri.analysis
        t = an.get("macro/time")
        g = an.get("macro/gamma")
        keep = t > 0
        if a.log_frames_only:
            if not an.has("macro/kind"):
                raise cp.PlotError(f"{an.path}: --log-frames-only needs /macro/kind (not in the CSV tables)")
            kind = an.get("macro/kind")
            if np.any(kind & cp.KIND_LOG):
                keep &= (kind & cp.KIND_LOG) != 0
        if not np.any(keep):
            raise cp.PlotError(f"{an.path}: no frame with t > 0 in /macro/time")
        x = t[keep] / ri.tau1
        color, label = colours[k]
        pts, = ax.plot(x, g[keep], "o", color=color, mfc="none", label=label)
        pts.set_gid(f"data:{an.path}")
        par = cp.creep_params(ri.fit, f"{fits} run {an.path}")
        if par is None:
            cp.warn(f"{fits}: no finite creep-law parameters for {an.path}: data drawn without a fit")
        else:
            tt = np.geomspace(t[keep].min(), t[keep].max(), 200)
            conv = ri.fit["creep_law"].get("converged", True)
            line, = ax.plot(tt / ri.tau1, cp.creep_law(tt, **par), "-" if conv else "--", color=color,
                            label=None if conv else "fit not converged")
            line.set_gid(f"fit:{an.path}")
        tmin, tmax = min(tmin, x.min()), max(tmax, x.max())
    ax.set_xscale("log")
    ax.set_xlabel(r"$t/\tau_1$")
    ax.set_ylabel(r"deviatoric strain $\gamma$")
    ps = {ri.pressure for ri in infos if ri.pressure is not None}
    title = "lines: Eq. 3 fits"
    if len(ps) == 1:
        title = cp.pressure_label(ps.pop()) + "; " + title
    cp.sci_ticks(ax)
    cp.legend_best(ax, title=title)
    fig.tight_layout()
    cp.save(fig, a.out, "fig1a_gamma")
    return fig


if __name__ == "__main__":
    cp.run(main)
