#!/usr/bin/env bash
# tsgflow equilibrium: the paper's Ex. 1 (nodes 1-3 fixed, every string at 5√3 N/m) moves
# to an equilibrium whose written model is at rest (a second run moves nothing and
# `check` sees no residual); --update-rest-lengths keeps the geometry; a free prism under
# gravity has none (exit 3, "no equilibrium found", nothing written); never over the input;
# `check` points to `equilibrium` for Ex. 1 as given, and not for its equilibrium.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
rm -rf "$work"; mkdir -p "$work"
ex1=$src/examples/paper/ex1_free_vacuum.yaml
"$bin" equilibrium "$ex1" -o "$work/eq.yaml" > "$work/out"; rc=$?
ok test $rc -eq 0
ok grep -q "residual" "$work/out"
ok grep -q "max node move   0.000507" "$work/out"
ok grep -q "compression" "$work/out"
ok test -s "$work/eq.yaml"
"$bin" equilibrium "$work/eq.yaml" -o "$work/eq2.yaml" > "$work/out2"; ok test $? -eq 0
move=$(awk '/max node move/ {print $4}' "$work/out2")
ok awk -v m="$move" 'BEGIN { exit !(m < 1e-12) }'
"$bin" check "$ex1" > "$work/check0" 2>&1; ok test $? -eq 0
ok grep -q "the model is not in equilibrium (residual .* N): try \`tsgflow equilibrium\`" "$work/check0"
"$bin" check "$work/eq.yaml" > "$work/check" 2>&1; ok test $? -eq 0
ok bash -c "! grep -q 'not in equilibrium' '$work/check'"
# the given geometry kept, rest lengths changed
"$bin" equilibrium "$ex1" --update-rest-lengths -o "$work/rl.yaml" > "$work/out3"; ok test $? -eq 0
ok grep -q "max node move   0 m" "$work/out3"
"$bin" equilibrium "$work/rl.yaml" -o "$work/rl2.yaml" > "$work/out4"; ok test $? -eq 0
move=$(awk '/max node move/ {print $4}' "$work/out4")
ok awk -v m="$move" 'BEGIN { exit !(m < 1e-12) }'
# default output name next to the input
cp "$ex1" "$work/ex1.yaml"
"$bin" equilibrium "$work/ex1.yaml" > /dev/null; ok test $? -eq 0
ok test -s "$work/ex1.equilibrium.yaml"
ok cmp -s "$work/ex1.yaml" "$ex1"
# failures
"$bin" equilibrium "$src/tests/statics/data/falling.yaml" -o "$work/f.yaml" > /dev/null 2> "$work/err"
ok test $? -eq 3
ok grep -q "no equilibrium found: residual .* after [0-9]* iterations" "$work/err"
ok grep -q "mechanism" "$work/err"
ok test ! -e "$work/f.yaml"
"$bin" equilibrium "$work/ex1.yaml" -o "$work/ex1.yaml" 2> /dev/null; ok test $? -eq 2
ok cmp -s "$work/ex1.yaml" "$ex1"
"$bin" equilibrium "$work/nothing.yaml" 2> /dev/null; ok test $? -eq 2
# the prism twisted 130° has no self-stress: said so, rounding not taken for a push
"$bin" equilibrium "$src/tests/statics/data/prism130.yaml" --update-rest-lengths -o "$work/p130.yaml" > /dev/null 2> "$work/err130"
ok test $? -eq 3
ok grep -q "no self-stress exists at this geometry" "$work/err130"
ok grep -q "would be slack (tension .* N: zero to rounding" "$work/err130"
ok bash -c "! grep -q 'would have to push' '$work/err130'"
ok test ! -e "$work/p130.yaml"
# equilibrium has no --json (refused, not ignored)
"$bin" equilibrium "$ex1" --json - -o "$work/j.yaml" > "$work/jout" 2> "$work/jerr"; ok test $? -eq 2
ok grep -q "unknown option '--json'" "$work/jerr"
ok test ! -s "$work/jout"
echo "statics_equilibrium: $pass passed, $fail failed"
test $fail -eq 0
