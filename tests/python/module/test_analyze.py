"""creepkit.analyze gives creepkit-analyze's numbers bit for bit: on a creepkit trajectory (stored contacts,
orientations, uniform frames: S(t)), on a LAMMPS dump with cutoff neighbours and the exact correlation, and
in the HDF5 file it writes itself."""
import numpy as np

import creepkit
from conftest import DATA, assert_same_as_file, read_datasets, run_analyze


def test_creepkit_trajectory_with_contacts(creep_trajectory, tmp_path):
    app = run_analyze([creep_trajectory, "--frames", "uniform"], tmp_path)
    result = creepkit.analyze(creep_trajectory, frames="uniform")
    assert_same_as_file(result, app)
    assert "stats/S" in app and "correlation/C" in app and "grains/F" in app
    assert np.all(np.isfinite(result["stats"]["rate_misorientation"]))


def test_reference_pairs_from_an_opened_trajectory(creep_trajectory, tmp_path):
    app = run_analyze([creep_trajectory, "--pairs", "reference", "--reference", 1, "--no-tensors",
                       "--correlation", "direct", "--pdf-bins", 20], tmp_path)
    t = creepkit.open_trajectory(creep_trajectory)
    result = creepkit.analyze(t, pairs="reference", reference=1, tensors=False, correlation="direct", pdf_bins=20)
    assert_same_as_file(result, app)
    assert "F" not in result["grains"] and "stats/S" not in app


def test_lammps_dump_with_cutoff_neighbours(tmp_path):
    dump = DATA / "foreign" / "lammps_tri_wrapped.dump"
    app = run_analyze([dump, "--neighbors", "cutoff", "--cutoff", 1.8, "--correlation", "direct",
                       "--bin-width", 0.2], tmp_path)
    result = creepkit.analyze(dump, cutoff=1.8, correlation="direct", bin_width=0.2)
    assert_same_as_file(result, app)


def test_explicit_times_and_the_written_file(tmp_path):
    dump = DATA / "foreign" / "lammps_tri_scaled.dump"
    args = [dump, "--neighbors", "cutoff", "--cutoff", 1.8, "--time-per-step", 0.005, "--t-a", 0.1,
            "--t-b", "0.3,0.6,1.0"]
    app = run_analyze(args, tmp_path)
    out = tmp_path / "module.h5"
    result = creepkit.analyze(dump, cutoff=1.8, time_per_step=0.005, t_a=0.1, t_b=[0.3, 0.6, 1.0], output=out)
    assert_same_as_file(result, app)
    assert list(result["pairs"]["frame_a"]) == [1, 1, 1]
    written = read_datasets(out)
    assert written.keys() == app.keys()
    for name, want in app.items():
        assert np.array_equal(written[name], want, equal_nan=True), name
