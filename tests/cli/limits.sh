#!/usr/bin/env bash
# Resource limits (issue: reliability): what is too large is refused up front with one
# line that says why, and outputs that cannot be written are reported.
#  1. a model too large for the dense LU solver: TSG_ERR_TOO_LARGE, exit 2, one line
#     with the memory estimate, refused before any allocation (under a memory limit);
#  2. deep nesting (flow and block) and oversized files or streams: the loader's limits
#     (depth 64, 64 MiB), exit 2 and the limit's message, also for a flow nesting deep
#     enough that reading it whole would need gigabytes; brackets inside text are not
#     nesting;
#  3. output directories and files that cannot be written: reported before the run
#     starts (exit 2, no summary.json); a link planted at an output's name is
#     replaced, not followed.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
note() { echo "note: $*"; }
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
pendulum=$src/tests/cli/data/pendulum.yaml
# Address-sanitised binaries reserve terabytes of virtual memory: no `ulimit -v` there.
limit_ok=1
if [ -n "${TSG_SANITIZE_FLAGS:-}" ] || ldd "$bin" 2>/dev/null | grep -q 'libasan\|libtsan'; then
  limit_ok=0
  note "sanitised binary: the checks under a memory limit are skipped"
fi
# run CMD... under a 1 GiB address-space limit (when allowed)
limited() { if [ $limit_ok = 1 ]; then (ulimit -v 1048576; "$@"); else "$@"; fi; }
one_line() { test "$(wc -l < "$1")" -eq 1; }

# ---- 1. too large for the dense solver ------------------------------------------------
# 2500 free bars, one fixed node: the LU path needs the 15000 x 15000 matrix A (and its
# factors), 1.8 GB per matrix; the limit is 4 GB for three.
awk -v nb=2500 'BEGIN {
  print "format: tsgflow/1"; print "nodes:"
  for (i = 1; i <= nb; i++) printf "  - [%d, 0, 0]\n  - [%d, 0, 1]\n", i, i
  print "bars:"
  for (i = 1; i <= nb; i++) printf "  - {nodes: [%d, %d], mass: 1, diameter: 0.01}\n", 2*i-1, 2*i
  print "constraints: [{fix: 1}]"
  print "simulation: {t_end: 0.01, solver: lu}" }' > big-lu.yaml
limited "$bin" run big-lu.yaml -o big-lu --quiet > big-lu.out 2> big-lu.err; rc=$?
ok test $rc -eq 2
ok one_line big-lu.err
ok grep -q "big-lu.yaml: error: .*too large" big-lu.err
# the estimate: how much memory the dense solver would need
ok grep -Eq "[0-9][0-9.e+]* ?([kKMGT]i?B|bytes)" big-lu.err
ok test ! -f big-lu/summary.json
# the same model with the sparse solver is fine (linear in size)
sed 's/solver: lu/solver: sparse/' big-lu.yaml > big-sparse.yaml
limited "$bin" run big-sparse.yaml -o big-sparse --quiet; ok test $? -eq 0

# ---- 2. nesting and size limits of the loader -------------------------------------------
{ cat "$pendulum"; printf 'description: %s%s\n' "$(printf '%.0s[' $(seq 100))" "$(printf '%.0s]' $(seq 100))"; } > deep-flow.yaml
"$bin" check deep-flow.yaml > /dev/null 2> deep-flow.err; ok test $? -eq 2
ok grep -q "^deep-flow.yaml:[0-9]*:[0-9]*: error: nesting deeper than 64 levels" deep-flow.err
awk 'BEGIN { print "format: tsgflow/1"; print "description:"
  for (d = 1; d <= 100; d++) { for (k = 0; k < d; k++) printf "  "; printf "k%d:\n", d } }' > deep-block.yaml
"$bin" check deep-block.yaml > /dev/null 2> deep-block.err; ok test $? -eq 2
ok grep -q "^deep-block.yaml:66:[0-9]*: error: nesting deeper than 64 levels" deep-block.err
awk 'BEGIN { print "format: tsgflow/1"; print "nodes:"
  for (d = 1; d <= 100; d++) { for (k = 0; k < d; k++) printf "  "; print "-" } }' > deep-seq.yaml
