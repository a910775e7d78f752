#!/bin/bash
# tsgflow sweep: grid and list cases, DIR/cases/NNNN as run writes them, sweep.csv rows,
# -j 2 gives the same sweep.csv as -j 1, failed and bad cases recorded while the sweep
# goes on, SIGKILL mid-way loses only the cases in progress and a rerun completes them
# without repeating the finished ones. Usage: sweep.sh TSGFLOW_BIN SOURCE_DIR WORK_DIR
set -u
BIN=$1 SRC=$2 W=$3
rm -rf "$W" && mkdir -p "$W" || exit 1
fail=0
die() { echo "FAIL: $*"; fail=1; }
cp "$SRC/examples/basic/prism.yaml" "$W/prism.yaml"
cat >"$W/grid.yaml" <<'YAML'
format: tsgflow-sweep/1
model: prism.yaml                 # relative to the sweep file
mode: grid
parameters:
  fluid.velocity: [[0, 0, 0], [1, 0, 0], [3, 0, 0]]
  strings.*.stiffness: [1000, 2000]
simulation: {t_end: 0.2}
YAML
"$BIN" sweep "$W/grid.yaml" -o "$W/serial" >/dev/null || die "serial sweep exited $?"
"$BIN" sweep "$W/grid.yaml" -o "$W/j2" -j 2 >/dev/null || die "-j 2 sweep exited $?"
cmp -s "$W/serial/sweep.csv" "$W/j2/sweep.csv" || die "-j 2 gives another sweep.csv"
[ "$(wc -l <"$W/serial/sweep.csv")" -eq 7 ] || die "expected a header and 6 rows"
head -1 "$W/serial/sweep.csv" | grep -q '^case,status,fluid.velocity,strings.\*.stiffness,t_end,.*,steps,.*max_bar_length_error,.*,mean_x,mean_y,mean_z$' ||
  die "header: $(head -1 "$W/serial/sweep.csv")"
# the last parameter varies fastest; values as written; each case as `run` would write it
sed -n 5p "$W/serial/sweep.csv" | grep -q '^3,ok,"\[1, 0, 0\]",2000,0.2' || die "row of case 3: $(sed -n 5p "$W/serial/sweep.csv")"
"$BIN" run "$W/prism.yaml" -o "$W/single" --quiet --set 'simulation.t_end=0.2' \
  --set 'fluid.velocity=[1, 0, 0]' --set 'strings.*.stiffness=2000' || die "single run"
cmp -s "$W/single/trajectory.csv" "$W/serial/cases/0003/trajectory.csv" || die "case 3 differs from its run"
# mean_x of case 3 is the mean of the final x of all nodes
want=$(tail -1 "$W/single/trajectory.csv" | awk -F, '{s=0; for (i=2; i<=19; i+=3) s+=$i; printf "%.6e", s/6}')
got=$(sed -n 5p "$W/serial/sweep.csv" | awk -F, '{printf "%.6e", $(NF-2)}')
[ "$want" = "$got" ] || die "mean_x $got, expected $want"

# list mode; a failing case (exit 3) and a bad one (exit 2) are recorded, the rest run
cat >"$W/list.yaml" <<'YAML'
format: tsgflow-sweep/1
model: prism.yaml
mode: list
parameters:
  simulation.max_steps: [100000, 20, 100000]
  strings.*.stiffness: [2000, 2000, -1]
simulation: {t_end: 0.2}
YAML
"$BIN" sweep "$W/list.yaml" -o "$W/list" >/dev/null 2>&1
rc=$?
[ $rc -eq 2 ] || die "a sweep with a bad case exited $rc, expected 2"
cut -d, -f1-2 "$W/list/sweep.csv" | tr '\n' ' ' | grep -q '^case,status 0,ok 1,failed 2,error $' ||
  die "list statuses: $(cut -d, -f1-2 "$W/list/sweep.csv" | tr '\n' ' ')"
grep -q "stiffness must be a positive number" "$W/list/cases/0002.log" || die "the bad case's message is not in its log"

# bad sweep files: exit 2, one line
printf 'format: tsgflow-sweep/1\nmodel: prism.yaml\nmode: list\nparameters: {bars.1.mass: [1, 2], fluid.velocity: [[0,0,0]]}\n' >"$W/bad.yaml"
"$BIN" sweep "$W/bad.yaml" -o "$W/bad" 2>"$W/err" >/dev/null
[ $? -eq 2 ] && grep -q "^$W/bad.yaml: error: parameters: mode list zips the lists" "$W/err" || die "bad sweep: $(cat "$W/err")"

# SIGKILL mid-way, then the rerun: only the unfinished cases run again
sed -e 's/t_end: 0.2/t_end: 30/' "$W/grid.yaml" >"$W/long.yaml"
"$BIN" sweep "$W/long.yaml" -o "$W/long" -j 2 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do
  [ "$(ls "$W"/long/cases/*/exit_status 2>/dev/null | wc -l)" -ge 2 ] && break
  sleep 0.05
done
kill -9 $pid
wait $pid 2>/dev/null
done1=$(ls "$W"/long/cases/*/exit_status 2>/dev/null | wc -l)
[ "$done1" -ge 1 ] && [ "$done1" -lt 6 ] || echo "note: $done1 of 6 cases had finished at the kill"
stamp=$(for f in "$W"/long/cases/*/exit_status; do stat -c '%n %Y.%y' "$f"; done)
sleep 1
"$BIN" sweep "$W/long.yaml" -o "$W/long" -j 2 >/dev/null || die "rerun after SIGKILL exited $?"
[ "$(ls "$W"/long/cases/*/exit_status | wc -l)" -eq 6 ] || die "the rerun did not finish every case"
for f in $(echo "$stamp" | awk '{print $1}'); do
  grep -qF "$(stat -c '%n %Y.%y' "$f")" <<<"$stamp" || die "finished case $f ran again"
done
"$BIN" sweep "$W/long.yaml" -o "$W/long_ref" -j 2 >/dev/null || die "uninterrupted long sweep"
cmp -s "$W/long/sweep.csv" "$W/long_ref/sweep.csv" || die "the resumed sweep.csv differs from an uninterrupted one"

[ $fail -eq 0 ] && echo "sweep: all checks passed ($done1 of 6 cases finished before the SIGKILL)"
exit $fail
