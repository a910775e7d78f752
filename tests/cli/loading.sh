#!/usr/bin/env bash
# Bounded loading (issue: reliability II): every file within the 64 MiB limit loads or is
# refused in time and memory linear in its size, whatever libfyaml does:
#  1. runs of blanks that libfyaml 0.7 parses in quadratic time (after a closing bracket
#     or quote, after ':' in a flow collection, after '-', '?', an anchor or a tag):
#     trailing ones load (64 KiB: 4-5 s before, 128 KiB: 86 s), long ones before more
#     text are refused with the reason, both at once;
#  2. deep flow nesting is refused before libfyaml allocates for it wherever it starts
#     (after an anchor, an alias, a tag, a quoted scalar, a lone CR);
#  3. linear: 4x the input takes at most about 4x the time and the memory stays within
#     20x the file size (docs/reliability.md states the bound);
#  4. directives: unknown ones, and any after the end of the document ('...'), refused;
#     double-quoted scalars with very many escapes refused (libfyaml's memory per escape).
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
note() { echo "note: $*"; }
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
pendulum=$src/tests/cli/data/pendulum.yaml
limit_ok=1
if [ -n "${TSG_SANITIZE_FLAGS:-}" ] || ldd "$bin" 2>/dev/null | grep -q 'libasan\|libtsan'; then
  limit_ok=0; note "sanitised binary: no memory limit, no timing bounds"
fi
limited() { if [ $limit_ok = 1 ]; then (ulimit -v 1048576; "$@"); else "$@"; fi; }
blanks() { head -c "$1" /dev/zero | tr '\0' ' '; }
now() { date +%s%N; }
# check FILE within SECONDS (wall): exit status in $rc, stderr in FILE.err
timed_check() {
  local t0; t0=$(now)
  limited "$bin" check "$1" > /dev/null 2> "$1.err"; rc=$?
  ms=$(( ($(now) - t0) / 1000000 ))
  if [ $limit_ok = 1 ]; then ok test $ms -le $(( $2 * 1000 )); fi
}
nodes='nodes: [[0, 0, 0], [0.0998334166, 0, -0.9950041653]]'
rest() { tail -n +5 "$pendulum"; }

# ---- 1. slow blanks ------------------------------------------------------------------------
sp=$(blanks 65536)
{ echo 'format: tsgflow/1'; echo "$nodes$sp"; rest; } > trailing.yaml       # valid: loads
timed_check trailing.yaml 2; ok test $rc -eq 0
{ echo 'format: tsgflow/1'; echo "$nodes$sp# c"; rest; } > trailing-comment.yaml
timed_check trailing-comment.yaml 2; ok test $rc -eq 0
{ echo "format: 'tsgflow/1'$sp"; echo "$nodes"; rest; } > trailing-quote.yaml
timed_check trailing-quote.yaml 2; ok test $rc -eq 0
{ echo 'format: tsgflow/1'; echo "nodes: [[0, 0, 0]$sp, [0.0998334166, 0, -0.9950041653]$sp]"; rest; } > before-comma.yaml
timed_check before-comma.yaml 2; ok test $rc -eq 0                               # moved: loads
for pat in "description: {a:${sp}b}" "description: [[a]${sp}: b]" "description: &x${sp}[a]" \
           "description: !!str${sp}a" "- ${sp}[a]" "'a'${sp}: b"; do
  { echo 'format: tsgflow/1'; echo "$nodes"; echo "$pat"; rest; } > slow.yaml
  timed_check slow.yaml 2; ok test $rc -eq 2
  ok grep -q "^slow.yaml:3:[0-9]*: error: more than 16 blanks in a row after" slow.yaml.err
done
# at the limit (16) the file loads and means the same
{ echo 'format: tsgflow/1'; echo "$nodes"; echo "bars: [{nodes: [1, 2], mass:$(blanks 16)1.0, diameter: 0.02}]"; tail -n +6 "$pendulum"; } > sixteen.yaml
"$bin" check sixteen.yaml > /dev/null; ok test $? -eq 0

