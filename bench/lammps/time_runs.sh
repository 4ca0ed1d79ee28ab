#!/bin/sh
# Times force evaluations of a LAMMPS deck of this directory (docs/lammps.md, "Performance"): runs it
# REPEATS times on RANKS MPI ranks and prints, per repeat, the loop time and the Pair time of its second
# run (run STEPS) divided by STEPS, then the medians. One OpenMP thread per rank.
#   time_runs.sh LMP DECK DATA RANKS REPEATS STEPS
#   e.g. time_runs.sh build/release/bin/creepkit-lmp bench/lammps/overlap.in n4096.data 2 5 100
set -eu
lmp=$1 deck=$2 data=$3 ranks=$4 repeats=$5 steps=$6
log=$(mktemp)
trap 'rm -f "$log"' EXIT
k=0
while [ "$k" -lt "$repeats" ]; do
  if [ "$ranks" -eq 1 ]; then
    OMP_NUM_THREADS=1 "$lmp" -in "$deck" -var data "$data" -var steps "$steps" -log none > "$log"
  else
    # No --oversubscribe: it unbinds the ranks from the cores and lets idle ranks yield (2 ranks then ran
    # no faster than 1 on 2 free cores). RANKS must not exceed the cores.
    OMP_NUM_THREADS=1 mpirun --allow-run-as-root -np "$ranks" -x OMP_NUM_THREADS \
      "$lmp" -in "$deck" -var data "$data" -var steps "$steps" -log none > "$log"
  fi
  # The second "Loop time" line and the second "Pair |" line belong to run STEPS.
  loop=$(grep '^Loop time of' "$log" | sed -n 2p | awk '{print $4}')
  pair=$(grep '^Pair  *|' "$log" | sed -n 2p | awk -F'|' '{print $3}')
  echo "$loop $pair" | awk -v s="$steps" '{printf "repeat: loop %.4g s, pair %.4g s per force evaluation\n", $1 / s, $2 / s}'
  echo "$loop $pair" >> "$log.all"
  k=$((k + 1))
done
sort -g "$log.all" | awk -v s="$steps" '{l[NR] = $1} END {printf "median loop %.4g s per force evaluation\n", l[int((NR + 1) / 2)] / s}'
awk '{print $2}' "$log.all" | sort -g | awk -v s="$steps" '{p[NR] = $1} END {printf "median pair %.4g s per force evaluation\n", p[int((NR + 1) / 2)] / s}'
rm -f "$log.all"
