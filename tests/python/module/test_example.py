"""examples/python/d2_map_mdanalysis.py runs, draws its map, and prints the mean D2 that the analysis of
the same dump file gives (to MDAnalysis's float32 precision)."""
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import creepkit
from conftest import DATA

EXAMPLE = pathlib.Path(__file__).resolve().parents[3] / "examples" / "python" / "d2_map_mdanalysis.py"


def test_d2_map_example(tmp_path):
    pytest.importorskip("MDAnalysis")
    out = tmp_path / "d2_map.png"
    run = subprocess.run([sys.executable, "-W", "ignore", str(EXAMPLE), "--out", str(out)], check=True,
                         capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"})
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    printed = np.array([float(x) for x in re.search(r"\[([^\]]*)\]", run.stdout).group(1).split()])
    want = creepkit.analyze(DATA / "foreign" / "lammps_tri_unwrapped.dump", cutoff=1.8, time_per_step=0.005,
                            correlation="none")["stats"]["mean_D2"]
    assert np.allclose(printed, want, rtol=1e-5, atol=1e-6)
