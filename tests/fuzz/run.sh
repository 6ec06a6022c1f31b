#!/bin/sh
# Builds the libFuzzer targets (cmake --preset fuzz: clang, libFuzzer + ASan + UBSan) and runs each for
# SECONDS (findings go to build/fuzz/tests/fuzz/artifacts/):
#   circuit_loader_fuzz      the circuit loader (YAML)
#   checkpoint_reader_fuzz   the checkpoint reader (Simulator::load_checkpoint_image)
#   nir_import_fuzz          the NIR importer (HDF5 bytes)
#   run_folder_resume_fuzz   ganglion-hexapod learn --resume on a run folder made from the input
#   tests/fuzz/run.sh [SECONDS] [extra libFuzzer flags...]     default 30 s each
# CI: tests/fuzz/run.sh 20   (each runs with -max_total_time=20 -rss_limit_mb=2048 -timeout=10)
# Two targets run at a time (libFuzzer uses one core each), so four take 2 x SECONDS; each one's output is
# printed when its pair ends, and the script fails when any target found something.
# Needs: clang and libclang-rt-14-dev, the build dependencies of ./run.sh, and libhdf5-dev.
set -eu
seconds=${1:-30}
[ $# -gt 0 ] && shift
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$root"
cmake --preset fuzz
cmake --build --preset fuzz
out="$root/build/fuzz/tests/fuzz"
# The working corpora grow under build/fuzz; the seed corpora stay as committed.
mkdir -p "$out/artifacts"
run_target() {  # NAME SEEDS [libFuzzer flags...]: its output into $out/NAME.log
  name=$1
  seeds=$2
  shift 2
  mkdir -p "$out/$seeds"
  "$out/$name" "$out/$seeds" "$here/$seeds" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$out/artifacts/$name-" "$@" > "$out/$name.log" 2>&1
}
failed=0
for pair in circuit_loader_fuzz:corpus,checkpoint_reader_fuzz:checkpoint_corpus \
            nir_import_fuzz:nir_corpus,run_folder_resume_fuzz:resume_corpus; do
  first=${pair%%,*}
  second=${pair#*,}
  echo "== ${first%%:*} and ${second%%:*}, $seconds s"
  run_target "${first%%:*}" "${first#*:}" "$@" &
  first_pid=$!
  run_target "${second%%:*}" "${second#*:}" "$@" &
  second_pid=$!
  for target in "$first:$first_pid" "$second:$second_pid"; do
    name=${target%%:*}
    status=0
    wait "${target##*:}" || status=$?
    echo "== $name (exit $status)"
    cat "$out/$name.log"
    [ "$status" -eq 0 ] || failed=1
  done
done
exit "$failed"
