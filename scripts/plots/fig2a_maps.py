#!/usr/bin/python3
"""Fig. 2a: maps of the deviations of the local axial strain from its mean, eps_xx,i - <eps_xx> (the
paper's "deviations in the compressive strain": regions of both signs; --raw draws eps_xx,i itself;
tension-positive, < 0 = locally shortened along x more than on average) for the three intervals
[t_a, t_b], drawn in the xy plane for the grains whose centres at t_a lie in a slab of thickness d_p
normal to z. <eps_xx> is the mean over every valid grain of the packing (not only the slab's) for that
interval. Diverging colour map symmetric about 0, one colour bar shared by the panels; grey = invalid
local fit."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import creepkit_plot as cp  # noqa: E402
from creepkit_plot import plt  # noqa: E402  (imported on first use)

NEEDS = """\
  ANALYSIS.h5         a creepkit-analyze result with the intervals as pairs, e.g.
                      creepkit-analyze TRAJ.h5 -o ref.h5 --t-a 20T --t-b 30T,60T,100T (T = tau_1 in t_0);
                      reads /pairs/frame_a, /pairs/t_a, /pairs/t_b, /grains/id, /grains/eps_xx;
  --trajectory TRAJ.h5  the H5MD trajectory that was analysed: grain positions at each pair's frame_a
                      (/particles/<group>/position/value, id/value; creepkit files are rotated back into
                      the simulation frame with /creepkit/frames/rotation, wrapped with /creepkit/frames/h);
  --fit FIT.json or --tau1  optional: intervals labelled and chosen in tau_1 (else in t_0)."""


def slab_grains(ids_traj, r, h, ids_an, z0, thickness):
    """Indices into the analysis grain order, and the wrapped (x, y) of the grains with |z - z0| <= t/2."""
    rw = cp.wrap(r, h)
    order = np.argsort(ids_traj)
    pos = np.searchsorted(ids_traj[order], ids_an)
    pos = np.clip(pos, 0, len(order) - 1)
    if np.any(ids_traj[order][pos] != ids_an):
        return None, None
    rw = rw[order][pos]  # analysis (ascending id) order
    # periodic distance in z from the slab centre, in the z extent of the cell
    lz = h[2, 2]
    dz = rw[:, 2] - z0
    dz -= lz * np.round(dz / lz)
    sel = np.nonzero(np.abs(dz) <= 0.5 * thickness)[0]
    return sel, rw[sel, :2]


def main(argv=None):
    p = cp.parser(__doc__, NEEDS)
    p.add_argument("analysis", metavar="ANALYSIS.h5")
    p.add_argument("--trajectory", required=True, metavar="TRAJ.h5", help="the analysed H5MD trajectory")
    p.add_argument("--fit", metavar="FIT.json", help="creepkit-fit JSON (tau_1 of this run)")
    p.add_argument("--tau1", type=float, help="tau_1 [t_0]")
    p.add_argument("--show", type=cp.int_list, metavar="K1,K2,K3",
                   help="pair indices to draw (default: Delta t = 10, 40, 80 tau_1 from t_a = 20 tau_1 if tau_1 "
                        "is known, else first, middle, last pair)")
    p.add_argument("--z0", type=float, help="slab centre z [d_p] (default: the middle of the cell)")
    p.add_argument("--thickness", type=float, default=1.0, help="slab thickness [d_p] (default 1)")
    p.add_argument("--vmax", type=float,
                   help="colour range [-vmax, vmax] (default: the 99th percentile of the |values| shown)")
    p.add_argument("--grain-diameter", type=float, default=1.0, help="marker diameter [d_p] (default 1)")
    p.add_argument("--raw", action="store_true", help="draw eps_xx,i itself, not its deviation from <eps_xx>")
    a = p.parse_args(argv)
    from matplotlib.collections import EllipseCollection
    from matplotlib.colors import Normalize
    cp.style()
    ri = cp.run_infos([a.analysis], a.fit, a.tau1)[0]
    an = ri.analysis
    show = cp.choose_intervals(an, a.show, ri.tau1)
    frame_a = an.get("pairs/frame_a")
    ids_an = an.get("grains/id")
    eps = an.get("grains/eps_xx")
    if eps.ndim != 2 or eps.shape[1] != len(ids_an):
        raise cp.PlotError(f"{an.path}: /grains/eps_xx has shape {eps.shape}, expected [P][{len(ids_an)}]")
    # foreign trajectories: the analysis multiplied every length by --length-scale
    length_scale = float(an.parameters.get("length_scale", 1.0) or 1.0)
    panels = []
    for k in show:
        ids_t, r, h = cp.trajectory_positions(a.trajectory, int(frame_a[k]))
        r, h = r * length_scale, h * length_scale
        if len(ids_t) != len(ids_an):
            raise cp.PlotError(f"{a.trajectory}: {len(ids_t)} grains, {an.path} has {len(ids_an)}")
        z0 = a.z0 if a.z0 is not None else float((h @ np.array([0.5, 0.5, 0.5]))[2])
        sel, xy = slab_grains(ids_t, r, h, ids_an, z0, a.thickness)
        if sel is None:
            raise cp.PlotError(f"{a.trajectory}: grain ids at frame {frame_a[k]} differ from {an.path} /grains/id")
        shift = 0.0 if a.raw else float(np.nanmean(eps[k]))  # invalid fits are NaN
        panels.append((k, sel, xy, eps[k, sel] - shift, h, z0))
    shown = np.concatenate([pe[3] for pe in panels])
    shown = shown[np.isfinite(shown)]
    vmax = a.vmax if a.vmax else (float(np.percentile(np.abs(shown), 99)) if shown.size else 1.0)
    if not vmax > 0:
        vmax = 1.0
    norm = Normalize(vmin=-vmax, vmax=vmax)
    cmap = plt.get_cmap("RdBu_r").copy()
    cmap.set_bad("0.8")
    fig, axs = plt.subplots(1, len(panels), figsize=(3.2 * len(panels) + 0.8, 3.4), squeeze=False)
    axs = axs[0]
    coll = None
    for axk, (k, sel, xy, e, h, z0) in zip(axs, panels):
        d = np.full(len(sel), a.grain_diameter)
        coll = EllipseCollection(d, d, np.zeros(len(sel)), units="xy", offsets=xy,
                                 offset_transform=axk.transData, cmap=cmap, norm=norm,
                                 edgecolors="0.3", linewidths=0.2)
        coll.set_array(np.ma.masked_invalid(e))
        coll.set_gid(f"map:{k}")
        axk.add_collection(coll)
        # the xy projection of the cell (a, b lattice vectors) at the slab
        c = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], float)
        poly = c @ h[:2, :2].T
        axk.plot(poly[:, 0], poly[:, 1], "k-", lw=0.6)
        lo = poly.min(axis=0) - 0.6
        hi = poly.max(axis=0) + 0.6
        axk.set_xlim(lo[0], hi[0])
        axk.set_ylim(lo[1], hi[1])
        axk.set_aspect("equal")
        axk.set_xlabel(r"$x$ [$d_p$]")
        axk.set_title(cp.interval_label(an, k, ri.tau1) + f"  ({len(sel)} grains)", fontsize=9)
    axs[0].set_ylabel(r"$y$ [$d_p$]")
    z0txt = f"slab |z - {panels[0][5]:.2f}| <= {a.thickness / 2:g} d_p"
    sup = z0txt if ri.sigma_ext is None else cp.sigma_label(ri.sigma_ext) + ", " + z0txt
    fig.suptitle(sup, fontsize=9)
    cb = fig.colorbar(coll, ax=list(axs), shrink=0.85, extend="both", pad=0.02)
    cb.set_label(r"local strain $\varepsilon_{xx,i}$" if a.raw else
                 r"$\varepsilon_{xx,i}-\langle\varepsilon_{xx}\rangle$")
    cp.save(fig, a.out, "fig2a_maps")
    return fig


if __name__ == "__main__":
    cp.run(main)
