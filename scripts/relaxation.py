#!/usr/bin/python3
"""Stress relaxation at a fixed cell after an affine step strain (docs/relaxation.md).

Reads creepkit-creep trajectories made with --fixed-cell --step-strain-xx EPS and computes, per run,
  * the axial stress relaxation  Δσ(t) = σ_xx(t) − σ_xx(∞)  from the dense series /creepkit/series/sigma_int
    (compressive-positive, Y), with σ_xx(∞) from a fit  σ∞ + A exp(−t/τ_L)  to the run's last decade;
  * the jump  σ_xx(0⁺) − σ_xx(0⁻)  (σ(0⁻) = /parameters/creep/sigma_int_before_step, the unstrained packing);
  * the mean-square non-affine displacement  ⟨|r_i(t) − r_i(0⁺)|²⟩  [d_p²] from the stored frames (the cell is
    fixed, so with r(0⁺) the affinely strained positions this is the whole non-affine motion);
  * local slopes on a log-spaced grid: n(t) = −d ln Δσ / d ln t (a power law Δσ ~ t^−n has constant n),
    1/τ(t) = −d ln Δσ / dt (an exponential has constant τ), b(t) = −d Δσ / d ln t (a logarithm has constant b);
  * fits over stated windows: an exponential  A e^(−t/τ_fast)  on the first decay (t ≤ --t-fast), a power law
    B t^−n  and a logarithm  a − b ln t  on the widest window [t_pl0, t_pl1] ⊂ [t_fast, t_meas] where the local
    n stays within ±--window-tol of its median, and the exponential tail τ_L (the σ∞ fit; flagged as a lower
    bound when the run is shorter than 8 τ_L);
  * the noise floor (larger of the tail fit's rms and |σ∞ − mean σ over the last 10%|) and t_meas, the last
    time Δσ is above three floors; the mean relaxation time τ_mean = ∫_0^t_meas Δσ dt / Δσ(0⁺) and t_½;
  * moduli from the step, C11 = −Δσ_xx/ε and C12 = −Δσ_transverse/ε, affine (t = 0⁺) and relaxed, with
    G = (C11 − C12)/2, K = (C11 + 2 C12)/3, and the shear relaxation modulus G(t); from it the cell time that a
    D_c gives (the cell law linearised about a cube of side L relaxes shear at the rate G/(D_c L), so
    t_c = D_c L / G(t_c), --cell-times) and the D_c that makes t_c equal t_½, τ_mean or τ_L;
  * between runs on one packing with different ε: linearity (--linearity); an ε = 0 run (--control) gives the
    packing's own residual drift.

A run is RUN = [LABEL=]A[+B...] where each of A, B is a trajectory or a chain of legs X>Y>Z (leg Y started by
creepkit-creep from X's last frame with --fixed-cell and no step; its times are offset by X's duration): the
integration of one relaxation in legs of growing time step. Alternatives joined by + are integrations of the
same packing and step from t = 0 with different time steps: the series is taken from the finest up to its end
and from the next one after it, each coarser one only beyond --valid-steps of its own steps (an RKC2 run
started at the step carries its stiff transient for tens of steps); where two overlap, their difference is
reported as the integration error.

Writes --csv (one row per run), per-run tables (--tables DIR: t, Δσ/Δσ(0), the slopes, G(t) and the MSD on
the log grid) and the figure --figure BASE(.png, .pdf): Δσ/Δσ(0) against t on log-log and log-lin axes, the
local exponent n(t), and the MSD/ε². Run with Debian's /usr/bin/python3 (numpy, h5py, matplotlib).
"""
import argparse
import csv
import json
import os
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")  # read trajectories a running creepkit-creep holds open

import h5py  # noqa: E402
import numpy as np  # noqa: E402


class RelaxationError(Exception):
    pass


def read_scalar(f, path, default=None):
    if path not in f:
        if default is not None:
            return default
        raise RelaxationError(f"{f.filename}: missing {path}")
    v = f[path][()]
    return v.decode() if isinstance(v, bytes) else v


