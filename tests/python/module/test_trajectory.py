"""creepkit.open_trajectory against the files read with h5py: frame count, times, steps, ids, lattice
coordinates (gauge-invariant, so comparable although creepkit restores the simulation frame), image
counters, orientations, contact counts; and a foreign H5MD file in its own frame."""
import h5py
import numpy as np

import creepkit
from conftest import DATA


def rotation_matrices(q):
    w, x, y, z = q.T
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                     np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                     np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], 1)


def test_creepkit_trajectory_as_stored(creep_trajectory):
    with h5py.File(creep_trajectory, "r") as f:
        g = f["particles/grains"]
        edges, r_file = g["box/edges/value"][()], g["position/value"][()]
        ids, images, q = g["id/value"][()], g["image/value"][()], g["orientation/value"][()]
        times, steps = f["creepkit/frames/time"][()], f["creepkit/frames/step"][()]
        n_contacts = np.diff(f["creepkit/contacts/offset"][()])
    t = creepkit.open_trajectory(creep_trajectory)  # after h5py has closed it (HDF5's file locks differ)
    assert len(t) == len(times) == 14 and t.n_grains == 64 and t.has_contacts
    assert np.array_equal(t.times, times) and np.array_equal(t.steps, steps)
    frames = list(t)
    assert len(frames) == 14 and frames[-1].step == t[-1].step == steps[-1]
    for k, fr in enumerate(frames):
        order = np.argsort(ids[k])
        assert np.array_equal(fr.ids, ids[k][order])
        s_file = np.linalg.solve(edges[k].T, r_file[k][order].T).T
        assert np.allclose(fr.box.to_lattice(fr.positions), s_file, rtol=0, atol=1e-12)
        assert np.array_equal(fr.images, images[k][order])
        assert fr.orientations.shape == (64, 4)
        assert np.allclose(np.linalg.norm(fr.orientations, axis=1), 1.0, atol=1e-12)
        # body axes in lattice coordinates, h^-1 R(q): the same in the file's frame and the simulation frame
        lattice_axes = np.einsum("ij,njk->nik", fr.box.inverse, rotation_matrices(fr.orientations))
        want = np.einsum("ij,njk->nik", np.linalg.inv(edges[k].T), rotation_matrices(q[k][order]))
        assert np.allclose(lattice_axes, want, rtol=0, atol=1e-12)
        assert fr.contacts.shape == (n_contacts[k], 2) and len(fr.contact_volumes) == n_contacts[k]
        assert np.all(fr.contacts[:, 0] != fr.contacts[:, 1])


def test_foreign_h5md_in_its_own_frame():
    path = DATA / "foreign" / "h5md_triclinic_mdanalysis.h5md"
    with h5py.File(path, "r") as f:
        g = f["particles/trajectory"]
        edges, r = g["box/edges/value"][()], g["position/value"][()]
    t = creepkit.open_trajectory(path)
    assert len(t) == 3 and not t.has_contacts
    for k, fr in enumerate(t):
        assert np.array_equal(fr.box.edges, edges[k].astype(np.float64))
        assert np.array_equal(fr.positions, r[k].astype(np.float64))
        assert fr.orientations is None and fr.contacts is None
