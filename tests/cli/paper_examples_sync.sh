#!/usr/bin/env bash
# The paper's example models in examples/paper/ are exactly what their commands in
# examples/paper/GENERATE.sh write: regenerate them into WORK_DIR and compare.
#   usage: bash paper_examples_sync.sh TSGFLOW_BIN SOURCE_DIR WORK_DIR
set -u
bin=${1:?usage: paper_examples_sync.sh TSGFLOW_BIN SOURCE_DIR WORK_DIR}
src=${2:?usage: paper_examples_sync.sh TSGFLOW_BIN SOURCE_DIR WORK_DIR}
work=${3:?usage: paper_examples_sync.sh TSGFLOW_BIN SOURCE_DIR WORK_DIR}
shipped=$src/examples/paper
regen=$work/regenerated
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }

rm -rf "$regen"
mkdir -p "$regen"
if bash "$shipped/GENERATE.sh" "$bin" "$regen" >"$work/generate.log" 2>&1; then
  ok "GENERATE.sh ran"
else
  bad "GENERATE.sh failed:"
  sed 's/^/  /' "$work/generate.log"
fi

# the six models of the paper must be among them
for name in ex1_free_vacuum ex1_free_water ex2_water_still ex2_water_3ms \
  ex3_landing_vacuum ex3_landing_water; do
  if [ -f "$shipped/$name.yaml" ]; then ok "$name.yaml is shipped"; else bad "$name.yaml is not shipped"; fi
done

# every shipped file is regenerated identically, and nothing else is generated
for f in "$shipped"/*.yaml; do
  [ -e "$f" ] || continue
  b=$(basename "$f")
  if [ ! -f "$regen/$b" ]; then
    bad "$b: GENERATE.sh does not write it"
  elif diff -u "$f" "$regen/$b" >"$work/$b.diff"; then
    ok "$b matches its command"
  else
    bad "$b differs from what its command writes (regenerate with examples/paper/GENERATE.sh):"
    head -20 "$work/$b.diff" | sed 's/^/  /'
  fi
done
for f in "$regen"/*.yaml; do
  [ -e "$f" ] || continue
  b=$(basename "$f")
  [ -f "$shipped/$b" ] || bad "$b is generated but not shipped in examples/paper/"
done

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
