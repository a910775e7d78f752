#!/usr/bin/env bash
# The README's first example is true: its model (the ```yaml block) run as the README's
# ```console block says prints the lines shown there, but for the wall-clock time.
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
awk '/^```yaml/{f=1;next} /^```/{if(f)exit} f' "$src/README.md" > pendulum.yaml
awk '/^```console/{f=1;next} /^```/{if(f)exit} f' "$src/README.md" > console.txt
cmd=$(head -1 console.txt); ok=1
[ "${cmd%% *}" = '$' ] && [ -s pendulum.yaml ] || { echo "FAIL: README blocks not found"; exit 1; }
# shellcheck disable=SC2086 # the README's command line, split as a shell would
set -- ${cmd#\$ tsgflow }
"$bin" "$@" > got.txt 2>&1 || { echo "FAIL: the README's command failed"; cat got.txt; ok=0; }
mask() { sed -E 's/in [0-9.e+-]+ s wall/in T s wall/'; }
tail -n +2 console.txt | mask > want.masked
mask < got.txt > got.masked
if ! diff -u want.masked got.masked; then echo "FAIL: README transcript differs (above)"; ok=0; fi
[ $ok = 1 ] && echo "README transcript: $(wc -l < got.txt) lines as shown"
[ $ok = 1 ]
