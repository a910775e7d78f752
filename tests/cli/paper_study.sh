#!/usr/bin/env bash
# The paper's study end to end, with its physics checks (tsgflow paper --check) and the
# files it must leave.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
rm -rf "$work"
"$bin" paper -o "$work" --check --output-dt 0.02; ok test $? -eq 0
ok test -f "$work/REPORT.md"
ok grep -q "0 failed" "$work/REPORT.md"
for r in ex1_free_vacuum ex1_free_water ex2_water_still ex2_water_3ms ex3_landing_vacuum ex3_landing_water; do
  ok test -s "$work/$r/trajectory.csv"
  ok test -s "$work/$r/summary.json"
  for p in coordinates velocities bar_length_error timelapse; do ok test -s "$work/$r/$p.png"; done
done
for r in ex1_free_water ex2_water_3ms ex3_landing_water; do ok test -s "$work/$r/overlay_coordinates.png"; done
# the study runs exactly the models shipped in examples/paper/ (comments aside)
for r in ex1_free_vacuum ex1_free_water ex2_water_still ex2_water_3ms ex3_landing_vacuum ex3_landing_water; do
  ok diff -q <(grep -v '^#' "$work/$r/model.yaml") <(grep -v '^#' "$src/examples/paper/$r.yaml")
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
