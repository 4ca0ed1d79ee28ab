"""MDAnalysis (Debian's /usr/bin/python3) loads a trajectory creepkit wrote; positions and the triclinic
box match frame by frame the simulation-frame data mapped to the lower-triangular gauge, computed here
independently (Cholesky of the metric g = h^T h).

usage: check_mdanalysis_reads_creepkit_h5md.py IO_TOOL WORKDIR
"""
import os
import subprocess
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
import h5py  # noqa: E402
import MDAnalysis as mda  # noqa: E402
import numpy as np  # noqa: E402


def main():
    tool, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    h5 = os.path.join(work, "mda_sample.h5md")
    txt = os.path.join(work, "mda_sample.txt")
    subprocess.run([tool, "sample", h5, txt], check=True)

    frames = []
    for line in open(txt):
        tok = line.split()
        if tok[0] == "frame":
            frames.append({"step": int(tok[2]), "time": float(tok[3]), "r": []})
        elif tok[0] == "h":
            frames[-1]["h"] = np.array([float(x) for x in tok[1:]]).reshape(3, 3)
        else:
            frames[-1]["r"].append([float(x) for x in tok[1:]])
    n = len(frames[0]["r"])

    u = mda.Universe.empty(n, trajectory=True)
    u.load_new(h5, format="H5MD", convert_units=False)
    assert len(u.trajectory) == len(frames), (len(u.trajectory), len(frames))
    for k, ts in enumerate(u.trajectory):
        fr = frames[k]
        h = fr["h"]  # columns = lattice vectors, simulation frame
        g = h.T @ h
        R = np.linalg.cholesky(g).T  # upper triangular, positive diagonal: h_tri, g = R^T R
        edges = R.T  # rows = box vectors, lower triangular
        lengths = np.linalg.norm(h, axis=0)
        a, b, c = h[:, 0], h[:, 1], h[:, 2]

        def ang(x, y):
            return np.degrees(np.arccos(np.dot(x, y) / np.linalg.norm(x) / np.linalg.norm(y)))

        want_dims = np.array([*lengths, ang(b, c), ang(a, c), ang(a, b)])
        assert np.allclose(ts.dimensions, want_dims, rtol=1e-5, atol=1e-4), (k, ts.dimensions, want_dims)
        assert np.allclose(ts.triclinic_dimensions, edges, rtol=0, atol=1e-5 * lengths.max()), (k, ts.triclinic_dimensions, edges)
        s = np.linalg.solve(h, np.array(fr["r"]).T)  # lattice coordinates, 3 x n
        want_pos = (R @ s).T
        assert np.allclose(ts.positions, want_pos, rtol=0, atol=1e-5 * lengths.max()), (k, ts.positions, want_pos)
        assert abs(ts.time - fr["time"]) < 1e-12, (k, ts.time, fr["time"])
        assert abs(ts.data["pressure"] - 1e-4 * (1 + k)) < 1e-15, (k, ts.data)
        # positions far from trivial: the simulation frame differs from the file frame
        assert np.abs(np.array(fr["r"]) - want_pos).max() > 1e-3

    with h5py.File(h5, "r") as f:
        assert f.attrs["complete"] == 1
        pv = f["particles/grains/position/value"]
        assert pv.attrs["creepkit_unit"] == "d_p" and "unit" not in pv.attrs
        assert f["particles/grains/box/edges/step"].id == f["particles/grains/position/step"].id
    print("MDAnalysis %s read %d frames of %d grains: positions and box match" % (mda.__version__, len(frames), n))


if __name__ == "__main__":
    main()
