#!/bin/sh
# What mpirun returns after a SIGTERM stop of ganglion-run across 2 ranks (docs/scaling.md, "Running").
#   mpirun  SIGTERM sent to mpirun itself: it forwards SIGTERM to the ranks, which agree on the stop, stop
#           after the same tick, and rank 0 writes the run folder and returns 143; mpirun exits with 1, the
#           status its own signal handler sets before any rank ends (Open MPI 4.1). The ranks get
#           odls_base_sigkill_timeout seconds (default 1) to end before a SIGKILL, and mpirun waits them out
#           even when the ranks end sooner, so the test allows 10.
#   ranks   SIGTERM pending on every rank at start, none on mpirun: mpirun returns the lowest rank's non-zero
#           status, rank 0's 143.
#   rank1   SIGTERM pending on rank 1 only: rank 0 reports the stop and returns 143 without MPI_Abort.
#   signal_stop_exit_status.sh MPIRUN PROGRAM CIRCUIT WORKDIR mpirun|ranks|rank1
set -u
mpirun=$1 program=$2 circuit=$3 work=$4 target=$5
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work"
launch="$mpirun -np 2 --oversubscribe --allow-run-as-root"
if [ "$target" = mpirun ]; then
  $launch --mca odls_base_sigkill_timeout 10 "$program" "$circuit" --ticks 100000000 --seed 5 --threads 1 --out "$work/out" \
    > "$work/stdout" 2> "$work/stderr" &
  job=$!
  # The run folder's made_by.json is written once the ranks are past their start (signal handlers installed).
  waited=0
  while [ ! -e "$work/out/made_by.json" ] && [ "$waited" -lt 200 ]; do sleep 0.1; waited=$((waited + 1)); done
  sleep 1
  kill -TERM "$job"
  waited=0
  while kill -0 "$job" 2> /dev/null && [ "$waited" -lt 300 ]; do sleep 0.1; waited=$((waited + 1)); done
  if kill -0 "$job" 2> /dev/null; then kill -KILL "$job"; echo "HANG: the job did not end within 30 s"; exit 1; fi
  wait "$job"
  status=$?
  expected=1
else
  signalled=all
  [ "$target" = rank1 ] && signalled=1
  timeout 30 $launch perl "$here/with_pending_signal.pl" "$signalled" "$program" "$circuit" --ticks 100000 --seed 5 --threads 1 \
    --out "$work/out" > "$work/stdout" 2> "$work/stderr"
  status=$?
  if [ "$status" -eq 124 ]; then echo "HANG: the job did not end within 30 s"; exit 1; fi
  expected=143
fi
cat "$work/stderr"
grep -q "^rank 0: ganglion-run: SIGTERM: stopped after [0-9]* of [0-9]* ticks; what they recorded is in $work/out\$" \
  "$work/stderr" || { echo "no stop line from rank 0"; exit 1; }
if grep -q "failed (exit status" "$work/stderr"; then echo "a rank ended the job with MPI_Abort"; exit 1; fi
tr -d ' \n' < "$work/out/config.json" | grep -q '"stopped_by":"SIGTERM"' || { echo "config.json: no stopped_by"; exit 1; }
[ "$status" -eq "$expected" ] || { echo "job exit status $status, not $expected"; exit 1; }
echo "SIGTERM to the $target: every rank stopped, rank 0 wrote the run folder, and mpirun exited with $status"
