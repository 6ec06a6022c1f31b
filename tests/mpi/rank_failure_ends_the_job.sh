#!/bin/sh
# Rank 0 cannot open its run folder (--out names a file) while rank 1 has gone on into the run: the job
# must end, not hang in the exchange, with the failing rank and the cause on standard error.
#   rank_failure_ends_the_job.sh MPIRUN PROGRAM CIRCUIT WORKDIR
set -u
mpirun=$1 program=$2 circuit=$3 work=$4
rm -rf "$work" && mkdir -p "$work" && echo "not a folder" > "$work/out"
timeout 30 $mpirun -np 2 --oversubscribe --allow-run-as-root "$program" "$circuit" --ticks 100000 --threads 1 \
  --out "$work/out" > "$work/stdout" 2> "$work/stderr"
status=$?
cat "$work/stderr"
if [ "$status" -eq 124 ]; then echo "HANG: the job did not end within 30 s"; exit 1; fi
if [ "$status" -eq 0 ]; then echo "the job succeeded, but rank 0 could not write"; exit 1; fi
# The cause, then which rank ended the job and with what status (mpirun passes MPI_Abort's code on).
grep -qxF "rank 0: ganglion-run: --out $work/out: exists and is not a folder" "$work/stderr" || exit 1
grep -qxF "rank 0: ganglion-run: rank 0 of 2 failed (exit status 2, the cause is above); ending the job" "$work/stderr" ||
  exit 1
[ "$status" -eq 2 ] || { echo "job exit status $status, not 2"; exit 1; }
echo "the job ended with rank 0's cause and exit status 2"
