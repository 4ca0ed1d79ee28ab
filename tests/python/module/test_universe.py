"""creepkit.analyze on an MDAnalysis Universe gives what it gives on the Universe's file: a LAMMPS dump
read by MDAnalysis's own reader (float32 positions and box dimensions, so to float32 precision), and an
object with exactly MDAnalysis's documented attributes holding the file's float64 frames (to round-off of
the box rebuilt from its dimensions)."""
import warnings

import numpy as np
import pytest

import creepkit
from conftest import DATA

DUMP = DATA / "foreign" / "lammps_tri_unwrapped.dump"
KEYS = {"grains": ["D2", "gamma", "eps_xx", "F"], "stats": ["mean_D2", "mean_gamma", "rate_gamma"],
        "macro": ["gamma", "volume_ratio"]}


def compare(result, reference, rtol, atol):
    for group, names in KEYS.items():
        for name in names:
            got, want = result[group][name], reference[group][name]
            assert got.shape == want.shape, (group, name)
            assert np.allclose(got, want, rtol=rtol, atol=atol, equal_nan=True), (group, name)
    for name in ("n_neighbors", "valid"):
        assert np.array_equal(result["grains"][name], reference["grains"][name]), name
    assert np.array_equal(result["pairs"]["step_b"], reference["pairs"]["step_b"])
    assert np.array_equal(result["pairs"]["t_b"], reference["pairs"]["t_b"])


class FakeTimestep:
    def __init__(self, frame, step, time, dimensions):
        self.frame, self.time, self.dimensions, self.data = frame, time, dimensions, {"step": step}


class FakeTrajectory:
    def __init__(self, owner, frames):
        self.owner, self.frames = owner, frames

    def __len__(self):
        return len(self.frames)

    def __iter__(self):
        for k in range(len(self)):
            yield self[k]

    def __getitem__(self, k):
        f = self.frames[k]
        self.owner.atoms.positions = f.positions.copy()
        return FakeTimestep(k, f.step, f.time, dims_of(f.box))


class FakeAtoms:
    def __init__(self, ids):
        self.ids, self.positions = ids, None


class FakeUniverse:
    """u.trajectory, u.atoms.positions, u.atoms.ids and ts.dimensions / ts.time / ts.frame / ts.data."""

    def __init__(self, trajectory):
        frames = list(trajectory)
        self.atoms = FakeAtoms(np.asarray(frames[0].ids).copy())
        self.trajectory = FakeTrajectory(self, frames)


def dims_of(box):
    a = box.edges
    lengths = np.linalg.norm(a, axis=1)
    cos = lambda i, j: a[i] @ a[j] / (lengths[i] * lengths[j])
    return np.concatenate([lengths, np.degrees(np.arccos([cos(1, 2), cos(0, 2), cos(0, 1)]))])


def test_duck_typed_universe_equals_its_file():
    reference = creepkit.analyze(DUMP, cutoff=1.8, time_per_step=0.005)
    fake = FakeUniverse(creepkit.open_trajectory(DUMP, time_per_step=0.005))
    result = creepkit.analyze(fake, cutoff=1.8, time_per_step=0.005)
    compare(result, reference, rtol=1e-9, atol=1e-12)


def test_mdanalysis_universe_equals_its_file():
    mda = pytest.importorskip("MDAnalysis")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = mda.Universe.empty(24, trajectory=False)
        u.add_TopologyAttr("ids", np.arange(1, 25))
        u.load_new(str(DUMP), format="LAMMPSDUMP")
    reference = creepkit.analyze(DUMP, cutoff=1.8, time_per_step=0.005)
    result = creepkit.analyze(u, cutoff=1.8, time_per_step=0.005)
    # float32 positions of size ~5: ~3e-7 absolute; D2 and strains follow to ~1e-5 of their size
    compare(result, reference, rtol=1e-4, atol=1e-5)
    assert result["grains"]["D2"].shape == (10, 24)
