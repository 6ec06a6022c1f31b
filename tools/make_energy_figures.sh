#!/bin/sh
# Regenerates the energy figures that docs/energy.md shows (docs/img/energy_*.png) with this build's
# ganglion-energy and apps/energy/plot_energy.py, so the figures are what the code gives today.
#
#   tools/make_energy_figures.sh [BUILD_DIR]     (default build/release; needs /usr/bin/python3 with matplotlib)
#
#   energy_hexapod.png           the hexapod learning, 20 seeds, per median run's work (one run to convergence)
#   energy_cuba.png              CUBA, 1 s, per synaptic operation
#   energy_paper_arithmetic.png  the `paper` profile beside `loihi`, for the hexapod's median run: the seed
#                                paper's arithmetic reproduced, next to the full accounting
set -eu
source_dir=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${1:-$source_dir/build/release}
energy=$build_dir/apps/ganglion-energy
plot="/usr/bin/python3 $source_dir/apps/energy/plot_energy.py"
out=$source_dir/docs/img
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$energy" --workload hexapod --seeds 20 --json "$work/hexapod.json" > /dev/null
"$energy" --workload cuba --json "$work/cuba.json" > /dev/null
$plot "$work/hexapod.json" --per run -o "$out/energy_hexapod.png"
$plot "$work/cuba.json" --per synaptic-operation -o "$out/energy_cuba.png"
$plot "$work/hexapod.json" --per run --profile paper --profile loihi -o "$out/energy_paper_arithmetic.png"
