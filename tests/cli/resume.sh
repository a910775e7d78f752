#!/usr/bin/env bash
# Interruption and resume: a run killed with SIGKILL part-way and resumed from its last
# checkpoint ends with the same trajectory as an uninterrupted run, bit for bit; SIGINT
# stops a run cleanly with a checkpoint (exit 3, status "interrupted").
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
model=$src/tests/cli/data/prism_water.yaml
args=(--t-end 12 --checkpoint-every 0.5 --quiet)
"$bin" run "$model" -o A "${args[@]}"; ok test $? -eq 0
# B: killed once a few checkpoints exist
"$bin" run "$model" -o B "${args[@]}" & pid=$!
for i in $(seq 1 600); do
  if [ -f B/checkpoint.opts ] && [ "$(awk '/^row/{print $2}' B/checkpoint.opts)" -ge 300 ] 2>/dev/null; then break; fi
  sleep 0.05
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
ok test -f B/checkpoint
"$bin" run --resume B --quiet; ok test $? -eq 0
ok cmp -s A/trajectory.csv B/trajectory.csv
ok test "$(wc -l < B/trajectory.csv)" -eq 1202
ok grep -q '"status": "ok"' B/summary.json
# C: SIGINT stops cleanly and leaves a checkpoint to resume from
"$bin" run "$model" -o C "${args[@]}" 2> C.err & pid=$!
for i in $(seq 1 600); do [ -f C/checkpoint.opts ] && break; sleep 0.05; done
kill -INT $pid; wait $pid; rc=$?
if [ $rc -eq 0 ]; then echo "note: the run ended before SIGINT arrived"; pass=$((pass+1)); else
  ok test $rc -eq 3
  ok grep -q '"status": "interrupted"' C/summary.json
  ok grep -q "resume" C.err
fi
"$bin" run --resume C --quiet; ok test $? -eq 0
# C restarted at another time than A's checkpoints: the same run within the tolerances
ok test "$(wc -l < C/trajectory.csv)" -eq 1202
paste -d, A/trajectory.csv C/trajectory.csv | awk -F, 'NR>1 { n=NF/2; for (i=2;i<=19;i++) { d=$i-$(i+n); if (d<0) d=-d; if (d>m) m=d } } END { print m+0 }' > diff.txt
ok awk '{ exit !($1 < 1e-6) }' diff.txt
# resuming something that is not a run
mkdir -p empty
"$bin" run --resume empty --quiet 2>/dev/null; ok test $? -eq 2
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
