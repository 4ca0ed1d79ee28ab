"""Shared helpers of the creepkit figure scripts (scripts/plots/fig*.py).

Loading: creepkit-analyze result files (layout: docs/analysis-output.md) or the directory of their CSV tables
(analysis_tables.py: what the tables hold and lack), creepkit-fit JSON files
(docs/fit-and-export.md) and creepkit H5MD trajectories (docs/file-format.md). Every loader turns a missing
file, dataset or key into `PlotError` with one line naming the file and the dataset; `run()` prints it as
`<script>: error: <message>` and exits with status 1.

Conventions (docs/model.md): strain tension-positive (eps_xx < 0 = shortened along x), stress
compressive-positive, lengths in d_p, times in t_0 (for foreign trajectories: the file's units times the
creepkit-analyze scale options), creep law of the paper's Eq. 3 with the natural log.

Run the scripts with Debian's /usr/bin/python3 (numpy, h5py, matplotlib); pyenv's python3 has no h5py.
"""
import argparse
import json
import math
import os
import sys

# Reading a trajectory that creepkit-creep still has open needs HDF5 file locking off (docs/file-format.md);
# the scripts only read.
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")

import numpy as np  # noqa: E402


class _Lazy:
    """A module imported on first use: matplotlib (Agg backend) and h5py take ~0.6 s to import, so --help
    and usage errors answer without them."""

    def __init__(self, load):
        self._load = load
        self._module = None

    def __getattr__(self, name):
        if self._module is None:
            self._module = self._load()
        return getattr(self._module, name)


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot
    return matplotlib.pyplot


def _h5py():
    import h5py as module
    return module


plt = _Lazy(_pyplot)  # the scripts use `from creepkit_plot import plt`
h5py = _Lazy(_h5py)

# Frame-kind bits of /macro/kind (core::FrameKind).
KIND_START, KIND_LOG, KIND_UNIFORM, KIND_REQUESTED = 1, 2, 4, 8


class PlotError(Exception):
    """A user error (missing file, dataset, key, bad option): reported in one line, exit status 1."""


# ----------------------------------------------------------------------------------------------- output

def style():
    """The common look of every figure (paper-like: serif labels, inward ticks)."""
    plt.rcParams.update({
        "figure.figsize": (5.0, 3.8),
        "font.size": 10,
        "axes.labelsize": 11,
        "legend.fontsize": 8,
        "legend.frameon": False,
        "xtick.direction": "in",
        "ytick.direction": "in",
        "xtick.top": True,
        "ytick.right": True,
        "lines.markersize": 3.5,
        "savefig.dpi": 150,
        "savefig.bbox": "tight",
        "pdf.fonttype": 42,
    })


def save(fig, prefix, name):
    """Writes PREFIX.png and PREFIX.pdf (creating the directory) and prints both paths. The PDF carries no
    creation date, so that the same data give the same bytes."""
    d = os.path.dirname(os.path.abspath(prefix))
    os.makedirs(d, exist_ok=True)
    paths = []
    for ext in ("png", "pdf"):
        path = f"{prefix}.{ext}"
        fig.savefig(path, **({"metadata": {"CreationDate": None}} if ext == "pdf" else {}))
        paths.append(path)
    print(f"{name}: wrote {paths[0]} and {paths[1]}")
    return paths


TABLES_NOTE = ("An ANALYSIS.h5 may also be given as the directory of its CSV tables (creepkit-analyze --csv, plain or\n"
               "gzipped): the same numbers, without the per-grain data, frame kinds and attributes.")


def parser(description, needs, epilog=None):
    """An argparse parser whose description says which files the figure needs; adds --out."""
    p = argparse.ArgumentParser(
        description=description + "\n\nNeeds:\n" + needs + "\n" + TABLES_NOTE,
        epilog=epilog,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, metavar="PREFIX",
                   help="output prefix: writes PREFIX.png and PREFIX.pdf")
    return p


def run(main, argv=None):
    """Calls main(argv); a PlotError becomes one line on stderr and exit status 1."""
    name = os.path.splitext(os.path.basename(sys.argv[0]))[0] or "plot"
    try:
        main(argv)
    except PlotError as e:
        print(f"{name}: error: {e}", file=sys.stderr)
        sys.exit(1)


# ----------------------------------------------------------------------------------------------- labels

