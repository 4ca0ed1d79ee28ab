#!/usr/bin/env python3
"""Runs the creep runs of the D_c map (docs/reproduction.md, "The D_c map") one after another, each
resumable: a finished trajectory is skipped, a checkpointed one continues with --resume.

Each run creeps one packing under sigma_ext for max(100 tau_1, 2e5 t_0) with RKC2 at dt = tau_1/20 and the
smallest S whose stability bound 0.8 beta(S) = 0.8 * 0.653 S^2 covers dt * 4 k_ref / D_g. Frames: the start,
requested frames every round_2(0.1 tau_1) up to 100 tau_1 (the uniform grid of S(t)), and log-spaced frames
from 1e-3 tau_1 at 20 per decade to the end; the dense macroscopic series every round_2(0.1 tau_1).
A dt-check run halves dt (same S) to 10 tau_1.

usage: run_map.py BIN_DIR OUTDIR PLAN.json [--only NAME,...]
PLAN.json: {"runs": [{"name", "packing", "D_c", "sigma_ext", "tau1" | "tau1_from", "dt_check": bool}]}
"""
import json
import math
import os
import subprocess
import sys
import time

DT_HEUN = 0.513199490906105          # creepkit-creep's Mode B default 0.25 D_g/(mu k_ref) on these packings
K_REF = 0.25 / DT_HEUN


def round2(x):
    return float("%.2g" % x)


def round3(x):
    return float("%.3g" % x)


def stages(dt):
    need = dt * 4.0 * K_REF
    s = 2
    while 0.8 * 0.653 * s * s < need:
        s += 1
    return s


def is_complete(path):
    import h5py
    os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"
    try:
        with h5py.File(path, "r") as f:
            return int(f.attrs.get("complete", 0)) == 1
    except OSError:
        return False


def creep_config(run, tau1, dt, s, duration, uniform_until):
    every = round2(0.1 * tau1)
    k_max = int(math.floor(uniform_until / every + 1e-9))
    at = ["%.10g" % (k * every) for k in range(1, k_max + 1)]
    return {"sigma-ext": "%.10g" % run["sigma_ext"], "duration": "%.10g" % duration, "D-c": "%.10g" % run["D_c"],
            "dt": "%.10g" % dt, "integrator": "rkc2:%d" % s, "frames-log-from": "%.10g" % (1e-3 * tau1),
            "frames-per-decade": "20", "frames-at": ",".join(at), "observables-every": "%.10g" % every,
            "checkpoint-every": "5min", "threads": "1", "quiet": None}


def run_one(bin_dir, outdir, name, packing, cfg):
    d = os.path.join(outdir, name)
    os.makedirs(d, exist_ok=True)
    traj = os.path.join(d, "traj.h5")
    with open(os.path.join(d, "creep.ini"), "w") as f:
        for k, v in cfg.items():
            if v is not None:
                f.write("%s = %s\n" % (k, v))
    if os.path.exists(traj) and is_complete(traj):
        print("[done] %s" % name, flush=True)
        return
    cmd = [os.path.join(bin_dir, "creepkit-creep"), packing, "-o", traj, "--config", os.path.join(d, "creep.ini"), "-q"]
    if os.path.exists(traj + ".ckpt"):
        cmd.append("--resume")
    print("[%s] %s %s" % (time.strftime("%H:%M:%S"), "resume" if "--resume" in cmd else "start", name), flush=True)
    t0 = time.time()
    rc = subprocess.run(["/usr/bin/time", "-v", "-o", os.path.join(d, "time.txt"), "-a"] + cmd).returncode
    with open(os.path.join(d, "wall.txt"), "a") as f:
        f.write("%.1f %d\n" % (time.time() - t0, rc))
    if rc != 0:
        sys.exit("%s: creepkit-creep exited %d" % (name, rc))


def main():
    bin_dir, outdir, plan_path = sys.argv[1], sys.argv[2], sys.argv[3]
    only = None
    if len(sys.argv) > 5 and sys.argv[4] == "--only":
        only = set(sys.argv[5].split(","))
    plan_dir = os.path.dirname(os.path.abspath(plan_path))
    with open(plan_path) as f:
        plan = json.load(f)
    for run in plan["runs"]:
        if only and run["name"] not in only:
            continue
        if "tau1" in run:
            tau1 = float(run["tau1"])
        else:
            with open(os.path.join(outdir, run["tau1_from"])) as f:
                tau1 = float(json.load(f)["tau1"])
        dt = round3(tau1 / 20.0)
        s = stages(dt)
        duration = max(100.0 * tau1, 2e5)
        packing = os.path.join(plan_dir, run["packing"])
        cfg = creep_config(run, tau1, dt, s, duration, 100.0 * tau1)
        run_one(bin_dir, outdir, run["name"], packing, cfg)
        if run.get("dt_check"):
            chk = creep_config(run, tau1, dt / 2.0, s, 10.0 * tau1, 10.0 * tau1)
            run_one(bin_dir, outdir, run["name"] + "_dt2", packing, chk)


if __name__ == "__main__":
    main()
