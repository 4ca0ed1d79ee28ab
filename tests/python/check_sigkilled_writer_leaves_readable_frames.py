"""A trajectory writer SIGKILLed mid-run leaves every flushed frame readable, by creepkit's reader and by
h5py, with complete == 0.

usage: check_sigkilled_writer_leaves_readable_frames.py IO_TOOL WORKDIR
"""
import os
import signal
import subprocess
import sys

os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"  # a killed writer leaves the file lock behind; readers must not wait on it
import h5py  # noqa: E402
import numpy as np  # noqa: E402


def expected_positions(k, n=64):
    i = np.arange(n, dtype=float)
    return np.stack([0.125 * i + 0.001 * k, 0.0625 * i, 10.0 - 0.0078125 * i - 0.002 * k], axis=1)


def main():
    tool, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    h5 = os.path.join(work, "killed.h5md")
    if os.path.exists(h5):
        os.remove(h5)
    p = subprocess.Popen([tool, "slow", h5, "100000", "20"], stdout=subprocess.PIPE, text=True)
    flushed = 0
    while flushed < 7:
        line = p.stdout.readline()
        if not line:
            sys.exit("writer ended early (rc %s)" % p.wait())
        flushed = int(line.split()[1])
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    assert p.returncode == -signal.SIGKILL, p.returncode

    with h5py.File(h5, "r") as f:
        assert f.attrs["complete"] == 0, f.attrs["complete"]
        n_frames = f["particles/grains/position/step"].shape[0]
        assert n_frames >= flushed, (n_frames, flushed)
        value = f["particles/grains/position/value"]
        h5py_pos = [value[k] for k in range(flushed)]
        for k in range(flushed):
            assert f["particles/grains/position/step"][k] == k
            assert np.allclose(h5py_pos[k], expected_positions(k), rtol=0, atol=1e-13), k

    out = subprocess.run([tool, "dump", h5], check=True, capture_output=True, text=True).stdout.splitlines()
    head = out[0].split()
    assert head[0] == "frames" and int(head[1]) >= flushed and head[3] == "0", out[0]
    frames, cur = [], None
    for line in out[1:]:
        tok = line.split()
        if tok[0] == "frame":
            cur = []
            frames.append(cur)
        else:
            cur.append([float(x) for x in tok])
    for k in range(flushed):
        assert np.allclose(np.array(frames[k]), h5py_pos[k], rtol=0, atol=1e-13), k
    print("writer killed after %d flushed frames; file holds %d; all flushed frames read back by h5py and creepkit"
          % (flushed, n_frames))


if __name__ == "__main__":
    main()
