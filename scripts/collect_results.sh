#!/usr/bin/env bash
# Copies the small outputs of a creepkit-study run into a directory meant for git (docs/reproduction.md):
#   scripts/collect_results.sh [--piece] OUTDIR DEST
# --piece: OUTDIR ran a part of a study (a subset INI, docs/reproduction.md "Order") and DEST gathers the
# parts: only the runs (the pilot is one), their stamps and the packings' summaries are copied, not
# summary.csv/json nor the group's fit files, which cover that part alone. Refused when DEST holds a
# summary.json or a group's tau1.json that differs from the piece's. scripts/reproduction_checks.py then rebuilds the rows from
# the stamps and joins the fits made over DEST's runs (scripts/reproduction_data.py).
# Kept: summary.csv/json; per group tau1.json, the fits (JSON, CSV), the jamming summaries of packings the
# study made; per run the macroscopic series and the per-pair statistics of its analyses as gzipped CSV
# (uniform_csv/{macro,pairs}.csv, log_csv/pairs.csv, intervals_csv/{pairs,correlation,pdf}.csv); every
# step's stamp (command, wall and CPU time, peak memory); per run the contact changes of its trajectory
# (contacts.json, scripts/reproduction_data.py). Not kept: trajectories, checkpoints, the HDF5 analyses
# (per-grain data), per-frame PDFs of the uniform and log analyses, logs.
set -euo pipefail
PIECE=0
if [ "${1:-}" = --piece ]; then PIECE=1; shift; fi
OUT=${1:?usage: collect_results.sh [--piece] OUTDIR DEST}
DEST=${2:?usage: collect_results.sh [--piece] OUTDIR DEST}
mkdir -p "$DEST"
if [ $PIECE = 1 ]; then
  # pieces are scored from the stamps; a complete study's summary.json in DEST would hide them
  if [ -f "$DEST/summary.json" ]; then
    echo "collect_results.sh: error: $DEST/summary.json: DEST holds a complete study's summary; a piece cannot be added" >&2
    exit 1
  fi
  # every piece of a study times its runs in the same tau_1
  for t in "$OUT"/*/tau1.json; do
    [ -f "$t" ] || continue
    d="$DEST/$(basename "$(dirname "$t")")/tau1.json"
    if [ -f "$d" ] && ! cmp -s "$t" "$d"; then
      echo "collect_results.sh: error: $t differs from $d (a piece of another study?)" >&2
      exit 1
    fi
  done
else
  cp -p "$OUT"/summary.csv "$OUT"/summary.json "$DEST"/
fi
mkdir -p "$DEST/state"
for s in "$OUT"/state/*.json; do
  [ -f "$s" ] || continue
  b=$(basename "$s" .json)
  case $b in *.started) continue ;; esac
  # a piece keeps the stamps of its runs (GROUP.RUN.STEP), not those of its group steps (GROUP.fit,
  # GROUP.jam.SEED, ...); group names may hold dots, so the group is the longest prefix with a directory
  keep=0
  if [ $PIECE = 0 ]; then keep=1; else
    grp=$b
    while [[ $grp == *.* ]]; do
      grp=${grp%.*}
      if [ -d "$OUT/$grp" ]; then
        rest=${b#"$grp".}; run=${rest%.*}
        [ "$rest" != "$run" ] && [ -d "$OUT/$grp/$run" ] && keep=1
        break
      fi
    done
  fi
  [ $keep = 1 ] && cp -p "$s" "$DEST/state/"
done
for g in "$OUT"/*/; do
  g=${g%/}
  name=$(basename "$g")
  case $name in logs|state) continue ;; esac
  [ -f "$g/tau1.json" ] || [ -d "$g/packings" ] || continue
  mkdir -p "$DEST/$name"
  for f in tau1.json fit.json fit.csv fit_sensitivity.json fit_sensitivity.csv fit_partial.json fit_partial.csv; do
    [ $PIECE = 1 ] && [ "$f" != tau1.json ] && continue
    [ -f "$g/$f" ] && cp -p "$g/$f" "$DEST/$name/"
  done
  if [ -d "$g/packings" ]; then
    mkdir -p "$DEST/$name/packings"
    cp -p "$g"/packings/*.json "$DEST/$name/packings/" 2>/dev/null || true
  fi
  for r in "$g"/*/; do
    r=${r%/}
    run=$(basename "$r")
    [ "$run" = packings ] && continue
    for f in uniform_csv/macro.csv uniform_csv/pairs.csv log_csv/pairs.csv intervals_csv/pairs.csv \
             intervals_csv/correlation.csv intervals_csv/pdf.csv fit.json; do
      [ -f "$r/$f" ] || continue
      mkdir -p "$DEST/$name/$run/$(dirname "$f")"
      case $f in
        *.csv) gzip -9 -n -c "$r/$f" > "$DEST/$name/$run/$f.gz" ;;
        *) cp -p "$r/$f" "$DEST/$name/$run/$f" ;;
      esac
    done
    # the contact changes of a finished creep step only (a running one's trajectory is still being written)
    if [ -f "$r/traj.h5" ] && [ -f "$g/tau1.json" ] && [ -f "$OUT/state/$name.$run.creep.json" ]; then
      tau1=$(/usr/bin/python3 -c "import json,sys; print(repr(json.load(open(sys.argv[1]))['tau1']))" "$g/tau1.json")
      mkdir -p "$DEST/$name/$run"
      /usr/bin/python3 "$(dirname "$0")/reproduction_data.py" contacts "$r" "$tau1" > "$DEST/$name/$run/contacts.json.tmp"
      mv "$DEST/$name/$run/contacts.json.tmp" "$DEST/$name/$run/contacts.json"
    fi
  done
done
du -sh "$DEST"
