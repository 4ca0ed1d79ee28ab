#!/usr/bin/python3
"""A creepkit packing with its axes permuted cyclically: the same grains in the same cell, turned as a whole
by 120 degrees about (1, 1, 1) (--shift 1: x -> y -> z -> x) or by 240 degrees (--shift 2).

    permute_axes.py IN.h5 OUT.h5 --shift 1|2

creepkit-creep loads along x. On OUT it therefore loads the grains of IN along their z axis (shift 1) or
their y axis (shift 2): three runs (IN, shift 1, shift 2) give one packing's response to the same uniaxial
stress along x, z and y, and their mean is the response with the packing's anisotropy averaged out
(docs/reproduction.md, "The dilation in linear response").

With P the permutation (P e_x = e_y, P e_y = e_z, P e_z = e_x for shift 1), the simulation-frame state maps as
    h -> P h P^T (still symmetric), r -> P r, image counters n -> P n, orientations R -> P R,
contact forces f -> P f, and /parameters/jamming/h and stress_internal -> P X P^T. The file stores the
result with the file-frame rotation Q = I (docs/file-format.md: box/edges = h^T, r_file = r); the only
arithmetic is the undoing of the input's own file rotation, so positions change by ~1 ulp. The root
attribute `creepkit_axes_permuted` records the input and the shift. Everything else is copied unchanged.
"""
import argparse
import os
import shutil
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
import h5py  # noqa: E402
import numpy as np  # noqa: E402


def quat_mul(a, b):
    """Hamilton product of (..., 4) quaternions (w, x, y, z)."""
    w1, x1, y1, z1 = np.moveaxis(a, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(b, -1, 0)
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=-1)


def quat_of(R):
    """The unit quaternion (w, x, y, z) of a proper rotation matrix (Shepperd's method, stable for any angle)."""
    t = np.trace(R)
    if t > 0:
        s = 2.0 * np.sqrt(1.0 + t)
        return np.array([s / 4, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s])
    i = int(np.argmax(np.diag(R)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * np.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
    q = np.zeros(4)
    q[0] = (R[k, j] - R[j, k]) / s
    q[1 + i] = s / 4
    q[1 + j] = (R[j, i] + R[i, j]) / s
    q[1 + k] = (R[k, i] + R[i, k]) / s
    return q


def permutation(shift):
    """P with P e_x = e_y, P e_y = e_z, P e_z = e_x (shift 1), or its square (shift 2)."""
    return np.roll(np.eye(3), shift, axis=0)


def permute(f, shift, source):
    P = permutation(shift)
    if f["creepkit/frames/h"].shape[0] != 1:
        raise ValueError("not a packing: /creepkit/frames/h holds more than one frame")
    Q = f["creepkit/frames/rotation"][0]
    h = f["creepkit/frames/h"][0]
    g = f["particles/grains"]
    r = g["position/value"][0] @ Q.T                              # simulation frame: r = Q r_file
    q = quat_mul(quat_of(Q), g["orientation/value"][0])           # q = q(Q) (x) q_file
    hp = P @ h @ P.T
    f["creepkit/frames/h"][0] = hp
    f["creepkit/frames/rotation"][0] = np.eye(3)
    g["box/edges/value"][0] = hp.T                                # rows = box vectors = columns of h
    g["position/value"][0] = r @ P.T
    g["orientation/value"][0] = quat_mul(quat_of(P), q)
    if "image/value" in g:
        g["image/value"][0] = g["image/value"][0] @ P.T.astype(g["image/value"].dtype)
    if "creepkit/contacts/force" in f:
        f["creepkit/contacts/force"][...] = f["creepkit/contacts/force"][()] @ Q.T @ P.T
    for k in ("parameters/jamming/h", "parameters/jamming/stress_internal"):
        if k in f:
            f[k][...] = P @ f[k][()] @ P.T
    f.attrs["creepkit_axes_permuted"] = f"cyclic shift {shift} of {source}"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("input")
    p.add_argument("output")
    p.add_argument("--shift", type=int, choices=(1, 2), required=True,
                   help="1: x -> y -> z -> x (a load along x acts along the input's z); 2: the inverse")
    a = p.parse_args(argv)
    if os.path.abspath(a.input) == os.path.abspath(a.output):
        sys.exit(f"permute_axes.py: error: {a.output}: the output must not be the input")
    tmp = a.output + ".tmp"
    try:
        shutil.copyfile(a.input, tmp)
        with h5py.File(tmp, "r+") as f:
            permute(f, a.shift, os.path.basename(a.input))
    except (OSError, KeyError, ValueError) as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        sys.exit(f"permute_axes.py: error: {a.input}: {e}")
    os.replace(tmp, a.output)


if __name__ == "__main__":
    main()
