#!/usr/bin/env bash
# Install the library into a temporary prefix and build tiny consumers against it: with
# CMake's find_package(tsgflow), shared and static (tsgflow::tsgflow_static, whose
# dependencies the package finds itself), and with pkg-config, shared and static
# (`pkg-config --static`: Requires.private/Libs.private), and a consumer of the plot
# library (tsgflow::plot). The static consumers must not need libtsgflow.so.
bin=$1; src=$2; work=$3; pass=0; fail=0
ok() { if "$@"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL: $*"; fi; }
build=$(dirname "$bin")
rm -rf "$work"; mkdir -p "$work/consumer"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"; ok test $? -eq 0
ok test -f "$work/prefix/include/tsgflow.h"
cat > "$work/consumer/main.c" <<'C'
#include <stdio.h>
#include <tsgflow.h>
int main(void) {
  tsg_model *m = NULL;
  double a[3] = {0, 0, 0}, b[3] = {1, 0, 0};
  if (tsg_model_create(&m)) return 1;
  tsg_model_add_node(m, a, NULL);
  tsg_model_add_node(m, b, NULL);
  tsg_bar_def bar = tsg_default_bar();
  bar.nodes[0] = 1;
  bar.nodes[1] = 2;
  tsg_model_add_bar(m, &bar);
  int st = tsg_model_finalize(m);
  printf("tsgflow %s: %s\n", tsg_version(), tsg_status_string(st));
  tsg_model_destroy(&m);
  return st;
}
C
cat > "$work/consumer/CMakeLists.txt" <<'C'
cmake_minimum_required(VERSION 3.16)
project(consumer C)
find_package(tsgflow REQUIRED)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE tsgflow::tsgflow)
add_executable(consumer_static main.c)
target_link_libraries(consumer_static PRIVATE tsgflow::tsgflow_static)
add_executable(consumer_plot plot.c)
target_link_libraries(consumer_plot PRIVATE tsgflow::plot)
C
cat > "$work/consumer/plot.c" <<'C'
#include <stdio.h>
#include <tsgflow_plot.h>
int main(void) {
  tsg_trajectory tr;
  char err[256];
  /* a missing file is an I/O error with a message, not a crash */
  int st = tsg_trajectory_read("no-such-file.csv", &tr, err, sizeof err);
  printf("tsgflow-plot %s: %s\n", tsg_version(), st == TSG_ERR_IO ? "ok" : "unexpected");
  return st == TSG_ERR_IO ? 0 : 1;
}
C
# under the sanitizer build the consumers are built with the same flags
san=$(echo "${TSG_SANITIZE_FLAGS:-}" | tr ';' ' ')
cmake -S "$work/consumer" -B "$work/consumer/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_C_FLAGS="$san" -DCMAKE_EXE_LINKER_FLAGS="$san" > "$work/c.log" 2>&1 \
  && cmake --build "$work/consumer/build" >> "$work/c.log" 2>&1; ok test $? -eq 0
libs="$work/prefix/lib:$work/prefix/lib/x86_64-linux-gnu"
LD_LIBRARY_PATH="$libs" "$work/consumer/build/consumer" | grep -q "tsgflow .*: ok"; ok test $? -eq 0
"$work/consumer/build/consumer_static" | grep -q "tsgflow .*: ok"; ok test $? -eq 0
ldd "$work/consumer/build/consumer_static" | grep -q libtsgflow; ok test $? -ne 0
LD_LIBRARY_PATH="$libs" "$work/consumer/build/consumer_plot" | grep -q "tsgflow-plot .*: ok"; ok test $? -eq 0
pc=$(find "$work/prefix" -name tsgflow.pc | head -1); ok test -n "$pc"
PKG_CONFIG_PATH=$(dirname "$pc") cc $san "$work/consumer/main.c" -o "$work/consumer/pkg" \
  $(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs tsgflow) 2>>"$work/c.log"; ok test $? -eq 0
LD_LIBRARY_PATH=$(dirname "$(dirname "$pc")") "$work/consumer/pkg" | grep -q ": ok"; ok test $? -eq 0
# static: libtsgflow.a by name, its dependencies from Requires.private/Libs.private
static_libs=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --static --libs tsgflow | sed 's/-ltsgflow\b/-l:libtsgflow.a/')
ok test -n "$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --print-requires-private tsgflow)"
cc $san "$work/consumer/main.c" -o "$work/consumer/pkg_static" \
  $(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags tsgflow) $static_libs 2>>"$work/c.log"; ok test $? -eq 0
"$work/consumer/pkg_static" | grep -q ": ok"; ok test $? -eq 0
ldd "$work/consumer/pkg_static" | grep -q libtsgflow; ok test $? -ne 0
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
