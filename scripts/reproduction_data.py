"""Where the numbers of scripts/reproduction_checks.py come from.

Two layouts hold the same numbers:

- a creepkit-study output directory: OUTDIR/summary.json (one row per run), and per run the HDF5 files
  uniform.h5, log.h5, intervals.h5 and traj.h5 (docs/study.md);
- a collected results directory (scripts/collect_results.sh), which keeps what git can hold: per run the
  gzipped CSV tables uniform_csv/macro.csv, log_csv/pairs.csv, intervals_csv/{pairs,correlation}.csv,
  and every step's stamp in state/. There the rows are rebuilt from the creep stamps (command line, final
  time, cost) and the tables (gamma at the end), and the pairs behind each bin of C_gamma come from
  correlation.csv or, for runs analysed before creepkit-analyze wrote them, from pair_count/GROUP/RUN/.

The CSV tables hold every double exactly (the shortest decimal that reads back as it), so every number taken
from them equals the HDF5 value bit for bit. Two things are not in the tables. The contact network is in traj.h5 only: the collector
keeps the contact changes the checks report in RUN/contacts.json (`reproduction_data.py contacts RUN_DIR
TAU1`), and a run without one reports them as unavailable. The half cell width w_min/2 of the correlation
(an attribute of intervals.h5) is the smallest of pairs.csv's w_min_half column; tables written before
creepkit-analyze wrote that column lack it, and xi / (w_min/2) is NaN there. For each run the HDF5 file is
used where it exists.

Fits: GROUP/fit.json (the study's group fit) where it exists, else every GROUP/fit_partial*.json (creepkit-fit
over the runs finished at the time, in batches); entries are keyed by run name, and a run fitted in two
batches must have the same entry in both. With --tau1 given, a run's entry does not depend on the other runs
of its batch.
"""
import glob
import json
import math
import os
import shlex
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
import h5py  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "plots"))
from analysis_tables import read_csv, w_min_half  # noqa: E402  (the one reader of creepkit-analyze's CSV tables)

MACRO_KEYS = ("time", "gamma", "eps_v", "eps_xx", "eps_transverse")
CONTACT_TIMES = (1, 20, 100)  # [tau_1]: where the contact changes against t = 0 are counted


def load_json(path):
    with open(path) as f:
        return json.load(f)


def read_table(path):
    """A CSV table (plain, or `path`.gz) as {column: np.array}; OSError when neither exists."""
    t = read_csv(path)
    if t is None:
        raise OSError(f"{path}: no such file (nor {path}.gz)")
    return t


