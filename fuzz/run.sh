#!/usr/bin/env bash
# Build and run the libFuzzer targets: fuzz/run.sh SECONDS (default 60) runs
# fuzz_loader and fuzz_builder side by side (two cores at most) for SECONDS each.
#
# Build: build-fuzz/ (clang, TSG_BUILD_FUZZ=ON, no tests). Corpora: the working corpus
# build-fuzz/corpus/<target>/ (kept between runs, new inputs are written there) plus the
# read-only seeds: fuzz/corpus/<target>/ and, for the loader, every example model,
# tests/cli/data/ and tests/bad-input/. Findings go to build-fuzz/artifacts/<target>/;
# each crash, leak, timeout or out-of-memory input is minimised and the script exits 1
# naming the reproducers. Replay one with: build-fuzz/fuzz/fuzz_loader FILE
# (TSG_FUZZ_TRACE=1 build-fuzz/fuzz/fuzz_builder FILE prints the builder's operations).
#
# Environment: FUZZ_TARGETS (default "fuzz_loader fuzz_builder"), FUZZ_BUILD (build-fuzz),
# FUZZ_EXTRA (more libFuzzer flags), FUZZ_VALGRIND=1 (then replay the working corpora
# under valgrind too, for reads of uninitialised memory), TMPDIR (the targets' scratch
# directory; default /dev/shm if writable, else /tmp).
# shellcheck disable=SC2034 # the per-target variables are read indirectly
set -uo pipefail
cd "$(dirname "$0")/.." || exit 2
secs=${1:-60}
case $secs in '' | *[!0-9]*) echo "usage: fuzz/run.sh SECONDS" >&2; exit 2 ;; esac
build=${FUZZ_BUILD:-build-fuzz}
targets=${FUZZ_TARGETS:-fuzz_loader fuzz_builder}
cc=${FUZZ_CC:-clang}

if ! command -v "$cc" >/dev/null; then
  echo "fuzz: $cc not found (scripts/setup-deps installs clang and libclang-rt-14-dev)" >&2
  exit 2
fi
mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_C_COMPILER="$cc" -DTSG_BUILD_FUZZ=ON -DTSG_BUILD_TESTS=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$build/configure.log" 2>&1 || {
  cat "$build/configure.log" >&2
  echo "fuzz: cmake configure failed" >&2
  exit 2
}
# shellcheck disable=SC2086
cmake --build "$build" -j 2 --target $targets >"$build/build.log" 2>&1 || {
  tail -n 40 "$build/build.log" >&2
  echo "fuzz: build failed (log $build/build.log)" >&2
  exit 2
}

# one thread per fuzzer; leaks are errors (no suppressions); UB aborts with a stack.
# Leaks inside libfyaml (no frame pointers) show only their first frame; to see whole
# stacks when replaying one, add fast_unwind_on_malloc=0 to ASAN_OPTIONS.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
# the scratch directory of the targets (fuzz_common.h): in memory when /dev/shm is there,
# since the loader's run path (fuzz_run.h) writes and fsyncs a run directory per input
# (twice the inputs per second against an ext4 /tmp)
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
asan=detect_leaks=1:symbolize=1:allocator_may_return_null=1
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
asan_fuzz_loader=${ASAN_OPTIONS:-$asan}
asan_fuzz_builder=${ASAN_OPTIONS:-$asan}

# per-target settings (asan_*, seeds_*, flags_*), read through ${!name} below
common=(-max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1
        -report_slow_units=5)
seeds_fuzz_loader=(fuzz/corpus/loader examples tests/cli/data tests/bad-input)
seeds_fuzz_builder=(fuzz/corpus/builder)
flags_fuzz_loader=(-max_len=16384 -dict=fuzz/loader.dict)
flags_fuzz_builder=(-max_len=2048)

