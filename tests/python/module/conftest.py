"""Shared set-up of the creepkit module's tests (run by ctest: tests/CMakeLists.txt sets the environment).

CREEPKIT_BIN_DIR: the build's bin/ (creepkit-analyze); CREEPKIT_TEST_DATA: tests/data; CREEPKIT_MODULE_WORK:
a scratch directory holding creep_n64.h5, the short creepkit-creep trajectory the fixture test writes.
"""
import os
import pathlib
import subprocess

import h5py
import numpy as np
import pytest

BIN = pathlib.Path(os.environ.get("CREEPKIT_BIN_DIR", "build/release/bin"))
DATA = pathlib.Path(os.environ.get("CREEPKIT_TEST_DATA", pathlib.Path(__file__).parents[2] / "data"))
WORK = pathlib.Path(os.environ.get("CREEPKIT_MODULE_WORK", "/tmp/creepkit_module_tests"))


def run_analyze(args, tmp_path):
    """creepkit-analyze with args; returns the result file's datasets as {"group/name": array}."""
    out = tmp_path / "app.h5"
    subprocess.run([str(BIN / "creepkit-analyze"), *map(str, args), "-o", str(out), "--quiet"], check=True)
    return read_datasets(out)


def read_datasets(path):
    found = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and not name.startswith("parameters"):
                found[name] = obj[()]
        f.visititems(visit)
    return found


def assert_same_as_file(result, datasets):
    """Every dataset of the file equals the module's array of the same group and name, bit for bit."""
    assert datasets, "the result file has no datasets"
    for name, want in datasets.items():
        group, key = name.split("/")
        got = np.asarray(result[group][key])
        assert got.shape == want.shape, name
        assert np.array_equal(got, want, equal_nan=True), name


@pytest.fixture(scope="session")
def creep_trajectory():
    path = WORK / "creep_n64.h5"
    if not path.exists():
        pytest.fail(f"{path} is missing: the ctest fixture python_module_trajectory writes it")
    return path