class Run:
    """One run of a study: its row and its numbers, read from HDF5 where present, else from the tables."""

    def __init__(self, outdir, group, row):
        self.row = row
        self.name = row["run"]
        self.kind = row["kind"]
        self.sigma = row.get("sigma_ext")
        self.packing = row.get("packing")
        self.group = group
        self.outdir = outdir
        self.dir = os.path.join(outdir, group, self.name)

    def _h5(self, name):
        p = os.path.join(self.dir, name)
        return p if os.path.exists(p) else None

    def macro(self):
        if getattr(self, "_macro", None) is not None:
            return self._macro
        p = self._h5("uniform.h5")
        if p:
            with h5py.File(p, "r") as f:
                cols = {k: f["macro/" + k][()] for k in MACRO_KEYS}
        else:
            t = read_table(os.path.join(self.dir, "uniform_csv", "macro.csv"))
            cols = {k: t[k] for k in MACRO_KEYS}
        order = np.argsort(cols["time"], kind="stable")
        self._macro = {k: v[order] for k, v in cols.items()}
        return self._macro

    def intervals(self):
        p = self._h5("intervals.h5")
        if p:
            with h5py.File(p, "r") as f:
                return {"t_a": f["pairs/t_a"][()], "t_b": f["pairs/t_b"][()], "std": f["stats/std_eps_xx"][()],
                        "alpha": f["stats/alpha_eps_xx"][()], "xi": f["correlation/xi"][()],
                        "xi_flag": f["correlation/xi_flag"][()], "r": f["correlation/r"][()],
                        "C": f["correlation/C"][()],
                        # the pairs behind each bin (files written before creepkit-analyze stored them: absent)
                        "pair_count": f["correlation/pair_count"][()] if "pair_count" in f["correlation"] else None,
                        "w_min_half": float(f["correlation"].attrs["w_min_half"])}
        d = os.path.join(self.dir, "intervals_csv")
        pairs = read_table(os.path.join(d, "pairs.csv"))
        corr = read_table(os.path.join(d, "correlation.csv"))
        n = len(pairs["t_b"])
        counts = corr if "pair_count_pair0" in corr else None
        if counts is None:
            q = os.path.join(self.outdir, "pair_count", self.group, self.name, "correlation.csv")
            if os.path.exists(q) or os.path.exists(q + ".gz"):
                counts = read_table(q)
        return {"t_a": pairs["t_a"], "t_b": pairs["t_b"], "std": pairs["std_eps_xx"],
                "alpha": pairs["alpha_eps_xx"], "xi": pairs["xi"], "xi_flag": pairs["xi_flag"].astype(int),
                "r": corr["r"], "C": np.array([corr[f"C_pair{k}"] for k in range(n)]),
                "pair_count": np.array([counts[f"pair_count_pair{k}"] for k in range(n)]) if counts else None,
                "w_min_half": float("nan") if (half := w_min_half(pairs)) is None else half}

    def rates(self):
        p = self._h5("log.h5")
        if p:
            with h5py.File(p, "r") as f:
                return {k: f[q][()] for k, q in (("t", "pairs/t_mid"), ("gamma", "stats/rate_gamma"),
                                                  ("D", "stats/rate_D"), ("R", "stats/rate_R"))}
        t = read_table(os.path.join(self.dir, "log_csv", "pairs.csv"))
        return {"t": t["t_mid"], "gamma": t["rate_gamma"], "D": t["rate_D"], "R": t["rate_R"]}

    def contact_changes(self, tau1, times=CONTACT_TIMES):
        """Contacts broken and made between t = 0 and t = x tau_1 (pairs of grain ids), and Z(t): from
        traj.h5, else from the RUN/contacts.json the collector wrote from it (for the same tau_1 and times)."""
        p = self._h5("traj.h5")
        if not p:
            q = os.path.join(self.dir, "contacts.json")
            if not os.path.exists(q):
                raise OSError(f"{os.path.join(self.dir, 'traj.h5')}: no such file, nor contacts.json beside it (a "
                              "collected results directory keeps the contact changes only where it has that file)")
            c = load_json(q)
            if c.get("tau1") != tau1 or c.get("times") != list(times):
                raise ValueError(f"{q}: written for tau1 = {c.get('tau1')} and times {c.get('times')}, "
                                 f"asked for tau1 = {tau1} and times {list(times)}")
            return c["changes"]
        with h5py.File(p, "r") as f:
            t = f["creepkit/frames/time"][()]
            off = f["creepkit/contacts/offset"][()]
            stored = f["creepkit/contacts/stored"][()]
            ids = f["particles/grains/id/value"]
            z = f["observables/z/value"][()]

            def pairs_at(k):
                if not stored[k]:
                    return None
                pr = f["creepkit/contacts/pairs"][off[k]:off[k + 1]]
                gid = ids[k]
                a, b = gid[pr[:, 0]], gid[pr[:, 1]]
                return set(zip(np.minimum(a, b).tolist(), np.maximum(a, b).tolist()))

            c0 = pairs_at(0)
            out = {"contacts_0": len(c0) if c0 is not None else None}
            for x in times:
                k = int(np.argmin(abs(t - x * tau1)))
                ck = pairs_at(k)
                if c0 is None or ck is None:
                    continue
                out[f"broken_0_{x:g}"] = len(c0 - ck)
                out[f"made_0_{x:g}"] = len(ck - c0)
                out[f"z_{x:g}"] = float(z[k])
            out["z_0"] = float(z[0])
            return out


def run_kind(name):
    for prefix, kind in (("control_", "control"), ("dtcheck_", "dt-check"), ("sens-", "sensitivity"),
                         ("pilot", "pilot")):
        if name.startswith(prefix):
            return kind
    return "main"


