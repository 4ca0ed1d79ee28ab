#!/usr/bin/env bash
# The paper's figures from a creepkit-study run of data/paper.ini or data/paper-dc0.01.ini (docs/reproduction.md):
#   scripts/reproduction_figures.sh OUTDIR FIGDIR [BUILD_DIR]
# Figs. 1a, 1b, 2a-c and 3a: the main group (P = 1e-4) on its first packing, the run of Figs. 2 and 3a at
# sigma_ext = 4e-7 (docs/model.md §8.1); fig1b_packings_GROUP: eps_v at sigma_ext = 4e-7 (P = 1e-4) and 8e-8
# (P = 2e-5) on every packing of the group, with their mean; Fig. 3b: S(gamma) of the other pressure
# (P = 2e-5) with the S/sigma_ext inset over both pressures, from a creepkit-fit of each pressure's main runs
# (on their first packings) in its group's tau_1.
# Every time axis is in units of the group's tau_1 (OUTDIR/GROUP/tau1.json). Runs that are not complete
# are left out, with a line saying so. OUTDIR may be a collected results directory (scripts/collect_results.sh,
# e.g. results/paper-dc0.05): then the figures are drawn from the runs' CSV tables, the same numbers; Fig. 2a
# (per-grain strain) is left out, and Fig. 3b takes the group's committed fits instead of fitting anew.
set -euo pipefail
OUT=${1:?usage: reproduction_figures.sh OUTDIR FIGDIR [BUILD_DIR]}
FIG=${2:?usage: reproduction_figures.sh OUTDIR FIGDIR [BUILD_DIR]}
BUILD=${3:-build/release}
MAIN=${MAIN_GROUP:-p1e-4}
OTHER=${OTHER_GROUP:-p2e-5}
SHOWN=${SHOWN_SIGMA:-4e-07}
OTHER_SHOWN=${OTHER_SHOWN_SIGMA:-8e-08}
PY=/usr/bin/python3
P=$(dirname "$0")/plots
export MPLBACKEND=Agg HDF5_USE_FILE_LOCKING=FALSE
mkdir -p "$FIG"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# into NAME CMD...: the lines CMD prints, as the array NAME; a failing CMD stops the script (a process
# substitution would hide its status)
into() {
  local name=$1; shift
  "$@" > "$TMP/lines" || { echo "reproduction_figures: error: $1 failed" >&2; exit 1; }
  mapfile -t "$name" < "$TMP/lines"
}

# The complete main runs of a group (status "done" in summary.json): runs_of GROUP gives its first packing's,
# in sigma order; runs_of GROUP SIGMA gives that sigma_ext's on every packing (the packings' spread and mean).
runs_of() {
  $PY - "$OUT" "$(dirname "$0")" "$@" <<'EOF'
import math, sys
sys.path.insert(0, sys.argv.pop(2))
from reproduction_data import study_summary
rows = [r for r in study_summary(sys.argv[1])["rows"] if r["group"] == sys.argv[2] and r["kind"] == "main"]
if len(sys.argv) > 3:
    rows = [r for r in rows if math.isclose(r["sigma_ext"], float(sys.argv[3]), rel_tol=1e-9)]
elif rows:
    rows = sorted((r for r in rows if r["packing"] == rows[0]["packing"]), key=lambda r: r["sigma_ext"])
for r in rows:
    if r.get("status") == "done":
        print(r["run"])
    else:
        print(f"reproduction_figures: {sys.argv[2]}/{r['run']} left out (status {r.get('status')}, "
              f"t/tau_1 = {r.get('t_over_tau1')})", file=sys.stderr)
EOF
}
tau1_of() { $PY -c "import json,sys; print(json.load(open(sys.argv[1]))['tau1'])" "$OUT/$1/tau1.json"; }
# A run's analysis NAME: its HDF5 file, or the directory of its CSV tables where only those were kept.
an() { if [ -f "$1/$2.h5" ]; then echo "$1/$2.h5"; else echo "$1/$2_csv"; fi; }
# The fits of a group: the study's group fit, or the batches over its finished runs.
fits_of() {
  if [ -f "$OUT/$1/fit.json" ]; then echo "$OUT/$1/fit.json"; else ls "$OUT/$1"/fit_partial*.json; fi
}

