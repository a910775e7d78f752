#!/bin/bash
# tsgflow run --set PATH=VALUE: the same trajectory as the edited file, recorded in
# summary.json; bad overrides exit 2 with one line naming the override; the file's own
# errors keep FILE:LINE:COL. Usage: set_overrides.sh TSGFLOW_BIN SOURCE_DIR WORK_DIR
set -u
BIN=$1 SRC=$2 W=$3
rm -rf "$W" && mkdir -p "$W" || exit 1
fail=0
die() { echo "FAIL: $*"; fail=1; }
M=$SRC/examples/basic/prism.yaml

# 1. --set gives bit for bit the run of the file edited by hand
sed -e 's/stiffness: 2000/stiffness: 1e5/' -e 's/velocity: \[0, 0, 0\]/velocity: [0.5, 0, 0]/' \
  "$M" >"$W/edited.yaml"
"$BIN" run "$W/edited.yaml" -o "$W/edited" --t-end 0.1 --quiet || die "edited run"
"$BIN" run "$M" -o "$W/set" --t-end 0.1 --quiet --set 'fluid.velocity=[0.5, 0, 0]' \
  --set 'strings.*.stiffness=1e5' || die "run with --set"
cmp -s "$W/edited/trajectory.csv" "$W/set/trajectory.csv" || die "--set trajectory differs from the edited file's"
grep -q '"overrides": \["fluid.velocity=\[0.5, 0, 0\]", "strings.\*.stiffness=1e5"\]' \
  "$W/set/summary.json" || die "summary.json does not record the overrides: $(grep overrides "$W/set/summary.json")"
grep -q '"overrides": \[\]' "$W/edited/summary.json" || die "summary.json of a run without --set"
grep -q 'stiffness: 100000' "$W/set/model.yaml" || die "DIR/model.yaml is not the overridden model"
# a later override wins, on the command line as in the library
"$BIN" run "$M" -o "$W/later" --t-end 0.1 --quiet --set 'strings.*.stiffness=7' \
  --set 'strings.*.stiffness=1e5' --set 'fluid.velocity=[0.5, 0, 0]' || die "later run"
cmp -s "$W/edited/trajectory.csv" "$W/later/trajectory.csv" || die "the later override does not win"

# 2. bad overrides: exit 2, one line naming the override, no output directory
expect() { # expect EXPECTED_LINE ARGS...
  local want=$1
  shift
  "$BIN" run "$M" -o "$W/bad" --t-end 0.1 --quiet "$@" >"$W/out" 2>"$W/err"
  local rc=$?
  [ $rc -eq 2 ] || die "$* exited $rc, expected 2"
  [ "$(cat "$W/err")" = "$want" ] || die "$*: got '$(cat "$W/err")', expected '$want'"
  [ ! -e "$W/bad" ] || die "$*: an output directory was created"
}
expect "--set fluid.velocty=[1,0,0]: error: unknown key 'velocty' in fluid; did you mean 'velocity'?" \
  --set 'fluid.velocty=[1,0,0]'
expect "--set strings.*.stiffness=-1: error: string 1: stiffness must be a positive number of N/m, got -1" \
  --set 'strings.*.stiffness=-1'
expect "--set bars.4.mass=1: error: bars has 3 items: there is no item 4" --set bars.4.mass=1
expect "--set fluid.velocity=[1,0]: error: fluid: velocity must be a list of 3 numbers [x, y, z], got a list of 2 items" \
  --set 'fluid.velocity=[1,0]'
expect "--set simulation.t_end: error: an override is PATH=VALUE, e.g. fluid.velocity=[1,0,0]" \
  --set simulation.t_end
expect "tsgflow run: --set needs PATH=VALUE (at most 256 of them)" --set

# 3. an error of the file itself keeps its position while overrides are given
printf 'format: tsgflow/1\nnodes: [[0, 0, 0], [1, 0, 0]]\nbars: [{nodes: [1, 2], mass: x, diameter: 0.01}]\n' >"$W/badfile.yaml"
"$BIN" run "$W/badfile.yaml" -o "$W/bad" --set gravity=[0,0,-9.81] 2>"$W/err" >/dev/null
rc=$?
[ $rc -eq 2 ] || die "bad file with --set exited $rc"
grep -q "^$W/badfile.yaml:3:[0-9]*: error: bar 1: mass must be a number, got 'x'$" "$W/err" ||
  die "bad file: $(cat "$W/err")"
# ... and an override can repair it
"$BIN" run "$W/badfile.yaml" -o "$W/fixed" --t-end 0.01 --quiet --set bars.1.mass=1 ||
  die "repairing override"

[ $fail -eq 0 ] && echo "set_overrides: all checks passed"
exit $fail
