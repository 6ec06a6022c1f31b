#!/bin/sh
# A circuit run under mpirun with --checkpoint-every, stopped by SIGTERM on one rank (pending from its start,
# with_pending_signal.pl), then resumed under mpirun at the same ranks, and from a copy of the stopped folder
# in one process, writes every file of an uninterrupted one-process run byte for byte (config.json aside).
#   resume_matches_one_process.sh MPIRUN RANKS WORKDIR PROGRAM CIRCUIT
set -eu
mpirun=$1 ranks=$2 work=$3 program=$4 circuit=$5
here=$(dirname "$0")
launch="$mpirun -np $ranks --oversubscribe --allow-run-as-root"
rm -rf "$work" && mkdir -p "$work"
"$program" "$circuit" --ticks 300 --seed 5 --quiet --out "$work/one"
status=0
$launch perl "$here/with_pending_signal.pl" 1 "$program" "$circuit" --ticks 300 --seed 5 --checkpoint-every 100 \
  --quiet --out "$work/ranks" 2> "$work/stop.log" || status=$?
grep -q '"state": "stopped"' "$work/ranks/config.json" || { cat "$work/stop.log"; echo "not stopped (exit $status)"; exit 1; }
cp -r "$work/ranks" "$work/single"
$launch "$program" "$circuit" --resume "$work/ranks" --quiet
"$program" "$circuit" --resume "$work/single" --quiet
files=0
for f in "$work/one"/*; do
  name=$(basename "$f")
  [ "$name" = config.json ] && continue
  cmp "$f" "$work/ranks/$name"
  cmp "$f" "$work/single/$name"
  files=$((files + 1))
done
grep -q '"state": "finished"' "$work/ranks/config.json"
grep -q '"state": "finished"' "$work/single/config.json"
echo "identical: $files file(s) after a SIGTERM at $ranks ranks, resumed at $ranks ranks and in one process"