def sci(x, digits=2):
    """Compact LaTeX scientific notation: 4e-07 -> '4\\times10^{-7}' (for math-mode labels)."""
    if x is None or not np.isfinite(x):
        return "?"
    if x == 0:
        return "0"
    e = int(math.floor(math.log10(abs(x))))
    m = x / 10 ** e
    ms = f"{m:.{digits}g}"
    if ms == "10":
        ms, e = "1", e + 1
    if e == 0:
        return ms
    return (ms + r"\times" if ms != "1" else "") + f"10^{{{e}}}"


def sigma_label(sigma_ext):
    return rf"$\sigma_{{ext}} = {sci(sigma_ext)}$"


def pressure_label(pressure):
    return rf"$P = {sci(pressure)}$"


# ----------------------------------------------------------------------------------------------- HDF5

def open_h5(path):
    if not os.path.isfile(path):
        raise PlotError(f"{path}: no such file")
    try:
        return h5py.File(path, "r")
    except OSError as e:
        raise PlotError(f"{path}: not a readable HDF5 file ({e})") from None


def read(f, name):
    """The dataset `name` of the open file f as a numpy array (scalar strings as str)."""
    if name not in f:
        raise PlotError(f"{f.filename}: missing dataset /{name.lstrip('/')}")
    obj = f[name]
    if not isinstance(obj, h5py.Dataset):
        raise PlotError(f"{f.filename}: /{name.lstrip('/')} is not a dataset")
    v = obj[()]
    if isinstance(v, bytes):
        v = v.decode("utf-8")
    return v


def read_json_dataset(f, name):
    """A scalar string dataset holding JSON (e.g. /parameters/analysis), or None if absent/unparsable."""
    if name not in f:
        return None
    try:
        v = read(f, name)
        return json.loads(v) if isinstance(v, str) else None
    except (ValueError, PlotError):
        return None


class Analysis:
    """One creepkit-analyze result file, opened lazily: `a.get('stats/alpha_eps_xx')`."""

    def __init__(self, path):
        self.path = path
        self._f = open_h5(path)
        self._cache = {}
        self.parameters = read_json_dataset(self._f, "parameters/analysis") or {}
        self.trajectory_parameters = read_json_dataset(self._f, "parameters/trajectory") or {}

    def close(self):
        self._f.close()

    def has(self, name):
        return name in self._f

    def get(self, name):
        if name not in self._cache:
            self._cache[name] = read(self._f, name)
        return self._cache[name]

    def attr(self, group, key, default=None):
        if group in self._f and key in self._f[group].attrs:
            return self._f[group].attrs[key]
        return default

    # Run parameters from the trajectory's /parameters (creepkit-creep writes them under "creep").
    def sigma_ext(self):
        c = self.trajectory_parameters.get("creep", {})
        v = c.get("sigma_ext", self.trajectory_parameters.get("sigma_ext"))
        return float(v) if isinstance(v, (int, float)) else None

    def pressure(self):
        c = self.trajectory_parameters.get("creep", {})
        v = c.get("pressure", self.trajectory_parameters.get("pressure"))
        return float(v) if isinstance(v, (int, float)) else None

    def pairs_mode(self):
        return self.parameters.get("pairs")

    def delta_t(self):
        return self.get("pairs/t_b") - self.get("pairs/t_a")


def open_analysis(path):
    """Analysis of an HDF5 file, or TableAnalysis of a directory of its CSV tables (creepkit-analyze --csv)."""
    if os.path.isdir(path):
        from analysis_tables import TableAnalysis, TableError
        try:
            return TableAnalysis(path)
        except TableError as e:
            raise PlotError(str(e)) from None
    return Analysis(path)


def open_analyses(paths):
    return [open_analysis(p) for p in paths]


# ----------------------------------------------------------------------------------------------- fit JSON

def load_fit(path):
    """The creepkit-fit JSON as a dict; checks the top-level "runs" list."""
    if not os.path.isfile(path):
        raise PlotError(f"{path}: no such file")
    try:
        with open(path, "r", encoding="utf-8") as fh:
            d = json.load(fh)
    except ValueError as e:
        raise PlotError(f"{path}: not valid JSON ({e})") from None
    if not isinstance(d, dict) or not isinstance(d.get("runs"), list):
        raise PlotError(f"{path}: missing key \"runs\" "
                        "(a creepkit-fit JSON has {\"runs\": [...], \"groups\": [...]})")
    d["_path"] = path
    return d


