#!/usr/bin/env bash
# Issue #11 (H9): extreme finite values get the right reason naming the member, valid
# numbers of any length load, generate refuses files the loader would refuse (exit 2),
# and bad generator values exit 2, never 1 ("internal error").
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $*"; fi; }
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
base=$src/tests/cli/data/prism_water.yaml # bars 0.5 kg, 0.04 m, bottom fixed, water

# refused: exit 2, one line FILE:LINE:COL naming the bar and the real cause
refused() { # file expected-substring
  "$bin" check "$1" > /dev/null 2> err.txt
  ok test $? -eq 2
  ok test "$(wc -l < err.txt)" -eq 1
  ok grep -q "^$1:[0-9]*:[0-9]*: error: .*$2" err.txt
  ok bash -c '! grep -q "redundant" err.txt'
}
sed 's/{nodes: \[2, 5\], mass: 0.5,/{nodes: [2, 5], mass: 1e-300,/' "$base" > mass.yaml
refused mass.yaml "bar 2: its added mass in the fluid, 0.873569 kg .* times its mass of 1e-300 kg"
sed 's/{nodes: \[2, 5\], mass: 0.5, diameter: 0.04}/{nodes: [2, 5], mass: 0.5, diameter: 1e150}/' \
  "$base" > dia.yaml
refused dia.yaml "bar 2: diameter 1e+150 m is larger than the bar's length (0.695164 m)"
sed 's/density: 1000,/density: 1e300,/' "$base" > dens.yaml
refused dens.yaml "bar 1: its added mass .*fluid density 1e+300 kg/m^3"
sed 's/{nodes: \[2, 5\], mass: 0.5,/{nodes: [2, 5], mass: 1e300,/; /^fluid:/d' "$base" > heavy.yaml
refused heavy.yaml "bar 2: mass 1e+300 kg is 2e+300 times the 0.5 kg of bar 1"
# inside the limit (1.37 kg against 1e-11 kg: ratio 1.4e11): accepted
sed 's/{nodes: \[2, 5\], mass: 0.5,/{nodes: [2, 5], mass: 1e-11,/' "$base" > edge.yaml
ok "$bin" check edge.yaml > /dev/null
# a bar thicker than long but harmless is not refused (default T-bar q = 5 in vacuum)
ok "$bin" generate tbar --q 5 -o tbar.yaml
ok "$bin" check tbar.yaml > /dev/null

# valid numbers of >= 128 characters: 0.000...01 (200 zeros), a node number 000...01
z=$(printf '0%.0s' $(seq 1 200))
sed "s/\[0, 0, 0\]/[0.${z}1, 0, 0]/; s/fix: 1/fix: ${z}1/" "$src/tests/cli/data/pendulum.yaml" > long.yaml
ok "$bin" check long.yaml > /dev/null
sed "s/mass: 1.0/mass: 1${z}${z}${z}/" "$src/tests/cli/data/pendulum.yaml" > huge.yaml
"$bin" check huge.yaml > /dev/null 2> err.txt
ok test $? -eq 2
ok grep -q "mass must be a finite number, got 1000.*(out of range)" err.txt

# generate: a file the loader would refuse (64 MiB) is refused up front, exit 2, no file
start=$(date +%s)
"$bin" generate grid --nx 1000 --ny 1000 -o grid.yaml 2> err.txt
ok test $? -eq 2
ok test $(($(date +%s) - start)) -le 10
ok test ! -e grid.yaml
ok grep -q "larger than 64 MiB, the most a model file may have" err.txt
"$bin" generate tower --stages 1000000 > /dev/null 2> err.txt
ok test $? -eq 2
# bad user values: exit 2 with the reason, never 1
for args in "prism --height 1e300" "prism --bar-mass 1e-300 --fluid water --fix-bottom" \
  "icosahedron --bar-length 1e-300" "dbar --angle 0.0000001" "prism --twist 1e300"; do
  # shellcheck disable=SC2086
  "$bin" generate $args > /dev/null 2> err.txt
  rc=$?
  ok test $rc -eq 2
  ok bash -c '! grep -q "internal error" err.txt'
done
echo "$pass passed, $fail failed"
test "$fail" -eq 0