class Segment:
    """One trajectory: dense σ_xx series and frames (unwrapped Cartesian positions in the file frame)."""

    def __init__(self, path):
        self.path = path
        with h5py.File(path, "r") as f:
            c = "/parameters/creep"
            if not bool(read_scalar(f, c + "/fixed_cell", False)):
                raise RelaxationError(f"{path}: not a --fixed-cell run")
            self.eps = float(read_scalar(f, c + "/step_strain_xx"))
            self.pressure = float(read_scalar(f, c + "/pressure"))
            self.dt = float(read_scalar(f, c + "/dt"))
            self.integrator = str(read_scalar(f, c + "/integrator"))
            self.packing = str(read_scalar(f, c + "/packing"))
            self.seed = int(read_scalar(f, "/parameters/seed", -1))
            self.before = np.asarray(f[c + "/sigma_int_before_step"][()]) if c + "/sigma_int_before_step" in f else None
            s = "/creepkit/series/sigma_int"
            if s + "/value" not in f:
                raise RelaxationError(f"{path}: no dense series {s} (run with --observables-every)")
            # dense series plus the frames' own σ_int (log-spaced frames resolve the first decay); the frames
            # are kept apart, since merge() uses them only from the finest segment
            self.t = np.asarray(f[s + "/time"][()], dtype=float)
            sig = np.asarray(f[s + "/value"][()], dtype=float)
            self.frame_sig = np.asarray(f["/observables/sigma_int/value"][()], dtype=float)
            self.sxx, self.syy, self.szz = sig[:, 0, 0], sig[:, 1, 1], sig[:, 2, 2]
            g = "/particles/grains"
            self.frame_t = np.asarray(f[g + "/position/time"][()], dtype=float)
            pos = np.asarray(f[g + "/position/value"][()], dtype=float)
            img = np.asarray(f[g + "/image/value"][()], dtype=float)
            edges = np.asarray(f[g + "/box/edges/value"][()], dtype=float)
        self.n = pos.shape[1]
        h = edges[0].T  # rows of edges are the box vectors: h = edgesᵀ (file frame)
        if not all(np.array_equal(e, edges[0]) for e in edges):
            raise RelaxationError(f"{path}: the cell changes between frames (not a fixed-cell run?)")
        # unwrapped r = h (h⁻¹ r + image) = r + h image
        self.r = pos + np.einsum("ab,fnb->fna", h, img)
        self.h = h
        self.volume = float(abs(np.linalg.det(h)))


def with_frames(seg):
    """The finest segment's series with its frames' σ_int added (sorted, duplicates dropped)."""
    t = np.concatenate([seg.t, seg.frame_t])
    k = np.concatenate([np.arange(len(seg.t)), -1 - np.arange(len(seg.frame_t))])
    t, first = np.unique(t, return_index=True)
    pick = k[first]
    get = lambda a, fa: np.where(pick >= 0, a[np.maximum(pick, 0)], fa[np.maximum(-1 - pick, 0)])
    fs = seg.frame_sig
    return t, get(seg.sxx, fs[:, 0, 0]), get(seg.syy, fs[:, 1, 1]), get(seg.szz, fs[:, 2, 2])


