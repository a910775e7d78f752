#!/usr/bin/env bash
# The layering (docs/architecture.md): the command line (cli/), the plot library (plot/),
# the bindings (python/, octave/) and the benchmarks (bench/) stand on the public headers
# of include/ only. Each #include "..." there must name a public header (tsgflow*.h), a
# header of the same directory or another package's header; one that is a header of src/
# (core/..., model/..., io/...) is private and fails this test. Exception: the benchmark programs that measure
# internals on purpose, listed in bench/CMakeLists.txt as TSG_BENCH_INTERNAL (and the
# headers only they include).
bin=$1; src=$2; work=$3; fail=0
: "$bin" "$work"
internal=$(sed -n 's/^ *set(TSG_BENCH_INTERNAL \(.*\))/\1/p' "$src/bench/CMakeLists.txt" 2>/dev/null)
checked=0
for dir in cli plot python octave bench; do
  [ -d "$src/$dir" ] || continue
  while IFS= read -r -d '' f; do
    rel=${f#"$src/"}
    base=$(basename "$f"); stem=${base%.*}
    if [ "$dir" = bench ] && [[ " $internal " == *" $stem "* || " $internal " == *" $base "* ]]; then
      continue
    fi
    checked=$((checked + 1))
    here=$(dirname "$f")
    while IFS= read -r line; do
      h=$(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' <<< "$line")
      [ -n "$h" ] || continue
      case "$h" in
        tsgflow.h | tsgflow_*.h) [ -f "$src/include/$h" ] && continue ;;
      esac
      [ -f "$here/$h" ] && [[ "$h" != */* ]] && continue
      # a header of another package (e.g. Octave's "mex.h"): not ours to judge
      [ -e "$src/src/$h" ] || [ -n "$(find "$src/src" -name "$(basename "$h")" -print -quit)" ] || continue
      echo "FAIL: $rel includes \"$h\", a private header (use include/ only)"
      fail=$((fail + 1))
    done < <(grep -E '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$f")
  done < <(find "$src/$dir" -type f \( -name '*.c' -o -name '*.h' \) -print0)
done
echo "$checked files checked, $fail private includes"
[ "$checked" -gt 0 ] && [ $fail -eq 0 ]
