#!/bin/sh
# Builds the libFuzzer targets with Debian's clang (libFuzzer + ASan + UBSan) and runs each for SECONDS:
#   circuit_loader_fuzz   the circuit loader (YAML)
#   nir_import_fuzz       the NIR importer (HDF5 bytes), when libhdf5-dev is installed
#   tests/fuzz/run.sh [SECONDS] [extra libFuzzer flags...]     default 30 s each
# CI: tests/fuzz/run.sh 30   (each runs with -max_total_time=30 -rss_limit_mb=2048 -timeout=10)
# Needs: clang++-14 (or clang++), libyaml-cpp-dev, libboost-dev, libeigen3-dev, nlohmann-json3-dev,
# and for the NIR target libhdf5-dev (pkg-config hdf5).
set -eu
seconds=${1:-30}
[ $# -gt 0 ] && shift
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${GANGLION_FUZZ_BUILD:-$root/build/fuzz}
cxx=$(command -v clang++-14 || command -v clang++)
mkdir -p "$out" "$out/corpus" "$out/nir_corpus"
flags="-std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined"
sources="$here/circuit_loader_fuzz.cc $root/kernels/circuit/circuit.cc $root/kernels/circuit/document.cc
  $root/kernels/circuit/plugin_loader.cc $root/kernels/builtin_registry.cc $root/kernels/models.cc
  $root/kernels/loihi_lif.cc $root/kernels/stdp.cc $root/kernels/hexapod_rules.cc"
for f in "$root"/kernels/cuba_lif.cc "$root"/kernels/hexapod_cpg.cc "$root"/kernels/nir_neuron.cc; do
  [ -f "$f" ] && sources="$sources $f"
done
runtime_sources=$(ls "$root"/runtime/*.cc)
# shellcheck disable=SC2086
"$cxx" $flags -DGANGLION_SOURCE_DATA_DIR="\"$root\"" -DGANGLION_INSTALL_DATA_DIR="\"/usr/share/ganglion\"" -I"$root" -I/usr/include/eigen3 $sources $runtime_sources -lyaml-cpp -ldl -lpthread \
  -o "$out/circuit_loader_fuzz"
# The working corpus grows in $out/corpus; the seed corpus stays as committed.
"$out/circuit_loader_fuzz" "$out/corpus" "$here/corpus" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
  -max_len=65536 -print_final_stats=1 "$@"

if ! pkg-config --exists hdf5; then
  echo "run.sh: libhdf5-dev not installed; nir_import_fuzz not built" >&2
  exit 1
fi
nir_sources="$here/nir_import_fuzz.cc $root/kernels/nir/hdf5_tree.cc $root/kernels/nir/graph.cc
  $root/kernels/nir/importer.cc $root/kernels/nir_neuron.cc $root/kernels/models.cc"
[ -f "$root/kernels/cuba_lif.cc" ] && nir_sources="$nir_sources $root/kernels/cuba_lif.cc"
# shellcheck disable=SC2086
"$cxx" $flags -DGANGLION_SOURCE_DATA_DIR="\"$root\"" -DGANGLION_INSTALL_DATA_DIR="\"/usr/share/ganglion\"" -I"$root" \
  -I/usr/include/eigen3 $(pkg-config --cflags hdf5) $nir_sources $runtime_sources $(pkg-config --libs hdf5) -ldl -lpthread \
  -o "$out/nir_import_fuzz"
"$out/nir_import_fuzz" "$out/nir_corpus" "$here/nir_corpus" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
  -max_len=65536 -print_final_stats=1 "$@"
