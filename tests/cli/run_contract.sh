#!/usr/bin/env bash
# The files `tsgflow run` writes: trajectory.csv columns and rows, summary.json keys,
# the model copy; exit statuses for bad input and usage.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
rm -rf "$work"; mkdir -p "$work"
model=$src/tests/cli/data/pendulum.yaml
"$bin" run "$model" -o "$work/run" --no-progress > "$work/stdout"; rc=$?
ok test $rc -eq 0
csv=$work/run/trajectory.csv
ok test "$(head -1 "$csv")" = "t,n1_x,n1_y,n1_z,n2_x,n2_y,n2_z,n1_vx,n1_vy,n1_vz,n2_vx,n2_vy,n2_vz"
# 0 to 2 s every 0.05 s inclusive: 41 rows + header
ok test "$(wc -l < "$csv")" -eq 42
ok test "$(sed -n 2p "$csv" | cut -d, -f1)" = "0"
ok test "$(tail -1 "$csv" | cut -d, -f1)" = "2"
ok test "$(awk -F, 'NR>1 && NF!=13' "$csv" | wc -l)" -eq 0
# the fixed node stays at the origin exactly
ok test "$(awk -F, 'NR>1 && ($2!=0 || $3!=0 || $4!=0)' "$csv" | wc -l)" -eq 0
js=$work/run/summary.json
for k in steps rhs_evals t_end wall_seconds max_bar_length_error max_constraint_error \
         first_ground_contact final_energy initial_energy status; do
  ok grep -q "\"$k\":" "$js"
done
ok grep -q '"first_ground_contact": null' "$js"
ok grep -q '"status": "ok"' "$js"
ok test -f "$work/run/model.yaml"
ok grep -q "simulated 2 s" "$work/stdout"
# overrides
"$bin" run "$model" -o "$work/run2" --t-end 0.5 --output-dt 0.1 --method verner65 --quiet; ok test $? -eq 0
ok test "$(wc -l < "$work/run2/trajectory.csv")" -eq 7
"$bin" run "$model" -o "$work/run3" --t-end 0.5 --method bdf --quiet; ok test $? -eq 0
# bad usage and input: exit status 2
"$bin" run "$model" --method rk99 -o "$work/x" 2>/dev/null; ok test $? -eq 2
"$bin" run "$model" --rtol abc -o "$work/x" 2>/dev/null; ok test $? -eq 2
"$bin" run "$work/does-not-exist.yaml" -o "$work/x" 2>"$work/err"; ok test $? -eq 2
ok test "$(wc -l < "$work/err")" -eq 1
"$bin" check "$model" > "$work/check.out"; ok test $? -eq 0
ok grep -q "dof" "$work/check.out"
ok grep -q "equilibrium" "$work/check.out"
# unwritable output directory is reported before the run
touch "$work/afile"
"$bin" run "$model" -o "$work/afile/sub" --quiet 2>/dev/null; ok test $? -eq 2
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