def merge(segments, valid_steps):
    """Series and frames of a run. Segments sorted by dt; the finest is used from t = 0, each coarser one from
    where the previous ends, and only beyond valid_steps of its own steps (an RKC2 run started at t = 0 with a
    large step carries the step strain's stiff transient for a few tens of steps). Returns also the overlaps
    (t, σ_xx of the coarser − σ_xx of the finer) beyond that point, to judge the integration error."""
    segs = sorted(segments, key=lambda s: s.dt)
    base = segs[0]
    if not getattr(base, "frames_done", False):
        base.t, base.sxx, base.syy, base.szz = with_frames(base)
        base.frames_done = True
    for s in segs[1:]:
        if s.eps != base.eps or s.packing != base.packing:
            raise RelaxationError(f"{s.path}: other packing or step than {base.path}")
    t, sxx, str_, ft, r = [base.t], [base.sxx], [0.5 * (base.syy + base.szz)], [base.frame_t], [base.r]
    end, prev = base.t[-1], base
    overlap = []
    for s in segs[1:]:
        lo = valid_steps * s.dt
        if lo > end:
            raise RelaxationError(f"{s.path}: valid from t = {lo:g} ({valid_steps:g} steps), the finer segments end "
                                  f"at {end:g}: the run has a gap")
        both = (s.t >= lo) & (s.t <= prev.t[-1])
        if both.any():
            overlap.append((s.t[both], s.sxx[both] - np.interp(s.t[both], prev.t, prev.sxx)))
        k = s.t > end
        t.append(s.t[k]), sxx.append(s.sxx[k]), str_.append(0.5 * (s.syy[k] + s.szz[k]))
        kf = s.frame_t > end
        ft.append(s.frame_t[kf]), r.append(s.r[kf])
        end, prev = max(end, s.t[-1]), s
    return (np.concatenate(t), np.concatenate(sxx), np.concatenate(str_), np.concatenate(ft), np.concatenate(r),
            overlap)


def exp_tail_fit(t, y):
    """y ≈ c + A exp(−t/τ) by least squares (linear in c, A): τ on a log grid, then refined around the best
    point to 0.01%. Returns (c, A, τ, rms)."""
    def fit(tau):
        M = np.column_stack([np.ones_like(t), np.exp(-(t - t[0]) / tau)])
        coef, *_ = np.linalg.lstsq(M, y, rcond=None)
        return float(np.sqrt(np.mean((M @ coef - y) ** 2))), coef

    span = t[-1] - t[0]
    taus = np.geomspace(span / 300.0, span * 30.0, 400)
    for _ in range(3):
        rms = [fit(tau)[0] for tau in taus]
        best = taus[int(np.argmin(rms))]
        taus = np.geomspace(best / (taus[1] / taus[0]), best * (taus[1] / taus[0]), 41)
    rms, coef = fit(best)
    return float(coef[0]), float(coef[1]) * np.exp(t[0] / best), float(best), rms


def log_grid(t, y, per_decade, t_min):
    """y averaged in log-spaced bins of t ≥ t_min (bin centres geometric means)."""
    k0, k1 = np.floor(np.log10(t_min) * per_decade), np.ceil(np.log10(t[-1]) * per_decade)
    edges = 10.0 ** (np.arange(k0, k1 + 1) / per_decade)
    tc, yc = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        k = (t >= a) & (t < b)
        if k.any():
            tc.append(float(np.exp(np.mean(np.log(t[k])))))
            yc.append(float(np.mean(y[k])))
    return np.array(tc), np.array(yc)


def slopes(tg, dg):
    """n = −d ln Δσ/d ln t, 1/τ = −d ln Δσ/dt, b = −dΔσ/d ln t (central differences on the log grid)."""
    lt, ld = np.log(tg), np.log(np.abs(dg))
    n = -np.gradient(ld, lt)
    inv_tau = -np.gradient(ld, tg)
    b = -np.gradient(dg, lt)
    return n, inv_tau, b


def fit_power_and_log(tg, dg, lo, hi):
    k = (tg >= lo) & (tg <= hi) & (dg > 0)
    if k.sum() < 3:
        return None
    lt, ld = np.log(tg[k]), np.log(dg[k])
    pn = np.polyfit(lt, ld, 1)
    pl = np.polyfit(lt, dg[k], 1)
    rel_pl = float(np.sqrt(np.mean((np.exp(np.polyval(pn, lt)) / dg[k] - 1) ** 2)))
    rel_log = float(np.sqrt(np.mean((np.polyval(pl, lt) / dg[k] - 1) ** 2)))
    return {"n": -pn[0], "B": float(np.exp(pn[1])), "b": -pl[0], "a": pl[1], "rms_pl": rel_pl, "rms_log": rel_log}


