#!/usr/bin/env bash
# Run the benchmarks of a build dir (configured with -DTSG_BUILD_BENCH=ON, Release) and
# print one table; record it in bench/results/<machine>.md and .csv.
#
#   bash bench/run.sh BUILD_DIR
#
# Environment: TSG_BENCH_MACHINE names the machine (default: arch-cores-cpu model),
# TSG_BENCH_COMMIT the commit measured (default: git rev-parse of the source tree),
# TSG_BENCH_QUICK=1 runs the small sizes only (a smoke test, nothing recorded).
# Heavy runs go one at a time: the machine may have only two cores.
set -euo pipefail
BUILD=${1:?usage: bench/run.sh BUILD_DIR}
SRC=$(cd "$(dirname "$0")/.." && pwd)
BIN=$BUILD/bench
[ -x "$BIN/bench_scale" ] || { echo "bench/run.sh: $BIN/bench_scale not built" >&2; exit 1; }

cpu=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: //' || echo unknown)
slug=$(echo "$cpu" | tr 'A-Z' 'a-z' | sed 's/([^)]*)//g; s/[^a-z0-9]\+/-/g; s/^-//; s/-$//' | cut -c1-32)
MACHINE=${TSG_BENCH_MACHINE:-$(uname -m)-$(nproc)cpu-$slug}
QUICK=${TSG_BENCH_QUICK:-0}
OUT=$BUILD/bench-results
mkdir -p "$OUT"
CSV=$OUT/$MACHINE.csv
MD=$OUT/$MACHINE.md
if [ "$QUICK" = 1 ]; then SIZES="3 30 99 300"; else SIZES="3 30 99 300 999 3000 9999 30000"; fi

LOAD0=$(cut -d' ' -f1-3 /proc/loadavg)
echo "bench: machine $MACHINE ($cpu, $(nproc) cores); load average at start: $LOAD0"
start=$(date +%s)

# ---- 1. cost against size --------------------------------------------------------------
"$BIN/bench_scale" tower1 3 --no-sim --header | head -1 >"$CSV"
# Every size simulates the same interval, [0.01 s, 1.01 s]: the cost per simulated second
# depends on the phase of the motion (the grid's early strings switch more often: its
# 30,000 bars took 690 steps per second over [0.01, 0.11] and 572 over [0.01, 1.01]).
for kind in tower1 tower2 grid; do
  for b in $SIZES; do
    "$BIN/bench_scale" "$kind" "$b" --sim-time 1 | tee -a "$CSV" >/dev/null
    echo "  $kind $b bars done ($(($(date +%s) - start)) s)"
  done
done
# the dense paths for comparison, on small constrained models
for b in 3 30; do
  for s in lu pi; do
    "$BIN/bench_scale" tower2 "$b" --solver "$s" --sim-time 1 | sed "s/^tower2,/tower2-$s,/" >>"$CSV"
  done
done

# ---- 2. a 3,000-bar class-2 tower in water: 1 s from rest, not scaled ------------------
if [ "$QUICK" = 1 ]; then T3K=$("$BIN/bench_scale" tower2 300 --warmup 0 --sim-time 1)
else T3K=$("$BIN/bench_scale" tower2 3000 --warmup 0 --sim-time 1); fi

# ---- 2b. stiff towers: bdf (sparse preconditioner) against dp45 and `method: auto` -------
# docs/numerics.md §4.6: class-2 towers, k = 1e6 N/m, light (10) and heavy (1e4 N·s/m)
# cable damping, 0.1 s; one configuration per process (its own peak memory).
STIFF=""
if [ -x "$BIN/bench_stiff" ]; then
  if [ "$QUICK" = 1 ]; then SBARS="30"; else SBARS="300 3000"; fi
  for b in $SBARS; do
    for c in 10 1e4; do
      for meth in dp45 bdf auto; do
        line=$("$BIN/bench_stiff" --bars "$b" --k 1e6 --c "$c" --t-end 0.1 --method "$meth" 2>&1) ||
          line="bench_stiff --bars $b --c $c --method $meth failed: $line"
        STIFF="$STIFF$line"$'\n'
      done
      echo "  stiff tower $b bars, c = $c done ($(($(date +%s) - start)) s)"
    done
  done
fi

# ---- 3. Ex. 1 in water at 1e-6 m -------------------------------------------------------
EX1=$OUT/ex1.csv
"$BIN/bench_ex1" --repeats 7 >"$EX1"
FIXED=$("$BIN/bench_fixed_step" "$SRC" 2>&1) || FIXED="bench_fixed_step failed: $FIXED"

# ---- 4. MuJoCo side by side ------------------------------------------------------------
MJ=""
if [ -x "$BIN/mujoco_compare" ]; then
  MJ=$("$BIN/mujoco_compare" $([ "$QUICK" = 1 ] && echo --quick) 2>&1) || MJ="mujoco_compare failed: $MJ"
fi

