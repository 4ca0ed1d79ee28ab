#!/usr/bin/python3
"""Analyses the finished runs of the D_c map (scripts/dc-map/run_map.py) and writes its table.

For every run of PLAN.json whose trajectory is complete, and that has not been analysed since:
  creepkit-analyze  --frames requested (the 0.1 tau_1 grid to 100 tau_1: S(t), /macro) -> uniform.h5
  creepkit-analyze  --frames log                                                        -> log.h5
  creepkit-analyze  --t-a, --t-b: the frames nearest 20 and 21, 22, 23, 25, 30, 40, 60, 100 tau_1 -> intervals.h5
  creepkit-fit      uniform.h5 (the creep law, paper Eq. 3, and S = a gamma + b over t >= 2 tau_1 of the
                    schedule, the same window for every run)                            -> fit.json
then, from the dense series of the trajectory (every 0.1 tau_1 to the end) and its frames' contacts, one
row per run of OUTDIR/summary.csv (columns below), the dt/2 check (max |gamma - gamma_dt/2| / max gamma
over the check's span) and the verdicts of scripts/reproduction_checks.py for results 1-3, 7 and 8 on a
study-shaped view of the runs (OUTDIR/checks/).

usage: analyze_map.py BIN_DIR RUNDIR PLAN.json OUTDIR
"""
import csv
import importlib.util
import json
import math
import os
import subprocess
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
import h5py  # noqa: E402
import numpy as np  # noqa: E402

COLUMNS = ["D_c", "packing_seed", "pressure", "sigma_ext", "tau_1_t0", "t_end_t0", "t_end_tau1", "gamma_end",
           "log_slope_last_decade", "log_slope_last_decade_rel", "eps_v_min", "t_eps_v_min_t0", "eps_v_rise_rel",
           "E_xx_end", "E_transverse_end", "z_start", "z_end", "contacts_broken", "contacts_made",
           "fit_tau_1_t0", "fit_tau_2_t0", "fit_gamma_0", "fit_gamma_1", "fit_r2", "s_gamma_slope", "s_gamma_r2",
           "dt_check_rel_diff", "integrator", "dt_t0", "steps", "evaluations", "wall_s", "peak_rss_mb",
           "result1", "result2", "result3", "result7", "result8_r2_only"]


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit("%s: exit %d: %s" % (os.path.basename(cmd[0]), r.returncode, r.stderr.strip()[-400:]))


def complete(path):
    try:
        with h5py.File(path, "r") as f:
            return int(f.attrs.get("complete", 0)) == 1
    except OSError:
        return False


def config(run_dir):
    out = {}
    with open(os.path.join(run_dir, "creep.ini")) as f:
        for line in f:
            if "=" in line:
                k, v = line.split("=", 1)
                out[k.strip()] = v.strip()
    return out


def analyse(bin_dir, d, tau1, t_end):
    traj = os.path.join(d, "traj.h5")
    stamp = os.path.join(d, "analysed.json")
    mtime = os.path.getmtime(traj)
    if os.path.exists(stamp) and json.load(open(stamp)).get("traj_mtime") == mtime:
        return
    a = os.path.join(bin_dir, "creepkit-analyze")
    common = ["--no-tensors", "--correlation", "none", "--threads", "1"]
    run([a, traj, "-o", os.path.join(d, "uniform.h5"), "--frames", "requested", "--pairs", "consecutive"] + common)
    run([a, traj, "-o", os.path.join(d, "log.h5"), "--frames", "log", "--pairs", "consecutive"] + common)
    if t_end >= 100 * tau1 * (1 - 1e-9):
        with h5py.File(traj, "r") as f:
            times = f["creepkit/frames/time"][()]
        nearest = [float(times[int(np.argmin(np.abs(times - x * tau1)))]) for x in (20, 21, 22, 23, 25, 30, 40, 60, 100)]
        run([a, traj, "-o", os.path.join(d, "intervals.h5"), "--t-a", repr(nearest[0]), "--t-b",
             ",".join(repr(x) for x in nearest[1:]), "--threads", "1"])
    json.dump({"traj_mtime": mtime}, open(stamp, "w"))


def fit(bin_dir, d, tau1):
    """creepkit-fit, with S = a gamma + b over t >= 2 tau_1 of the schedule (the pilot's), the same window
    for every run (--tau1; without it creepkit-fit would count the window in each run's fitted tau_1)."""
    f, out = os.path.join(bin_dir, "creepkit-fit"), os.path.join(d, "fit.json")
    run([f, os.path.join(d, "uniform.h5"), "-o", out, "--allow-unconverged", "--tau1", repr(tau1)])


