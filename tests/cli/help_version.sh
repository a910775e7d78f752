#!/usr/bin/env bash
# tsgflow --help / --version / unknown command / subcommand --help.
bin=$1; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
out=$("$bin" --help); rc=$?
ok test $rc -eq 0
for w in check run generate paper plot "exit status"; do ok grep -q -- "$w" <<<"$out"; done
ver=$("$bin" --version); ok test $? -eq 0
ok grep -Eq '^tsgflow [0-9]+\.[0-9]+\.[0-9]+$' <<<"$ver"
"$bin" frobnicate >/dev/null 2>&1; ok test $? -eq 2
"$bin" >/dev/null 2>&1; ok test $? -eq 2
for c in check run generate paper plot; do "$bin" $c --help >/dev/null; ok test $? -eq 0; done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
