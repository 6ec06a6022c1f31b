#!/bin/sh
# Regenerates the run-folder figures that docs/hexapod.md shows (docs/img/hexapod_*.png), one image of each
# kind that `ganglion-hexapod replay` draws for a run folder, with this build's ganglion-hexapod and
# apps/hexapod/plots.py. (The sweep kinds, Fig. 7a and 7b, are docs/img/physics_fig7*.png, from the sweeps
# that docs/paper-reproduction.md describes.)
#
#   tools/make_hexapod_figures.sh [BUILD_DIR]    (default build/release; needs /usr/bin/python3 with matplotlib)
#
# The run: the improved rule learning on the fast MuJoCo body, seed 1, 400 ticks.
#   hexapod_fig6a_legs_moving.png          legs moving per tick (the paper's Fig. 6a)
#   hexapod_fig6b_accumulated_reward.png   accumulated reward (Fig. 6b)
#   hexapod_fig7c_weights.png              the CPG's weights over the run (Fig. 7c)
#   hexapod_spike_raster.png               the spikes of the input, gyro and CPG neurons
set -eu
source_dir=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${1:-$source_dir/build/release}
hexapod=$build_dir/apps/ganglion-hexapod
out=$source_dir/docs/img
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$hexapod" learn --body mujoco-fast --rule improved --seed 1 --ticks 400 --quiet --out "$work/run" > /dev/null
/usr/bin/python3 "$source_dir/apps/hexapod/plots.py" "$work/run" > /dev/null
for kind in fig6a_legs_moving fig6b_accumulated_reward fig7c_weights spike_raster; do
  cp "$work/run/plots/$kind.png" "$out/hexapod_$kind.png"
done
