#!/usr/bin/python3
"""Overview figure of one creepkit-analyze result file: macroscopic strain of the cell, mean D2 and
<eps_xx> per interval, the eps_xx PDF with its Gaussian fit, and C_gamma(r) with xi.

Usage: /usr/bin/python3 scripts/plots/analysis_overview.py ANALYSIS.h5 OUT.png
(Debian's python3: it has h5py and matplotlib; pyenv's python3 on PATH does not.) A missing file or
dataset is one line on stderr and exit status 1 (creepkit_plot.run).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402
from creepkit_plot import PlotError, open_h5, plt, read, run  # noqa: E402


def parse(argv):
    p = argparse.ArgumentParser(
        description="Overview figure of one creepkit-analyze result file (docs/analysis-output.md): cell "
                    "strain, <D2_i> and alpha per interval, eps_xx PDFs with Gaussian fits, C_gamma(r) with xi.")
    p.add_argument("analysis", metavar="ANALYSIS.h5", help="a creepkit-analyze result file")
    p.add_argument("out", metavar="OUT.png", help="the figure (its extension chooses the format)")
    return p.parse_args(argv)


def main(argv=None):
    args = parse(argv)
    path, out = args.analysis, args.out
    with open_h5(path) as f:
        t = read(f, "macro/time")
        exx = read(f, "macro/eps_xx")
        etr = read(f, "macro/eps_transverse")
        ev = read(f, "macro/eps_v")
        gam = read(f, "macro/gamma")
        tb = read(f, "pairs/t_b")
        ta = read(f, "pairs/t_a")
        d2 = read(f, "stats/mean_D2")
        alpha = read(f, "stats/alpha_eps_xx")
        pdf = read(f, "stats/pdf")
        edges = read(f, "stats/pdf_edges")
        mu = read(f, "stats/gauss_mu")
        w = read(f, "stats/gauss_w")
        has_c = "correlation" in f
        if has_c:
            r = read(f, "correlation/r")
            C = read(f, "correlation/C")
            xi = read(f, "correlation/xi")
    if len(tb) == 0:
        raise PlotError(f"{path}: /pairs/t_b is empty: no frame pairs to show")
    fig, ax = plt.subplots(2, 2, figsize=(10, 8))
    a = ax[0, 0]
    a.plot(t, exx, label=r"$E_{xx}$")
    a.plot(t, etr, label=r"$E_{yy}+E_{zz}$")
    a.plot(t, ev, label=r"$\varepsilon_v$")
    a.plot(t, gam, label=r"$\gamma$")
    a.set_xlabel("time")
    a.set_ylabel("cell strain (Green-Lagrange)")
    a.legend()
    a = ax[0, 1]
    a.plot(tb - ta, d2, "o-", label=r"$\langle D^2_i\rangle$ [$d_p^2$]")
    a.set_xlabel(r"interval $t_b - t_a$")
    a.set_ylabel(r"$\langle D^2_i \rangle$")
    a2 = a.twinx()
    a2.plot(tb - ta, alpha, "s--", color="C3", label=r"$\alpha(\varepsilon_{xx})$")
    a2.set_ylabel(r"non-Gaussian parameter $\alpha$", color="C3")
    a = ax[1, 0]
    floor = np.inf
    for k in sorted({0, len(pdf) // 2, len(pdf) - 1}):
        if not np.all(np.isfinite(pdf[k])):
            continue
        pos = pdf[k][pdf[k] > 0]
        floor = min(floor, pos.min() if pos.size else np.inf)
        c = 0.5 * (edges[k][1:] + edges[k][:-1])
        line, = a.semilogy(c, pdf[k], "o", ms=3, label=rf"$\Delta t$ = {tb[k] - ta[k]:.3g}")
        g = np.exp(-((c - mu[k]) ** 2) / (2 * w[k] ** 2)) / (np.sqrt(2 * np.pi) * w[k])
        a.semilogy(c, g, "-", color=line.get_color())
    if np.isfinite(floor):
        a.set_ylim(bottom=floor / 3)
    a.set_xlabel(r"$\varepsilon_{xx,i}$")
    a.set_ylabel("probability density")
    a.legend()
    a = ax[1, 1]
    if has_c:
        for k in sorted({0, len(C) // 2, len(C) - 1}):
            line, = a.plot(r, C[k], label=rf"$\Delta t$ = {tb[k] - ta[k]:.3g}, $\xi$ = {xi[k]:.2f} $d_p$")
            a.axvline(xi[k], color=line.get_color(), ls=":")
        a.axhline(0, color="k", lw=0.5)
        a.set_xlabel(r"$r/d_p$")
        a.set_ylabel(r"$C_\gamma(r)$")
        a.legend()
    fig.suptitle(path)
    fig.tight_layout()
    d = os.path.dirname(os.path.abspath(out))
    os.makedirs(d, exist_ok=True)
    try:
        fig.savefig(out, dpi=110)
    except (OSError, ValueError) as e:
        raise PlotError(f"{out}: cannot write the figure ({e})") from None
    print(f"analysis_overview: wrote {out}")
    return fig


if __name__ == "__main__":
    run(main)