def power_window(tg, n, t_lo, t_hi, tol):
    """Widest run of grid points in [t_lo, t_hi] whose local exponent stays within ±tol of its median."""
    best = (None, None, 0)
    idx = np.where((tg >= t_lo) & (tg <= t_hi))[0]
    for i0 in idx:
        for i1 in idx[idx > i0 + 3]:
            seg = n[i0:i1 + 1]
            med = np.median(seg)
            if med > 0 and np.all(np.abs(seg - med) <= tol * med) and (i1 - i0) > best[2]:
                best = (i0, i1, i1 - i0)
    return best[:2]


NAN = float("nan")


def stress_relaxation(t, sxx, args):
    """σ∞ from the exponential fit to the last decade, the noise floor, Δσ(t) and the time it stays above
    three floors. The floor is the larger of the fit's rms residual and |σ∞ − mean σ over the last 10%|."""
    T = t[-1]
    tail = t >= T / 10.0
    s_inf, A_L, tau_L, rms_tail = exp_tail_fit(t[tail], sxx[tail])
    floor = max(rms_tail, abs(s_inf - float(np.mean(sxx[t >= 0.9 * T]))), 1e-300)
    d = sxx - s_inf
    above = np.where(d > 3.0 * floor)[0]
    return {"s_inf": s_inf, "A_L": A_L, "tau_L": tau_L, "floor": floor, "d": d, "tail": tail,
            "t_meas": float(t[above[-1]]) if len(above) else 0.0}


def regimes(t, d, t_meas, floor, dt, args):
    """Fast exponential (t ≤ t_fast), the log grid with local slopes, and the power-law / log window and fits."""
    kf = (t > 0) & (t <= args.t_fast) & (d > 0)
    tau_fast = float(-1.0 / np.polyfit(t[kf], np.log(d[kf]), 1)[0]) if kf.sum() >= 3 else NAN
    t_min = max(2.0 * dt, t[t > 0][0])
    tg, dg = log_grid(t[t > 0], d[t > 0], args.per_decade, t_min)
    ok = dg > 3.0 * floor
    tg, dg = tg[ok], dg[ok]
    n, inv_tau, b = slopes(tg, dg)
    i0, i1 = power_window(tg, n, args.t_fast, t_meas, args.window_tol)
    pl = fit_power_and_log(tg, dg, tg[i0], tg[i1]) if i0 is not None else None
    return {"tau_fast": tau_fast, "tg": tg, "dg": dg, "ok": ok, "t_min": t_min, "n": n, "inv_tau": inv_tau, "b": b,
            "window": (float(tg[i0]), float(tg[i1])) if i0 is not None else (NAN, NAN), "pl": pl}


def moduli(t, sxx, strans, before, eps, rel):
    """C11 = −Δσ_xx/ε, C12 = −Δσ_transverse/ε against the unstrained packing; G = (C11 − C12)/2 and
    K = (C11 + 2 C12)/3 (isotropic reading), affine (t = 0⁺) and relaxed (σ∞ of both from the tail fit), and
    the fixed-cell shear relaxation modulus G(t)."""
    if before is None:
        return {}, np.full_like(t, np.nan)
    bt = 0.5 * (before[1] + before[2])
    st_inf = exp_tail_fit(t[rel["tail"]], strans[rel["tail"]])[0]
    out = {}
    for key, dxx, dtr in (("aff", sxx[0] - before[0], strans[0] - bt), ("rel", rel["s_inf"] - before[0], st_inf - bt)):
        c11, c12 = -dxx / eps, -dtr / eps
        out.update({"C11_" + key: c11, "C12_" + key: c12, "G_" + key: 0.5 * (c11 - c12), "K_" + key: (c11 + 2 * c12) / 3})
    G_t = -((sxx - strans) - (before[0] - bt)) / (2.0 * eps)
    return out, G_t


def cell_times(t, G_t, L, dcs):
    """The cell law linearised about a cube of side L relaxes a deviatoric strain at the rate G/(D_c L): the
    self-consistent cell time t_c solves t_c = D_c L / G(t_c) (first crossing; NaN beyond the run)."""
    out = []
    for D_c in dcs:
        f = t[1:] - D_c * L / G_t[1:]
        k = np.where((f[:-1] < 0) & (f[1:] >= 0))[0]
        out.append(float(t[1:][k[0] + 1]) if len(k) else NAN)
    return out