pids=()
for t in $targets; do
  corpus=$build/corpus/${t#fuzz_}
  art=$build/artifacts/${t#fuzz_}
  mkdir -p "$corpus" "$art"
  seeds_var="seeds_${t}[@]"
  flags_var="flags_${t}[@]"
  asan_var="asan_${t}"
  seeds=()
  for d in "${!seeds_var}"; do [ -d "$d" ] && seeds+=("$d"); done
  echo "fuzz: $t for ${secs}s (corpus $corpus, findings $art/, log $build/$t.log)"
  # shellcheck disable=SC2086
  ASAN_OPTIONS=${!asan_var} "$build/fuzz/$t" "${common[@]}" "${!flags_var}" \
    -artifact_prefix="$art/" ${FUZZ_EXTRA:-} "$corpus" "${seeds[@]}" >"$build/$t.log" 2>&1 &
  pids+=($!)
done
rcs=()
for p in "${pids[@]}"; do wait "$p"; rcs+=($?); done

status=0
i=0
for t in $targets; do
  rc=${rcs[$i]}
  i=$((i + 1))
  log=$build/$t.log
  art=$build/artifacts/${t#fuzz_}
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1)
  echo "fuzz: $t: exit $rc, ${execs:-?} inputs run, ${cov:-cov ?}"
  # the artifacts of this run (older ones were reported by earlier runs)
  found=()
  while IFS= read -r f; do found+=("$f"); done < <(grep -Eo "Test unit written to [^ ]+" "$log" |
    sed 's/Test unit written to //' | grep -Ev '/slow-unit-' | sort -u)
  if [ "$rc" -ne 0 ] || [ ${#found[@]} -gt 0 ]; then
    status=1
    grep -E "^(==[0-9]+==ERROR|SUMMARY|.*runtime error|.*fuzz contract violated|ALARM|.*out-of-memory)" "$log" |
      head -5 | sed "s/^/fuzz: $t: /"
    [ ${#found[@]} -eq 0 ] && echo "fuzz: $t: failed without a reproducer (see $log)"
    for f in "${found[@]}"; do
      [ -f "$f" ] || continue
      min=$f.min
      case $(basename "$f") in
        crash-* | leak-*)
          asan_var="asan_${t}"
          ASAN_OPTIONS=${!asan_var} "$build/fuzz/$t" -minimize_crash=1 -max_total_time=60 -timeout=10 -rss_limit_mb=2048 \
            -exact_artifact_path="$min" "$f" >"$f.minimize.log" 2>&1 ;;
      esac
      echo "fuzz: $t: REPRODUCER $f"
      [ -s "$min" ] && echo "fuzz: $t: minimised    $min ($(wc -c <"$min") bytes)"
    done
  fi
done
# FUZZ_VALGRIND=1: replay the working corpora under valgrind (uninitialised reads, which
# ASan and UBSan do not see), with the uninstrumented library
if [ "${FUZZ_VALGRIND:-0}" = 1 ]; then
  replays=""
  for t in $targets; do replays="$replays ${t}_replay"; done
  # shellcheck disable=SC2086
  cmake --build "$build" -j 2 --target $replays >>"$build/build.log" 2>&1 || {
    tail -n 40 "$build/build.log" >&2
    echo "fuzz: replay build failed (log $build/build.log)" >&2
    exit 2
  }
  for t in $targets; do
    log=$build/${t}_valgrind.log
    valgrind -q --error-exitcode=1 --track-origins=yes --num-callers=30 --leak-check=full \
      --errors-for-leak-kinds=definite,indirect \
      "$build/fuzz/${t}_replay" "$build/corpus/${t#fuzz_}" >"$log" 2>&1
    rc=$?
    echo "fuzz: $t under valgrind: exit $rc ($(grep -c 'ERROR SUMMARY\|^==[0-9]*== [A-Z]' "$log") reports, log $log)"
    [ $rc -ne 0 ] && status=1
  done
fi
if [ $status -ne 0 ]; then
  echo "fuzz: FAILED: replay with $build/fuzz/TARGET REPRODUCER" >&2
else
  echo "fuzz: no crash, leak, timeout or out-of-memory in ${secs}s per target"
fi
exit $status
