#!/bin/sh
# A ganglion-hexapod sweep in one process and under mpirun at RANKS ranks: the same printed results and the
# same sweep folder (made_by.json, config.json, runs.csv, summary.json), byte for byte.
#   hexapod_sweep_matches_one_process.sh MPIRUN RANKS WORKDIR PROGRAM paper|mujoco
set -eu
mpirun=$1 ranks=$2 work=$3 program=$4 body=$5
rm -rf "$work" && mkdir -p "$work"
if [ "$body" = paper ]; then
  # 3 seeds x 2 learning rates; at 160 ticks half the runs converge.
  sweep="sweep --body paper --seeds 3 --lr 0.1,0.2 --ticks 160 --threads 2"
else
  # A physics body with randomised draws: physics summaries, speeds and draws travel to rank 0 too.
  sweep="sweep --body mujoco-fast --rule improved --seeds 2 --lr 0.1,0.2 --ticks 40 --threads 1 --randomize all"
fi
"$program" $sweep --out "$work/one" > "$work/one.txt"
$mpirun -np "$ranks" --oversubscribe --allow-run-as-root "$program" $sweep --out "$work/ranks" > "$work/ranks.txt"
sed "s|$work/ranks|$work/one|" "$work/ranks.txt" | diff "$work/one.txt" -
files=0
for f in "$work/one"/*; do
  cmp "$f" "$work/ranks/$(basename "$f")"
  files=$((files + 1))
done
[ "$(ls "$work/one" | wc -l)" = "$(ls "$work/ranks" | wc -l)" ]
[ "$files" = 4 ]
echo "identical: printed results and $files files of a $body sweep at $ranks ranks"
