#!/bin/sh
# The LAMMPS backend's cost per creep step (fix creepkit/overdamped + pair_style creepkit/overlap, RKC2 with
# 13 stages) at N = 4096, 32768 and 262144 (the shipped jammed packing replicated 1, 2 and 4 times along each
# lattice vector) on 1 and 2 MPI ranks: the median of REPEAT runs of in.creep_step, and the peak memory
# summed over the ranks (GNU time's maximum resident set size), per grain at the largest N.
#   sh bench/lammps/creep_step.sh [BIN_DIR (build/release/bin)] [REPEAT (3)]
set -eu
bin=${1:-build/release/bin}
repeat=${2:-3}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# No --oversubscribe: it unbinds the ranks from the cores and lets idle ranks yield (2 ranks then ran 2x
# slower on 2 free cores). Needs 2 cores.
mpi="mpiexec"
[ "$(id -u)" = 0 ] && mpi="$mpi --allow-run-as-root"
"$bin/creepkit-export" "$here/../../data/packings/oct_n4096_p1e-4_s4096.h5" --format lammps-data -o "$work/r1.data" > /dev/null
for r in 2 4; do /usr/bin/python3 "$here/replicate_data.py" "$work/r1.data" "$work/r$r.data" $r; done
echo "| N | ranks | per creep step (13 evaluations) [ms] | per evaluation [ms] | grain-steps/s | peak memory [MB] | per grain [kB] |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
for r in 1 2 4; do
  steps=$((r == 1 ? 10 : (r == 2 ? 4 : 2)))
  for np in 1 2; do
    : > "$work/times"
    for k in $(seq "$repeat"); do
      OMP_NUM_THREADS=1 $mpi -n $np /usr/bin/time -f "rss %M" "$bin/creepkit-lmp" -in "$here/in.creep_step" -log none \
        -var data "$work/r$r.data" -var steps $steps > "$work/out" 2>&1
      loop=$(grep "Loop time" "$work/out" | tail -1 | awk '{print $4}')
      rss=$(grep "^rss" "$work/out" | awk '{s += $2} END {print s}')
      echo "$loop $rss" >> "$work/times"
    done
    sort -n "$work/times" | awk -v n=$((4096 * r * r * r)) -v s=$steps -v np=$np -v c="$repeat" '
      { t[NR] = $1; m[NR] = $2 } END {
        med = t[int((NR + 1) / 2)]; step = 1000 * med / s
        printf "| %d | %d | %.1f | %.2f | %.3g | %.0f | %.2f |\n", n, np, step, step / 13, n * s / med, m[NR] / 1024, m[NR] / n }'
  done
done
