#!/bin/sh
# CUBA × 16, Simulator::run alone: one process × 1 thread against `mpirun -np 2` × 1 thread, alternating,
# ROUNDS rounds (default 5); prints every line of ganglion-cuba-ranks, then the best of each and their ratio.
#   bench/mpi/run_cuba_x16.sh [BUILD_DIR] [TICKS] [ROUNDS]
set -eu
build=${1:-build/release} ticks=${2:-2000} rounds=${3:-5}
program=$build/bench/ganglion-cuba-ranks
out=$(mktemp)
trap 'rm -f "$out"' EXIT
i=0
while [ "$i" -lt "$rounds" ]; do
  "$program" 16 "$ticks" | tee -a "$out"
  mpirun -np 2 --oversubscribe --allow-run-as-root "$program" 16 "$ticks" | tee -a "$out"
  i=$((i + 1))
done
awk '{ s[$2] = (s[$2] == "" || $10 < s[$2]) ? $10 : s[$2] }
     END { printf "best seconds: 1 process %.4f, 2 ranks %.4f; speed-up %.2f\n", s[1], s[2], s[1] / s[2] }' "$out"