def overlap_mismatch(overlap, t, d, floor):
    """Largest |coarser − finer| / local Δσ where two segments overlap and Δσ is above three floors."""
    worst = NAN
    for to, dd in overlap:
        loc = np.interp(to, t, d)
        k = loc > 3.0 * floor
        if k.any():
            m = float(np.max(np.abs(dd[k]) / loc[k]))
            worst = m if worst != worst else max(worst, m)
    return worst


def grain_times(t, d, t_meas):
    """Half-relaxation time and the mean relaxation time ∫ Δσ dt / Δσ(0⁺) over [0, t_meas]."""
    k = np.where(d <= 0.5 * d[0])[0]
    km = t <= t_meas
    return (float(t[k[0]]) if len(k) else NAN), float(np.trapz(d[km], t[km]) / d[0])


def analyse(label, segments, args):
    base = min(segments, key=lambda s: s.dt)
    t, sxx, strans, ft, r, overlap = merge(segments, args.valid_steps)
    rel = stress_relaxation(t, sxx, args)
    d, floor, t_meas = rel["d"], rel["floor"], rel["t_meas"]
    d0 = d[0]
    reg = regimes(t, d, t_meas, floor, base.dt, args)
    msd = np.mean(np.sum((r - r[0]) ** 2, axis=2), axis=1)  # non-affine MSD against frame 0 (t = 0⁺)
    mod, G_t = moduli(t, sxx, strans, base.before, base.eps, rel)
    t_half, tau_mean = grain_times(t, d, t_meas)
    L = base.volume ** (1.0 / 3.0)
    before_xx = float(base.before[0]) if base.before is not None else NAN
    jump = float(sxx[0] - before_xx)
    pl = reg["pl"] or {}
    row = {
        "label": label, "N": base.n, "P": base.pressure, "packing_seed": base.seed, "eps_xx": base.eps,
        "integrators": "+".join(f"{s.integrator}@dt=" + ">".join(f"{x:.4g}" for x in getattr(s, "chain_dts", [s.dt]))
                                for s in sorted(segments, key=lambda s: s.dt)),
        "T_end": t[-1], "sigma_jump": jump, "delta_sigma0": d0, "modulus_affine": -jump / base.eps,
        "modulus_relaxed": -(rel["s_inf"] - before_xx) / base.eps, "relaxed_fraction": (sxx[0] - rel["s_inf"]) / jump,
        "tau_fast": reg["tau_fast"], "t_fast_window": args.t_fast,
        "power_n": pl.get("n", NAN), "log_slope_rel": pl.get("b", NAN) / d0,
        "rms_power": pl.get("rms_pl", NAN), "rms_log": pl.get("rms_log", NAN),
        "pl_window_lo": reg["window"][0], "pl_window_hi": reg["window"][1],
        "tau_tail": rel["tau_L"], "tail_window_lo": t[-1] / 10.0, "tail_amp_rel": rel["A_L"] / d0,
        "tail_is_lower_bound": bool(t[-1] < 8.0 * rel["tau_L"]),  # fit window shorter than 0.9·8 τ: σ∞ biased
        "sigma_inf": rel["s_inf"], "noise_floor_rel": floor / d0, "t_measurable": t_meas,
        "overlap_mismatch_rel": overlap_mismatch(overlap, t, d, floor),
        "msd_end_per_eps2": float(msd[-1]) / base.eps ** 2 if base.eps else NAN,
        "t_half": t_half, "tau_mean": tau_mean, "L": L,
        **{k: mod.get(k, NAN) for k in ("C11_aff", "C12_aff", "G_aff", "K_aff", "C11_rel", "C12_rel", "G_rel", "K_rel")},
        "noise_floor_abs": floor, "sigma_before_xx": before_xx, "packing": os.path.basename(base.packing),
    }
    Gg = log_grid(t[t > 0], G_t[t > 0], args.per_decade, reg["t_min"])[1][reg["ok"]]
    table = {"t": reg["tg"], "d_rel": reg["dg"] / d0, "n_local": reg["n"], "inv_tau_local": reg["inv_tau"],
             "b_rel": reg["b"] / d0, "G": Gg}
    G_at = lambda tt: float(np.interp(np.log(tt), np.log(t[1:]), G_t[1:])) if tt == tt and tt > 0 else NAN
    for name, tau in (("t_half", t_half), ("tau_mean", tau_mean)):
        row["Dc_match_" + name] = tau * G_at(min(tau, t[-1])) / L
    row["Dc_match_tau_tail"] = rel["tau_L"] * row["G_rel"] / L
    row["cell_times"] = cell_times(t, G_t, L, args.dc)
    return row, table, (t, d / d0), (ft, msd), (t, d), (t, sxx)


