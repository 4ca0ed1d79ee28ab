#!/usr/bin/python3
"""A creepkit-export LAMMPS data file (atom_style sphere + Quaternions) as a data file of LAMMPS'
atom_style body rounded/polyhedron: the same box, positions, image flags and orientations, each grain a
regular octahedron of in-sphere diameter d_p (vertices at +-(sqrt(3)/2) d_p on the body axes, rotated into
the lab frame by its quaternion) with a rounding diameter ROUNDING [d_p]. Mass = the octahedron volume
(4/3) a^3 (density 1), moment of inertia m a^2/5 (isotropic, so the same in every frame).

    /usr/bin/python3 body_data.py PACKING.data BODY.data [--rounding 0.01]

For the benchmark of docs/lammps.md ("Performance") only: the body style's contact law is not creepkit's.
"""
import argparse
import math


def read_export(path):
    header, sections, name = [], {}, None
    with open(path) as f:
        lines = f.read().split("\n")
    for line in lines[1:]:
        body = line.split("#")[0].strip()
        if not body:
            continue
        tok = body.split()
        try:
            float(tok[0])
            numeric = True
        except ValueError:
            numeric = False
        if not numeric:
            name = body
            sections[name] = []
        elif name is None:
            header.append(line.strip())
        else:
            sections[name].append(tok)
    return header, sections


def rotate(q, v):
    w, x, y, z = q
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
         [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return [sum(r[i][k] * v[k] for k in range(3)) for i in range(3)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--rounding", type=float, default=0.01, help="rounding diameter [d_p]")
    a = ap.parse_args()
    header, sections = read_export(a.input)
    atoms, quats = sections["Atoms"], {int(t[0]): [float(v) for v in t[1:5]] for t in sections["Quaternions"]}
    half = math.sqrt(3.0) / 2.0                      # vertex distance of the octahedron of in-sphere diameter 1
    mass = 4.0 / 3.0 * half ** 3
    inertia = mass * half * half / 5.0
    body_vertices = [(half, 0, 0), (-half, 0, 0), (0, half, 0), (0, -half, 0), (0, 0, half), (0, 0, -half)]
    edges = [(0, 2), (0, 3), (0, 4), (0, 5), (1, 2), (1, 3), (1, 4), (1, 5), (2, 4), (2, 5), (3, 4), (3, 5)]
    faces = [(0, 2, 4), (0, 4, 3), (0, 3, 5), (0, 5, 2), (1, 4, 2), (1, 3, 4), (1, 5, 3), (1, 2, 5)]
    n_double = 6 + 3 * len(body_vertices) + 2 * len(edges) + 4 * len(faces) + 1
    out = ["LAMMPS data file: " + a.input + " as rounded octahedra (rounding diameter %g)" % a.rounding, ""]
    out.append("%d atoms" % len(atoms))
    out.append("%d bodies" % len(atoms))
    out += [h for h in header if "atoms" not in h]
    out += ["", "Atoms # body", ""]
    for t in atoms:  # id type diameter density x y z ix iy iz
        out.append(" ".join([t[0], t[1], "1", repr(mass)] + t[4:]))
    out += ["", "Bodies", ""]
    for t in atoms:
        q = quats[int(t[0])]
        out.append("%s 3 %d" % (t[0], n_double))
        out.append("%d %d %d" % (len(body_vertices), len(edges), len(faces)))
        out.append("%r %r %r 0 0 0" % (inertia, inertia, inertia))
        for v in body_vertices:
            out.append(" ".join(repr(c) for c in rotate(q, v)))
        for e in edges:
            out.append("%d %d" % e)
        for f in faces:
            out.append("%d %d %d -1" % f)
        out.append(repr(a.rounding))
    with open(a.output, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