def packing_label(name, kind):
    """The packing label of a run name: what follows its sigma_ext label (docs/study.md, run names)."""
    parts = name.split("_")
    skip = {"main": 1, "control": 1, "dt-check": 2, "sensitivity": 2}.get(kind)
    return "_".join(parts[skip:]) if skip and len(parts) > skip else None


def option(argv, name):
    return argv[argv.index(name) + 1] if name in argv and argv.index(name) + 1 < len(argv) else None


def split_step(outdir, name):
    """(group, rest) of a stamp name GROUP.REST: the longest GROUP with a directory OUTDIR/GROUP (group and
    run names may both hold dots, e.g. sens-dc0.1_...); None if no directory matches."""
    parts = name.split(".")
    for k in range(len(parts) - 1, 0, -1):
        group = ".".join(parts[:k])
        if os.path.isdir(os.path.join(outdir, group)):
            return group, ".".join(parts[k:])
    return None


def analyses_of(kind):
    """The analyses creepkit-study runs for a run of this kind (the Delta t check and the pilot: uniform only)."""
    return ("uniform",) if kind in ("dt-check", "pilot") else ("uniform", "log", "intervals")


def run_status(outdir, group, run, kind, creep, duration):
    """"done" when the creep step reached its duration and every analysis of the run finished after it;
    "incomplete" otherwise (an analysis missing, or older than the creep step: a re-run left stale tables)."""
    if not (math.isfinite(duration) and creep.get("final_time", 0.0) >= duration * (1 - 1e-9)):
        return "incomplete"
    for a in analyses_of(kind):
        p = os.path.join(outdir, "state", f"{group}.{run}.analyze-{a}.json")
        if not os.path.exists(p) or str(load_json(p).get("finished", "")) < str(creep.get("finished", "")):
            return "incomplete"
        if not any(os.path.exists(os.path.join(outdir, group, run, f"{a}_csv", t)) for t in ("pairs.csv", "pairs.csv.gz")):
            return "incomplete"
    return "done"


def dt_check_rel_diff(dt_run, main_run):
    """max |gamma_dt - gamma_main| / max |gamma_main| at the times both have (to 1e-9 relative), as
    creepkit-study's summary computes it."""
    a, b = dt_run.macro(), main_run.macro()
    j = np.searchsorted(b["time"], a["time"] * (1 - 1e-9))
    ok = j < len(b["time"])
    j, ta, ga = j[ok], a["time"][ok], a["gamma"][ok]
    same = np.abs(b["time"][j] - ta) <= 1e-9 * np.maximum(1.0, ta)
    gb = b["gamma"][j][same]
    gmax = float(np.max(np.abs(gb))) if gb.size else 0.0
    return float(np.max(np.abs(ga[same] - gb))) / gmax if gmax > 0 else float("nan")


def row_from_stamp(outdir, group, run, st):
    argv = shlex.split(st["command"])
    kind = run_kind(run)
    t1p = os.path.join(outdir, group, "tau1.json")
    t1 = load_json(t1p) if os.path.exists(t1p) else {}
    d_c = float(option(argv, "--D-c") or "nan")
    # a D_c sensitivity run (sens-dcF_...) is timed in its own tau_1 = F tau_1, as creepkit-study does
    factor = float(run.split("_")[0][len("sens-dc"):]) if run.startswith("sens-dc") else 1.0
    tau1 = t1.get("tau1", float("nan")) * factor
    duration = float(option(argv, "--duration") or "nan")
    row = {"group": group, "kind": kind, "run": run, "pressure": t1.get("pressure", float("nan")),
           "sigma_ext": float(option(argv, "--sigma-ext") or "nan"), "packing": packing_label(run, kind),
           "tau1": tau1, "D_c": d_c, "duration": duration, "t_final": st.get("final_time"),
           "t_over_tau1": st.get("final_time", float("nan")) / tau1, "steps": st.get("final_step"),
           "status": run_status(outdir, group, run, kind, st, duration)}
    if row["status"] == "done":
        m = Run(outdir, group, row).macro()
        row["gamma_final"], row["eps_v_final"] = float(m["gamma"][-1]), float(m["eps_v"][-1])
    wall, rss = 0.0, 0.0
    for s in glob.glob(os.path.join(outdir, "state", f"{group}.{run}.*.json")):
        if not s.endswith(".started.json"):
            j = load_json(s)
            wall += float(j.get("wall_seconds", 0.0))
            rss = max(rss, float(j.get("peak_rss_mb", 0.0)))
    row["wall_seconds"], row["peak_rss_mb"] = wall, rss
    return row