def control_drift(segments, args):
    """σ_xx(t) − σ_xx(∞) of an ε = 0 run (the packing's own residual relaxation) and its MSD."""
    t, sxx, _, ft, r, _ = merge(segments, args.valid_steps)
    s_inf = exp_tail_fit(t[t >= t[-1] / 10.0], sxx[t >= t[-1] / 10.0])[0]
    msd = np.mean(np.sum((r - r[0]) ** 2, axis=2), axis=1)
    return segments[0].packing, t, sxx - s_inf, ft, msd


def linearity(results):
    """Pairs of runs on one packing with different ε: the response per unit step, R(t) = −(σ_xx(t) − σ_xx(0⁻))/ε
    (no σ∞ needed), of the one against the other, relative to the relaxing part R(0⁺) − R(∞) of the larger
    step; its maximum over the times both runs cover, and that of Δσ/ε (each with its own σ∞, so only for
    runs of the same duration)."""
    rows = []
    for a in range(len(results)):
        for b in range(a + 1, len(results)):
            ra, rb = results[a], results[b]
            if ra[0]["packing"] != rb[0]["packing"] or ra[0]["eps_xx"] == rb[0]["eps_xx"]:
                continue
            ea, eb = ra[0]["eps_xx"], rb[0]["eps_xx"]
            (ta, sa), (tb, sb) = ra[5], rb[5]
            Ra, Rb = -(sa - ra[0]["sigma_before_xx"]) / ea, -(sb - rb[0]["sigma_before_xx"]) / eb
            k = (ta > 0) & (ta <= min(ta[-1], tb[-1]))
            dev = np.abs(Ra[k] - np.interp(ta[k], tb, Rb))
            relax = abs(rb[0]["delta_sigma0"] / eb)
            (_, da), (_, db) = ra[4], rb[4]
            kk = k & (da > 3 * ra[0]["noise_floor_abs"])
            if ra[0]["T_end"] != rb[0]["T_end"]:  # each σ∞ comes from its own last decade: not comparable
                kk = np.zeros_like(kk)
            rel = np.abs((da[kk] / ea) / (np.interp(ta[kk], tb, db) / eb) - 1.0)
            rows.append({"run_a": ra[0]["label"], "run_b": rb[0]["label"], "eps_a": ea, "eps_b": eb,
                         "jump_per_eps_ratio": ra[0]["sigma_jump"] / rb[0]["sigma_jump"] * eb / ea,
                         "max_dev_R_rel_to_relaxing_part": float(np.max(dev)) / relax,
                         "t_compared_to": float(ta[k][-1]),
                         "max_rel_dev_delta_sigma_per_eps": float(np.max(rel)) if rel.size else float("nan"),
                         "t_delta_sigma_compared_to": float(ta[kk][-1]) if rel.size else float("nan")})
    return rows


def write_csv(path, rows):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in r.items()})


def write_table(path, table, frames):
    ft, msd = frames
    msd_g = np.interp(np.log(table["t"]), np.log(np.maximum(ft, 1e-300))[1:], msd[1:]) if len(ft) > 2 else \
        np.full_like(table["t"], np.nan)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "delta_sigma_rel", "n_local", "inv_tau_local", "log_slope_rel", "G_shear", "msd_nonaffine"])
        for k in range(len(table["t"])):
            w.writerow([f"{table[c][k]:.6g}" for c in ("t", "d_rel", "n_local", "inv_tau_local", "b_rel", "G")] +
                       [f"{msd_g[k]:.6g}"])


