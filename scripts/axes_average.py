#!/usr/bin/python3
"""One packing's volume response to a uniaxial stress along each of its three axes, and their mean: the runs of
creepkit-creep on a packing and on its two turns by scripts/permute_axes.py (docs/reproduction.md, "The dilation
in linear response").

    axes_average.py TRAJ_X.h5 TRAJ_Z.h5 TRAJ_Y.h5 [--at 900,9000,90000] [--json OUT.json]

Reads each trajectory's dense series (/creepkit/series/{eps_v,gamma}); the three must share their sample times
up to the shortest run. For each run and for the mean over the three: the eps_v minimum and its time, the
rise after it to the end, (eps_v(end) - eps_v,min) / |eps_v,min|, the largest rise of eps_v between any two
samples in time order, relative to |eps_v,min| (zero for a curve that never rises), and eps_v and gamma at the
--at times [t_0]. In linear response the mean is sigma_ext/3 times the response to a pressure step, which can
only compact (a sum of decaying exponentials with positive weights), so its largest rise is zero up to the
nonlinear part of the response.
"""
import argparse
import json
import os
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
import h5py  # noqa: E402
import numpy as np  # noqa: E402


def series(path, name):
    with h5py.File(path, "r") as f:
        return f[f"creepkit/series/{name}/time"][()], f[f"creepkit/series/{name}/value"][()]


def largest_rise(e):
    """max over i < j of e[j] - e[i] (0 for a non-increasing curve)."""
    return float(np.max(e - np.minimum.accumulate(e)))


def summary(t, e, g, at):
    k = int(np.argmin(e))
    m = abs(float(e[k]))
    return {"eps_v_min": float(e[k]), "t_min": float(t[k]), "t_end": float(t[-1]),
            "rise_after_min_rel": float(e[-1] - e[k]) / m if m > 0 else 0.0,
            "largest_rise_rel": largest_rise(e) / m if m > 0 else 0.0,
            "eps_v_at": {f"{x:g}": float(np.interp(x, t, e)) for x in at},
            "gamma_at": {f"{x:g}": float(np.interp(x, t, g)) for x in at}}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("x")
    p.add_argument("z")
    p.add_argument("y")
    p.add_argument("--at", default="900,9000,90000", help="times [t_0] at which eps_v and gamma are reported")
    p.add_argument("--json", help="write the numbers here")
    a = p.parse_args(argv)
    at = [float(v) for v in a.at.split(",")]
    runs = {}
    for axis, path in (("x", a.x), ("z", a.z), ("y", a.y)):
        try:
            te, e = series(path, "eps_v")
            tg, g = series(path, "gamma")
        except (OSError, KeyError) as err:
            sys.exit(f"axes_average.py: error: {path}: {err}")
        runs[axis] = (te, e, g)
    n = min(len(r[0]) for r in runs.values())
    t = runs["x"][0][:n]
    for axis, (te, _, _) in runs.items():
        if not np.array_equal(te[:n], t):
            sys.exit(f"axes_average.py: error: {getattr(a, axis)}: its eps_v series is sampled at other times")
    out = {axis: summary(t, e[:n], g[:n], at) for axis, (_, e, g) in runs.items()}
    out["mean"] = summary(t, np.mean([r[1][:n] for r in runs.values()], axis=0),
                          np.mean([r[2][:n] for r in runs.values()], axis=0), at)
    print("| load along | ε_v minimum | at t [t_0] | rise after it to t = %.3g | largest rise |" % t[-1])
    print("|---|---|---|---|---|")
    for k, v in out.items():
        print(f"| {k} | {v['eps_v_min']:.4e} | {v['t_min']:.0f} | {100 * v['rise_after_min_rel']:.2f}% | "
              f"{100 * v['largest_rise_rel']:.2f}% |")
    if a.json:
        with open(a.json + ".tmp", "w") as f:
            json.dump(out, f, indent=1)
        os.replace(a.json + ".tmp", a.json)


if __name__ == "__main__":
    main()
