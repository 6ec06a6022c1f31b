#!/usr/bin/env bash
# ganglion quick start: installs what is missing, builds the release preset, then runs the demo or the tests.
#
#   ./run.sh demo [ARGS...]   build, then run the demo (ARGS go to the demo program)
#   ./run.sh test             build, then run every test (ctest --preset release)
#   ./run.sh help             this text
#
# Environment: GANGLION_SKIP_APT=1 skips the package step; CTEST_PARALLEL_LEVEL sets how many tests run at once
# (default: one per core).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")"
export CTEST_PARALLEL_LEVEL="${CTEST_PARALLEL_LEVEL:-$(nproc)}"

# ---- The demo: change it here. -------------------------------------------------------------------
# Runs the hexapod learning a tripod gait on the paper's rule-table body when that app is built,
# else the CUBA energy benchmark priced with the Loihi profile.
run_demo() {
  if [[ -x build/release/apps/ganglion-hexapod ]]; then
    # Without ARGS every demo starts afresh in runs/demo, so the demo runs again and again.
    if [[ $# -eq 0 ]]; then set -- --out runs/demo --force; fi
    run build/release/apps/ganglion-hexapod learn --body paper "$@"
  elif [[ -x build/release/apps/ganglion-cuba ]]; then
    run build/release/apps/ganglion-cuba --seconds 1 --energy loihi "$@"
  else
    die "no demo program was built (looked for build/release/apps/ganglion-hexapod and ganglion-cuba)"
  fi
}
# ---------------------------------------------------------------------------------------------------

required_packages=(
  cmake ninja-build g++ pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libboost-dev libeigen3-dev nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  libgpiod-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-videoio-dev libopencv-imgcodecs-dev
  libhdf5-dev
  libopenmpi-dev openmpi-bin
  python3 python3-numpy python3-matplotlib python3-brian python3-h5py
  python3-dev pybind11-dev python3-pybind11 python3-pytest
  help2man
)
# Installed only where the distribution has them (MuJoCo is not built for every architecture).
optional_packages=(libmujoco-dev libosmesa6-dev)

bold="" red="" plain=""
if [[ -t 1 ]]; then bold=$'\033[1m' red=$'\033[31m' plain=$'\033[0m'; fi
step_number=0
step() { step_number=$((step_number + 1)); printf '\n%s==> [%d] %s%s\n' "$bold" "$step_number" "$*" "$plain"; }
die() { printf '%srun.sh: %s%s\n' "$red" "$*" "$plain" >&2; exit 1; }
run() { printf '+ %s\n' "$*"; "$@"; }

usage() {
  sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

as_root() {
  if [[ $(id -u) -eq 0 ]]; then
    "$@"
  elif command -v sudo >/dev/null; then
    sudo "$@"
  else
    die "need root to run: $* (install sudo, or run as root)"
  fi
}

is_installed() {
  [[ "$(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null)" == "installed" ]]
}

has_candidate() {
  local candidate
  candidate="$(apt-cache policy "$1" 2>/dev/null | awk '/Candidate:/ { print $2 }')"
  [[ -n $candidate && $candidate != "(none)" ]]
}

install_packages() {
  step "Debian packages"
  if [[ -n ${GANGLION_SKIP_APT:-} ]]; then
    echo "skipped (GANGLION_SKIP_APT is set)"
    return
  fi
  command -v dpkg-query >/dev/null || die "this script installs Debian packages; dpkg-query not found"
  local missing=() optional_missing=() pkg
  for pkg in "${required_packages[@]}"; do
    is_installed "$pkg" || missing+=("$pkg")
  done
  for pkg in "${optional_packages[@]}"; do
    is_installed "$pkg" || optional_missing+=("$pkg")
  done
  local updated=""
  if [[ ${#missing[@]} -gt 0 ]]; then
    as_root apt-get update -q
    updated=1
  fi
  for pkg in "${optional_missing[@]}"; do
    if has_candidate "$pkg"; then
      missing+=("$pkg")
    else
      echo "note: $pkg is not available here; building without it"
    fi
  done
  if [[ ${#missing[@]} -eq 0 ]]; then
    echo "all present"
    return
  fi
  [[ -n $updated ]] || as_root apt-get update -q
  echo "installing: ${missing[*]}"
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build() {
  step "Configure (cmake --preset release)"
  run cmake --preset release
  step "Build (cmake --build --preset release)"
  run cmake --build --preset release
}

command="${1:-help}"
[[ $# -gt 0 ]] && shift
case "$command" in
  demo)
    install_packages
    build
    step "Demo"
    run_demo "$@"
    ;;
  test)
    [[ $# -eq 0 ]] || die "test takes no arguments"
    install_packages
    build
    step "Tests (ctest --preset release)"
    run ctest --preset release || die "tests failed"
    ;;
  help | -h | --help)
    usage
    ;;
  *)
    usage >&2
    die "unknown command: $command"
    ;;
esac
