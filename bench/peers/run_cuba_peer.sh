#!/usr/bin/env bash
# Runs Brian2 2.5.1 cpp_standalone and ganglion-cuba on the same CUBA network, for the same model time, at the
# same thread count, in one go, and compares their run times, whole processes and mean rates.
#
#   bench/peers/run_cuba_peer.sh [--seconds S] [--scale K] [--threads N] [--seed M] [--repeat R]
#                                [--ganglion PATH] [--core-size C]
#
# S defaults to 1, K to 1 (4000·K neurons at p = 0.02/K, passed to both), N to 1 (Brian2 without OpenMP;
# N > 1 is Brian2's OpenMP with N threads and ganglion-cuba --threads N), M to 1, R (runs of each
# simulator, alternating) to 3. PATH defaults to $GANGLION_CUBA, else build/release/apps/ganglion-cuba under
# the repository. C is passed to ganglion-cuba --core-size (default: its own, 800 neurons a core within
# Loihi's limits at K = 1, 4000 without fan limits above).
# Run time excludes building: Brian2's code generation, compilation and network construction, ganglion's
# network construction. Brian2's standalone timer (device._last_run_time) is std::clock() without OpenMP,
# i.e. CPU time of the run loop, so at N = 1 the ratio divides ganglion's simulation_cpu_seconds by it;
# with OpenMP it is omp_get_wtime(), wall-clock, so at N > 1 the ratio divides ganglion's
# simulation_seconds (wall-clock) by it. The whole process is each binary from start to exit (network
# build, run, output; not Brian2's code generation or compilation), timed the same way for both by
# cuba_brian2.py: wall-clock around the child, and its user + system CPU time.
# Prints `key: value` lines; time_ratio is ganglion/brian2 of the fastest runs (target <= 0.25),
# time_ratio_paired_* the ratio within each pair, process_{wall,cpu}_ratio_paired_* the same for the
# whole processes, rate_difference_percent is 100·(ganglion − brian2)/brian2 (target within ±5).
# OMP_WAIT_POLICY, if set, reaches Brian2's OpenMP threads (it is printed as omp_wait_policy).
# The two networks are statistically identical, not the same draw: each simulator draws its own
# connectivity and initial potentials from the seed.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
seconds=1
scale=1
threads=1
seed=1
repeat=3
ganglion=${GANGLION_CUBA:-$repo/build/release/apps/ganglion-cuba}
core_size=()

