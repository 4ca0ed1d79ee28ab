#!/usr/bin/python3
"""Replicates a LAMMPS data file as creepkit-export --format lammps-data writes it (atom_style sphere,
a Quaternions section) R x R x R times along its lattice vectors: the benchmark systems of
bench/lammps/creep_step.sh (LAMMPS' own `replicate` refuses fix property/atom arrays).

    replicate_data.py IN.data R OUT.data

The box is R times each lattice vector (tilts scale with it); copy (i, j, k) of atom n has ID
n + N (i + R j + R^2 k) and position x + i a1 + j a2 + k a3, with the same orientation and image flags.
"""
import sys


def main(src, r, dst):
    lines = open(src).read().split("\n")
    box = {}
    for line in lines:
        w = line.split()
        if w[-2:] in (["xlo", "xhi"], ["ylo", "yhi"], ["zlo", "zhi"]):
            box[w[-2]] = (float(w[0]), float(w[1]))
        elif w[-3:] == ["xy", "xz", "yz"]:
            box["tilt"] = tuple(float(v) for v in w[:3])
    lx, ly, lz = (box[k][1] - box[k][0] for k in ("xlo", "ylo", "zlo"))
    xy, xz, yz = box["tilt"]
    a = [(lx, 0.0, 0.0), (xy, ly, 0.0), (xz, yz, lz)]

    def section(name):
        i = lines.index(next(l for l in lines if l.split()[:1] == [name]))
        rows, k = [], i + 2
        while k < len(lines) and lines[k].strip():
            rows.append(lines[k].split())
            k += 1
        return rows

    atoms, quats = section("Atoms"), section("Quaternions")
    n = len(atoms)
    out = [f"LAMMPS data file: {src} replicated {r} x {r} x {r}", "", f"{n * r ** 3} atoms", "1 atom types", ""]
    for k, key in enumerate(("x", "y", "z")):
        lo = box[key + "lo"][0]
        out.append(f"{lo!r} {lo + r * (lx, ly, lz)[k]!r} {key}lo {key}hi")
    out += [f"{r * xy!r} {r * xz!r} {r * yz!r} xy xz yz", "", "Atoms # sphere", ""]
    copies = [(i, j, k) for k in range(r) for j in range(r) for i in range(r)]
    for c, (i, j, k) in enumerate(copies):
        shift = [i * a[0][d] + j * a[1][d] + k * a[2][d] for d in range(3)]
        for w in atoms:
            x = [float(w[4 + d]) + shift[d] for d in range(3)]
            out.append(" ".join([str(int(w[0]) + n * c)] + w[1:4] + [repr(v) for v in x] + w[7:]))
    out += ["", "Quaternions", ""]
    for c in range(len(copies)):
        for w in quats:
            out.append(" ".join([str(int(w[0]) + n * c)] + w[1:]))
    open(dst, "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(sys.argv[1], int(sys.argv[2]), sys.argv[3])