def rows_from_stamps(outdir):
    """The study's rows, rebuilt from a collected directory: one per creep stamp state/GROUP.RUN.creep.json
    (a collected directory holds the runs whose creep step finished; see run_status for "done")."""
    rows = []
    for path in sorted(glob.glob(os.path.join(outdir, "state", "*.creep.json"))):
        split = split_step(outdir, os.path.basename(path)[:-len(".creep.json")])
        if split is None:
            raise OSError(f"{path}: no group directory in {outdir} for this stamp")
        rows.append(row_from_stamp(outdir, *split, load_json(path)))
    for r in rows:
        if r["kind"] == "dt-check" and r["status"] == "done":
            main = [m for m in rows if m["group"] == r["group"] and m["kind"] == "main" and m["status"] == "done"
                    and m["packing"] == r["packing"] and m["sigma_ext"] == r["sigma_ext"]]
            if main:
                r["dt_check_rel_diff"] = dt_check_rel_diff(Run(outdir, r["group"], r), Run(outdir, r["group"], main[0]))
    return rows


def study_summary(outdir):
    """OUTDIR/summary.json where creepkit-study wrote one, else the rows rebuilt from the stamps."""
    p = os.path.join(outdir, "summary.json")
    if os.path.exists(p):
        return load_json(p)
    if not glob.glob(os.path.join(outdir, "state", "*.creep.json")):
        raise OSError(f"{p}: no such file, and no creep stamps in {outdir}/state (run creepkit-study first, or "
                      "creepkit-study STUDY.ini --summary-only)")
    return {"rows": rows_from_stamps(outdir), "description": None, "rebuilt_from_stamps": True}


def fit_entries(outdir, group):
    """{run name: creepkit-fit run entry} from GROUP/fit.json, else from every GROUP/fit_partial*.json."""
    p = os.path.join(outdir, group, "fit.json")
    files = [p] if os.path.exists(p) else sorted(glob.glob(os.path.join(outdir, group, "fit_partial*.json")))
    out = {}
    for path in files:
        for r in load_json(path).get("runs", []):
            name = os.path.basename(os.path.dirname(r["input"]))
            if name in out and out[name] != r:
                a = {k: v for k, v in out[name].items() if k != "input"}
                b = {k: v for k, v in r.items() if k != "input"}
                if a != b:
                    raise ValueError(f"{path}: run {name} is fitted differently in another fit file of {group}")
            out[name] = r
    return out


def main(argv=None):
    """reproduction_data.py contacts RUN_DIR TAU1: the contact changes of RUN_DIR/traj.h5 as contacts.json on
    stdout (what scripts/collect_results.sh keeps of the trajectory)."""
    import argparse
    p = argparse.ArgumentParser(description=main.__doc__)
    p.add_argument("what", choices=["contacts"])
    p.add_argument("run_dir")
    p.add_argument("tau1", type=float)
    a = p.parse_args(argv)
    if not os.path.exists(os.path.join(a.run_dir, "traj.h5")):
        sys.exit(f"reproduction_data.py: error: {os.path.join(a.run_dir, 'traj.h5')}: no such file")
    r = Run(os.path.dirname(os.path.dirname(a.run_dir)), os.path.basename(os.path.dirname(a.run_dir)),
            {"run": os.path.basename(a.run_dir), "kind": None})
    json.dump({"tau1": a.tau1, "times": list(CONTACT_TIMES), "changes": r.contact_changes(a.tau1)}, sys.stdout,
              indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