into main_runs runs_of "$MAIN"
if [ ${#main_runs[@]} -eq 0 ]; then
  echo "reproduction_figures: error: no complete main run of group $MAIN in $OUT" >&2
  exit 1
fi
G="$OUT/$MAIN"
TAU1=$(tau1_of "$MAIN")
into FIT fits_of "$MAIN"
uniform=()
for r in "${main_runs[@]}"; do uniform+=("$(an "$G/$r" uniform)"); done
shown=""
for r in "${main_runs[@]}"; do [[ $r == sigma${SHOWN}_* ]] && shown="$G/$r"; done
[ -n "$shown" ] || shown="$G/${main_runs[-1]}"

echo "== Figs. 1a, 1b: ${#uniform[@]} runs of $MAIN (tau_1 = $TAU1 t_0)"
$PY "$P/fig1a_gamma.py" "${uniform[@]}" --fit "${FIT[@]}" --tau1 "$TAU1" --out "$FIG/fig1a_gamma"
$PY "$P/fig1b_volumetric.py" "${uniform[@]}" --fit "${FIT[@]}" --tau1 "$TAU1" --out "$FIG/fig1b_volumetric"
# Fig. 1b over the packings: eps_v at one sigma_ext on every packing of each pressure, and their mean.
for pair in "$MAIN:$SHOWN" "$OTHER:$OTHER_SHOWN"; do
  grp=${pair%%:*}; sig=${pair#*:}
  into at_sigma runs_of "$grp" "$sig"
  [ ${#at_sigma[@]} -gt 0 ] || continue
  files=(); for r in "${at_sigma[@]}"; do files+=("$(an "$OUT/$grp/$r" uniform)"); done
  into gfit fits_of "$grp"
  echo "== Fig. 1b over the packings: ${#files[@]} runs of $grp at sigma_ext = $sig"
  $PY "$P/fig1b_volumetric.py" "${files[@]}" --fit "${gfit[@]}" --tau1 "$(tau1_of "$grp")" --mean \
      --out "$FIG/fig1b_packings_$grp"
done
echo "== Figs. 2a-c, 3a: $shown"
if [ -f "$shown/intervals.h5" ] && [ -f "$shown/traj.h5" ]; then
  $PY "$P/fig2a_maps.py" "$shown/intervals.h5" --trajectory "$shown/traj.h5" --tau1 "$TAU1" --out "$FIG/fig2a_maps"
else
  echo "reproduction_figures: Fig. 2a left out: it needs $shown/intervals.h5 and traj.h5 (per-grain strain)" >&2
fi
$PY "$P/fig2b_pdfs.py" "$(an "$shown" intervals)" --tau1 "$TAU1" --out "$FIG/fig2b_pdfs"
$PY "$P/fig2c_correlation.py" "$(an "$shown" intervals)" --tau1 "$TAU1" --out "$FIG/fig2c_correlation"
$PY "$P/fig3a_rates.py" "$(an "$shown" log)" --tau1 "$TAU1" --out "$FIG/fig3a_rates"

into other_runs runs_of "$OTHER"
# Each pressure's runs are fitted in their own group's tau_1 (S over t >= 2 tau_1 of that group); from tables
# (no HDF5 file to fit) the group's own fits are used, made the same way (docs/reproduction.md).
fit3b() {  # GROUP ANALYSIS...: prints the fit files to draw with
  local grp=$1; shift
  if [[ $1 == *.h5 ]]; then
    "$BUILD/bin/creepkit-fit" "$@" -o "$FIG/fit3b_$grp.json" --csv "$FIG/fit3b_$grp.csv" \
        --tau1 "$(tau1_of "$grp")" --allow-unconverged -q >&2 || return 1
    echo "$FIG/fit3b_$grp.json"
  else
    fits_of "$grp"
  fi
}
both=("${uniform[@]}")
into fits fit3b "$MAIN" "${uniform[@]}"
focus=$MAIN
if [ ${#other_runs[@]} -gt 0 ]; then
  other=()
  for r in "${other_runs[@]}"; do other+=("$(an "$OUT/$OTHER/$r" uniform)"); done
  into more fit3b "$OTHER" "${other[@]}"
  both+=("${other[@]}")
  fits+=("${more[@]}")
  focus=$OTHER
else
  echo "reproduction_figures: no complete main run of $OTHER: Fig. 3b shows $MAIN only" >&2
fi
echo "== Fig. 3b: S(gamma) at $focus, inset over ${#both[@]} runs"
P_FOCUS=$($PY -c "import json,sys; print(json.load(open(sys.argv[1]))['pressure'])" "$OUT/$focus/tau1.json")
$PY "$P/fig3b_s_vs_gamma.py" "${both[@]}" --fit "${fits[@]}" --pressure "$P_FOCUS" \
    --out "$FIG/fig3b_s_vs_gamma"
echo "figures: $FIG/*.png (and .pdf)"
