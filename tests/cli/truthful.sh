#!/usr/bin/env bash
# Runs that say the truth (issue: reliability II): absurd row counts refused with the
# reason; --resume honours --t-end and refuses options that would change the run;
# SIGTERM stops a run with dense output between rows; `check` on a FIFO with no writer
# does not block; a file name with a newline or ESC stays one escaped line.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
pendulum=$src/tests/cli/data/pendulum.yaml
prism=$src/tests/cli/data/prism_water.yaml
# ---- output_dt 1e-300: refused up front, no files --------------------------------------
"$bin" run "$pendulum" -o tiny --output-dt 1e-300 --quiet 2> tiny.err; ok test $? -eq 2
ok grep -q "output-dt 1e-300 s gives 2e+300 output rows up to t-end 2 s, more than the limit" tiny.err
ok test ! -e tiny/summary.json
# ---- --resume: --t-end extends the run, --rtol is refused --------------------------------
"$bin" run "$pendulum" -o R --t-end 1 --checkpoint-every 0.5 --quiet; ok test $? -eq 0
ok test "$(wc -l < R/trajectory.csv)" -eq 22
"$bin" run --resume R --rtol 1e-3 --quiet 2> rtol.err; ok test $? -eq 2
ok grep -q "\-\-rtol cannot change on --resume" rtol.err
ok test "$(wc -l < R/trajectory.csv)" -eq 22        # nothing changed
"$bin" run --resume R --t-end 2 --quiet; ok test $? -eq 0
ok test "$(wc -l < R/trajectory.csv)" -eq 42
ok grep -q '"t_reached": 2' R/summary.json
"$bin" run "$pendulum" -o R2 --quiet; ok test $? -eq 0   # the same as a run to t = 2 s
ok awk -F, 'NR==FNR { a[FNR]=$2; next } { d=$2-a[FNR]; if (d<0) d=-d; if (d>1e-6) bad=1 } END { exit bad }' R/trajectory.csv R2/trajectory.csv
# ---- SIGTERM between rows (dense output: many rows per integrator step) ------------------
"$bin" run "$pendulum" -o S --output-dt 1e-6 --t-end 50 --quiet 2> S.err & pid=$!
for i in $(seq 1 200); do [ -s S/trajectory.csv ] && break; sleep 0.05; done
sleep 0.3; kill -TERM $pid; wait $pid; rc=$?
ok test $rc -eq 3
size1=$(stat -c %s S/trajectory.csv); sleep 0.3; size2=$(stat -c %s S/trajectory.csv)
ok test "$size1" -eq "$size2"                          # stopped: the file no longer grows
ok grep -q '"status": "interrupted"' S/summary.json
ok grep -q '"reason": "interrupted by signal 15' S/summary.json
# ---- check on a FIFO: refused at once -------------------------------------------------------
mkfifo fifo.yaml
timeout 5 "$bin" check fifo.yaml > /dev/null 2> fifo.err; ok test $? -eq 2
ok grep -q "^fifo.yaml: error: cannot open: not a regular file" fifo.err
# ---- a file name with a newline and ESC: one line, escaped -----------------------------------
name=$'bad\nname\033[31m.yaml'
"$bin" run "$pendulum" -o "$name" --quiet --t-end 0.1; ok test $? -eq 0
mkdir -p busy && : > "busy/tsgflow.lock"
"$bin" run "$pendulum" -o "$name" --quiet --t-end 0.1 --output-dt 1e-300 2> esc.err
ok test "$(wc -l < esc.err)" -eq 1
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
