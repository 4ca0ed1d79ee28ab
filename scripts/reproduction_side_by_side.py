#!/usr/bin/python3
"""The eight verdicts of two studies side by side, each with the numbers its criterion judges
(docs/reproduction.md): the checks.json files that scripts/reproduction_checks.py wrote for each.

    reproduction_side_by_side.py A.json LABEL_A B.json LABEL_B [--markdown OUT.md]

A row per result: the verdict of each study and, in one line, the numbers behind it (packing means per
sigma_ext, or per packing at the sigma_ext of Figs. 2 and 3a). A number a study did not produce is "—"; a
check with nothing to judge (no finished run, or the group fit not yet run) is "not judged".
"""
import argparse
import json
import math
import os
import re


def g(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "—"
    if 10 ** digits <= abs(x) < 1e6:
        out = f"{x:.0f}"  # 100, 1100: no exponent for a time in tau_1
    else:
        out = f"{x:.{digits}g}"
    return "−" + out[1:] if out.startswith("-") else out  # a minus sign, not a hyphen


def span(values, digits=3):
    v = [x for x in values if x is not None]
    if not v:
        return "—"
    lo, hi = g(min(v), digits), g(max(v), digits)
    if lo == hi:
        return lo
    return f"{lo} to {hi}" if min(v) < 0 else f"{lo}–{hi}"  # "−2 to −1" where a dash would read as a minus


def r1(n):
    per = n.get("per_sigma", {}).values()
    return (f"fits {n.get('fits_converged', '—')}, R² ≥ {g(n.get('min_r2'), 5)}; growth 10→100 τ_1 "
            f"{span([p.get('late_growth_10_100') for p in per], 2)} of γ(100 τ_1); log-slope ratio "
            f"{span([p.get('log_slope_ratio') for p in per], 2)}; γ(100 τ_1)/σ_ext spread "
            f"{g(100 * n['spread_gamma100_over_sigma'], 2) if n.get('spread_gamma100_over_sigma') is not None else '—'}%"
            + one_sigma(list(per), "γ ∝ σ_ext") + packings(p.get("packings") for p in per))


def r2(n):
    per = list(n.get("per_sigma", {}).values())
    end = span([p.get("t_end_over_tau1", 100.0) for p in per], 4)
    return (f"ε_v minimum at {span([p.get('t_min_over_tau1') for p in per], 2)} τ_1, rise after it "
            f"{span([100 * p['rise_over_abs_min'] for p in per if p.get('rise_over_abs_min') is not None], 2)}% "
            f"of \\|min\\| by {end} τ_1"
            + (f" ({span([100 * p['rise_within_100_over_abs_min'] for p in per if p.get('rise_within_100_over_abs_min') is not None], 2)}% within 100 τ_1)"
               if any("rise_within_100_over_abs_min" in p for p in per) and end != "100" else "")
            + packings(p.get("packings") for p in per))


def packings(counts):
    """How many packings each sigma_ext's mean curve averages (None: not recorded), when they differ (a study
    still running)."""
    n = [c for c in counts if c is not None]
    return f"; means over {min(n)}–{max(n)} packings per σ_ext" if n and min(n) != max(n) else ""


def r3(n):
    per = n.get("per_sigma", {}).values()
    return (f"(E_yy+E_zz)/\\|E_xx\\| {span([p.get('transverse_over_abs_axial_at_0.01') for p in per], 2)} at 0.01 τ_1, "
            f"{span([p.get('transverse_over_abs_axial_at_100') for p in per], 2)} at 100 τ_1" + packings(p.get("packings") for p in per))


def per_packing(n, f):
    rows = n.get("per_packing", [])
    return "; ".join(f"{r['packing'].rsplit('_s', 1)[-1]}: {f(r)}" for r in rows) or "no run"


def r4(n):
    return per_packing(n, lambda r: f"ξ {g(r['xi'].get('10'))}→{g(r['xi'].get('80'))} d_p")


def r5(n):
    return per_packing(n, lambda r: f"α {g(r['alpha'].get('10'))}→{g(r['alpha'].get('80'))}")


def r6(n):
    return per_packing(n, lambda r: f"ξ {g(r['xi'].get('10'))}, {g(r['xi'].get('40'))}, {g(r['xi'].get('80'))}"
                       + ("" if all(v == 0 for v in r["xi_flag"].values()) else " (no crossing)"))


def r7(n):
    def one(r):
        v = r["rates"]
        return (f"γ̇ {g(v['gamma'].get('0.01'), 2)}→{g(v['gamma'].get('1'), 2)}, "
                f"Ḋ {g(v['D'].get('0.01'), 2)}→{g(v['D'].get('1'), 2)}")
    return per_packing(n, one)


def r8(n):
    pg = n.get("per_group", {})
    parts = [f"{k}: a/σ_ext {span(list(v.get('a_over_sigma', {}).values()))}, R² ≥ {g(v.get('min_r2'), 5)}"
             + one_sigma(v.get("a_over_sigma", {}), "a/σ_ext collapse")
             + packings(v.get("packings", {}).values())
             for k, v in pg.items()]
    return "; ".join(parts) + f"; slope ratio {g(slope_ratio(n), 2)}"


def slope_ratio(n):
    """Result 8's mean a/sigma_ext at the higher pressure over the lower (older files: main over other, where
    the main group was the higher pressure)."""
    return n.get("slope_ratio_higher_over_lower_P", n.get("slope_ratio_main_over_other"))


def one_sigma(per, what):
    """A check across sigma_ext says it tested nothing when there is one sigma_ext."""
    return f" ({what} not tested: one σ_ext)" if len(per) == 1 else ""


NUMBERS = {1: r1, 2: r2, 3: r3, 4: r4, 5: r5, 6: r6, 7: r7, 8: r8}


def judged(res):
    """False where the study has no finished run (or no group fit) for the check to judge."""
    n = res["numbers"]
    if res["result"] == 1 and n.get("fits_converged") == "0/0":
        return False
    if res["result"] == 8:
        return any(v.get("a_over_sigma") for v in n.get("per_group", {}).values())
    return bool(n.get("per_sigma") or n.get("per_packing"))


def cell(res):
    if res is None:
        return "—"
    if not judged(res):
        return "not judged (no finished run or no group fit)"
    if res["result"] == 8 and slope_ratio(res["numbers"]) is None:
        return f"not judged (needs both pressures): {NUMBERS[8](res['numbers'])}"
    return f"{'yes' if res['reproduced'] else '**no**'}: {NUMBERS[res['result']](res['numbers'])}"


def common_title(ta, tb):
    """The title both columns share: where the two name different groups or sigma_ext (the checks judged with
    another main group), without the group and the sigma_ext, which the column labels then give."""
    if not ta or not tb or ta == tb:
        return ta or tb or ""
    return re.sub(r" in p[^\s:,]+|, sigma_ext = [^\s:,]+", "", tb)


def table(a, la, b, lb):
    by_a = {r["result"]: r for r in a["results"]}
    by_b = {r["result"]: r for r in b["results"]}
    out = [f"| # | result | {la} | {lb} |", "|---|---|---|---|"]
    for k in range(1, 9):
        title = common_title((by_a.get(k) or {}).get("title"), (by_b.get(k) or {}).get("title"))
        out.append(f"| {k} | {title} | {cell(by_a.get(k))} | {cell(by_b.get(k))} |")
    return "\n".join(out) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("a")
    p.add_argument("label_a")
    p.add_argument("b")
    p.add_argument("label_b")
    p.add_argument("--markdown", help="write the table here")
    o = p.parse_args(argv)
    with open(o.a) as fa, open(o.b) as fb:
        text = table(json.load(fa), o.label_a, json.load(fb), o.label_b)
    if o.markdown:
        tmp = o.markdown + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, o.markdown)
    print(text, end="")


if __name__ == "__main__":
    main()
