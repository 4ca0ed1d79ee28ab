#!/usr/bin/env python3
"""Re-analyse a LAMMPS trajectory loaded with MDAnalysis and draw a D2 map (docs/python.md).

Usage: PYTHONPATH=build/release/python /usr/bin/python3 examples/python/d2_map_mdanalysis.py \
           [DUMP] [--cutoff 1.8] [--time-per-step 0.005] [--out d2_map.png]
DUMP defaults to tests/data/foreign/lammps_tri_unwrapped.dump (24 soft spheres in a sheared triclinic box).
"""
import argparse
import pathlib
import warnings

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import MDAnalysis as mda
import numpy as np

import creepkit

DEFAULT = pathlib.Path(__file__).resolve().parents[2] / "tests/data/foreign/lammps_tri_unwrapped.dump"
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("dump", nargs="?", default=str(DEFAULT))
ap.add_argument("--cutoff", type=float, default=1.8, help="neighbour cutoff [length units of the dump]")
ap.add_argument("--time-per-step", type=float, default=0.005, help="the run's timestep (time = step x it)")
ap.add_argument("--out", default="d2_map.png")
a = ap.parse_args()

# The dump has no 'type' column for MDAnalysis's topology parser: an empty Universe takes its frames.
# With a LAMMPS data file, this is just mda.Universe("system.data", a.dump, format="LAMMPSDUMP").
n_atoms = int(open(a.dump).read().split("ITEM: NUMBER OF ATOMS")[1].split()[0])
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    u = mda.Universe.empty(n_atoms, trajectory=False)
    u.add_TopologyAttr("ids", np.arange(1, n_atoms + 1))
    u.load_new(a.dump, format="LAMMPSDUMP")

# --- the analysis: every consecutive pair of frames, neighbours within the cutoff at t_a ---
r = creepkit.analyze(u, cutoff=a.cutoff, time_per_step=a.time_per_step, correlation="none")
p = len(r["pairs"]["t_a"]) - 1                                    # the last pair [t_a, t_b]
u.trajectory[int(r["pairs"]["frame_a"][p])]                       # positions at t_a (ids 1..N are rows 0..N-1)
box = creepkit.Box.from_dimensions(u.dimensions)
xy, d2 = box.wrap(u.atoms.positions)[:, :2], r["grains"]["D2"][p]  # wrapped into the cell
fig, ax = plt.subplots(figsize=(4.5, 4))
sc = ax.scatter(xy[:, 0], xy[:, 1], c=d2, s=120, cmap="viridis", edgecolors="k")
fig.colorbar(sc, label=r"$D^2_i$")
ax.set(xlabel="x", ylabel="y", aspect="equal",
       title=f"t = {r['pairs']['t_a'][p]:g} to {r['pairs']['t_b'][p]:g}")
fig.savefig(a.out, dpi=120, bbox_inches="tight")
print(f"mean D2 per pair: {np.array2string(r['stats']['mean_D2'], precision=6)}; map of the last in {a.out}")
