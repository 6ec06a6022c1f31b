#!/usr/bin/env bash
# Builds the arm64 (aarch64) sysroot that cmake/aarch64-toolchain.cmake cross-compiles against.
#
# Recipe: apt runs with its own state, so it resolves arm64 dependencies without
# touching the host's dpkg database; the .debs are unpacked with `dpkg -x`; the links that maintainer
# scripts and update-alternatives would have made are made by hand.
#
# Usage: tools/make-sysroot.sh [SYSROOT]
#   SYSROOT defaults to $GANGLION_SYSROOT, else <repo>/build/sysroot-arm64.
#   Idempotent: does nothing when SYSROOT/.ganglion-sysroot.stamp matches this recipe.
#   Set GANGLION_SYSROOT_FORCE=1 to rebuild anyway.
set -euo pipefail

repo_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sysroot="${1:-${GANGLION_SYSROOT:-${repo_dir}/build/sysroot-arm64}}"
mkdir -p "$(dirname "$sysroot")"
sysroot="$(cd "$(dirname "$sysroot")" && pwd)/$(basename "$sysroot")"
apt_dir="${sysroot}.apt"
stamp="${sysroot}/.ganglion-sysroot.stamp"

triple=aarch64-linux-gnu
suite=bookworm
recipe_version=3
packages=(
  libc6-dev libstdc++-12-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libboost-dev libeigen3-dev nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  libgpiod-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-videoio-dev libopencv-imgcodecs-dev
  python3-dev python3-numpy pybind11-dev
)

log() { printf '[make-sysroot] %s\n' "$*"; }
die() { printf '[make-sysroot] error: %s\n' "$*" >&2; exit 1; }

command -v apt-get >/dev/null || die "apt-get not found: this script needs a Debian-based host"
command -v dpkg >/dev/null || die "dpkg not found"

# The host's Debian mirrors for bookworm (main, updates, security), as apt itself parses them from
# sources.list and sources.list.d (one-line .list and deb822 .sources alike).
host_sources() {
  apt-get -o Dir::State::Lists=/nonexistent indextargets --no-release-info \
      --format '$(TARGET_OF) $(REPO_URI) $(RELEASE)' 2>/dev/null |
    awk -v s="$suite" '$1 == "deb" && $3 ~ ("^" s "(-updates|-security)?$") { print $2, $3 }' |
    sort -u
}