def load_fits(paths):
    """One creepkit-fit JSON, or several (one per group, each fitted in its own tau_1) read as one: their
    "runs" lists joined in order. A run is looked up in the joined list."""
    if isinstance(paths, str):
        return load_fit(paths)
    fits = [load_fit(p) for p in paths]
    return {"runs": [r for f in fits for r in f["runs"]], "_path": ", ".join(paths)}


def fit_run(fit, analysis_path):
    """The entry of fit["runs"] whose "input" is the analysis file: same string, same real path, or (if
    unique) the same base name; for a directory of tables RUN/NAME_csv, the unique input RUN/NAME.h5 of the
    same run name. None if there is none."""
    if fit is None:
        return None
    runs = fit["runs"]
    for r in runs:
        if r.get("input") == analysis_path:
            return r
    real = os.path.realpath(analysis_path)
    base = os.path.dirname(os.path.abspath(fit["_path"]))
    for r in runs:
        inp = r.get("input")
        if isinstance(inp, str) and (os.path.realpath(inp) == real
                                     or os.path.realpath(os.path.join(base, inp)) == real):
            return r
    if os.path.isdir(analysis_path):
        # the tables of GROUP/RUN/uniform.h5 are GROUP/RUN/uniform_csv (creepkit-study's layout); fit batches may
        # repeat a run with the same entry
        run, table = os.path.split(os.path.abspath(analysis_path))
        key = (os.path.basename(os.path.dirname(run)), os.path.basename(run), table)
        same = [r for r in runs if isinstance(r.get("input"), str)
                and (os.path.basename(os.path.dirname(os.path.dirname(r["input"]))),
                     os.path.basename(os.path.dirname(r["input"])),
                     os.path.splitext(os.path.basename(r["input"]))[0] + "_csv") == key]
        distinct = {json.dumps({k: v for k, v in r.items() if k != "input"}, sort_keys=True) for r in same}
        return same[0] if len(distinct) == 1 else None
    else:
        same = [r for r in runs if isinstance(r.get("input"), str)
                and os.path.basename(r["input"]) == os.path.basename(analysis_path)]
    return same[0] if len(same) == 1 else None


def need_key(d, keys, where):
    """d[k0][k1]... as float, or PlotError naming the JSON path."""
    v = d
    for k in keys:
        if not isinstance(v, dict) or k not in v:
            raise PlotError(f"{where}: missing key \"{'.'.join(keys)}\"")
        v = v[k]
    return v


def creep_law(t, gamma_0, tau_1, gamma_1, tau_2):
    """Seed Eq. 3: gamma(t) = gamma_0 (1 - exp(-t/tau_1)) + gamma_1 ln(t/tau_2 + 1) (natural log)."""
    t = np.asarray(t, dtype=float)
    return gamma_0 * (1.0 - np.exp(-t / tau_1)) + gamma_1 * np.log(t / tau_2 + 1.0)


def creep_params(run, where):
    """The four Eq. 3 parameters of a fit entry, or None if creepkit-fit wrote null (JSON has no NaN) or a
    non-positive value for any of them. A missing key is a PlotError."""
    law = need_key(run, ["creep_law"], where)
    if law is None:
        return None
    out = {}
    for k in ("gamma_0", "tau_1", "gamma_1", "tau_2"):
        v = need_key(law, [k], where + " creep_law")
        if not isinstance(v, (int, float)) or not np.isfinite(v) or v <= 0:
            return None
        out[k] = float(v)
    return out


def warn(msg):
    name = os.path.splitext(os.path.basename(sys.argv[0]))[0] or "plot"
    print(f"{name}: warning: {msg}", file=sys.stderr)


