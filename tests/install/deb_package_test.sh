#!/bin/sh
# Builds the Debian package in BUILD_DIR with CPack, checks what it holds, then unpacks it and runs its programs
# from the unpacked tree with the source and build folders out of reach (hidden behind an empty folder in a
# private mount namespace when `unshare -m` is allowed), as on a Pi that has only the package. When lintian is
# installed, the package must have no lintian errors. (CMakeLists.txt, cmake/GanglionDebPackage.cmake.)
# usage: deb_package_test.sh BUILD_DIR ARCH SOURCE_DIR RUN_MUJOCO(0|1) [EMULATOR [PYTHON]]
#   EMULATOR: a cross build's command prefix for its programs (qemu-aarch64-static -L SYSROOT); with it the
#   source folder stays reachable (the sysroot may live in it) and only the path check proves independence.
#   PYTHON: the target's python3 (a cross build's: the sysroot's, run through EMULATOR); /usr/bin/python3 by
#   default.
set -eu
build=$(cd "$1" && pwd)
arch=$2
source_dir=$(cd "$3" && pwd)
run_mujoco=$4
emulator=${5:-}
target_python=${6:-/usr/bin/python3}
cd "$build"
rm -f ganglion_*.deb
cpack -G DEB > cpack.log 2>&1 || { cat cpack.log; exit 1; }
deb="$build/$(ls ganglion_*_"$arch".deb)"
contents=$(dpkg-deb -c "$deb")
info=$(dpkg-deb -I "$deb")
fail() { echo "deb_package_test: $*" >&2; exit 1; }
for path in ./usr/bin/ganglion-hexapod ./usr/bin/ganglion-energy ./usr/bin/ganglion-run ./usr/bin/ganglion-plot \
            ./etc/ganglion/robot.yaml ./etc/ganglion/raspclaws_calibration.yaml \
            ./lib/systemd/system/ganglion-hexapod.service ./usr/share/doc/ganglion/hardware.md \
            ./usr/share/doc/ganglion/copyright ./usr/share/doc/ganglion/changelog.gz \
            ./usr/share/ganglion/plots.py ./usr/share/ganglion/plot_energy.py ./usr/share/ganglion/profiles/paper.json; do
  echo "$contents" | grep -q " $path\$" || fail "$deb lacks $path"
done
if [ "$run_mujoco" = 1 ]; then
  echo "$contents" | grep -q " ./usr/share/ganglion/mujoco/raspclaws.xml\$" || fail "$deb lacks the MuJoCo model"
fi
echo "$contents" | grep -q '\.h$' && fail "$deb holds headers (the development component)"
# A build that made the Python module ships it.
if ls "$build"/python/ganglion/_ganglion*.so > /dev/null 2>&1; then
  echo "$contents" | grep -Eq " ./usr/lib/python3/dist-packages/ganglion/_ganglion[^/]*\.so\$" ||
    fail "$deb lacks the Python module"
fi
echo "$info" | grep -q "Package: ganglion" || fail "package name"
echo "$info" | grep -q "Architecture: $arch" || fail "architecture is not $arch"
dependencies="libyaml-cpp0.7 python3 python3-matplotlib python3-numpy adduser libc6"
for dependency in $dependencies; do
  echo "$info" | grep -Eq "Depends:.*(^| |,)$dependency( |,|\$)" || fail "Depends lacks $dependency"
done
echo "$info" | grep -q " conffiles" || fail "no conffiles"
echo "$info" | grep -q " postinst" || fail "no postinst (it creates the service user)"
echo "$info" | grep -Eq " (preinst|prerm|postrm)" && fail "maintainer scripts beyond the postinst"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
dpkg-deb -x "$deb" "$dir/root"
dpkg-deb -e "$deb" "$dir/control"
grep -q 'systemctl' "$dir/control/postinst" && fail "the postinst must not enable or start the unit"
grep -qx '/etc/ganglion/robot.yaml' "$dir/control/conffiles" || fail "robot.yaml is not a conffile"
unit="$dir/root/lib/systemd/system/ganglion-hexapod.service"
grep -q '^SupplementaryGroups=i2c gpio video$' "$unit" || fail "unit groups"
grep -q '^User=ganglion$' "$unit" || fail "unit user"
grep -q -- '--config /etc/ganglion/robot.yaml' "$unit" || fail "unit config"
grep -q -- '--runs /var/lib/ganglion/runs' "$unit" || fail "unit: resume the unfinished run at boot"
grep -q '^Type=notify$' "$unit" || fail "unit: Type=notify"
# The hardening holds: systemd-analyze rates the unit's exposure at most 1.0 (docs/hardware.md gives 0.7).
if command -v systemd-analyze > /dev/null 2>&1; then
  systemd-analyze security --offline=true --threshold=10 "$unit" > "$dir/security.txt" 2>&1 ||
    { cat "$dir/security.txt"; fail "unit exposure above 1.0 (systemd-analyze security)"; }