"$bin" check deep-seq.yaml > /dev/null 2> deep-seq.err; ok test $? -eq 2
ok grep -q "nesting deeper than 64 levels" deep-seq.err
# 4 MiB of '[' (well inside the 64 MiB file limit): refused by the depth limit, within a
# 1 GiB memory limit and in seconds, not after reading the whole unclosed collection
{ echo 'format: tsgflow/1'; printf 'description: '; head -c 4194304 /dev/zero | tr '\0' '['; echo; } > deep-4mib.yaml
start=$(date +%s)
limited "$bin" check deep-4mib.yaml > /dev/null 2> deep-4mib.err; rc=$?
ok test $rc -eq 2
ok grep -q "^deep-4mib.yaml:2:[0-9]*: error: nesting deeper than 64 levels" deep-4mib.err
ok test $(( $(date +%s) - start )) -le 5
# brackets that are text (a block scalar, a plain scalar) are not nesting, however many
{ cat "$pendulum"; printf 'description: |\n  '; head -c 2000 /dev/zero | tr '\0' '['; echo; } > brackets-block.yaml
"$bin" check brackets-block.yaml > /dev/null 2> brackets-block.err; ok test $? -eq 0
{ cat "$pendulum"; printf 'description: a'; head -c 2000 /dev/zero | tr '\0' '['; echo; } > brackets-plain.yaml
"$bin" check brackets-plain.yaml > /dev/null 2> brackets-plain.err; ok test $? -eq 0
# a file over 64 MiB (sparse: nothing is written) is refused before it is read
truncate -s 65M huge.yaml
limited "$bin" check huge.yaml > /dev/null 2> huge.err; ok test $? -eq 2
ok grep -q "^huge.yaml: error: the file is too large (68157440 bytes; the limit is 64 MiB)" huge.err
# an endless stream stops at the limit
limited "$bin" check /dev/zero > /dev/null 2> zero.err; ok test $? -eq 2
ok grep -q "the file is too large (the limit is 64 MiB)" zero.err
ok one_line zero.err

# ---- 3. outputs that cannot be written ----------------------------------------------------
expect_refused() { # name, output dir, pattern: exit 2 before the run, one line, no summary
  local name=$1 out=$2 pat=$3
  "$bin" run "$pendulum" -o "$out" > "$name.out" 2> "$name.err"; local rc=$?
  ok test $rc -eq 2
  ok one_line "$name.err"
  ok grep -q "$pat" "$name.err"
  ok test ! -s "$name.out" # nothing simulated
  ok test ! -e "$out/summary.json"
}
touch a-file
expect_refused out-is-file a-file "^a-file: error: cannot create output directory"
expect_refused out-under-file a-file/run "^a-file/run: error: cannot create output directory: Not a directory"
mkdir -p csv-is-dir/trajectory.csv
expect_refused csv-is-dir csv-is-dir "^csv-is-dir/trajectory.csv: error: cannot write: Is a directory"
if [ "$(id -u)" != 0 ]; then
  mkdir read-only && chmod 555 read-only
  expect_refused read-only read-only/run "^read-only/run: error: cannot create output directory: Permission denied"
  chmod 755 read-only
else
  note "running as root: the read-only directory case is skipped (root writes anyway)"
fi
# a link to /dev/full planted as trajectory.csv is replaced, not written through (a full
# disk itself: tests/cli/rundir.sh)
if [ -c /dev/full ]; then
  mkdir disk-full && ln -s /dev/full disk-full/trajectory.csv
  "$bin" run "$pendulum" -o disk-full --quiet > disk-full.out 2> disk-full.err; rc=$?
  ok test $rc -eq 0
  ok test -f disk-full/trajectory.csv
  ok test ! -L disk-full/trajectory.csv
  ok grep -q '"status": "ok"' disk-full/summary.json
fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
