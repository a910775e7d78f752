#!/usr/bin/env bash
# tsgflow prestress: the 3-bar prism at 150° has one feasible self-stress state with
# γ_vertical/γ_top = √3 and bars at −γ_vertical, and one mechanism; at 130° it has none
# (exit 3, JSON still written); bad input exits 2; the JSON never overwrites the model.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
py=/usr/bin/python3
rm -rf "$work"; mkdir -p "$work"
data=$src/tests/statics/data
"$bin" prestress "$data/prism150.yaml" --json "$work/p150.json" > "$work/out150"; rc=$?
ok test $rc -eq 0
ok grep -q "self-stress states  1" "$work/out150"
ok $py - "$work/p150.json" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
q = d["force_densities"]
assert d["self_stress_states"] == 1 and d["mechanisms"] == 1 and d["feasible"] is True, d
assert d["rigid_body_modes"] == 6 and d["maxwell_calladine"]["ok"] is True
assert len(q) == 12
for k in range(3):
    assert abs(q[6 + k] / q[3 + k] - math.sqrt(3)) < 1e-9, q
    assert abs(q[9 + k] + q[6 + k]) < 1e-9 * abs(q[6 + k]), q
assert abs(q[6] - 15) < 1e-8, q     # fitted to the model's own prestress
PY
# --json -: stdout holds the JSON alone, the report goes to stderr
"$bin" prestress "$data/prism150.yaml" --json - --target-force 100 > "$work/t.json" 2> "$work/t.err"
ok test $? -eq 0
ok grep -q "self-stress states  1" "$work/t.err"
ok $py -m json.tool "$work/t.json" > /dev/null
ok $py - "$work/t.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert abs(max(abs(x) for x in d["force_densities"]) * 0.6952 - 100) < 0.1, d
PY
"$bin" prestress "$data/prism130.yaml" --json "$work/p130.json" > /dev/null 2> "$work/err130"; rc=$?
ok test $rc -eq 3
ok grep -q "no self-stress state" "$work/err130"
ok grep -q '"self_stress_states": 0' "$work/p130.json"
ok grep -q '"feasible": false' "$work/p130.json"
"$bin" prestress "$data/prism130.yaml" --json - > "$work/s130.json" 2> /dev/null; ok test $? -eq 3
ok $py -m json.tool "$work/s130.json" > /dev/null
# bad input and usage; options of other commands are refused
"$bin" prestress "$data/prism150.yaml" --json 2> /dev/null; ok test $? -eq 2
"$bin" prestress "$data/prism150.yaml" --vacuum 2> "$work/uerr"; ok test $? -eq 2
ok grep -q "unknown option '--vacuum'" "$work/uerr"
"$bin" prestress "$work/missing.yaml" 2> /dev/null; ok test $? -eq 2
"$bin" prestress 2> /dev/null; ok test $? -eq 2
"$bin" prestress "$data/prism150.yaml" --target-force -1 2> /dev/null; ok test $? -eq 2
cp "$data/prism150.yaml" "$work/in.yaml"
"$bin" prestress "$work/in.yaml" --json "$work/in.yaml" > /dev/null 2>&1; ok test $? -eq 2
ok cmp -s "$work/in.yaml" "$data/prism150.yaml"
echo "statics_prestress: $pass passed, $fail failed"
test $fail -eq 0