def draw(base, results, controls):
    """2×2: Δσ/Δσ(0⁺) log-log (dashed: power-law fits; dotted: an ε = 0 run's drift), log-lin, the local
    exponent n(t) = −d ln Δσ/d ln t, and the non-affine MSD/ε²."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(13, 9.5))
    ax = axes.ravel()
    for k, (row, table, series, frames, *_) in enumerate(results):
        c = f"C{k % 10}"
        t, d = series
        m = (t > 0) & (d > 3 * row["noise_floor_rel"])
        ax[0].loglog(t[m], d[m], color=c, lw=1.2, label=f"{row['label']}")
        ax[1].semilogx(t[t > 0], d[t > 0], color=c, lw=1.2, label=f"{row['label']}")
        ax[2].semilogx(table["t"], table["n_local"], color=c, lw=1.0)
        ft, msd = frames
        ax[3].loglog(ft[1:], msd[1:] / row["eps_xx"] ** 2, "o-", ms=2.5, color=c, lw=1)
        if row["power_n"] == row["power_n"]:
            tw = np.geomspace(row["pl_window_lo"], row["pl_window_hi"], 20)
            amp = np.interp(np.log(tw[0]), np.log(table["t"]), np.log(table["d_rel"]))
            ax[0].loglog(tw, np.exp(amp) * (tw / tw[0]) ** (-row["power_n"]), "k--", lw=0.8)
    for packing, t, d, ft, msd in controls:
        ref = [r[0] for r in results if r[0]["packing"] == os.path.basename(packing)]
        if ref:
            m = t > 0
            ax[0].loglog(t[m], np.abs(d[m]) / ref[0]["delta_sigma0"], ":", color="0.4", lw=1,
                         label=f"|drift|, ε = 0 ({ref[0]['label']}'s packing, per its Δσ(0⁺))")
            ax[3].loglog(ft[1:], msd[1:] / ref[0]["eps_xx"] ** 2, ":", color="0.4", lw=1)
    ax[0].set(xlabel="t [t_0]", ylabel="Δσ_xx(t)/Δσ_xx(0⁺)", title="relaxation (dashed: power-law fits)")
    ax[1].set(xlabel="t [t_0]", ylabel="Δσ_xx(t)/Δσ_xx(0⁺)", title="relaxation, log-lin")
    ax[1].axhline(0, color="0.6", lw=0.6)
    ax[2].set(xlabel="t [t_0]", ylabel="n(t) = −d ln Δσ / d ln t", title="local exponent", ylim=(0, 3))
    ax[3].set(xlabel="t [t_0]", ylabel="⟨|r(t) − r(0⁺)|²⟩ / ε² [d_p²]", title="non-affine MSD (dotted: ε = 0 drift)")
    h, lab = ax[0].get_legend_handles_labels()
    ax[1].legend(h, lab, fontsize=7, loc="upper right")
    fig.tight_layout()
    os.makedirs(os.path.dirname(base) or ".", exist_ok=True)
    for ext in (".png", ".pdf"):
        fig.savefig(base + ext, dpi=120)


def chain(legs):
    """One Segment from legs run one after the other: leg k+1 started from leg k's last frame (its packing is
    leg k's file, it has no step of its own). Times are offset by the previous legs' durations; each leg's
    t = 0 sample and frame (the previous leg's end) are dropped."""
    first = legs[0]
    offset = first.t[-1]
    first.t, first.sxx, first.syy, first.szz = with_frames(first)
    first.frames_done = True
    dts = [first.dt]
    for prev, leg in zip(legs, legs[1:]):
        if os.path.realpath(leg.packing) != os.path.realpath(prev.path) or leg.eps != 0.0:
            raise RelaxationError(f"{leg.path}: does not continue {prev.path} (its packing is {leg.packing}, "
                                  f"step {leg.eps:g})")
        k = leg.t > 0
        first.t = np.concatenate([first.t, leg.t[k] + offset])
        for name in ("sxx", "syy", "szz"):
            setattr(first, name, np.concatenate([getattr(first, name), getattr(leg, name)[k]]))
        kf = leg.frame_t > 0
        first.frame_t = np.concatenate([first.frame_t, leg.frame_t[kf] + offset])
        first.r = np.concatenate([first.r, leg.r[kf]])
        offset += leg.t[-1]
        dts.append(leg.dt)
        first.integrator += ">" + leg.integrator
    first.chain_dts = dts
    return first


def parse_run(spec):
    """[LABEL=]A[+B...]: segments from t = 0; each of A, B may be a chain X>Y>Z of legs."""
    label, _, files = spec.rpartition("=")
    segs = []
    for alt in files.split("+"):
        legs = [Segment(p) for p in alt.split(">")]
        segs.append(chain(legs) if len(legs) > 1 else legs[0])
    return (label or os.path.splitext(os.path.basename(files.split("+")[0].split(">")[0]))[0]), segs


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("runs", nargs="+", metavar="[LABEL=]FILE[+FILE...]")
    p.add_argument("--csv", default="results/relaxation/summary.csv")
    p.add_argument("--tables", default=None, help="directory for per-run tables (LABEL.csv)")
    p.add_argument("--figure", default="docs/figures/relaxation/relaxation", help="figure base name")
    p.add_argument("--valid-steps", type=float, default=40.0,
                   help="a coarser segment is used only beyond this many of its own steps")
    p.add_argument("--t-fast", type=float, default=5.0, help="end of the fast exponential window [t_0]")
    p.add_argument("--per-decade", type=int, default=10, help="log-grid points per decade")
    p.add_argument("--window-tol", type=float, default=0.25,
                   help="power-law window: local exponent within this relative band of its median")
    p.add_argument("--control", action="append", default=[], metavar="FILE[+FILE...]",
                   help="an eps = 0 run of a packing (its residual drift is drawn against that packing's runs)")
    p.add_argument("--linearity", default="results/relaxation/linearity.csv",
                   help="CSV of Delta sigma/eps compared between steps on one packing")
    p.add_argument("--dc", type=lambda x: [float(v) for v in x.split(",")],
                   default=[1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0], help="D_c values for the cell-time table")
    p.add_argument("--cell-times", default="results/relaxation/cell_time.csv",
                   help="CSV: self-consistent cell time t_c = D_c L / G(t_c) per run and D_c")
    a = p.parse_args(argv)
    try:
        results = []
        for spec in a.runs:
            label, segs = parse_run(spec)
            results.append(analyse(label, segs, a))
        controls = [control_drift(parse_run(spec)[1], a) for spec in a.control]
        for (packing, t, d, _, _) in controls:
            for row, *_ in results:
                if row["packing"] == os.path.basename(packing):
                    k = t >= 40.0
                    row["control_drift_rel"] = float(np.max(np.abs(d[k]))) / row["delta_sigma0"]
        for row, *_ in results:
            row.setdefault("control_drift_rel", float("nan"))
        cells = []
        for row, *_ in results:
            for D_c, tc in zip(a.dc, row.pop("cell_times")):
                cells.append({"label": row["label"], "P": row["P"], "L": row["L"], "D_c": D_c, "t_cell": tc})
        write_csv(a.cell_times, cells)
        write_csv(a.csv, [r[0] for r in results])
        lin = linearity(results)
        if lin:
            write_csv(a.linearity, lin)
        if a.tables:
            os.makedirs(a.tables, exist_ok=True)
            for row, table, _, frames, *_ in results:
                write_table(os.path.join(a.tables, row["label"] + ".csv"), table, frames)
        draw(a.figure, results, controls)
        for row, *_ in results:
            print(json.dumps({k: (round(v, 6) if isinstance(v, float) and abs(v) > 1e-3 else v) for k, v in row.items()}))
    except (RelaxationError, OSError, KeyError) as e:
        print(f"relaxation.py: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
