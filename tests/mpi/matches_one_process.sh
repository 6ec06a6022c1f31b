#!/bin/sh
# Runs a program in one process and under mpirun, and checks that a user sees the same: the printed results
# (less the wall-clock and CPU-time lines) and every output file, byte for byte.
#   matches_one_process.sh MPIRUN RANKS THREADS WORKDIR cuba PROGRAM
#   matches_one_process.sh MPIRUN RANKS THREADS WORKDIR run PROGRAM CIRCUIT
set -eu
mpirun=$1 ranks=$2 threads=$3 work=$4 kind=$5 program=$6 circuit=${7:-}
rm -rf "$work" && mkdir -p "$work"
timing='^simulation_seconds:\|^simulation_cpu_seconds:'
run_one() {  # $1: launcher prefix (empty for one process), $2: output name
  if [ "$kind" = cuba ]; then
    $1 "$program" --seconds 0.05 --threads "$threads" --seed 7 --spikes "$work/$2.csv" |
      grep -v "$timing" > "$work/$2.txt"
  else
    $1 "$program" "$circuit" --ticks 300 --seed 5 --threads "$threads" --out "$work/$2" > "$work/$2.txt"
  fi
}
run_one "" one
run_one "$mpirun -np $ranks --oversubscribe --allow-run-as-root" ranks
diff "$work/one.txt" "$work/ranks.txt"
if [ "$kind" = cuba ]; then
  cmp "$work/one.csv" "$work/ranks.csv"
  files=1
else
  files=0
  for f in "$work/one"/*; do
    cmp "$f" "$work/ranks/$(basename "$f")"
    files=$((files + 1))
  done
  [ "$(ls "$work/one" | wc -l)" = "$(ls "$work/ranks" | wc -l)" ]
fi
echo "identical: printed results and $files file(s) at $ranks ranks x $threads thread(s)"