def series(f, name):
    """The dense series `name` merged with the frames' observable of the same name (the log-spaced frames
    resolve the times before the first dense entry), sorted by time, each time once."""
    t = np.concatenate([f["creepkit/series/%s/time" % name][()], f["creepkit/frames/time"][()]])
    v = np.concatenate([f["creepkit/series/%s/value" % name][()], f["observables/%s/value" % name][()]])
    t, first = np.unique(t, return_index=True)
    return t, v[first]


def contact_changes(f):
    """Contacts broken and made, summed over consecutive stored frames."""
    pairs, offset, stored = f["creepkit/contacts/pairs"], f["creepkit/contacts/offset"][()], f["creepkit/contacts/stored"][()]
    n = int(f["particles/grains/position/value"].shape[1])
    prev, broken, made = None, 0, 0
    for k in range(len(stored)):  # offset has one entry more than there are frames
        if not stored[k]:
            continue
        lo, hi = int(offset[k]), int(offset[k + 1])
        p = pairs[lo:hi].astype(np.int64)
        key = np.unique(p[:, 0] * n + p[:, 1])
        if prev is not None:
            broken += int(np.count_nonzero(~np.isin(prev, key, assume_unique=True)))
            made += int(np.count_nonzero(~np.isin(key, prev, assume_unique=True)))
        prev = key
    return broken, made


def row_of(run_spec, d, tau1):
    cfg = config(d)
    with h5py.File(os.path.join(d, "traj.h5"), "r") as f:
        t, g = series(f, "gamma")
        _, ev = series(f, "eps_v")
        _, exx = series(f, "eps_xx")
        _, etr = series(f, "eps_transverse")
        _, z = series(f, "z")
        broken, made = contact_changes(f)
        steps = int(f["particles/grains/position/step"][-1])
        t_end = float(f["creepkit/frames/time"][-1])
        g_end = float(f["observables/gamma/value"][-1])
    late = (t >= t_end / 10) & (t > 0)
    slope = float(np.polyfit(np.log(t[late]), g[late], 1)[0])
    k = int(np.argmin(ev))
    rise = (ev[-1] - ev[k]) / abs(ev[k]) if k < len(ev) - 1 and ev[k] != 0 else 0.0
    fit = json.load(open(os.path.join(d, "fit.json")))["runs"][0]
    cl, sg = fit["creep_law"], fit.get("s_vs_gamma", {})
    s_stages = int(cfg["integrator"].split(":")[1]) if cfg["integrator"].startswith("rkc2:") else 2
    wall = sum(float(line.split()[0]) for line in open(os.path.join(d, "wall.txt")))
    rss = 0.0
    if os.path.exists(os.path.join(d, "time.txt")):
        for line in open(os.path.join(d, "time.txt")):
            if "Maximum resident set size" in line:
                rss = max(rss, float(line.split(":")[1]) / 1024.0)
    return {"D_c": run_spec["D_c"], "packing_seed": int(run_spec["packing"].split("_s")[-1].split(".")[0]),
            "pressure": fit.get("pressure"), "sigma_ext": run_spec["sigma_ext"], "tau_1_t0": tau1,
            "t_end_t0": t_end, "t_end_tau1": t_end / tau1, "gamma_end": g_end,
            "log_slope_last_decade": slope, "log_slope_last_decade_rel": slope / g_end,
            "eps_v_min": float(ev[k]), "t_eps_v_min_t0": float(t[k]), "eps_v_rise_rel": float(rise),
            "E_xx_end": float(exx[-1]), "E_transverse_end": float(etr[-1]), "z_start": float(z[0]), "z_end": float(z[-1]),
            "contacts_broken": broken, "contacts_made": made, "fit_tau_1_t0": cl.get("tau_1"),
            "fit_tau_2_t0": cl.get("tau_2"), "fit_gamma_0": cl.get("gamma_0"), "fit_gamma_1": cl.get("gamma_1"),
            "fit_r2": cl.get("r2"), "s_gamma_slope": sg.get("a"), "s_gamma_r2": sg.get("r2"),
            "integrator": cfg["integrator"], "dt_t0": float(cfg["dt"]), "steps": steps, "evaluations": steps * s_stages,
            "wall_s": wall, "peak_rss_mb": rss}


