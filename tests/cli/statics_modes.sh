#!/usr/bin/env bash
# tsgflow modes: the paper's Ex. 1 in water and in vacuum (6 modes each, sorted, the
# frequency ratio √((mb + mA)/mb) with mA = ρ π (d/2)² l), the JSON keys and shapes, the
# mode-shape figures; a free prism lists its 6 rigid-body modes as zero modes; a model
# with no equilibrium exits 3.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
py=/usr/bin/python3
rm -rf "$work"; mkdir -p "$work"
"$bin" modes "$src/examples/paper/ex1_free_water.yaml" --json "$work/w.json" -o "$work/fig" > "$work/out"; rc=$?
ok test $rc -eq 0
ok grep -q "in the fluid" "$work/out"
ok grep -q "in vacuum" "$work/out"
ok test -s "$work/fig/mode_01.png"
ok test -s "$work/fig/mode_06.png"
ok $py - "$work/w.json" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
w, v = d["modes"], d["vacuum"]["modes"]
assert d["medium"] == "fluid" and len(w) == 6 and len(v) == 6, (len(w), len(v))
f = [m["frequency_hz"] for m in w]
assert f == sorted(f) and f[0] > 0
assert d["zero_modes"] == [] and d["vacuum"]["zero_modes"] == []
L = 0.6952  # the paper's bar length (generated geometry: 0.69521...)
ratio = math.sqrt((0.5 + 1000 * math.pi * 0.02 ** 2 * L) / 0.5)
for a, b in zip(v, w):
    assert abs(a["frequency_hz"] / b["frequency_hz"] / ratio - 1) < 1e-4, (a, b)
for m in w:
    assert len(m["shape"]) == 6 and all(len(s) == 3 for s in m["shape"])
    assert m["shape"][0] == [0, 0, 0]           # node 1 is fixed
    assert abs(max(math.hypot(*s) for s in m["shape"]) - 1) < 1e-12
    assert m["damping_ratio"] >= 0
PY
"$bin" modes "$src/tests/statics/data/prism150.yaml" --at-given-state --json "$work/f.json" > /dev/null
ok test $? -eq 0
ok $py - "$work/f.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["medium"] == "vacuum" and len(d["zero_modes"]) == 6 and len(d["modes"]) == 9, d.keys()
assert all(m["frequency_hz"] == 0 for m in d["zero_modes"])
PY
# --json -: stdout holds the JSON alone (both media), the report goes to stderr
"$bin" modes "$src/examples/paper/ex1_free_water.yaml" --json - > "$work/s.json" 2> "$work/s.err"
ok test $? -eq 0
ok grep -q "in vacuum" "$work/s.err"
ok $py - "$work/s.json" "$work/w.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert a == b
PY
"$bin" modes "$src/tests/statics/data/falling.yaml" > /dev/null 2> "$work/err"; ok test $? -eq 3
ok grep -q "no equilibrium found" "$work/err"
"$bin" modes "$src/tests/statics/data/prism150.yaml" --json "$src/tests/statics/data/prism150.yaml" 2> /dev/null
ok test $? -eq 2
"$bin" modes "$src/tests/statics/data/prism150.yaml" --update-rest-lengths 2> "$work/uerr"
ok test $? -eq 2
ok grep -q "unknown option '--update-rest-lengths'" "$work/uerr"
echo "statics_modes: $pass passed, $fail failed"
test $fail -eq 0
