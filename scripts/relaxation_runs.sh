#!/bin/bash
# The fixed-cell stress-relaxation runs of docs/relaxation.md, one at a time on one thread.
#
#   scripts/relaxation_runs.sh OUTDIR PACKING EPS LABEL [LAST_LEG]
#
# Runs the legs of one relaxation into OUTDIR/LABEL_{heun,L2,L3,L4}.h5, each leg started from the previous
# leg's last frame (--fixed-cell, no step of its own):
#   heun  Heun, default dt (0.513 t_0), the step EPS at t = 0, to t = 600      dense series every 1
#   L2    RKC2:8,   dt = 15,   t = 600 .. 12 000                               every 60
#   L3    RKC2:36,  dt = 300,  t = 12 000 .. 1.2e5                             every 1200
#   L4    RKC2:100, dt = 2500, t = 1.2e5 .. 1e6 (skipped if LAST_LEG = L3)     every 5000
# Frames: 10 per decade from 0.5 t_0 in the first leg, then at the absolute times 10^(k/10).
# A leg whose checkpoint says it is complete is skipped; an interrupted one continues with --resume.
# CREEPKIT_CREEP overrides the binary (default build/release/bin/creepkit-creep).
set -euo pipefail
[ $# -ge 4 ] || { sed -n 2,14p "$0"; exit 2; }
out=$1 packing=$2 eps=$3 label=$4 last=${5:-L4}
bin=$(realpath "${CREEPKIT_CREEP:-$(dirname "$0")/../build/release/bin/creepkit-creep}")
packing=$(realpath "$packing")
common=(--fixed-cell --threads 1 --checkpoint-every 5min -q)
mkdir -p "$out"
cd "$out"

frames_at() {  # leg-relative times of the absolute frames 10^(k/10) in (t0, t1], and t1
  /usr/bin/python3 -c "
import math, sys
t0, t1 = $1, $2
ts = [10 ** (k / 10) for k in range(math.floor(10 * math.log10(t0)) + 1, math.floor(10 * math.log10(t1)) + 1)]
print(','.join(f'{t - t0:.6g}' for t in [t for t in ts if t0 < t < t1 * (1 - 1e-9)] + [t1]))"
}

run() {  # output, then the creepkit-creep arguments; resumes an interrupted leg, skips a finished one
  local o=$1
  shift
  if [ -e "$o.ckpt" ]; then
    if [ -e "$o.done" ]; then return 0; fi
    "$bin" "$@" -o "$o" "${common[@]}" --resume
  else
    "$bin" "$@" -o "$o" "${common[@]}"
  fi
  touch "$o.done"
}

leg() {  # from to name integrator dt every
  run "${label}_$3.h5" "$prev" --frames-per-decade 0 --frames-at "$(frames_at "$1" "$2")" --duration $(($2 - $1)) \
    --integrator "$4" --dt "$5" --observables-every "$6"
  prev=${label}_$3.h5
}

run "${label}_heun.h5" "$packing" --frames-per-decade 10 --step-strain-xx "$eps" --duration 600 --frames-log-from 0.5 \
  --observables-every 1
prev=${label}_heun.h5
leg 600 12000 L2 rkc2:8 15 60
leg 12000 120000 L3 rkc2:36 300 1200
[ "$last" = L3 ] || leg 120000 1000000 L4 rkc2:100 2500 5000
