#!/usr/bin/env bash
# The light run path (issue #12 §1, docs/benchmarks.md §4): tsgflow maps neither PLplot nor
# HDF5 nor OpenBLAS; results.h5 comes from the module libtsgflow-hdf5.so found beside the
# program or the library, with one line of error when it is missing; every command that
# tsgflow does not do itself runs in tsgflow-full beside it, and says so when that is gone.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
build=$(cd "$(dirname "$bin")" && pwd)
model=$src/tests/cli/data/prism_water.yaml
rm -rf "$work"; mkdir -p "$work"

# nothing heavy mapped at start (the sanitizer build links the shared libraries)
san=$(echo "${TSG_SANITIZE_FLAGS:-}" | tr ';' ' ')
heavy="libplplot libhdf5 libcurl"
[ -z "$san" ] && heavy="$heavy libopenblas libgfortran libquadmath libtsgflow"
libs=$(ldd "$bin")
for heavy in $heavy; do
  echo "$libs" | grep -q "$heavy"; ok test $? -ne 0
done
ok test -x "$build/tsgflow-full"
ok test -f "$build/libtsgflow-hdf5.so"

# HDF5 output through the module beside the program, read back by plot (tsgflow-full)
"$bin" run "$model" --t-end 0.02 -o "$work/h5" --output-format hdf5 --quiet --no-progress
ok test $? -eq 0
ok test -s "$work/h5/results.h5"
"$bin" plot "$work/h5" > "$work/plot.out" 2>&1; ok test $? -eq 0
ok test -s "$work/h5/coordinates.png"

# a module that cannot be loaded: exit 2, one line naming it
TSGFLOW_HDF5_MODULE=$work/none.so "$bin" run "$model" --t-end 0.02 -o "$work/bad" \
  --output-format hdf5 --quiet --no-progress 2> "$work/bad.err"
ok test $? -eq 2
ok test "$(wc -l < "$work/bad.err")" -eq 1
grep -q "libtsgflow-hdf5.so" "$work/bad.err"; ok test $? -eq 0

# the program alone in a directory: CSV runs work, HDF5 and handed-over commands say why not
mkdir -p "$work/alone"
cp "$bin" "$work/alone/tsgflow"
if ! ldd "$work/alone/tsgflow" | grep -q "not found"; then
  "$work/alone/tsgflow" run "$model" --t-end 0.02 -o "$work/csv" --quiet --no-progress
  ok test $? -eq 0
  ok test -s "$work/csv/trajectory.csv"
  "$work/alone/tsgflow" plot "$work/csv" 2> "$work/alone.err"
  ok test $? -eq 1
  grep -q "tsgflow-full" "$work/alone.err"; ok test $? -eq 0
  LD_LIBRARY_PATH="" "$work/alone/tsgflow" run "$model" --t-end 0.02 -o "$work/h5b" \
    --output-format hdf5 --quiet --no-progress 2> "$work/alone_h5.err"
  code=$?
  # found only if an installed copy of the same version is in the library path
  if [ $code -ne 0 ]; then
    ok test $code -eq 2
    grep -q "libtsgflow-hdf5.so" "$work/alone_h5.err"; ok test $? -eq 0
  fi
fi

# a program linked with the shared library finds the module beside libtsgflow.so
cat > "$work/consumer.c" <<'C'
#include <stdio.h>
#include <tsgflow.h>
#include <tsgflow_output.h>
int main(int argc, char **argv) {
  char err[512];
  tsg_model *m = NULL;
  if (argc < 3 || tsg_model_load(argv[1], &m, err, sizeof err)) return 2;
  tsg_output_options o;
  tsg_model_output_options(m, &o);
  o.format = TSG_FORMAT_HDF5;
  tsg_output *w = NULL;
  tsg_status st = tsg_output_open(m, &o, argv[2], NULL, &w, err, sizeof err);
  if (st) fprintf(stderr, "%s\n", err);
  tsg_output_close(&w);
  tsg_model_destroy(&m);
  return st ? 1 : 0;
}
C
if cc $san -I"$src/include" "$work/consumer.c" -o "$work/consumer" -L"$build" -ltsgflow \
     -Wl,-rpath,"$build" 2> "$work/cc.log"; then
  mkdir -p "$work/lib_h5"
  "$work/consumer" "$model" "$work/lib_h5"; ok test $? -eq 0
  ok test -s "$work/lib_h5/results.h5"
  ldd "$work/consumer" | grep -q libhdf5; ok test $? -ne 0
else
  echo "note: no shared-library consumer ($(head -1 "$work/cc.log"))"
fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