# ---- 5. whole processes, paired rounds (bench/proc_time.c) -----------------------------
# start-up (the spawn floor /bin/true, `tsgflow --version`, a run of 1 ms), and Ex. 1 in
# water at 1e-6 m as a user runs it: `tsgflow run` at the loosest dp45 rtol of section 3
# against mujoco_run (Ex. 1 as MJCF at the largest RK4 step reaching 1e-6 m in section 4),
# both writing their trajectory every 0.01 s.
PROC=""
if [ -x "$BIN/proc_time" ] && [ -x "$BUILD/tsgflow" ]; then
  MODEL=$SRC/tests/cli/data/prism_water.yaml
  RT=$(awk -F, '$1 == "ex1" && $2 == "dp45" { print $3 }' "$EX1")
  RT=${RT:-1e-5}
  AT=$(awk -v r="$RT" 'BEGIN { printf "%g", r / 100 }')
  PD=$(mktemp -d)
  set -- -- true /bin/true -- version "$BUILD/tsgflow" --version \
    -- run_1ms "$BUILD/tsgflow" run "$MODEL" --t-end 0.001 -o "$PD/a" --quiet --no-progress \
    -- ex1_tsgflow "$BUILD/tsgflow" run "$MODEL" --rtol "$RT" --atol "$AT" -o "$PD/b" --quiet --no-progress
  # the same 1 ms run into a directory in memory: without the file system's cost of the run
  # directory's safety (temporary files, renames, fsync; docs/benchmarks.md §4)
  SHM=""
  if [ -d /dev/shm ] && [ -w /dev/shm ]; then
    SHM=$(mktemp -d /dev/shm/tsgflow-bench.XXXXXX)
    set -- "$@" -- run_1ms_tmpfs "$BUILD/tsgflow" run "$MODEL" --t-end 0.001 -o "$SHM/a" --quiet --no-progress
  fi
  NLIBS=$(ldd "$BUILD/tsgflow" 2>/dev/null | grep -c '=>' || true)
  MJH=""
  if [ -x "$BIN/mujoco_run" ] && [ -x "$BIN/mujoco_compare" ]; then
    MJH=$(echo "$MJ" | awk -F'|' '/Ex\. 1 in water/ { w = 1 }
      w && /^\| MuJoCo/ && /h = / { sub(/.*h = /, "", $3); sub(/ s.*/, "", $3); print $3; exit }')
    MJH=${MJH:-0.00142857142857}
    "$BIN/mujoco_compare" --write-ex1-mjcf "$PD/ex1.xml" "$MJH"
    set -- "$@" -- ex1_mujoco "$BIN/mujoco_run" "$PD/ex1.xml" 5 0.01 "$PD/mj.csv"
  fi
  PROC=$("$BIN/proc_time" --rounds "$([ "$QUICK" = 1 ] && echo 5 || echo 31)" --csv "$@")
  rm -rf "$PD" ${SHM:+"$SHM"}
fi

# ---- the table ---------------------------------------------------------------------------
fit() { # least-squares slope of log(column) against log(bars), 30 <= bars <= 30000
  awk -F, -v k="$1" -v col="$2" 'NR > 1 && $1 == k && $2 >= 30 && $2 <= 30000 && $col > 0 {
      x = log($2); y = log($col); n++; sx += x; sy += y; sxx += x * x; sxy += x * y }
    END { if (n >= 2) printf "%.3f", (n * sxy - sx * sy) / (n * sxx - sx * sx); else printf "n/a" }' "$CSV"
}
{
  echo "# tsgflow benchmarks on $MACHINE"
  echo
  echo "$cpu, $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo); $(date -u +%Y-%m-%d);"
  echo "commit ${TSG_BENCH_COMMIT:-$(git -C "$SRC" rev-parse --short HEAD 2>/dev/null || echo unknown)}; load average at the start: $LOAD0;"
  echo "written by \`make bench\` (bench/run.sh). Times: rhs = median CPU time of one tsgi_dyn_eval();"
  echo "sim = tsg_sim_advance, dp45, rtol 1e-6, atol 1e-8, per simulated second (CPU and wall),"
  echo "measured over [0.01 s, 0.01 s + T] and scaled by 1/T; memory = peak RSS of the process."
  echo
  echo "## Cost against size (water, pseudo-random loads, see bench/bench_common.h)"
  echo
  echo "| model | bars | strings | rows of P | solver | rhs (µs) | rhs per bar (ns) | T (s) | steps/s | events/s | rhs/s | sim CPU per s (s) | sim wall per s (s) | peak RSS (MB) |"
  echo "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  awk -F, 'NR > 1 { printf "| %s | %d | %d | %d | %s | %.2f | %.0f | %g | %.0f | %.0f | %.0f | %.4g | %.4g | %.1f |\n",
      $1, $2, $3, $4, $5, $7, $7 * 1000 / $2, $11, $14 / $11, $20 / $11, $15 / $11, $17, $16, $18 }' "$CSV"
  echo
  echo "Fitted exponents p of cost ∝ bars^p (least squares of log cost against log bars, 30 to 30,000 bars):"
  echo
  echo "| model | rhs | sim CPU per simulated second | sim wall per simulated second |"
  echo "|---|---:|---:|---:|"
  for kind in tower1 tower2 grid; do
    echo "| $kind | $(fit "$kind" 7) | $(fit "$kind" 17) | $(fit "$kind" 16) |"
  done
  echo
  echo "## A class-2 tower in water, 1 s simulated from rest (not scaled)"
  echo
  echo "$T3K" | awk -F, '{ printf "%d bars, %d constraint rows, solver %s: %.2f s wall (%.2f s CPU) for 1 s, %d steps, %d rhs evaluations, set-up %.3f s, peak RSS %.1f MB\n",
      $2, $4, $5, $12, $13, $14, $15, $6 + $9, $18 }'
  echo
  if [ -n "$STIFF" ]; then
    echo "## Stiff towers: bdf against dp45 (bench/bench_stiff.c, docs/numerics.md §4.6)"
    echo
    echo "Class-2 towers fixed at the bottom, in water, k = 1e6 N/m, 0.1 s simulated, rtol 1e-6,"
    echo "atol 1e-9; CPU time of the run and the process's peak memory; \`auto\` prints its pick."
    echo
    echo '```'
    printf '%s' "$STIFF"
    echo '```'
    echo
  fi
  echo "## The paper's Ex. 1 in water: 5 s at 1e-6 m on nodes 4–6"
  echo
  grep '^reference\|^motion\|^rcond' "$EX1" | awk -F, '/^reference/ { printf "Reference: Dormand-Prince 5(4), rtol 1e-12, atol 1e-14 (%d steps); Verner 6(5) at the same tolerances differs from it by %s m.\n", $6, $5 }
      /^motion/ { printf "Motion of nodes 4-6: %s.\n", $3 }
      /^rcond/ { printf "Conditioning at t = 0 (tsgi_dyn_rcond, 1-norm estimates): %s, %s, i.e. %s and %s.\n", $2, $3, $4, $5 }'
  echo
  echo "| method | loosest rtol (atol = rtol/100) | max error nodes 4–6 (m) | steps | wall, median of 7 (ms) |"
  echo "|---|---:|---:|---:|---:|"
  awk -F, '$1 == "ex1" { printf "| %s | %s | %s | %s | %.2f |\n", $2, $3, $5, $6, $7 * 1000 }' "$EX1"
  echo
  echo "Scan (one run each): method, rtol, max error (m), steps, wall (s)"
  echo
  echo '```'
  awk -F, '$1 == "scan" { printf "%-10s %-9s %-9s %6d %8.4f\n", $2, $3, $5, $6, $7 }' "$EX1"
  echo '```'
  echo
  echo "## Fixed steps (tsg_sim_step, rk4 and verlet) on Ex. 1 in water against dp45"
  echo
  echo '```'
  echo "$FIXED"
  echo '```'
  if [ -n "$MJ" ]; then
    echo
    echo "## Side by side with MuJoCo (bench/mujoco_compare.c)"
    echo
    echo "$MJ"
  fi
  if [ -n "$PROC" ]; then
    echo
    echo "## Whole processes, side by side (bench/proc_time.c, paired rounds)"
    echo
    echo "Ex. 1 in water, 5 s, 1e-6 m on nodes 4-6: \`tsgflow run\` (dp45, rtol $RT, atol $AT) and"
    echo "mujoco_run (RK4, h = ${MJH:-n/a} s), each writing its trajectory every 0.01 s."
    echo "CPU = user + system of the process and its threads."
    echo
    echo "| process | runs | wall median (ms) | wall min (ms) | CPU median (ms) | CPU min (ms) |"
    echo "|---|---:|---:|---:|---:|---:|"
    echo "$PROC" | awk -F, '{ printf "| %s | %d | %.2f | %.2f | %.2f | %.2f |\n", $2, $3, $4, $5, $6, $7 }'
    echo "$PROC" | awk -F, '{ w[$2] = $4; c[$2] = $6 }
      END { if (("ex1_mujoco" in w) && w["ex1_tsgflow"] > 0)
              printf "\nMuJoCo / tsgflow, whole process: %.2f× (wall median), %.2f× (CPU median).\n",
                w["ex1_mujoco"] / w["ex1_tsgflow"], c["ex1_mujoco"] / c["ex1_tsgflow"]
            printf "Start-up of a run above the spawn floor (run_1ms - true, CPU median): %.2f ms; of tsgflow --version: %.2f ms.\n",
              c["run_1ms"] - c["true"], c["version"] - c["true"]
            if ("run_1ms_tmpfs" in c)
              printf "The same run into a directory on tmpfs: %.2f ms above the spawn floor.\n", c["run_1ms_tmpfs"] - c["true"] }'
    echo "Shared objects loaded by \`tsgflow\` at start (ldd, the loader and the vDSO excluded): ${NLIBS:-n/a}."
  fi
  echo
  echo "Total benchmark time: $(($(date +%s) - start)) s."
} >"$MD"
cat "$MD"
if [ "$QUICK" != 1 ]; then
  mkdir -p "$SRC/bench/results"
  cp "$MD" "$CSV" "$SRC/bench/results/"
  echo "bench: recorded in bench/results/$MACHINE.md and .csv"
fi
