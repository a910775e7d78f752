#!/bin/bash
# tsgflow sweep under mpirun (OpenMPI, the helper tsgflow-mpi beside tsgflow): the same
# sweep.csv as the serial run; SIGKILL to mpirun mid-way loses only the cases in progress
# and the rerun completes them. Usage: sweep_mpi.sh TSGFLOW_BIN SOURCE_DIR WORK_DIR
set -u
BIN=$1 SRC=$2 W=$3
rm -rf "$W" && mkdir -p "$W" || exit 1
fail=0
die() { echo "FAIL: $*"; fail=1; }
command -v mpirun >/dev/null || { echo "FAIL: no mpirun (openmpi-bin)"; exit 1; }
[ -x "$(dirname "$BIN")/tsgflow-mpi" ] || { echo "FAIL: tsgflow-mpi not built (libopenmpi-dev)"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_warn_on_fork=0
MPIRUN="mpirun -n 2 --oversubscribe"
cp "$SRC/examples/basic/prism.yaml" "$W/prism.yaml"
cat >"$W/s.yaml" <<'YAML'
format: tsgflow-sweep/1
model: prism.yaml
mode: grid
parameters:
  fluid.velocity: [[0, 0, 0], [1, 0, 0], [3, 0, 0]]
  strings.*.stiffness: [1000, 2000]
simulation: {t_end: 0.3}
YAML
"$BIN" sweep "$W/s.yaml" -o "$W/serial" >/dev/null || die "serial sweep exited $?"
timeout 120 $MPIRUN "$BIN" sweep "$W/s.yaml" -o "$W/mpi" >"$W/mpi.out" 2>&1 || die "mpirun sweep exited $?: $(tail -3 "$W/mpi.out")"
cmp -s "$W/serial/sweep.csv" "$W/mpi/sweep.csv" || die "mpirun -n 2 gives another sweep.csv"
# both ranks took cases (rank 0 runs cases in a child process while it serves rank 1)
grep -q "6 of 6 cases finished" "$W/mpi.out" || die "mpirun output: $(cat "$W/mpi.out")"

# SIGKILL to mpirun mid-way; the rerun completes the sweep
sed -e 's/t_end: 0.3/t_end: 150/' "$W/s.yaml" >"$W/long.yaml"
$MPIRUN "$BIN" sweep "$W/long.yaml" -o "$W/long" >/dev/null 2>&1 &
pid=$! # mpirun itself
for _ in $(seq 200); do
  [ "$(ls "$W"/long/cases/*/exit_status 2>/dev/null | wc -l)" -ge 2 ] && break
  sleep 0.05
done
kill -9 $pid
wait $pid 2>/dev/null
sleep 1
done1=$(ls "$W"/long/cases/*/exit_status 2>/dev/null | wc -l)
[ "$done1" -lt 6 ] || die "every case had finished at the kill: the test shows nothing"
sleep 2 # the ranks must be gone with mpirun: no case finishes after the kill
[ "$(ls "$W"/long/cases/*/exit_status 2>/dev/null | wc -l)" -eq "$done1" ] || die "cases finished after mpirun was killed"
timeout 120 $MPIRUN "$BIN" sweep "$W/long.yaml" -o "$W/long" >"$W/rerun.out" 2>&1 || die "rerun exited $?: $(tail -3 "$W/rerun.out")"
"$BIN" sweep "$W/long.yaml" -o "$W/long_ref" -j 2 >/dev/null || die "reference sweep"
cmp -s "$W/long/sweep.csv" "$W/long_ref/sweep.csv" || die "the resumed sweep.csv differs from an uninterrupted one"

[ $fail -eq 0 ] && echo "sweep_mpi: all checks passed ($done1 of 6 cases finished before the SIGKILL)"
exit $fail
