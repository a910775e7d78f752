#!/usr/bin/env bash
# make mutate: deliberate physics mutations, one at a time, each on a copy of the tree
# built once in a temporary directory; the test suite must kill every one (fail).
# Exits 1 if any mutation survives, 2 if a mutation no longer applies (the code moved).
#   usage: bash tests/mutate/run.sh [SOURCE_DIR]   (MUTATE_TESTS: ctest -R regex, default all)
set -u
src=$(cd "${1:-$(dirname "$0")/../..}" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/tsg-mutate.XXXXXX")
trap 'rm -rf "$work"' EXIT
# file | exact text | replacement | what the mutation breaks
mutations=(
  "src/fluid/fluid.c|v3_scale(vn, -f->c_pressure * 0.5 * rho * l * d * vn_norm, fR);|v3_scale(vn, f->c_pressure * 0.5 * rho * l * d * vn_norm, fR);|pressure drag sign"
  "src/fluid/fluid.c|v3_scale(vn, -f->c_pressure * 0.5 * rho * l * d * vn_norm, fR);|v3_scale(vn, -f->c_pressure * 0.25 * rho * l * d * vn_norm, fR);|pressure drag halved"
  "src/fluid/fluid.c|v3_axpy(-2.7 * f->c_tangential * l * sqrt(|v3_axpy(-1.35 * f->c_tangential * l * sqrt(|Taylor friction halved"
  "src/fluid/fluid.c|v3_axpy(-2.7 * f->c_tangential * l * sqrt(|v3_axpy(2.7 * f->c_tangential * l * sqrt(|Taylor friction sign"
  "src/fluid/fluid.c|vn_norm / 12.0, tauR);|vn_norm / 6.0, tauR);|drag torque doubled"
  "src/fluid/fluid.c|                                                             : 1.0;|                                                             : 2.0;|crossflow coupling factor 2"
  "src/fluid/fluid.c|v3_axpy(-in->mA, munk, tauR);|v3_axpy(in->mA, munk, tauR);|Munk moment sign"
  "src/fluid/fluid.c|v3_axpy(in->mA * v3_dot(wxb, vn) * in->inv_l2, in->b, fR);|(void)wxb;|kirchhoff axial term removed"
  "src/fluid/fluid.c|if (f->buoyancy) v3_axpy(-f->density * volume, g, fR);|if (f->buoyancy) v3_axpy(f->density * volume, g, fR);|buoyancy sign"
  "src/fluid/fluid.c|v3_scale(vn, -fl->c_pressure * 0.5 * rho * l * d * vnn, F);|v3_scale(vn, -fl->c_pressure * 0.25 * rho * l * d * vnn, F);|string drag halved"
  "src/model/model.c|m->mA[i] = m->fluid.c_added_mass *|m->mA[i] = 0 * m->fluid.c_added_mass *|added mass removed"
  "src/forces/forces.c|double spring = -gr->stiffness * depth;|double spring = -0.5 * gr->stiffness * depth;|ground stiffness halved"
  "src/forces/forces.c|double fz = spring - gr->damping * zd;|double fz = spring + gr->damping * zd;|ground damping sign"
  "src/forces/forces.c|double c = gr->friction * fn /|double c = 0.5 * gr->friction * fn /|ground friction halved"
  "src/forces/forces.c|double zeta = m->s_mu[s] * v3_dot(sd, sv) / l2;|double zeta = 0 * m->s_mu[s] * v3_dot(sd, sv) / l2;|string damping removed"
)
echo "tsg mutate: copying and building the tree in $work"
(cd "$src" && tar --exclude='./build*' --exclude=./.git --exclude=./out -cf - .) | tar -xf - -C "$work" || exit 2
cmake -S "$work" -B "$work/_mutate_build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$work/build.log" 2>&1 &&
  cmake --build "$work/_mutate_build" -j 2 >>"$work/build.log" 2>&1 || { tail -20 "$work/build.log"; exit 2; }
survived=0 killed=0
for m in "${mutations[@]}"; do
  IFS='|' read -r file from to what <<<"$m"
  f="$work/$file"
  cp "$f" "$f.orig"
  n=$(grep -cF -- "$from" "$f")
  if [ "$n" != 1 ]; then
    echo "ERROR: mutation '$what' does not apply: '$from' found $n times in $file"; exit 2
  fi
  FROM="$from" TO="$to" perl -0pi -e 's/\Q$ENV{FROM}\E/$ENV{TO}/' "$f"
  cmp -s "$f" "$f.orig" && { echo "ERROR: mutation '$what' changed nothing"; exit 2; }
  if ! cmake --build "$work/_mutate_build" -j 2 >"$work/mut.log" 2>&1; then
    echo "killed   $what (does not build)"; killed=$((killed + 1))
  elif (cd "$work/_mutate_build" && ctest -j 2 --stop-on-failure ${MUTATE_TESTS:+-R "$MUTATE_TESTS"} \
        >"$work/ctest.log" 2>&1); then
    echo "SURVIVED $what ($file: '$from' -> '$to')"; survived=$((survived + 1))
  else
    echo "killed   $what by $(grep -m1 -oE '[0-9]+ - [A-Za-z0-9_]+' "$work/ctest.log" | sed 's/.* - //')"
    killed=$((killed + 1))
  fi
  mv "$f.orig" "$f"
done
cmake --build "$work/_mutate_build" -j 2 >/dev/null 2>&1
echo "tsg mutate: $killed killed, $survived survived of ${#mutations[@]}"
[ "$survived" -eq 0 ]
