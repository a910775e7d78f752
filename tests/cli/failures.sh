#!/usr/bin/env bash
# Runs that fail (issue: reliability): each stops with exit status 3, says when, why and
# which member, keeps the complete rows written so far and marks summary.json failed.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
base=$src/tests/cli/data/prism_water.yaml
expect_failure() { # name, model, pattern in the message
  local name=$1 model=$2 pat=$3
  "$bin" run "$model" -o "$name" --quiet 2> "$name.err"; local rc=$?
  ok test $rc -eq 3
  ok grep -q "error: simulation failed: at t = " "$name.err"
  ok grep -Eq "$pat" "$name.err"
  ok grep -q '"status": "failed"' "$name/summary.json"
  ok grep -Eq "\"reason\": \".*($pat)" "$name/summary.json"
  # every row kept is complete: 1 + 3*6*2 = 37 fields
  ok test "$(awk -F, 'NF!=37' "$name/trajectory.csv" | wc -l)" -eq 0
  ok test "$(wc -l < "$name/trajectory.csv")" -ge 2
}
# a string stretched past its strain limit (string 4 starts at strain 0.00435, above the limit)
sed 's/{nodes: \[4, 5\], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386}/{nodes: [4, 5], stiffness: 2000, damping: 0.1, force_density: 8.660254037844386, strain_limit: 0.0043}/' \
  "$base" > strain.yaml
expect_failure strain strain.yaml "string 4 \\(nodes 4-5\\) is stretched"
# bar-length drift past its bound with loose tolerances
sed 's/rtol: 1.0e-08, atol: 1.0e-10}/rtol: 1.0e-3, atol: 1.0e-3, max_drift: 1e-7}/' "$base" > drift.yaml
expect_failure drift drift.yaml "the length of bar [0-9]+ drifted"
ok test "$(wc -l < drift/trajectory.csv)" -ge 3
# step size floor
sed 's/rtol: 1.0e-08, atol: 1.0e-10}/rtol: 1.0e-8, atol: 1.0e-10, min_step: 0.001}/' "$base" > floor.yaml
expect_failure floor floor.yaml "below its floor"
# non-finite state: an absurd load overflows the state
{ cat "$base"; echo 'loads: [{node: 4, force: [1e306, 0, 0]}]'; } > nan.yaml
expect_failure nan nan.yaml "node 4 became non-finite"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
