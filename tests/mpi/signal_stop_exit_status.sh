#!/bin/sh
# What mpirun returns after a SIGTERM stop of ganglion-run across 2 ranks (docs/scaling.md, "Running").
#   ranks   SIGTERM pending on every rank at start: the ranks agree on the stop, stop after the same tick,
#           rank 0 writes the run folder, and mpirun returns the lowest rank's non-zero status, rank 0's 143.
#   rank1   SIGTERM pending on rank 1 only: rank 0 reports the stop and returns 143 without MPI_Abort.
# A SIGTERM sent to mpirun itself makes mpirun exit 1 whatever the ranks return (Open MPI 4.1 sets that
# status in its own signal handler), and it SIGKILLs the ranks odls_base_sigkill_timeout seconds after
# forwarding the signal; docs/scaling.md says so. That case races with the SIGKILL, so it is not tested here.
#   signal_stop_exit_status.sh MPIRUN PROGRAM CIRCUIT WORKDIR ranks|rank1
set -u
mpirun=$1 program=$2 circuit=$3 work=$4 target=$5
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work"
signalled=all
[ "$target" = rank1 ] && signalled=1
timeout 30 "$mpirun" -np 2 --oversubscribe --allow-run-as-root perl "$here/with_pending_signal.pl" "$signalled" \
  "$program" "$circuit" --ticks 100000 --seed 5 --threads 1 --out "$work/out" > "$work/stdout" 2> "$work/stderr"
status=$?
if [ "$status" -eq 124 ]; then echo "HANG: the job did not end within 30 s"; exit 1; fi
cat "$work/stderr"
grep -q "^rank 0: ganglion-run: SIGTERM: stopped after [0-9]* of [0-9]* ticks; what they recorded is in $work/out\$" \
  "$work/stderr" || { echo "no stop line from rank 0"; exit 1; }
if grep -q "failed (exit status" "$work/stderr"; then echo "a rank ended the job with MPI_Abort"; exit 1; fi
tr -d ' \n' < "$work/out/config.json" | grep -q '"stopped_by":"SIGTERM"' || { echo "config.json: no stopped_by"; exit 1; }
[ "$status" -eq 143 ] || { echo "job exit status $status, not 143"; exit 1; }
echo "SIGTERM on $target: every rank stopped, rank 0 wrote the run folder, and mpirun exited with 143"