usage() { sed -n '2,/^set -euo/p' "$0" | grep '^#' | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds=${2:?--seconds needs a value}; shift 2 ;;
    --scale) scale=${2:?--scale needs a value}; shift 2 ;;
    --threads) threads=${2:?--threads needs a value}; shift 2 ;;
    --seed) seed=${2:?--seed needs a value}; shift 2 ;;
    --repeat) repeat=${2:?--repeat needs a value}; shift 2 ;;
    --ganglion) ganglion=${2:?--ganglion needs a value}; shift 2 ;;
    --core-size) core_size=(--core-size "${2:?--core-size needs a value}"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "run_cuba_peer.sh: unknown flag '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if ! [[ "$threads" =~ ^[1-9][0-9]*$ ]]; then
  echo "run_cuba_peer.sh: --threads: expected a positive integer, got '$threads'" >&2
  exit 2
fi
if [[ ! -x "$ganglion" ]]; then
  echo "run_cuba_peer.sh: no ganglion-cuba at '$ganglion' (build it, or pass --ganglion PATH)" >&2
  exit 2
fi

value() { awk -v key="$1" -F': ' '$1 == key { print $2; exit }'; }
median() {
  printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
fastest() { printf '%s\n' "$@" | sort -g | head -1; }
ratios() {  # ratios NAME_OF_GANGLION_ARRAY NAME_OF_BRIAN2_ARRAY: g[i] / b[i], one a pair
  local -n g=$1 b=$2
  for ((i = 0; i < ${#g[@]}; ++i)); do awk -v g="${g[i]}" -v b="${b[i]}" 'BEGIN { printf "%.4f ", g / b }'; done
}

# Brian2 runs its compiled binary R times and runs ganglion-cuba right after each run, so the two are
# timed in the same moments of a shared machine; each pair also gives a ratio of its own.
ganglion_command="$(printf '%q ' "$ganglion" --seconds "$seconds" --scale "$scale" --seed "$seed" --threads "$threads" \
                    "${core_size[@]}")"
brian=$(/usr/bin/python3 -W ignore "$here/cuba_brian2.py" --seconds "$seconds" --scale "$scale" --seed "$seed" \
          --threads "$threads" \
          --repeat "$repeat" --alternate-with "$ganglion_command" 2> >(grep -v -i warning >&2))
brian_clock=$(value brian2_simulation_clock <<<"$brian")
brian_rate=$(value brian2_mean_rate_hz <<<"$brian")
read -r -a brian_times <<<"$(value brian2_simulation_seconds_all <<<"$brian")"
read -r -a brian_process_walls <<<"$(value brian2_process_wall_seconds_all <<<"$brian")"
read -r -a brian_process_cpus <<<"$(value brian2_process_cpu_seconds_all <<<"$brian")"

# Ganglion's run time on Brian2's clock: CPU time against std::clock(), wall-clock against omp_get_wtime().
ganglion_key=simulation_cpu_seconds
[[ "$brian_clock" == wall ]] && ganglion_key=simulation_seconds
ganglion_times=()
ganglion_walls=()
ganglion_process_walls=()
ganglion_process_cpus=()
out=""
block=""
while IFS= read -r line; do
  case "$line" in
    alternate_output_begin) block="" ;;
    alternate_output_end)
      out=$block
      ganglion_times+=("$(value "$ganglion_key" <<<"$out")")
      ganglion_walls+=("$(value simulation_seconds <<<"$out")")
      ganglion_process_walls+=("$(value process_wall_seconds <<<"$out")")
      ganglion_process_cpus+=("$(value process_cpu_seconds <<<"$out")") ;;
    *) block+="$line"$'\n' ;;
  esac
done <<<"$brian"
if [[ ${#ganglion_times[@]} -ne $repeat || ${#brian_times[@]} -ne $repeat ||
      ${#brian_process_walls[@]} -ne $repeat ]]; then
  echo "run_cuba_peer.sh: expected $repeat timings of each, got ${#brian_times[@]} and ${#ganglion_times[@]}" >&2
  exit 1
fi
read -r -a paired <<<"$(ratios ganglion_times brian_times)"
read -r -a process_wall_paired <<<"$(ratios ganglion_process_walls brian_process_walls)"
read -r -a process_cpu_paired <<<"$(ratios ganglion_process_cpus brian_process_cpus)"
brian_time=$(fastest "${brian_times[@]}")
ganglion_time=$(fastest "${ganglion_times[@]}")
ganglion_rate=$(value mean_rate_hz <<<"$out")

echo "model_seconds: $seconds"
echo "scale: $scale"
echo "neurons: $(value neurons <<<"$out")"
echo "threads: $threads"
echo "seed: $seed"
echo "repeat: $repeat"
echo "brian2_version: $(value brian2_version <<<"$brian")"
echo "run_time_clock: $brian_clock"
echo "brian2_simulation_seconds: $brian_time"
echo "brian2_simulation_seconds_all: ${brian_times[*]}"
echo "ganglion_simulation_seconds: $ganglion_time"
echo "ganglion_simulation_seconds_all: ${ganglion_times[*]}"
echo "ganglion_wall_seconds: $(fastest "${ganglion_walls[@]}")"
echo "time_ratio_paired_all: ${paired[*]}"
echo "time_ratio_paired_median: $(median "${paired[@]}")"
echo "brian2_process_wall_seconds_all: ${brian_process_walls[*]}"
echo "ganglion_process_wall_seconds_all: ${ganglion_process_walls[*]}"
echo "process_wall_ratio_paired_all: ${process_wall_paired[*]}"
echo "process_wall_ratio_paired_median: $(median "${process_wall_paired[@]}")"
echo "brian2_process_cpu_seconds_all: ${brian_process_cpus[*]}"
echo "ganglion_process_cpu_seconds_all: ${ganglion_process_cpus[*]}"
echo "process_cpu_ratio_paired_all: ${process_cpu_paired[*]}"
echo "process_cpu_ratio_paired_median: $(median "${process_cpu_paired[@]}")"
echo "brian2_mean_rate_hz: $brian_rate"
echo "ganglion_mean_rate_hz: $ganglion_rate"
echo "brian2_synapses: $(value brian2_synapses <<<"$brian")"
echo "ganglion_synapses: $(value synapses <<<"$out")"
echo "ganglion_cores: $(value cores <<<"$out")"
echo "brian2_build_seconds: $(value brian2_build_seconds <<<"$brian")"
echo "omp_wait_policy: ${OMP_WAIT_POLICY:-unset}"
echo "load_average: $(cut -d' ' -f1-3 /proc/loadavg)"
awk -v g="$ganglion_time" -v b="$brian_time" -v gr="$ganglion_rate" -v br="$brian_rate" 'BEGIN {
  printf "time_ratio: %.4f\n", g / b
  printf "speedup: %.2f\n", b / g
  printf "rate_difference_percent: %.2f\n", 100 * (gr - br) / br
}'