mapfile -t sources < <(host_sources)
if [[ ${#sources[@]} -eq 0 ]]; then
  log "no ${suite} entry in the host's apt sources; using deb.debian.org"
  sources=("http://deb.debian.org/debian/ ${suite}" "http://deb.debian.org/debian/ ${suite}-updates"
           "http://deb.debian.org/debian-security/ ${suite}-security")
fi

signed_by=""
keyring=/usr/share/keyrings/debian-archive-keyring.gpg
[[ -r $keyring ]] && signed_by=" signed-by=${keyring}"

stamp_text="$(
  printf 'recipe %s\narch arm64\n' "$recipe_version"
  printf 'package %s\n' "${packages[@]}" | sort
  printf 'source %s\n' "${sources[@]}"
)"

if [[ -z ${GANGLION_SYSROOT_FORCE:-} && -f $stamp && "$(cat "$stamp")" == "$stamp_text" ]]; then
  log "up to date: ${sysroot}"
  exit 0
fi

start=$SECONDS
log "building ${sysroot}"
rm -rf "$apt_dir" "${sysroot}.tmp"
mkdir -p "$apt_dir"/{lists/partial,cache/archives/partial,state,sources.list.d,preferences.d}
: >"$apt_dir/status"
for entry in "${sources[@]}"; do
  read -r uri release <<<"$entry"
  printf 'deb [arch=arm64%s] %s %s main\n' "$signed_by" "$uri" "$release"
done >"$apt_dir/sources.list"
log "apt sources:"
sed 's/^/    /' "$apt_dir/sources.list"

apt_opts=(
  -o APT::Architecture=arm64 -o APT::Architectures=arm64
  -o Dir::State="$apt_dir/state"
  -o Dir::State::Lists="$apt_dir/lists"
  -o Dir::State::status="$apt_dir/status"
  -o Dir::State::extended_states="$apt_dir/state/extended_states"
  -o Dir::Cache="$apt_dir/cache"
  -o Dir::Etc::SourceList="$apt_dir/sources.list"
  -o Dir::Etc::SourceParts="$apt_dir/sources.list.d"
  -o Dir::Etc::Preferences="$apt_dir/preferences"
  -o Dir::Etc::PreferencesParts="$apt_dir/preferences.d"
  -o APT::Install-Recommends=false -o APT::Install-Suggests=false
  -o Acquire::Languages=none
)
# As root, apt drops to the _apt user to download; that user may not be able to enter the tree.
[[ $(id -u) -eq 0 ]] && apt_opts+=(-o APT::Sandbox::User=root)

log "apt-get update (arm64, private state in ${apt_dir})"
apt-get "${apt_opts[@]}" -q update >"$apt_dir/update.log" 2>&1 ||
  { cat "$apt_dir/update.log" >&2; die "apt-get update failed"; }
grep -E '^(W|E):' "$apt_dir/update.log" >&2 || true

download_start=$SECONDS
log "downloading ${packages[*]} and their dependencies"
DEBIAN_FRONTEND=noninteractive apt-get "${apt_opts[@]}" -q -y --download-only --no-install-recommends \
  install "${packages[@]}" >"$apt_dir/install.log" 2>&1 ||
  { cat "$apt_dir/install.log" >&2; die "apt-get install --download-only failed"; }
shopt -s nullglob
debs=("$apt_dir"/cache/archives/*.deb)
[[ ${#debs[@]} -gt 0 ]] || die "apt downloaded no packages"
log "downloaded ${#debs[@]} packages ($(du -sh "$apt_dir/cache/archives" | cut -f1)) in $((SECONDS - download_start)) s"

extract_start=$SECONDS
tmp="${sysroot}.tmp"
mkdir -p "$tmp"
for deb in "${debs[@]}"; do
  dpkg -x "$deb" "$tmp"
done
log "unpacked into the sysroot in $((SECONDS - extract_start)) s"

# update-alternatives never ran: make the links it would have made for the reference BLAS/LAPACK.
libdir="$tmp/usr/lib/$triple"
for alt in blas lapack; do
  for lib in "$libdir/$alt"/lib*.so*; do
    name="$(basename "$lib")"
    [[ -e $libdir/$name || -L $libdir/$name ]] || ln -s "$alt/$name" "$libdir/$name"
  done
done

# Absolute symlinks (e.g. libfoo.so -> /lib/aarch64-linux-gnu/libfoo.so.1) would resolve on the host.
# Make them relative, so they resolve inside the sysroot wherever it lives.
fixed=0
while IFS= read -r -d '' link; do
  target="$(readlink "$link")"
  [[ $target == /* ]] || continue
  ln -sfn "$(realpath -s -m --relative-to="$(dirname "$link")" "$tmp$target")" "$link"
  fixed=$((fixed + 1))
done < <(find "$tmp" -type l -print0)
log "made ${fixed} absolute symlinks relative"

broken="$(find "$tmp/usr/lib/$triple" "$tmp/lib/$triple" -maxdepth 1 -xtype l -name '*.so*' 2>/dev/null || true)"
if [[ -n $broken ]]; then
  log "warning: dangling library links:"
  sed 's/^/    /' <<<"$broken"
fi

for must in "usr/include/stdio.h" "lib/ld-linux-aarch64.so.1" "usr/include/c++/12/vector" \
            "usr/lib/$triple/libgtest.a" "usr/lib/$triple/libopencv_core.so" \
            "usr/lib/$triple/pkgconfig/libgpiod.pc" "usr/lib/$triple/libblas.so.3" \
            "usr/bin/python3" "usr/include/pybind11/pybind11.h"; do
  [[ -e $tmp/$must ]] || die "sysroot is missing ${must}"
done

printf '%s\n' "$stamp_text" >"$tmp/.ganglion-sysroot.stamp"
rm -rf "$sysroot"
mv "$tmp" "$sysroot"
# The .debs are not needed once unpacked; the logs stay in the apt folder.
rm -f "$apt_dir"/cache/archives/*.deb "$apt_dir"/cache/*.bin
log "done: ${sysroot} ($(du -sh "$sysroot" | cut -f1)) in $((SECONDS - start)) s"
