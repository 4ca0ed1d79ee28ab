"""Bad input raises ValueError (or OSError for files) with a message that names what is wrong."""
import numpy as np
import pytest

import creepkit
from conftest import DATA

BOX = creepkit.Box.from_matrix(4.0 * np.eye(3))


def test_non_positive_or_non_finite_box():
    with pytest.raises(ValueError, match="det"):
        creepkit.Box.from_matrix(np.diag([1.0, -1.0, 1.0]))
    with pytest.raises(ValueError, match="det"):
        creepkit.Box.from_matrix(np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"h: entry \[1, 2\] is not finite"):
        creepkit.Box.from_matrix([[1, 0, 0], [0, 1, np.nan], [0, 0, 1]])
    with pytest.raises(ValueError, match=r"expected a \(3, 3\) array, got shape \(2, 3\)"):
        creepkit.Box.from_matrix(np.eye(3)[:2])
    with pytest.raises(ValueError, match="every length must be > 0"):
        creepkit.Box.from_dimensions([1, 0, 1, 90, 90, 90])
    with pytest.raises(ValueError, match="expected 6 values"):
        creepkit.Box.from_dimensions([1, 1, 1])
    with pytest.raises(ValueError, match="lx"):
        creepkit.Box.from_lammps([[1, 1], [0, 1], [0, 1]])


def test_bad_position_arrays():
    x = np.random.default_rng(1).uniform(0, 4, size=(50, 3))
    with pytest.raises(ValueError, match=r"positions_a: expected an \(N, 3\) array, got shape \(50, 2\)"):
        creepkit.affine_fit(BOX, x[:, :2], BOX, x, cutoff=1.5)
    bad = x.copy()
    bad[7, 1] = np.nan
    with pytest.raises(ValueError, match=r"positions_b: entry \[7, 1\] is not finite"):
        creepkit.affine_fit(BOX, x, BOX, bad, cutoff=1.5)
    with pytest.raises(ValueError, match="50 and 49 grains"):
        creepkit.affine_fit(BOX, x, BOX, x[:49], cutoff=1.5)
    with pytest.raises(ValueError, match="exactly one of cutoff= and neighbors="):
        creepkit.affine_fit(BOX, x, BOX, x)
    with pytest.raises(ValueError, match="w_min/2"):
        creepkit.affine_fit(BOX, x, BOX, x, cutoff=2.5)
    with pytest.raises(ValueError, match=r"images_a: expected shape \(50, 3\)"):
        creepkit.affine_fit(BOX, x, BOX, x, cutoff=1.5, images_a=np.zeros((3, 3), int))
    with pytest.raises(ValueError, match=r"neighbors: expected an \(M, 2\) integer array"):
        creepkit.affine_fit(BOX, x, BOX, x, neighbors=np.zeros((4, 3), int))
    with pytest.raises(ValueError, match="outside"):
        creepkit.affine_fit(BOX, x, BOX, x, neighbors=[[0, 50]])
    with pytest.raises(ValueError, match=r"values: expected 50 values, got 49"):
        creepkit.correlation(BOX, x, np.ones(49))
    with pytest.raises(ValueError, match="method spline"):
        creepkit.correlation(BOX, x, np.ones(50), method="spline")


def test_files_and_options():
    with pytest.raises(OSError, match="no_such_file.h5"):
        creepkit.open_trajectory("no_such_file.h5")
    with pytest.raises(ValueError, match="auto"):
        creepkit.open_trajectory("x.dump", "xyz")
    dump = DATA / "foreign" / "lammps_tri_wrapped.dump"
    with pytest.raises(ValueError, match="neighbors sideways: must be contacts or cutoff"):
        creepkit.analyze(dump, neighbors="sideways")
    with pytest.raises(ValueError, match="stores no contacts"):
        creepkit.analyze(dump)
    with pytest.raises(ValueError, match="cutoff"):
        creepkit.analyze(dump, cutoff=3.0)
    with pytest.raises(ValueError, match="--frames log"):
        creepkit.analyze(dump, cutoff=1.8, frames="log")
    with pytest.raises(IndexError):
        creepkit.open_trajectory(dump)[11]
