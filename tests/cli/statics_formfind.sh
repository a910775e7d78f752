#!/usr/bin/env bash
# tsgflow formfind: from the prism twisted 130° with the 150° self-stress's force densities
# (the strings', the bars' found; or all of them from `prestress --json`), a geometry whose
# `prestress` has one feasible self-stress state with those force densities; force
# densities that admit no 3-D form exit 3; bad files exit 2.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
py=/usr/bin/python3
rm -rf "$work"; mkdir -p "$work"
data=$src/tests/statics/data
"$bin" formfind "$data/prism130.yaml" -o "$work/form.yaml" > "$work/out"; ok test $? -eq 0
ok grep -q "bar 1 density   -15 N/m" "$work/out"
"$bin" prestress "$work/form.yaml" --json "$work/p.json" > /dev/null; ok test $? -eq 0
"$bin" prestress "$data/prism150.yaml" --json "$work/p150.json" > /dev/null; ok test $? -eq 0
ok $py - "$work/p.json" "$work/p150.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert a["self_stress_states"] == 1 and a["feasible"] is True
for x, y in zip(a["force_densities"], b["force_densities"]):
    assert abs(x - y) < 1e-8 * abs(y), (x, y)
PY
# all force densities from prestress --json (scaled by 2: the same form)
$py -c "import json,sys; d=json.load(open(sys.argv[1])); print(json.dumps({'force_densities':[2*x for x in d['force_densities']]}))" "$work/p150.json" > "$work/q2.json"
"$bin" formfind "$data/prism130.yaml" --force-densities "$work/q2.json" -o "$work/form2.yaml" > /dev/null
ok test $? -eq 0
"$bin" prestress "$work/form2.yaml" > "$work/out2"; ok test $? -eq 0
ok grep -q "self-stress states  1" "$work/out2"
# too weak bars: no 3-D form
"$bin" formfind "$data/prism130.yaml" --bar-force-density 10 -o "$work/bad.yaml" > /dev/null 2> "$work/err"
ok test $? -eq 3
ok grep -q "null space" "$work/err"
ok test ! -e "$work/bad.yaml"
# all force densities zero: a zero force-density matrix determines no form (exit 2)
echo '{"force_densities": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}' > "$work/zero.json"
"$bin" formfind "$data/prism130.yaml" --force-densities "$work/zero.json" -o "$work/z.yaml" > "$work/zout" 2> "$work/zerr"
ok test $? -eq 2
ok grep -q "every force density is zero" "$work/zerr"
ok bash -c "! grep -q 'form found' '$work/zout'"
ok test ! -e "$work/z.yaml"
# node 1's members (strings 1, 3, 7, bar 1) all at zero: node 1 is undetermined (exit 2)
echo "0 1 0 1 1 1 0 1 1 0 -1 -1" > "$work/n1.txt"
"$bin" formfind "$data/prism130.yaml" --force-densities "$work/n1.txt" -o "$work/z.yaml" > /dev/null 2> "$work/nerr"
ok test $? -eq 2
ok grep -q "no member of nonzero force density acts on node 1 along x" "$work/nerr"
ok test ! -e "$work/z.yaml"
echo "1 2 3" > "$work/short.txt"
"$bin" formfind "$data/prism130.yaml" --force-densities "$work/short.txt" -o "$work/x.yaml" 2> "$work/err2"
ok test $? -eq 2
ok grep -q "expected 12 finite force densities" "$work/err2"
"$bin" formfind "$data/prism130.yaml" -o "$data/prism130.yaml" 2> /dev/null; ok test $? -eq 2
echo "statics_formfind: $pass passed, $fail failed"
test $fail -eq 0
