"""A creepkit-analyze result read from its CSV tables instead of its HDF5 file.

`creepkit-analyze … --csv DIR` writes DIR/macro.csv, pairs.csv, and (where the analysis made them) pdf.csv
and correlation.csv (docs/analysis-output.md); scripts/collect_results.sh keeps them gzipped. They hold
every per-pair and macroscopic number of the HDF5 file exactly (the shortest decimal that reads back as the
same double), so a figure drawn from them is the figure of the HDF5 file. TableAnalysis answers the same dataset names as the HDF5 Analysis of
creepkit_plot.py. Not in the tables: the per-grain datasets (/grains/*: Fig. 2a needs the HDF5 file), the
frame kinds (/macro/kind), the attributes and the analysis options; of the attributes, /correlation's w_min_half is
the smallest of pairs.csv's w_min_half column, where creepkit-analyze wrote one.

sigma_ext and P come from the run's creep stamp and group's tau1.json where the directory sits in a
collected results directory (RESULTS/GROUP/RUN/DIR, stamps in RESULTS/state/GROUP.RUN.creep.json);
otherwise from a creepkit-fit entry or the command line, as for any analysis.
"""
import csv
import gzip
import json
import os
import shlex

import numpy as np

# /macro/strain from the six independent components of macro.csv (symmetric tensor, row-major).
STRAIN = (("E_xx", "E_xy", "E_xz"), ("E_xy", "E_yy", "E_yz"), ("E_xz", "E_yz", "E_zz"))
INT_COLUMNS = {"frame", "step", "frame_a", "frame_b", "n_invalid", "xi_flag", "pair"}


class TableError(Exception):
    """A missing table or column, named with its file."""


def read_csv(path):
    """{column: array} of DIR/NAME.csv or its .gz; None when neither exists."""
    for p, opener in ((path, open), (path + ".gz", gzip.open)):
        if os.path.exists(p):
            with opener(p, "rt", newline="") as f:
                r = csv.reader(f)
                head = next(r, None)
                if head is None:
                    raise TableError(f"{p}: empty table (no header)")
                rows = [row for row in r if row]
            bad = [k for k, row in enumerate(rows) if len(row) != len(head)]
            if bad:
                raise TableError(f"{p}: row {bad[0] + 2} has {len(rows[bad[0]])} fields, the header {len(head)}")
            try:
                a = np.array(rows, dtype=float).reshape(len(rows), len(head))
            except ValueError as e:
                raise TableError(f"{p}: not a numeric table ({e})") from None
            return {"_path": p, **{h: a[:, k] for k, h in enumerate(head)}}
    return None


def w_min_half(pairs):
    """/correlation's w_min_half from a pairs.csv table: the smallest of its w_min_half column (each pair's
    w_min(t_a)/2); None for tables written before creepkit-analyze wrote that column."""
    return float(np.min(pairs["w_min_half"])) if "w_min_half" in pairs else None


class TableAnalysis:
    """One analysis directory of CSV tables, with the interface of creepkit_plot.Analysis."""

    def __init__(self, path):
        self.path = path
        self._t = {name: read_csv(os.path.join(path, name + ".csv"))
                   for name in ("macro", "pairs", "pdf", "correlation")}
        if self._t["macro"] is None and self._t["pairs"] is None:
            raise TableError(f"{path}: neither macro.csv nor pairs.csv (plain or .gz): not a creepkit-analyze "
                             "--csv directory")
        self.parameters = {}
        self.trajectory_parameters = self._run_parameters()
        self._cache = {}

    def _run_parameters(self):
        """sigma_ext and pressure of a run in a collected results directory (RESULTS/GROUP/RUN/DIR)."""
        run_dir = os.path.dirname(os.path.abspath(self.path))
        group_dir = os.path.dirname(run_dir)
        results = os.path.dirname(group_dir)
        out = {}
        stamp = os.path.join(results, "state", f"{os.path.basename(group_dir)}.{os.path.basename(run_dir)}.creep.json")
        if os.path.exists(stamp):
            with open(stamp) as f:
                argv = shlex.split(json.load(f).get("command", ""))
            if "--sigma-ext" in argv[:-1]:
                out["sigma_ext"] = float(argv[argv.index("--sigma-ext") + 1])
        tau1 = os.path.join(group_dir, "tau1.json")
        if os.path.exists(tau1):
            with open(tau1) as f:
                p = json.load(f).get("pressure")
            if isinstance(p, (int, float)):
                out["pressure"] = float(p)
        return out

    def close(self):
        pass

    def _column(self, table, col):
        t = self._t[table]
        if t is None:
            raise TableError(f"{os.path.join(self.path, table + '.csv')}: no such file (nor .gz)")
        if col not in t:
            raise TableError(f"{t['_path']}: no column {col}")
        v = t[col]
        return v.astype(np.int64) if col in INT_COLUMNS else v

    def _pairs_matrix(self, table, prefix):
        n = len(self._column("pairs", "t_b"))
        return np.array([self._column(table, f"{prefix}{k}") for k in range(n)])

    def _pdf(self, what):
        pair = self._column("pdf", "pair")
        n = len(self._column("pairs", "t_b"))
        rows = [np.flatnonzero(pair == k) for k in range(n)]
        if len({len(r) for r in rows}) != 1:
            raise TableError(f"{self._t['pdf']['_path']}: the pairs have different numbers of bins")
        if what == "density":
            return np.array([self._column("pdf", "density")[r] for r in rows])
        lo, hi = self._column("pdf", "bin_lo"), self._column("pdf", "bin_hi")
        return np.array([np.append(lo[r], hi[r][-1]) for r in rows])

    def _lookup(self, name):
        group, _, key = name.strip("/").partition("/")
        if group == "macro":
            if key == "strain":
                return np.stack([np.stack([self._column("macro", c) for c in row], axis=-1) for row in STRAIN],
                                axis=-2)
            return self._column("macro", key)
        if group == "pairs":
            return self._column("pairs", key)
        if group == "stats":
            if key in ("pdf", "pdf_edges"):
                return self._pdf("density" if key == "pdf" else "edges")
            v = self._column("pairs", key)
            if key == "S" and not np.isfinite(v).any():
                # the HDF5 file has no /stats/S unless the pairs are uniformly spaced and consecutive
                raise TableError(f"{self._t['pairs']['_path']}: S is nan for every pair (S needs uniformly spaced "
                                 "consecutive pairs; the HDF5 file has no /stats/S then)")
            return v
        if group == "correlation":
            if key == "r":
                return self._column("correlation", "r")
            if key in ("C", "pair_count"):
                return self._pairs_matrix("correlation", "C_pair" if key == "C" else "pair_count_pair")
            return self._column("pairs", key)
        raise TableError(f"{self.path}: /{name.strip('/')} is not in the CSV tables (per-grain data and the "
                         "frame kinds are in the HDF5 file only)")

    def has(self, name):
        try:
            self.get(name)
            return True
        except TableError:
            return False

    def get(self, name):
        if name not in self._cache:
            self._cache[name] = self._lookup(name)
        return self._cache[name]

    def attr(self, group, key, default=None):
        if (group, key) == ("correlation", "w_min_half") and self._t["correlation"] is not None:
            v = w_min_half(self._t["pairs"])
            return default if v is None else v
        return default

    def sigma_ext(self):
        return self.trajectory_parameters.get("sigma_ext")

    def pressure(self):
        return self.trajectory_parameters.get("pressure")

    def pairs_mode(self):
        return None

    def delta_t(self):
        return self.get("pairs/t_b") - self.get("pairs/t_a")
