#!/usr/bin/env bash
# Run directories (issue: reliability II): a run never writes over its input, whatever the
# spelling of the output directory; one writer per directory (a lock with the pid); the
# directory says "running" with the new model's identity from the start and holds no
# outputs of the previous run; planted links are not followed; stale temporary files of a
# killed run are removed; a full disk or a file size limit fails the run with exit 3, the
# reason in summary.json and only complete rows; a damaged checkpoint changes nothing.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
note() { echo "note: $*"; }
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
pendulum=$src/tests/cli/data/pendulum.yaml
prism=$src/tests/cli/data/prism_water.yaml
sum_of() { (cd "$1" && find . -type f | LC_ALL=C sort | xargs -r md5sum); }
complete_rows() { # every row of a CSV has the header's field count, and ends in a newline
  awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad}' "$1" && [ "$(tail -c1 "$1" | od -An -c | tr -d ' ')" = '\n' ]
}

# ---- 1. the input model inside the output directory, under every spelling ---------------
mkdir D; cp "$pendulum" D/model.yaml; want=$(md5sum < D/model.yaml)
ln -s D L
for out in D D/ ./D D/./ "$PWD/D" L L/ ../"$(basename "$PWD")"/D; do
  "$bin" run D/model.yaml -o "$out" --t-end 0.1 --quiet 2> spell.err; rc=$?
  ok test $rc -eq 0
  ok test "$(md5sum < D/model.yaml)" = "$want"
done
for in in ./D/model.yaml "$PWD/D/model.yaml" L/model.yaml; do
  "$bin" run "$in" -o D --t-end 0.1 --quiet; ok test $? -eq 0
  ok test "$(md5sum < D/model.yaml)" = "$want"
done
ok grep -q '"status": "ok"' D/summary.json
# a model that is another output of the run (a hard link or the file itself): refused
mkdir H; cp "$pendulum" H/trajectory.csv
"$bin" run H/trajectory.csv -o H --quiet 2> self.err; ok test $? -eq 2
ok grep -q "^H/trajectory.csv: error: this output of the run is the input file" self.err
ok test "$(md5sum < H/trajectory.csv)" = "$want"
mkdir -p H2; cp "$pendulum" in.yaml; ln in.yaml H2/summary.json
"$bin" run in.yaml -o H2 --quiet 2> link.err; ok test $? -eq 2
ok grep -q "the input file in.yaml itself" link.err
ok test "$(md5sum < in.yaml)" = "$want"

# ---- 2. one writer at a time --------------------------------------------------------------
"$bin" run "$prism" -o W --t-end 3000 --quiet 2> W1.err & pid=$! # killed below: it must outlast the checks
for i in $(seq 1 200); do [ -f W/trajectory.csv ] && break; sleep 0.05; done
# the directory says it is in progress, with the model's identity and the writer
ok grep -q '"status": "running"' W/summary.json
ok grep -q '"model_hash": "fnv1a64:' W/summary.json
ok grep -q "\"pid\": $pid" W/summary.json
ok grep -qx "$pid" W/tsgflow.lock
"$bin" run "$pendulum" -o W --quiet > W2.out 2> W2.err; rc=$?
ok test $rc -eq 2
ok grep -q "^W: error: another tsgflow run (pid $pid) is writing to this directory" W2.err
ok test "$(wc -l < W2.err)" -eq 1
# killed: the next run takes over, removes the stale temporary files and the old outputs
kill -9 $pid; wait $pid 2>/dev/null
touch W/.summary.json.999.0.tmp W/checkpoint.tmp W/figure.png W/old.h5 W/energy.csv
mkdir -p W/vtk; touch W/vtk/frame_00001.vtp
"$bin" run "$pendulum" -o W --quiet; ok test $? -eq 0
ok test "$(find W -name '*.tmp' | wc -l)" -eq 0
ok test ! -e W/figure.png
ok test ! -e W/old.h5
ok test ! -e W/energy.csv
ok test ! -e W/vtk
ok test ! -e W/tsgflow.lock
ok grep -q '"model": ".*pendulum.yaml"' W/summary.json
ok test "$(wc -l < W/trajectory.csv)" -eq 42
# a directory that never held a run keeps the user's files (only the run's names change)
mkdir U; touch U/notes.csv U/photo.png
"$bin" run "$pendulum" -o U --quiet; ok test $? -eq 0
ok test -e U/notes.csv
ok test -e U/photo.png

# ---- 3. planted links are replaced, never followed ----------------------------------------
mkdir P; echo "precious" > victim.txt
for f in trajectory.csv summary.json model.yaml checkpoint.opts; do ln -s ../victim.txt "P/$f"; done
ln -s ../victim.txt P/.summary.json.1.0.tmp
"$bin" run "$pendulum" -o P --quiet --checkpoint-every 1; ok test $? -eq 0
ok test "$(cat victim.txt)" = "precious"
ok test ! -L P/trajectory.csv
ok test ! -L P/summary.json
ok test ! -L P/model.yaml

# ---- 4. a file size limit (ulimit -f): exit 3, the reason, only complete rows ---------------
(ulimit -f 40; "$bin" run "$prism" -o F --t-end 2 --quiet 2> F.err); rc=$?
ok test $rc -eq 3
ok grep -q "^F/trajectory.csv: error: cannot write: File too large" F.err
ok grep -q '"status": "failed"' F/summary.json
ok grep -q '"reason": "at t = .*trajectory.csv: cannot write: File too large"' F/summary.json
ok complete_rows F/trajectory.csv
ok test "$(wc -l < F/trajectory.csv)" -ge 10

# ---- 5. a full disk (a 256 KiB tmpfs, where user namespaces allow mounting one) ------------
if unshare -rm true 2>/dev/null; then
  mkdir -p full
  unshare -rm bash -c "mount -t tmpfs -o size=256k tmpfs full && cd full &&
    '$bin' run '$prism' -o R --t-end 5 --quiet 2> ../R.err; echo \$? > ../R.rc;
    cp R/summary.json ../R.summary; cp R/trajectory.csv ../R.csv"
  ok test "$(cat R.rc)" -eq 3
  ok grep -q "^R/trajectory.csv: error: cannot write: No space left on device" R.err
  ok grep -q '"status": "failed"' R.summary
  ok grep -q '"reason": "at t = .*No space left on device"' R.summary
  ok grep -q '"rows": [1-9]' R.summary
  ok complete_rows R.csv
else
  note "no user namespaces here: the full-disk check (tmpfs) is not run"
fi

# ---- 6. a damaged checkpoint: exit 2, nothing on disk changes --------------------------------
"$bin" run "$pendulum" -o C --checkpoint-every 0.5 --t-end 2 --quiet; ok test $? -eq 0
for bad in nan -1 1e300; do
  rm -rf Cb; cp -a C Cb
  sed -i "s/^t .*/t $bad/" Cb/checkpoint
  before=$(sum_of Cb)
  "$bin" run --resume Cb --quiet 2> Cb.err; rc=$?
  ok test $rc -eq 2
  ok test "$(sum_of Cb)" = "$before"
  ok test "$(wc -l < Cb.err)" -eq 1
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