class RunInfo:
    """What a figure needs to know about one run: sigma_ext, P, tau_1 (t_0) and its fit entry."""

    def __init__(self, analysis, fit=None, tau1=None, sigma_ext=None):
        self.analysis = analysis
        self.fit = fit_run(fit, analysis.path)
        self.sigma_ext = sigma_ext
        if self.sigma_ext is None and self.fit is not None and isinstance(self.fit.get("sigma_ext"), (int, float)):
            self.sigma_ext = float(self.fit["sigma_ext"])
        if self.sigma_ext is None:
            self.sigma_ext = analysis.sigma_ext()
        self.pressure = None
        if self.fit is not None and isinstance(self.fit.get("pressure"), (int, float)):
            self.pressure = float(self.fit["pressure"])
        if self.pressure is None:
            self.pressure = analysis.pressure()
        self.tau1 = tau1
        if self.tau1 is None and self.fit is not None:
            law = self.fit.get("creep_law") or {}
            if isinstance(law.get("tau_1"), (int, float)) and law["tau_1"] > 0:
                self.tau1 = float(law["tau_1"])

    def label(self):
        return sigma_label(self.sigma_ext) if self.sigma_ext is not None else os.path.basename(self.analysis.path)


def run_infos(paths, fit_path=None, tau1=None, sigma_ext=None, need_tau1=False, need_fit=False):
    """RunInfo for each analysis file. fit_path: one creepkit-fit JSON or a list of them (load_fits).
    sigma_ext: optional list (one per file) overriding the files'."""
    fit = load_fits(fit_path) if fit_path else None
    fit_path = fit["_path"] if fit else fit_path
    if sigma_ext is not None and len(sigma_ext) != len(paths):
        raise PlotError(f"--sigma-ext has {len(sigma_ext)} values for {len(paths)} analysis files")
    infos = []
    for k, p in enumerate(paths):
        a = open_analysis(p)
        ri = RunInfo(a, fit, tau1, None if sigma_ext is None else sigma_ext[k])
        if need_fit and ri.fit is None:
            raise PlotError(f"{fit_path}: no run with \"input\" = {p}")
        if need_tau1 and ri.tau1 is None:
            raise PlotError(f"{p}: tau_1 unknown (give --fit FIT.json with this file as a run's \"input\", or --tau1)")
        infos.append(ri)
    return infos


