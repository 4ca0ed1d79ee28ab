#!/usr/bin/python3
"""The Python module as `cmake --install` put it: imported from the prefix's site directory (not the build
tree), it reads a trajectory and fits an exact affine map to 1e-12.
usage: check_python_prefix.py SITE_DIR TRAJECTORY"""
import sys

import numpy as np

site, trajectory = sys.argv[1], sys.argv[2]
sys.path.insert(0, site)
import creepkit  # noqa: E402

if not creepkit.__file__.startswith(site):
    sys.exit(f"creepkit was imported from {creepkit.__file__}, not from the prefix {site}")
traj = creepkit.open_trajectory(trajectory)
if len(traj) < 2:
    sys.exit(f"{trajectory}: {len(traj)} frames read from the installed module")
rng = np.random.default_rng(7)
h = np.diag([6.0, 6.0, 6.0])
x = rng.uniform(0.0, 6.0, size=(200, 3))
f = np.array([[1.01, 0.02, 0.0], [0.0, 0.99, 0.01], [0.005, 0.0, 1.0]])
fit = creepkit.affine_fit(creepkit.Box.from_matrix(h), x, creepkit.Box.from_matrix(f @ h), x @ f.T, cutoff=1.5)
err = np.max(np.abs(np.asarray(fit.F)[np.asarray(fit.valid, dtype=bool)] - f))
if not err < 1e-12:
    sys.exit(f"installed module: F of an exact affine map off by {err}")
print(f"creepkit from {creepkit.__file__}: {len(traj)} frames, affine F error {err:.1e}")
