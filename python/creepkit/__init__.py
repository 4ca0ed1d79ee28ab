"""creepkit: per-grain affine fits, D2, local strain, correlations and fits of granular trajectories.

A thin binding of creepkit's C++ libraries (docs/python.md): numpy arrays in and out, lengths in d_p (or
the file's units), the GIL released in the heavy calls, ValueError for bad input and OSError for files that
cannot be read or written, with the library's messages.
"""
import os

from ._creepkit import (AffineFit, Box, Correlation, DensityHistogram, Frame, GaussianFit, Neighbors,
                        Trajectory, __version__, affine_fit, correlation, creep_law_fit, cumulative_nonaffine,
                        density_histogram, gaussian_fit, git_commit, neighbors_from_pairs, neighbors_within,
                        non_gaussian, open_trajectory)
from ._creepkit import _analyze
from ._universe import UniverseFrames

__all__ = ["AffineFit", "Box", "Correlation", "DensityHistogram", "Frame", "GaussianFit", "Neighbors",
           "Trajectory", "UniverseFrames", "affine_fit", "analyze", "correlation", "creep_law_fit",
           "cumulative_nonaffine", "density_histogram", "gaussian_fit", "neighbors_from_pairs",
           "neighbors_within", "non_gaussian", "open_trajectory"]


def analyze(source, *, neighbors=None, cutoff=None, pairs="consecutive", reference=0, frames="all", t_a=None,
            t_b=None, correlation="fft", grid_spacing=0.125, bin_width=0.25, r_direct=4.0, r_max=None,
            pdf_bins=60, tensors=True, output=None, format="auto", length_scale=1.0, time_per_step=0.0,
            quat_columns=None):
    """The whole ``creepkit-analyze`` on a trajectory, with the same options and the same numbers.

    source: a path (creepkit or foreign H5MD, LAMMPS dump), a Trajectory from open_trajectory(), or an
    MDAnalysis Universe (or any object with its ``trajectory``, ``atoms.positions``, ``atoms.ids`` and
    ``ts.dimensions``; see UniverseFrames). neighbors: "contacts" (the contacts stored at t_a) or "cutoff"
    (every grain within ``cutoff`` d_p at t_a); default: "cutoff" when a cutoff is given. t_a with t_b (a
    list of times) selects explicit pairs; otherwise ``pairs`` ("consecutive" | "reference") over
    ``frames`` ("all" | "log" | "uniform" | "requested"). r_max None: the smallest w_min/2 over the pairs.
    output: also write the HDF5 result file of docs/analysis-output.md there.

    Returns a dict of the result groups, each a dict of arrays named as the file's datasets: "grains"
    ([P][N], F and strain [P][N][3][3]), "pairs" and "stats" ([P]), "correlation" ([P][B], or None with
    correlation="none"), "macro" ([F]); and "warnings", "mean_invalid".
    """
    if neighbors is None:
        neighbors = "contacts" if cutoff is None else "cutoff"
    if isinstance(source, (str, os.PathLike)):
        input_name = os.fspath(source)
        source = open_trajectory(source, format, length_scale=length_scale, time_per_step=time_per_step,
                                 quat_columns=quat_columns)
    elif isinstance(source, Trajectory):
        input_name = os.fspath(source.path)
    else:
        input_name = "MDAnalysis Universe"
        if not isinstance(source, UniverseFrames):
            source = UniverseFrames(source, length_scale=length_scale, time_per_step=time_per_step)
    return _analyze(source, input_name, neighbors, 0.0 if cutoff is None else float(cutoff), pairs, int(reference),
                    frames, None if t_a is None else float(t_a), [] if t_b is None else [float(t) for t in t_b],
                    correlation, float(grid_spacing), float(bin_width), float(r_direct),
                    0.0 if r_max is None else float(r_max), int(pdf_bins), bool(tensors),
                    None if output is None else os.fspath(output))
