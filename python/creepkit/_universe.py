"""Frames of an MDAnalysis Universe for creepkit.analyze(), by MDAnalysis's documented attributes only
(duck typing: MDAnalysis itself is not imported): ``u.trajectory`` (len, iteration, indexing that sets the
current ``ts``), ``u.atoms.positions`` (N, 3), ``u.atoms.ids``, ``ts.dimensions``
([lx, ly, lz, alpha, beta, gamma]), ``ts.time``, ``ts.frame`` and ``ts.data["step"]`` where the reader
stores it.
"""
import numpy as np

from ._creepkit import Box, Frame


class UniverseFrames:
    """A Universe's frames as creepkit Frames: positions and box as MDAnalysis gives them (float32, box
    from ts.dimensions, MDAnalysis's triclinic convention), times ts.time (or step x time_per_step when it
    is > 0), ids u.atoms.ids, no image counters (creepkit unwraps consecutive frames by the minimum image,
    as its own readers do for files without counters) and no contacts."""

    has_contacts = False

    def __init__(self, universe, *, length_scale=1.0, time_per_step=0.0):
        self.universe = universe
        self.length_scale = float(length_scale)
        self.time_per_step = float(time_per_step)
        self.ids = np.asarray(universe.atoms.ids, dtype=np.int64)
        self.times, self.steps = [], []
        for ts in universe.trajectory:
            step = int(getattr(ts, "data", {}).get("step", ts.frame))
            self.steps.append(step)
            self.times.append(step * self.time_per_step if self.time_per_step > 0 else float(ts.time))

    def __len__(self):
        return len(self.times)

    def __getitem__(self, k):
        if not -len(self) <= k < len(self):
            raise IndexError(f"frame {k} of a Universe of {len(self)} frames")
        ts = self.universe.trajectory[k]
        dims = np.asarray(ts.dimensions, dtype=np.float64).copy()
        dims[:3] *= self.length_scale
        box = Box.from_dimensions(dims)
        positions = np.asarray(self.universe.atoms.positions, dtype=np.float64) * self.length_scale
        return Frame(box, positions, ids=self.ids, time=self.times[k], step=self.steps[k])
