#!/usr/bin/env bash
# Determinism of `tsgflow run`: the same model run twice, with OMP_NUM_THREADS=1 and
# with OMP_NUM_THREADS=2 (tsgflow has no threads of its own, but the BLAS/LAPACK it links
# may: the thread count must not change a bit of the result), gives byte-identical
# trajectory.csv files; so does a third run into an output directory that already holds
# a run.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
model=$src/tests/cli/data/prism_water.yaml
unset OPENBLAS_NUM_THREADS
OMP_NUM_THREADS=1 "$bin" run "$model" -o t1 --quiet; ok test $? -eq 0
OMP_NUM_THREADS=2 "$bin" run "$model" -o t2 --quiet; ok test $? -eq 0
ok test -s t1/trajectory.csv
# 0 to 5 s every 0.01 s: 501 rows and the header
ok test "$(wc -l < t1/trajectory.csv)" -eq 502
ok cmp t1/trajectory.csv t2/trajectory.csv
# the same counters (steps, evaluations) in both summaries
for k in steps rhs_evals failed_steps max_bar_length_error; do
  ok test "$(grep "\"$k\":" t1/summary.json)" = "$(grep "\"$k\":" t2/summary.json)"
done
# a rerun over an existing run directory rewrites the same file
OMP_NUM_THREADS=2 "$bin" run "$model" -o t1 --quiet; ok test $? -eq 0
ok cmp t1/trajectory.csv t2/trajectory.csv
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