# ---- 2. deep nesting, wherever it starts -----------------------------------------------------
deep=$(head -c 1048576 /dev/zero | tr '\0' '[')
for start in '&a ' '*a ' '!!seq ' "'q' " '"q" ' $'\r'; do
  { echo 'format: tsgflow/1'; printf 'description: %s%s\n' "$start" "$deep"; } > deep.yaml
  timed_check deep.yaml 5; ok test $rc -eq 2
  # the depth message, or a syntax error for text after a quoted scalar: one line, at once
  ok grep -Eq "^deep.yaml:[0-9]+:[0-9]+: error: (nesting deeper than 64 levels|YAML syntax error: .+)" deep.yaml.err
  ok test "$(wc -l < deep.yaml.err)" -eq 1
done

# ---- 3. linear in time and memory -----------------------------------------------------------
gen() { # pattern, bytes: a valid-looking model with a long flow list of that pattern
  { echo 'format: tsgflow/1'; echo "$nodes"; printf 'description: ['
    yes "$1" | head -c "$2" | tr -d '\n'; echo '0]'; rest; } > "lin-$3.yaml"
}
if [ $limit_ok = 1 ] && [ -x /usr/bin/time ]; then
  for pat in "[a]$(blanks 15), " "{a:$(blanks 16)b}, " "&a 1, "; do
    gen "$pat" 524288 1; gen "$pat" 2097152 4
    /usr/bin/time -f "%e %M" -o t1 "$bin" check lin-1.yaml > /dev/null 2>&1
    /usr/bin/time -f "%e %M" -o t4 "$bin" check lin-4.yaml > /dev/null 2>&1
    read -r s1 m1 < <(tail -n 1 t1); read -r s4 m4 < <(tail -n 1 t4)
    echo "pattern '$pat': 0.5 MiB ${s1} s ${m1} KB, 2 MiB ${s4} s ${m4} KB"
    ok awk -v a="$s1" -v b="$s4" 'BEGIN { exit !(b <= 6 * a + 0.5) }'   # linear (4x), with slack
    ok test "$m4" -le $(( 20 * 2048 + 16384 ))                          # 20x the file + 16 MB
  done
else
  note "no /usr/bin/time or a sanitised binary: the linearity measurements are not run"
fi

# ---- 4. directives, escapes ------------------------------------------------------------------
{ cat "$pendulum"; echo '...'; echo '%FOO bar'; } > after-end.yaml
"$bin" check after-end.yaml > /dev/null 2> after-end.err; ok test $? -eq 2
ok grep -q "^after-end.yaml:10:1: error: a YAML directive after the end of the document" after-end.err
{ echo '%FOO bar'; echo '---'; cat "$pendulum"; } > unknown-directive.yaml
"$bin" check unknown-directive.yaml > /dev/null 2> unknown.err; ok test $? -eq 2
ok grep -q "^unknown-directive.yaml:1:1: error: unknown YAML directive '%FOO'" unknown.err
{ echo '%YAML 1.2'; echo '---'; cat "$pendulum"; } > yaml-directive.yaml
"$bin" check yaml-directive.yaml > /dev/null; ok test $? -eq 0
{ cat "$pendulum"; printf 'description: "'; yes 'x\"' | head -n 20000 | tr -d '\n'; echo '"'; } > escapes.yaml
"$bin" check escapes.yaml > /dev/null 2> escapes.err; ok test $? -eq 2
ok grep -q "error: more than 10000 escapes" escapes.err
{ cat "$pendulum"; printf 'description: "'; yes 'x\"' | head -n 100 | tr -d '\n'; echo '"'; } > few-escapes.yaml
"$bin" check few-escapes.yaml > /dev/null; ok test $? -eq 0
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
