#!/usr/bin/python3
"""A creepkit-export LAMMPS data file (atom_style sphere + Quaternions) replicated K x K x K times: the cell
K h (box lengths and tilts times K), atom i of copy (a, b, c) at x_i + a a1 + b a2 + c a3 with the id
i + copy * N, the same image flags and quaternions. LAMMPS' own `replicate` refuses a system with a
fix property/atom ("Cannot replicate with fixes that store atom quantities"), so the benchmark of
docs/lammps.md ("Performance") replicates the file instead.

    /usr/bin/python3 replicate_data.py PACKING.data OUT.data [K]
"""
import sys


def main():
    src, dst = sys.argv[1], sys.argv[2]
    k = int(sys.argv[3]) if len(sys.argv) > 3 else 2
    lines = open(src).read().split("\n")
    box, tilt, atoms, quats, section = {}, [0.0, 0.0, 0.0], [], [], None
    for line in lines[1:]:
        tok = line.split("#")[0].split()
        if not tok:
            continue
        if tok[-2:] in (["xlo", "xhi"], ["ylo", "yhi"], ["zlo", "zhi"]):
            box[tok[-2][0]] = (float(tok[0]), float(tok[1]))
        elif tok[-3:] == ["xy", "xz", "yz"]:
            tilt = [float(t) for t in tok[:3]]
        elif tok[0] in ("Atoms", "Quaternions"):
            section = tok[0]
        elif section == "Atoms":
            atoms.append(tok)
        elif section == "Quaternions":
            quats.append(tok)
    n = len(atoms)
    lx, ly, lz = (box[a][1] - box[a][0] for a in "xyz")
    xy, xz, yz = tilt
    a1, a2, a3 = (lx, 0.0, 0.0), (xy, ly, 0.0), (xz, yz, lz)
    out = ["LAMMPS data file: %s replicated %d x %d x %d" % (src, k, k, k), "",
           "%d atoms" % (n * k ** 3), "1 atom types", ""]
    for a in "xyz":
        lo, hi = box[a]
        out.append("%r %r %slo %shi" % (lo, lo + k * (hi - lo), a, a))
    out += ["%r %r %r xy xz yz" % (k * xy, k * xz, k * yz), "", "Atoms # sphere", ""]
    copies = [(a, b, c) for c in range(k) for b in range(k) for a in range(k)]
    for m, (a, b, c) in enumerate(copies):
        shift = [a * a1[d] + b * a2[d] + c * a3[d] for d in range(3)]
        for t in atoms:  # id type diameter density x y z ix iy iz
            x = [repr(float(t[4 + d]) + shift[d]) for d in range(3)]
            out.append(" ".join([str(int(t[0]) + m * n)] + t[1:4] + x + t[7:]))
    out += ["", "Quaternions", ""]
    for m in range(len(copies)):
        for t in quats:
            out.append(" ".join([str(int(t[0]) + m * n)] + t[1:]))
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
