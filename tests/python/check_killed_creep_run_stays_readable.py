"""creepkit-creep SIGKILLed at random moments (30 deterministic delays after its first checkpoint) leaves
trajectories whose every dataset h5py can read, with complete == 0 and frames in step order. The run's
duration (1e7 t_0, 2e7 steps) cannot be reached within the test, so every kill lands on a running writer
whatever the machine's speed; the delays count from the first checkpoint (written right after frame 0), so
every file has at least one frame.

One broken file in 30 is tolerated: a kill *during* a flush can still break a file (HDF5 without SWMR writes
a flush's metadata in no guaranteed order, the superblock last). Measured on this N = 64 run, which
flushes every few milliseconds: 1 kill in 150-250 (frames every 20 t_0); here frames and series come ~5x
more rarely, so two such kills in 30 are very unlikely.

usage: check_killed_creep_run_stays_readable.py CREEPKIT_CREEP PACKING WORKDIR
"""
import os
import random
import subprocess
import sys
import time

os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"  # the killed writer held the file
import h5py  # noqa: E402
import numpy as np  # noqa: E402


def read_everything(path):
    with h5py.File(path, "r") as f:
        assert f.attrs["complete"] == 0, f.attrs["complete"]
        f.visititems(lambda name, obj: obj[()] if isinstance(obj, h5py.Dataset) else None)
        steps = f["particles/grains/position/step"][()]
        n = steps.shape[0]
        assert f["particles/grains/position/value"].shape[0] == n
        assert f["particles/grains/orientation/value"].shape[0] == n
        assert np.all(np.diff(steps) > 0), steps
        if n:
            assert np.all(np.isfinite(f["particles/grains/position/value"][n - 1]))
        return n


def main():
    creep, packing, work = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(work, exist_ok=True)
    rng = random.Random(20261213)
    read = 0
    broken = []
    for trial in range(30):
        out = os.path.join(work, "killed%d.h5" % trial)
        for f in (out, out + ".ckpt"):
            if os.path.exists(f):
                os.remove(f)
        p = subprocess.Popen([creep, packing, "-o", out, "--sigma-ext", "1e-5", "--duration", "1e7",
                              "--frames-per-decade", "10", "--frames-every", "100", "--observables-every", "100",
                              "--checkpoint-every", "100steps", "--threads", "2", "-q"])
        while not os.path.exists(out + ".ckpt"):
            assert p.poll() is None, "trial %d: creepkit-creep ended (rc %s) before its first checkpoint" % (trial, p.returncode)
            time.sleep(0.001)
        time.sleep(rng.uniform(0.0, 1.0))
        assert p.poll() is None, "trial %d: creepkit-creep ended (rc %s) before the kill" % (trial, p.returncode)
        p.kill()
        p.wait()
        if not os.path.exists(out):
            continue
        try:
            frames = read_everything(out)
        except Exception as e:  # noqa: BLE001 - report which trial broke the file
            broken.append("trial %d: %r" % (trial, e))
            continue
        read += frames > 0
        os.remove(out)
    assert len(broken) <= 1, "killed runs left unreadable files:\n" + "\n".join(broken)
    assert read == 30 - len(broken), "only %d of 30 killed runs had a frame after their first checkpoint" % read
    print("30 kills, %d files with frames, every dataset readable; broken: %s" % (read, broken or "none"))


if __name__ == "__main__":
    main()
