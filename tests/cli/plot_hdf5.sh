#!/usr/bin/env bash
# `tsgflow plot` on a run that wrote results.h5 only: the same figures as from the CSV,
# and a clear refusal when the HDF5 file lacks what the figures need.
set -euo pipefail
BIN=$1 SRC=$2 WORK=$3
D=$WORK/plot_hdf5
rm -rf "$D" && mkdir -p "$D"
M=$SRC/examples/paper/ex1_free_water.yaml
fail() { echo "FAIL: $*"; exit 1; }

"$BIN" run "$M" -o "$D/h5" --output-format hdf5 --t-end 0.2 --quiet >/dev/null 2>&1 || fail "run hdf5"
[ -f "$D/h5/results.h5" ] && [ ! -e "$D/h5/trajectory.csv" ] || fail "hdf5 run wrote a CSV"
"$BIN" plot "$D/h5" >"$D/list.txt" || fail "plot from results.h5"
for f in coordinates velocities bar_length_error timelapse; do
  grep -q "$f.png" "$D/list.txt" || fail "$f.png not listed"
  [ -s "$D/h5/$f.png" ] || fail "$f.png not written"
done

# positions only: the velocities figure cannot be drawn -> exit 2 with the reason
"$BIN" run "$M" -o "$D/pos" --output-format hdf5 --quantities positions --t-end 0.2 --quiet \
  >/dev/null 2>&1 || fail "run positions only"
set +e
"$BIN" plot "$D/pos" >/dev/null 2>"$D/err.txt"
rc=$?
set -e
[ "$rc" = 2 ] || fail "plot of a positions-only results.h5 gave exit $rc, want 2"
grep -q "positions and velocities of every node" "$D/err.txt" || fail "message: $(cat "$D/err.txt")"
echo "plot_hdf5: ok"
