#!/bin/sh
# CUBA × 16 through ganglion-run: one process × 1 thread against `mpirun -np 2` × 1 thread, each the
# best of three, whole program wall-clock (both ranks build the whole network, so the build is in it).
# Prints both times, their ratio and the spike counts (which must be equal).
#   bench/mpi/run_cuba_x16.sh [BUILD_DIR] [TICKS]
set -eu
build=${1:-build/release} ticks=${2:-2000}
here=$(dirname "$0")
run=$build/apps/ganglion-run
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
best() {  # $1: launcher prefix; prints the best wall-clock of three runs and the circuit's summary line
  best_time=""
  for i in 1 2 3; do
    rm -rf "$work/out"
    start=$(date +%s.%N)
    $1 "$run" "$here/cuba_x16.yaml" --ticks "$ticks" --threads 1 --out "$work/out" > "$work/stdout"
    end=$(date +%s.%N)
    best_time=$(awk -v s="$start" -v e="$end" -v b="$best_time" 'BEGIN { t = e - s; print (b == "" || t < b) ? t : b }')
  done
  head -1 "$work/stdout"
}
best ""
one=$best_time
best "mpirun -np 2 --oversubscribe --allow-run-as-root"
two=$best_time
printf 'one process x 1 thread: %.3f s\nmpirun -np 2 x 1 thread: %.3f s\nratio (one / two ranks): %.3f\n' \
  "$one" "$two" "$(awk -v a="$one" -v b="$two" 'BEGIN { print a / b }')"
