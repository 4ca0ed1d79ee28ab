#!/usr/bin/env bash
# The main job on the embedded default in data/ (called by `make demo` with the build directory).
set -euo pipefail
BUILD=${1:-build/release}
BIN="$BUILD/bin"
OUT=${CREEPKIT_DEMO_OUT:-out/demo}
mkdir -p "$OUT"

if [ -x "$BIN/creepkit-analyze" ] && [ -f data/demo/lammps_creep.dump ]; then
  echo "== creepkit-analyze on data/demo/lammps_creep.dump (a LAMMPS trajectory, see data/demo/README.md)"
  "$BIN/creepkit-analyze" data/demo/lammps_creep.dump -o "$OUT/analysis.h5" --csv "$OUT/csv" \
      --neighbors cutoff --cutoff 1.3 --pairs reference --reference 0
  echo "demo: analysis in $OUT/analysis.h5, tables in $OUT/csv/"
else
  echo "== creepkit-cell: the LAMMPS sample box in both gauges, strained against its first frame"
  "$BIN/creepkit-cell" --lammps 2.9876,2.9876,2.9876,0.59752,0.44814,0.29876 \
      --ref-lammps 2.9876,2.9876,2.9876,0,0,0 | tee "$OUT/cell.json"
  echo "demo: wrote $OUT/cell.json"
fi