fi
# No installed file names a folder of the build machine.
leaks=$(grep -rlaF -e "$source_dir" -e "$build" "$dir/root" || true)
[ -z "$leaks" ] || fail "files naming the build machine's folders ($source_dir, $build): $leaks"
for program in "$dir"/root/usr/bin/*; do
  [ "$(head -c 4 "$program")" = "$(printf '\177ELF')" ] || continue  # a script (ganglion-plot)
  if readelf -S "$program" | grep -q '\.symtab'; then fail "$program is not stripped"; fi
done
# Every program has its man page (cmake/GanglionManPages.cmake) where help2man made them.
if command -v help2man > /dev/null 2>&1; then
  for program in "$dir"/root/usr/bin/*; do
    page="$dir/root/usr/share/man/man1/$(basename "$program").1.gz"
    [ -s "$page" ] || fail "$(basename "$program") has no man page ($page)"
    gzip -dc "$page" | grep -q '^\.TH' || fail "$page is not a man page"
  done
fi

# The programs, run from the unpacked tree in a folder of their own, with no data variables set.
cat > "$dir/programs.sh" <<SH
set -eu
cd "$dir"
unset GANGLION_DATA_DIR GANGLION_PROFILE_DIR GANGLION_CONFIG
bin="$dir/root/usr/bin"
test ! -e "$source_dir/CMakeLists.txt" || echo "note: the source folder is reachable (no private mount)"
$emulator "\$bin/ganglion-hexapod" learn --body paper --ticks 40 --quiet --out run > learn.log 2>&1 || { cat learn.log; exit 11; }
test -s run/energy.json || exit 12
$emulator "\$bin/ganglion-energy" --workload random --size 200 --ticks 10 > energy.log 2>&1 || { cat energy.log; exit 13; }
grep -q 'loihi' energy.log || { cat energy.log; exit 14; }
$emulator "\$bin/ganglion-hexapod" replay run --quiet > replay.log 2>&1 || { cat replay.log; exit 15; }
ls run/plots/*.png > /dev/null || exit 16
$emulator "\$bin/ganglion-hexapod" probe --fake-bus > probe.log 2>&1 || { cat probe.log; exit 17; }
grep -q 'probe: all found' probe.log || exit 18
if [ "$run_mujoco" = 1 ]; then
  $emulator "\$bin/ganglion-hexapod" walk --body mujoco --gait tripod --seconds 1 --out walk > walk.log 2>&1 || { cat walk.log; exit 19; }
  test -s walk/summary.json || exit 20
fi
module="$dir/root/usr/lib/python3/dist-packages"
if [ -d "\$module/ganglion" ]; then
  # The Python module finds its shipped data from its own path, as the programs do, and gives the spikes that
  # ganglion-run gives for the same circuit (a cross build: both through the emulator, on the target's python3).
  PYTHONPATH="\$module" $emulator "$target_python" -c "import ganglion, json
b = ganglion.CircuitBuilder('package', seed=2)
b.input('p', 'poisson', size=20, params={'probability': 0.2}).group('o', 'paper_lif', 5)
b.connect('p->o', 'p', 'o', connectivity='all_to_all', weight=0.4).record_spikes('o')
open('circuit.yaml', 'w').write(json.dumps(b.description()))
net = b.build()
assert net.run(50) == 50 and len(net.spikes('o')) > 0
assert net.energy()['profiles'][0]['profile'] == 'loihi'
with open('python_spikes.csv', 'w') as out:
    out.write('tick,neuron\\n' + ''.join(f'{t},{n}\\n' for t, n in net.spikes('o').tolist()))
print('python module ok')" > python.log 2>&1 || { cat python.log; exit 21; }
  $emulator "\$bin/ganglion-run" circuit.yaml --ticks 50 --out python_run > python_run.log 2>&1 ||
    { cat python_run.log; exit 22; }
  cmp python_spikes.csv python_run/o_spikes.csv || exit 23
fi
echo "programs ran from the unpacked package"
SH
if [ -z "$emulator" ] && unshare -m true 2> /dev/null; then
  mkdir "$dir/empty"
  unshare -m sh -c "mount --bind '$dir/empty' '$source_dir' && mount --bind '$dir/empty' '$build' 2> /dev/null; sh '$dir/programs.sh'" \
    || fail "a program failed from the unpacked package (exit $?)"
else
  sh "$dir/programs.sh" || fail "a program failed from the unpacked package (exit $?)"
fi
if command -v lintian > /dev/null 2>&1; then
  lintian --no-tag-display-limit "$deb" > "$dir/lintian.log" 2>&1 || true
  errors=$(grep -c '^E: ' "$dir/lintian.log" || true)
  warnings=$(grep -c '^W: ' "$dir/lintian.log" || true)
  echo "lintian: $errors errors, $warnings warnings"
  [ "$errors" -eq 0 ] || { cat "$dir/lintian.log"; fail "lintian reports $errors errors"; }
else
  echo "deb_package_test: lintian is not installed; its check is skipped"
fi
echo "deb_package_test: $deb ok"
