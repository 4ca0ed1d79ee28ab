#!/usr/bin/python3
"""Kill soak: random SIGKILLs of running creepkit-creep, creepkit-jam and creepkit-study processes, and
what each kill leaves checked against an uninterrupted run.

creep: runs that flush a frame every 4 steps (frames every 2 t_0) and cannot reach their end (1e7 t_0)
are killed at a random moment after their second checkpoint. Every file left must open in h5py and in
creepkit-analyze, hold frames whose steps, positions, orientations and boxes equal the first frames of
an uninterrupted reference run bit for bit (with every dense-series entry up to its last frame), and
`--resume --stop-at-step` must continue it to a trajectory that is again such a prefix.
jam: an endless jam (tolerance 1e-300) killed after its first checkpoint; --resume to a fixed iteration
must give the checkpoint of an uninterrupted run stopped there, bit for bit.
study: a small study killed at random moments, then run again to its end: its trajectories and analyses
must equal those of an uninterrupted study bit for bit.

The kills follow observed events (checkpoint writes), and the reference is extended whenever a killed run
got further than it, so what is checked does not depend on the machine's speed; the delays only spread
where the kills land.

usage: kill-soak.py BIN_DIR PACKING WORKDIR [--creep-kills N] [--jam-kills N] [--study-kills N]
                    [--resume-every K] [--seed S] [--no-fsync]
Prints one line per program and exits 1 with the failures listed if any check failed.
"""
import argparse
import os
import random
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

FRAME_DATASETS = ["particles/grains/position/value", "particles/grains/orientation/value",
                  "particles/grains/position/step", "particles/grains/box/edges/value", "creepkit/frames/h"]
SERIES = ["creepkit/series/gamma", "creepkit/series/energy"]


def wait_for_writes(proc, path, writes):
    """Polls until `path` has been written `writes` times (each write renames a new file onto it)."""
    seen, last = 0, None
    while seen < writes:
        if proc.poll() is not None:
            raise RuntimeError("%s ended (rc %s) before %d checkpoints" % (proc.args[0], proc.returncode, writes))
        try:
            st = os.stat(path)
            key = (st.st_ino, st.st_mtime_ns)
            if key != last:
                last, seen = key, seen + 1
                continue
        except FileNotFoundError:
            pass
        time.sleep(0.001)


def kill_after(cmd, ckpt, writes, delay):
    for f in (ckpt,):
        if os.path.exists(f):
            os.remove(f)
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wait_for_writes(p, ckpt, writes)
    time.sleep(delay)
    if p.poll() is not None:
        raise RuntimeError("%s ended by itself (rc %s): it must not be able to" % (cmd[0], p.returncode))
    p.kill()
    p.wait()


def read_prefix(path):
    """Frame datasets and series entries (up to the last frame's step) of a trajectory, checked readable."""
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: obj[()] if isinstance(obj, h5py.Dataset) else None)
        out = {k: f[k][()] for k in FRAME_DATASETS}
        n = out["particles/grains/position/step"].shape[0]
        for k in FRAME_DATASETS:
            if out[k].shape[0] != n:
                raise AssertionError("%s has %d rows, %d frames" % (k, out[k].shape[0], n))
        last = out["particles/grains/position/step"][-1] if n else -1
        for s in SERIES:
            steps = f[s + "/step"][()]
            keep = steps <= last
            out[s] = (steps[keep], f[s + "/value"][()][keep])
        out["complete"] = int(f.attrs["complete"])
    return out


def same_prefix(got, ref):
    n = got["particles/grains/position/step"].shape[0]
    if n > ref["particles/grains/position/step"].shape[0]:
        return "longer than the reference"
    for k in FRAME_DATASETS:
        if not np.array_equal(got[k], ref[k][:n]):
            return "%s differs from the reference" % k
    for s in SERIES:
        m = got[s][0].shape[0]
        if not (np.array_equal(got[s][0], ref[s][0][:m]) and np.array_equal(got[s][1], ref[s][1][:m])):
            return "%s differs from the reference" % s
    return None