def float_list(s):
    try:
        return [float(x) for x in s.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a comma-separated list of numbers: {s}") from None


def int_list(s):
    try:
        return [int(x) for x in s.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a comma-separated list of integers: {s}") from None


def time_axis(tau1):
    """(scale, label) for a time axis: t/tau_1 if tau_1 is known, else t in t_0."""
    if tau1:
        return 1.0 / tau1, r"$t/\tau_1$"
    return 1.0, r"$t$ [$t_0$]"


# ----------------------------------------------------------------------------------------------- intervals

def choose_intervals(analysis, show=None, tau1=None, delta_t=(10.0, 40.0, 80.0), t_a=20.0):
    """Indices of the pairs drawn as "the three intervals" of Fig. 2.

    show: explicit pair indices. Otherwise, with tau_1 known: the pair nearest to (t_a, t_a + dt) for each
    dt in delta_t (all in tau_1); without tau_1: every pair if there are <= 3, else first, middle, last."""
    ta = analysis.get("pairs/t_a")
    tb = analysis.get("pairs/t_b")
    n = len(tb)
    if n == 0:
        raise PlotError(f"{analysis.path}: no frame pairs in /pairs/t_b")
    if show:
        for k in show:
            if not 0 <= k < n:
                raise PlotError(f"--show {k}: {analysis.path} has pairs 0..{n - 1}")
        return list(show)
    if tau1:
        out = []
        for dt in delta_t:
            d = np.abs(ta / tau1 - t_a) + np.abs(tb / tau1 - (t_a + dt))
            k = int(np.argmin(d))
            if k not in out:
                out.append(k)
        return out
    if n <= 3:
        return list(range(n))
    return [0, n // 2, n - 1]


def interval_label(analysis, k, tau1):
    ta = analysis.get("pairs/t_a")[k]
    tb = analysis.get("pairs/t_b")[k]
    if tau1:
        return rf"$\Delta t = {(tb - ta) / tau1:.3g}\,\tau_1$"
    return rf"$\Delta t = {tb - ta:.3g}\,t_0$"


def inset_series(analysis, inset_path, name, ref_t_a):
    """(dt, values) for an inset against Delta t: every pair of `inset_path` (or of the main file) that
    starts at the same t_a as the drawn intervals, sorted by dt."""
    src = open_analysis(inset_path) if inset_path else analysis
    ta = src.get("pairs/t_a")
    tb = src.get("pairs/t_b")
    v = src.get(name)
    sel = np.isclose(ta, ref_t_a, rtol=1e-9, atol=0.0) if ref_t_a is not None else np.ones(len(ta), bool)
    if not np.any(sel):
        sel = np.ones(len(ta), bool)
    dt = (tb - ta)[sel]
    v = v[sel]
    o = np.argsort(dt)
    return dt[o], v[o]


# ----------------------------------------------------------------------------------------------- trajectory

def trajectory_positions(path, frame):
    """(ids, positions r [N][3] in the simulation frame, h [3][3] columns = lattice vectors) of one frame
    of an H5MD trajectory. creepkit files: r = Q r_file with Q = /creepkit/frames/rotation[frame] and
    h = /creepkit/frames/h[frame]; other H5MD files: as stored, h = box/edges rows transposed."""
    if os.path.isfile(path) and not h5py.is_hdf5(path):
        raise PlotError(f"{path}: not an HDF5 file (the maps need the H5MD trajectory; LAMMPS dumps are not read)")
    f = open_h5(path)
    with f:
        if "particles" not in f or len(f["particles"]) == 0:
            raise PlotError(f"{path}: missing group /particles")
        groups = sorted(f["particles"].keys())
        g = "particles/" + groups[0]
        pos = f"{g}/position/value"
        if pos not in f:
            raise PlotError(f"{path}: missing dataset /{pos}")
        nf = f[pos].shape[0]
        if not 0 <= frame < nf:
            raise PlotError(f"{path}: /{pos} has frames 0..{nf - 1}, frame {frame} asked")
        r = np.asarray(f[pos][frame], dtype=float)
        idp = f"{g}/id/value"
        if idp in f:
            ids = f[idp][frame] if f[idp].ndim == 2 else f[idp][()]
        else:
            ids = np.arange(1, r.shape[0] + 1)
        if "creepkit/frames/h" in f and "creepkit/frames/rotation" in f:
            h = np.asarray(f["creepkit/frames/h"][frame], dtype=float)
            Q = np.asarray(f["creepkit/frames/rotation"][frame], dtype=float)
            r = r @ Q.T
        else:
            e = f"{g}/box/edges/value"
            if e in f:
                edges = np.asarray(f[e][frame] if f[e].ndim == 3 else f[e][()], dtype=float)
            elif f"{g}/box/edges" in f and isinstance(f[f"{g}/box/edges"], h5py.Dataset):
                edges = np.asarray(f[f"{g}/box/edges"][()], dtype=float)
            else:
                raise PlotError(f"{path}: missing dataset /{e}")
            if edges.ndim == 1:
                edges = np.diag(edges)
            h = edges.T
    return np.asarray(ids, dtype=np.int64), r, h


def wrap(r, h):
    """Positions wrapped into the cell [0,1)^3 in lattice coordinates."""
    s = np.linalg.solve(h, r.T).T
    s -= np.floor(s)
    return s @ h.T


# ----------------------------------------------------------------------------------------------- layout

CORNERS = {"upper left": (0.0, 1.0), "upper right": (1.0, 1.0), "lower left": (0.0, 0.0), "lower right": (1.0, 0.0)}


def _axes_points(ax):
    """Every drawn line of ax, densely resampled, in axes coordinates (so corners can be judged empty)."""
    ax.get_xlim(), ax.get_ylim()  # brings the autoscaled view limits up to date
    to_axes = ax.transData + ax.transAxes.inverted()
    pts = []
    for ln in ax.get_lines():
        if ln.get_transform() != ax.transData:  # axhline, axvline: not data
            continue
        x, y = np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float)
        ok = np.isfinite(x) & np.isfinite(y)
        if ax.get_xscale() == "log":
            ok &= x > 0
        if ax.get_yscale() == "log":
            ok &= y > 0
        if not np.any(ok):
            continue
        p = to_axes.transform(np.c_[x[ok], y[ok]])
        if len(p) > 1 and ln.get_linestyle() not in ("None", "", " "):
            u = np.linspace(0.0, 1.0, 12)[:-1]
            seg = p[:-1, None, :] + u[None, :, None] * (p[1:, None, :] - p[:-1, None, :])
            p = np.r_[seg.reshape(-1, 2), p[-1:]]
        pts.append(p)
    return np.concatenate(pts) if pts else np.zeros((0, 2))


def _corner_box(corner, w, h, pad=0.03):
    cx, cy = CORNERS[corner]
    x0 = pad if cx == 0.0 else 1.0 - pad - w
    y0 = pad if cy == 0.0 else 1.0 - pad - h
    return x0, y0


def emptiest_corners(ax, w, h, exclude=()):
    """Corners of ax sorted by how many drawn points fall in a w x h box (axes fractions) there."""
    p = _axes_points(ax)
    score = {}
    for c in CORNERS:
        if c in exclude:
            continue
        x0, y0 = _corner_box(c, w, h)
        score[c] = int(np.sum((p[:, 0] >= x0) & (p[:, 0] <= x0 + w) & (p[:, 1] >= y0) & (p[:, 1] <= y0 + h)))
    return sorted(score, key=lambda c: (score[c], list(CORNERS).index(c)))


def inset_in_empty_corner(ax, w=0.38, h=0.36, margin=(0.08, 0.09)):
    """An inset axes (w x h axes fractions) in the corner of ax with the fewest drawn points; call after the
    main data, scales and limits are set. Returns (inset, corner). margin leaves room for its tick labels.
    legend_best(ax) then keeps the legend off the inset."""
    corner = emptiest_corners(ax, w + margin[0], h + margin[1])[0]
    x0, y0 = _corner_box(corner, w + margin[0], h + margin[1])
    ax._creepkit_keepout = (x0, y0, x0 + w + margin[0], y0 + h + margin[1])
    return ax.inset_axes([x0 + margin[0], y0 + margin[1], w, h]), corner


LEGEND_LOCS = ["upper left", "upper right", "lower left", "lower right", "upper center", "lower center",
               "center left", "center right"]


def legend_best(ax, **kw):
    """The legend of ax at the standard location that covers no drawn point and does not overlap an inset
    placed by inset_in_empty_corner; if every location inside covers some curve, outside the axes on the
    right (figure.tight_layout() then makes room for it)."""
    p = _axes_points(ax)
    keep = getattr(ax, "_creepkit_keepout", None)
    renderer = ax.figure.canvas.get_renderer()
    to_axes = ax.transAxes.inverted()
    best = None
    for loc in LEGEND_LOCS:
        leg = ax.legend(loc=loc, **kw)
        (x0, y0), (x1, y1) = to_axes.transform(leg.get_window_extent(renderer).get_points())
        n = int(np.sum((p[:, 0] >= x0) & (p[:, 0] <= x1) & (p[:, 1] >= y0) & (p[:, 1] <= y1)))
        hit = keep is not None and not (x1 <= keep[0] or x0 >= keep[2] or y1 <= keep[1] or y0 >= keep[3])
        score = (hit, n)
        if best is None or score < best[0]:
            best = (score, loc)
    if best[0][0] or best[0][1] > 0:
        return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, **kw)
    return ax.legend(loc=best[1], **kw)


def sci_ticks(ax, axis="y", fontsize=None):
    """Scientific tick labels (x10^n offset) on a linear axis."""
    if (ax.get_yscale() if axis == "y" else ax.get_xscale()) == "linear":
        ax.ticklabel_format(axis=axis, style="sci", scilimits=(-2, 3), useMathText=True)
        if fontsize:
            (ax.yaxis if axis == "y" else ax.xaxis).get_offset_text().set_fontsize(fontsize)


def no_minor_labels(ax):
    """No labels on minor ticks (small log insets spanning less than a decade would print 2x10^1, 3x10^1...)."""
    from matplotlib.ticker import NullFormatter
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.yaxis.set_minor_formatter(NullFormatter())


def colours_by_sigma(infos):
    """(colour, label or None) per run: runs with the same sigma_ext (seeds, packings) share a colour and one
    legend entry; runs without a known sigma_ext get their own colour and their file name."""
    keys = []
    for ri in infos:
        key = ri.sigma_ext if ri.sigma_ext is not None else ri.analysis.path
        if not any(k == key or (isinstance(k, float) and isinstance(key, float) and np.isclose(k, key, rtol=1e-9))
                   for k in keys):
            keys.append(key)
    out, seen = [], set()
    for ri in infos:
        key = ri.sigma_ext if ri.sigma_ext is not None else ri.analysis.path
        idx = next(i for i, k in enumerate(keys)
                   if k == key or (isinstance(k, float) and isinstance(key, float) and np.isclose(k, key, rtol=1e-9)))
        out.append((f"C{idx % 10}", None if idx in seen else ri.label()))
        seen.add(idx)
    return out