def dt_check(d, d2):
    with h5py.File(os.path.join(d, "traj.h5"), "r") as a, h5py.File(os.path.join(d2, "traj.h5"), "r") as b:
        ta, ga = a["creepkit/series/gamma/time"][()], a["creepkit/series/gamma/value"][()]
        tb, gb = b["creepkit/series/gamma/time"][()], b["creepkit/series/gamma/value"][()]
    m = min(len(ta), len(tb))
    if m == 0 or not np.allclose(ta[:m], tb[:m], rtol=1e-9, atol=0):
        return float("nan")
    return float(np.max(np.abs(ga[:m] - gb[:m])) / np.max(np.abs(ga[:m])))


def study_view(rows_by_name, rundir, outdir):
    """A creepkit-study-shaped directory of symlinks, for scripts/reproduction_checks.py."""
    view = os.path.join(outdir, "checks")
    rows = []
    for name, (spec, tau1) in rows_by_name.items():
        group = "dc%g" % spec["D_c"]
        gdir = os.path.join(view, group)
        os.makedirs(gdir, exist_ok=True)
        json.dump({"tau1": tau1}, open(os.path.join(gdir, "tau1.json"), "w"))
        link = os.path.join(gdir, name)
        if not os.path.islink(link):
            os.symlink(os.path.join(rundir, name), link)
        rows.append({"group": group, "run": name, "kind": "main", "status": "done", "sigma_ext": spec["sigma_ext"],
                     "packing": spec["packing"]})
        fit = json.load(open(os.path.join(rundir, name, "fit.json")))
        for r in fit["runs"]:
            r["input"] = os.path.join(link, "uniform.h5")
        json.dump(fit, open(os.path.join(gdir, "fit.json"), "w"))
    json.dump({"rows": rows}, open(os.path.join(view, "summary.json"), "w"))
    return view


def verdicts(view, groups):
    spec = importlib.util.spec_from_file_location("checks", os.path.join(os.path.dirname(__file__), "..",
                                                                          "reproduction_checks.py"))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    out = {}
    for g in groups:
        c = m.Checks(view, g, None, 4e-7, until=100)  # the map judges result 2 within 100 tau_1
        c.c1_gamma(g)
        c.c2_c3_strain(g)
        c.c7_rates(g)
        res = {r["result"]: r for r in c.results}
        out[g] = res
    return out


def main():
    bin_dir, rundir, plan_path, outdir = sys.argv[1:5]
    plan = json.load(open(plan_path))
    os.makedirs(outdir, exist_ok=True)
    done = {}
    for spec in plan["runs"]:
        d = os.path.join(rundir, spec["name"])
        if not complete(os.path.join(d, "traj.h5")):
            print("[not done] %s" % spec["name"])
            continue
        tau1 = float(spec["tau1"]) if "tau1" in spec else float(json.load(open(os.path.join(rundir, spec["tau1_from"])))["tau1"])
        t_end = float(config(d)["duration"])
        analyse(bin_dir, d, tau1, t_end)
        fit(bin_dir, d, tau1)
        done[spec["name"]] = (spec, tau1)
    rows = []
    for name, (spec, tau1) in done.items():
        r = row_of(spec, os.path.join(rundir, name), tau1)
        d2 = os.path.join(rundir, name + "_dt2")
        r["dt_check_rel_diff"] = dt_check(os.path.join(rundir, name), d2) if complete(os.path.join(d2, "traj.h5")) else None
        rows.append(r)
    if rows:
        view = study_view(done, rundir, outdir)
        v = verdicts(view, sorted({"dc%g" % s["D_c"] for s, _ in done.values()}))
        json.dump(v, open(os.path.join(outdir, "checks.json"), "w"), indent=1, default=float)
        for r in rows:
            res = v["dc%g" % r["D_c"]]
            for n in (1, 2, 3, 7):
                r["result%d" % n] = "yes" if res[n]["reproduced"] else "no"
            r["result8_r2_only"] = "yes" if (r["s_gamma_r2"] or 0) >= 0.98 else "no"
    rows.sort(key=lambda r: (r["D_c"], r["packing_seed"]))
    with open(os.path.join(outdir, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("%.6g" % v if isinstance(v, float) and math.isfinite(v) else v) for k, v in r.items()})
    print("wrote %s (%d runs)" % (os.path.join(outdir, "summary.csv"), len(rows)))


if __name__ == "__main__":
    main()
