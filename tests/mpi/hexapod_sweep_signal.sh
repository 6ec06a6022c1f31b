#!/bin/sh
# SIGTERM pending on one rank of a 2-rank sweep (or on both) when it starts: that rank runs none of its runs,
# the job ends (no rank waits forever), and rank 0 writes the partial summary of the runs that finished.
#   hexapod_sweep_signal.sh MPIRUN WORKDIR PROGRAM SIGNALLED_RANK|all
set -u
mpirun=$1 work=$2 program=$3 signalled=$4
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work"
timeout 30 $mpirun -np 2 --oversubscribe --allow-run-as-root perl "$here/with_pending_signal.pl" "$signalled" \
  "$program" sweep --body paper --seeds 3 --lr 0.1,0.2 --ticks 160 --threads 1 --quiet --out "$work/sweep" \
  > "$work/stdout" 2> "$work/stderr"
status=$?
cat "$work/stderr"
if [ "$status" -eq 124 ]; then echo "HANG: the job did not end within 30 s"; exit 1; fi
[ "$status" -eq 143 ] || { echo "job exit status $status, not 143"; exit 1; }
# Run k goes to rank k mod 2: rank 0 has runs 0, 2, 4 (lr 0.1 seeds 1 and 3, lr 0.2 seed 2), rank 1 the rest.
case $signalled in
  0) finished=3 rows="0.10000000000000001,2 0.20000000000000001,1 0.20000000000000001,3" ;;
  1) finished=3 rows="0.10000000000000001,1 0.10000000000000001,3 0.20000000000000001,2" ;;
  all) finished=0 rows="" ;;
esac
grep -qxF "rank 0: ganglion-hexapod sweep: SIGTERM: stopped after $finished of 6 runs; the finished ones are in \
$work/sweep/runs.csv and $work/sweep/summary.json" "$work/stderr" || { echo "no partial-summary line"; exit 1; }
expected=$(for r in $rows; do echo "paper,paper,$r"; done)
actual=$(tail -n +2 "$work/sweep/runs.csv" | cut -d, -f1,2,3,4)
[ "$actual" = "$expected" ] || { printf 'runs.csv has\n%s\nnot\n%s\n' "$actual" "$expected"; exit 1; }
grep -qx '  "runs": '"$finished"',' "$work/sweep/summary.json" || { echo "summary.json: runs is not $finished"; exit 1; }
tr -d ' \n' < "$work/sweep/summary.json" | grep -q '"stopped":{"runs_requested":6,"signal":"SIGTERM"}' ||
  { echo "summary.json does not say the sweep stopped"; exit 1; }
echo "rank $signalled signalled: the job ended with status 143 and a partial summary of $finished runs"
