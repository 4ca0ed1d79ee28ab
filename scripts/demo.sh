#!/usr/bin/env bash
# The main job on the embedded default in data/ (called by `make demo` with the build directory).
# Until the simulate-then-analyze pipeline exists, the most complete chain is re-analysis: a real LAMMPS
# trajectory (data/demo/README.md) through creepkit-analyze, then an overview figure.
set -euo pipefail
BUILD=${1:-build/release}
BIN="$BUILD/bin"
OUT=${CREEPKIT_DEMO_OUT:-out/demo}
mkdir -p "$OUT"
echo "== creepkit-analyze on data/demo/lammps_creep.dump (500-atom LJ glass creeping under uniaxial stress)"
"$BIN/creepkit-analyze" data/demo/lammps_creep.dump -o "$OUT/analysis.h5" --csv "$OUT/csv" \
    --neighbors cutoff --cutoff 1.4 --pairs reference --reference 0 --time-per-step 0.005
echo "== figure"
/usr/bin/python3 scripts/plots/analysis_overview.py "$OUT/analysis.h5" "$OUT/overview.png"
echo
echo "demo: results in $OUT/analysis.h5, tables in $OUT/csv/ (pairs, macro, correlation, pdf),"
echo "      figure in $OUT/overview.png"
