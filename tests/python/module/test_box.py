"""creepkit.Box against numpy: the lattice vectors are h's columns, and every conversion is checked by an
independent formula (solve, brute-force minimum image, MDAnalysis's convention written out)."""
import itertools

import numpy as np
import pytest

import creepkit

H = np.array([[5.0, 1.2, -0.7],
              [0.0, 4.5, 0.9],
              [0.3, 0.0, 6.0]])


def test_matrix_columns_are_lattice_vectors_and_edges_are_rows():
    box = creepkit.Box.from_matrix(H)
    assert np.array_equal(box.matrix, H)
    assert np.array_equal(creepkit.Box.from_edges(H.T).matrix, H)
    assert np.array_equal(box.edges, H.T)
    assert box.volume == pytest.approx(np.linalg.det(H), rel=1e-14)
    a = H.T
    widths = [box.volume / np.linalg.norm(np.cross(a[(k + 1) % 3], a[(k + 2) % 3])) for k in range(3)]
    assert np.allclose(box.widths, widths, rtol=1e-14)
    assert box.min_width == pytest.approx(min(widths), rel=1e-14)


def test_lattice_coordinates_wrap_and_minimum_image():
    rng = np.random.default_rng(3)
    box = creepkit.Box.from_matrix(H)
    x = rng.uniform(-20, 20, size=(200, 3))
    s = box.to_lattice(x)
    assert np.allclose(s, np.linalg.solve(H, x.T).T, rtol=0, atol=1e-12)
    assert np.allclose(box.to_cartesian(s), x, rtol=0, atol=1e-12)
    assert box.to_lattice(x[0]).shape == (3,)
    sw = np.linalg.solve(H, box.wrap(x).T).T
    assert np.all(sw >= -1e-12) and np.all(sw < 1 + 1e-12)
    assert np.allclose(sw, s - np.floor(s), rtol=0, atol=1e-12)
    d = rng.uniform(-1.5, 1.5, size=(100, 3)) + (H @ rng.integers(-3, 4, size=(3, 100))).T
    mi = box.minimum_image(d)
    for k in range(len(d)):
        images = [d[k] - H @ np.array(n) for n in itertools.product(range(-4, 5), repeat=3)]
        shortest = min(images, key=np.linalg.norm)
        if np.linalg.norm(shortest) < box.min_width / 2:
            assert np.allclose(mi[k], shortest, atol=1e-12)


def test_dimensions_follow_mdanalysis_triclinic_vectors():
    a1, a2, a3 = np.array([[5.0, 0, 0], [1.2, 4.5, 0], [-0.7, 0.9, 6.0]])  # a1 along x, a2 in the xy plane

    def angle(u, v):
        return np.degrees(np.arccos(u @ v / np.linalg.norm(u) / np.linalg.norm(v)))

    dims = [np.linalg.norm(a1), np.linalg.norm(a2), np.linalg.norm(a3), angle(a2, a3), angle(a1, a3), angle(a1, a2)]
    box = creepkit.Box.from_dimensions(dims)
    assert np.allclose(box.edges, [a1, a2, a3], rtol=0, atol=1e-12)
    assert np.array_equal(creepkit.Box.from_dimensions([2, 3, 4, 90, 90, 90]).matrix, np.diag([2.0, 3.0, 4.0]))
    mda = pytest.importorskip("MDAnalysis.lib.mdamath")
    assert np.allclose(box.edges, mda.triclinic_vectors(dims, dtype=np.float64), rtol=0, atol=1e-13)


def test_lammps_bounding_box():
    xy, xz, yz = 0.6, 0.4, -0.3
    # the first frame of tests/data/foreign/lammps_tri_wrapped.dump: bounding-box bounds
    bounds = [[0.0, 5.0], [-0.3, 4.5], [0.0, 5.0]]
    box = creepkit.Box.from_lammps(bounds, [xy, xz, yz])
    assert np.allclose(box.edges, [[4.0, 0, 0], [xy, 4.5, 0], [xz, yz, 5.0]], rtol=0, atol=1e-15)
    assert np.array_equal(creepkit.Box.from_lammps([[-1, 1], [0, 3], [2, 6]]).matrix, np.diag([2.0, 3.0, 4.0]))