class CreepSoak:
    def __init__(self, bin_dir, packing, work, fsync):
        self.fsync = fsync
        self.creep = os.path.join(bin_dir, "creepkit-creep")
        self.analyze = os.path.join(bin_dir, "creepkit-analyze")
        self.packing, self.work = packing, work
        self.ref = os.path.join(work, "creep_ref.h5")
        self.ref_stop = 0

    def args(self, out, threads):
        return [self.creep, self.packing, "-o", out, "--sigma-ext", "1e-5", "--duration", "1e7",
                "--frames-per-decade", "10", "--frames-every", "2", "--observables-every", "1",
                "--checkpoint-every", "100steps", "--threads", str(threads), "-q"] + ([] if self.fsync else ["--no-fsync"])

    def extend_ref(self, step):
        """Runs (or continues) the uninterrupted reference to at least `step`."""
        if step <= self.ref_stop:
            return
        new_stop = max(step, 2 * self.ref_stop, 1000)
        cmd = self.args(self.ref, 1) + ["--stop-at-step", str(new_stop)]
        if self.ref_stop:
            cmd.append("--resume")
        rc = subprocess.run(cmd).returncode
        if rc != 3:
            raise RuntimeError("reference creep run exited %d" % rc)
        self.ref_stop = new_stop
        self.ref_data = read_prefix(self.ref)

    def trial(self, k, rng, resume):
        out = os.path.join(self.work, "creep_killed.h5")
        for f in (out, out + ".twin", out + ".old"):
            if os.path.exists(f):
                os.remove(f)
        kill_after(self.args(out, 2), out + ".ckpt", 2, rng.uniform(0.0, 0.5))
        got = read_prefix(out)
        if got["complete"] != 0:
            return "complete = %d after a kill" % got["complete"]
        self.extend_ref(int(got["particles/grains/position/step"][-1]) + 1)
        why = same_prefix(got, self.ref_data)
        if why:
            return why
        a = subprocess.run([self.analyze, out, "-o", os.path.join(self.work, "creep_killed_analysis.h5"),
                            "--frames", "all", "--no-tensors", "--correlation", "none", "--threads", "1"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if a.returncode != 0:
            return "creepkit-analyze: " + a.stderr.strip().splitlines()[-1]
        if resume:
            with h5py.File(out + ".ckpt", "r") as c:
                at = int(c["state/counters"][0])
            stop = at + 200
            rc = subprocess.run(self.args(out, 1) + ["--resume", "--stop-at-step", str(stop)]).returncode
            if rc != 3:
                return "--resume exited %d" % rc
            self.extend_ref(stop + 1)
            why = same_prefix(read_prefix(out), self.ref_data)
            if why:
                return "after --resume: " + why
        return None


class JamSoak:
    def __init__(self, bin_dir, work):
        self.jam = os.path.join(bin_dir, "creepkit-jam")
        self.work = work

    def args(self, out):
        return [self.jam, "--n", "64", "--pressure", "1e-4", "--seed", "3", "--skin", "0.1", "-o", out,
                "--tolerance", "1e-300", "--max-iterations", "1000000000000", "--checkpoint-every", "200steps", "-q"]

    @staticmethod
    def checkpoint(path):
        import json
        with h5py.File(path, "r") as f:
            out = {k: f[k][()] for k in ("state/s", "state/q", "state/h", "state/counters", "fire/velocity")}
            extra = json.loads(f["extra"][()])
        # wall time, and how often the neighbour list was rebuilt (a resume rebuilds it once more), are
        # not part of the dynamics
        extra.pop("wall_seconds", None)
        extra.pop("neighbor_builds", None)
        out["extra"] = np.array(json.dumps(extra, sort_keys=True))
        return out

    def trial(self, k, rng, resume):
        out = os.path.join(self.work, "jam_killed.h5")
        kill_after(self.args(out), out + ".ckpt", 1, rng.uniform(0.0, 0.3))
        with h5py.File(out + ".ckpt", "r") as f:
            f.visititems(lambda name, obj: obj[()] if isinstance(obj, h5py.Dataset) else None)
        if os.path.exists(out):
            return "a packing was written by a run that cannot converge"
        import json
        with h5py.File(out + ".ckpt", "r") as f:
            at = int(json.loads(f["extra"][()])["iteration"])
        stop = str(at + 200)
        if subprocess.run(self.args(out) + ["--resume", "--stop-at-step", stop], stdout=subprocess.DEVNULL).returncode != 3:
            return "--resume did not stop at iteration " + stop
        ref = os.path.join(self.work, "jam_ref.h5")
        if subprocess.run(self.args(ref) + ["--stop-at-step", stop], stdout=subprocess.DEVNULL).returncode != 3:
            return "the reference did not stop at iteration " + stop
        a, b = self.checkpoint(out + ".ckpt"), self.checkpoint(ref + ".ckpt")
        for key in a:
            if not np.array_equal(a[key], b[key]):
                return "resumed checkpoint: %s differs from the uninterrupted run's (%s against %s)" % (
                    key, str(a[key])[:300], str(b[key])[:300])
        return None


STUDY_INI = """[study]
output = {out}
jobs = 1
threads = 1

[soak]
n = 64
pressure = 1e-3
packings = {packing}
sigma_ext = 1e-5
D_c = 0.01
tau1 = 20
duration = 30
frames_at = 10, 20, 30
frames_from = 1e-2
frames_per_decade = 10
uniform_every = 0.5
analysis_t_a = 10
analysis_t_b = 20, 30
creep_args = --checkpoint-every 50steps
"""


RUN = "sigma1e-05_oct_n64_p1e-3_s3"


def wait_for_no_process_using(directory):
    """Waits until no process has `directory` on its command line (the killed study's children)."""
    me = str(os.getpid())
    while True:
        busy = False
        for pid in os.listdir("/proc"):
            if not pid.isdigit() or pid == me:
                continue
            try:
                with open("/proc/%s/cmdline" % pid, "rb") as f:
                    busy = busy or directory.encode() in f.read()
            except OSError:
                pass
        if not busy:
            return
        time.sleep(0.01)


class StudySoak:
    def __init__(self, bin_dir, packing, work):
        self.study = os.path.join(bin_dir, "creepkit-study")
        self.packing, self.work = packing, work
        self.ref = self.run_whole("study_ref")

    def ini(self, name):
        d = os.path.join(self.work, name)
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
        path = os.path.join(d, "study.ini")
        with open(path, "w") as f:
            f.write(STUDY_INI.format(out=os.path.join(d, "out"), packing=self.packing))
        return path

    def run_whole(self, name, ini=None):
        ini = ini or self.ini(name)
        r = subprocess.run([self.study, ini], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise RuntimeError("creepkit-study %s exited %d: %s" % (ini, r.returncode, r.stderr.strip()[-300:]))
        return os.path.join(os.path.dirname(ini), "out")

    @staticmethod
    def datasets(path):
        out = {}
        with h5py.File(path, "r") as f:
            def take(name, obj):
                if isinstance(obj, h5py.Dataset) and not name.startswith("parameters"):
                    out[name] = obj[()]
            f.visititems(take)
        return out

    def trial(self, k, rng, resume):
        ini = self.ini("study_killed")
        p = subprocess.Popen([self.study, ini], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.0, 3.0))
        p.kill()
        p.wait()
        wait_for_no_process_using(os.path.dirname(ini))  # children stop on their parent's death (SIGTERM)
        out = self.run_whole("study_killed", ini)
        for rel in ("traj.h5", "uniform.h5", "log.h5", "intervals.h5"):
            rel = os.path.join("soak", RUN, rel)
            a, b = os.path.join(out, rel), os.path.join(self.ref, rel)
            if not os.path.exists(a):
                return rel + " missing after the rerun"
            da, db = self.datasets(a), self.datasets(b)
            for key in db:
                if key not in da or not np.array_equal(da[key], db[key], equal_nan=True):
                    return "%s: %s differs from the uninterrupted study's" % (rel, key)
        return None


def soak(name, runner, n, rng, resume_every):
    failures = []
    t0 = time.time()
    for k in range(n):
        try:
            why = runner.trial(k, rng, resume_every > 0 and k % resume_every == 0)
        except Exception as e:  # noqa: BLE001 - a failed check names the trial
            why = repr(e)
        if why:
            failures.append("%s kill %d: %s" % (name, k, why))
    print("%s: %d kills, %d broken or not continued bit for bit (%.0f s)" % (name, n, len(failures), time.time() - t0),
          flush=True)
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bin_dir")
    ap.add_argument("packing")
    ap.add_argument("work")
    ap.add_argument("--creep-kills", type=int, default=30)
    ap.add_argument("--jam-kills", type=int, default=5)
    ap.add_argument("--study-kills", type=int, default=2)
    ap.add_argument("--resume-every", type=int, default=5, help="resume every K-th killed creep run (0 = none)")
    ap.add_argument("--seed", type=int, default=20261224)
    ap.add_argument("--no-fsync", action="store_true", help="creep runs with --no-fsync (kills do not need fsync)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    rng = random.Random(a.seed)
    packing = os.path.abspath(a.packing)
    failures = []
    if a.creep_kills:
        failures += soak("creepkit-creep", CreepSoak(a.bin_dir, packing, a.work, not a.no_fsync), a.creep_kills, rng, a.resume_every)
    if a.jam_kills:
        failures += soak("creepkit-jam", JamSoak(a.bin_dir, a.work), a.jam_kills, rng, 1)
    if a.study_kills:
        failures += soak("creepkit-study", StudySoak(a.bin_dir, packing, a.work), a.study_kills, rng, 1)
    for f in failures:
        print(f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
