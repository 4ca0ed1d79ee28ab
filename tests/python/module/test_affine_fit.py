"""creepkit.affine_fit: an exact affine map is recovered to 1e-12, wrapped positions with image counters
and explicit neighbour pairs give the same numbers as unwrapped positions with a cutoff, and the per-grain
results of a stored trajectory equal creepkit-analyze's bit for bit."""
import numpy as np
import pytest

import creepkit
from conftest import DATA, run_analyze


def jittered_lattice(m=6, spacing=1.0, seed=7):
    rng = np.random.default_rng(seed)
    g = np.stack(np.meshgrid(*[np.arange(m)] * 3, indexing="ij"), -1).reshape(-1, 3) + 0.5
    return (g + rng.uniform(-0.2, 0.2, g.shape)) * spacing


def test_exact_affine_map_is_recovered():
    h_a = np.array([[6.0, 0.4, 0.2], [0.0, 6.2, -0.3], [0.0, 0.0, 5.9]])
    s = jittered_lattice() / 6.0
    F = np.array([[1 - 2e-3, 3e-4, -1e-4], [5e-4, 1 + 8e-4, 2e-4], [-2e-4, 1e-4, 1 + 6e-4]])
    box_a, box_b = creepkit.Box.from_matrix(h_a), creepkit.Box.from_matrix(F @ h_a)
    r_a = s @ h_a.T
    r_b = r_a @ F.T
    fit = creepkit.affine_fit(box_a, r_a, box_b, r_b, cutoff=1.6)
    assert fit.n_invalid == 0 and np.all(fit.valid == 1)
    assert fit.F.shape == (len(s), 3, 3)
    assert np.max(np.abs(fit.F - F)) < 1e-12
    E = 0.5 * (F.T @ F - np.eye(3))
    assert np.max(np.abs(fit.strain - E)) < 1e-12
    e = E - np.trace(E) / 3 * np.eye(3)
    assert np.allclose(fit.gamma, np.sqrt(1.5 * np.sum(e * e)), rtol=1e-9, atol=0)
    assert np.allclose(fit.eps_xx, E[0, 0], rtol=1e-9, atol=0)
    assert np.max(fit.D2) < 1e-20


def test_wrapped_with_images_and_pairs_equal_unwrapped_with_cutoff():
    rng = np.random.default_rng(11)
    L = 6.0
    box = creepkit.Box.from_matrix(L * np.eye(3))
    r_a = jittered_lattice()
    r_b = r_a + rng.normal(0, 0.05, r_a.shape) + [0.7, 0.0, -0.4]  # crosses the boundary
    ref = creepkit.affine_fit(box, r_a, box, r_b, cutoff=1.6)
    images_b = np.floor(r_b / L).astype(int)
    wrapped = creepkit.affine_fit(box, r_a, box, r_b - L * images_b, cutoff=1.6, images_b=images_b)
    neighbors = creepkit.neighbors_within(box, r_a, 1.6)
    by_pairs = creepkit.affine_fit(box, r_a, box, r_b, neighbors=neighbors.pairs())
    by_list = creepkit.affine_fit(box, r_a, box, r_b, neighbors=neighbors)
    for other in (wrapped, by_pairs, by_list):
        for name in ("F", "strain", "D2", "D", "gamma", "eps_xx", "n_neighbors", "valid"):
            assert np.allclose(getattr(other, name), getattr(ref, name), rtol=1e-12, atol=1e-15), name
    for name in ("F", "D2", "n_neighbors"):
        assert np.array_equal(getattr(by_pairs, name), getattr(ref, name)), name
    assert np.array_equal(neighbors.count(), ref.n_neighbors)
    no_tensors = creepkit.affine_fit(box, r_a, box, r_b, cutoff=1.6, tensors=False)
    assert no_tensors.F is None and np.array_equal(no_tensors.D2, ref.D2)


def test_frames_of_a_file_give_creepkit_analyze_numbers(tmp_path):
    dump = DATA / "foreign" / "lammps_tri_wrapped.dump"
    app = run_analyze([dump, "--neighbors", "cutoff", "--cutoff", 1.8, "--correlation", "none"], tmp_path)
    t = creepkit.open_trajectory(dump)
    for p in (0, 4, 9):
        a, b = t[p], t[p + 1]
        fit = creepkit.affine_fit(a.box, a.positions, b.box, b.positions, images_a=a.images, images_b=b.images,
                                  cutoff=1.8)
        assert np.array_equal(fit.F, app["grains/F"][p], equal_nan=True)
        assert np.array_equal(fit.D2, app["grains/D2"][p], equal_nan=True)
        assert np.array_equal(fit.gamma, app["grains/gamma"][p], equal_nan=True)
        assert np.array_equal(fit.valid, app["grains/valid"][p])
